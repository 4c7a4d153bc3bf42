//! Cubical complexes: pixel grids, voxel grids and their subcomplexes, addressed by
//! Khalimsky (doubled) coordinates.

use crate::{CellComplex, ComplexError, Incidence};

const ABSENT: u32 = u32::MAX;

/// A cubical complex in a regular grid of 1, 2 or 3 axes: the closure of a set of top cells
/// (pixels, voxels), or the whole grid.
///
/// **Khalimsky coordinates.** A grid of `size = [n₀, n₁, n₂]` top cells has the doubled
/// coordinate range `0..=2nᵢ` on each axis; the cell at doubled coordinates `c` has dimension
/// equal to the number of odd coordinates, and top cell `p` (pixel column x, row y, slice z)
/// sits at `c = 2p + 1`. Vertex `c` is embedded at `origin + spacing · c/2`.
///
/// **Numbering.** The cells of each degree are numbered in increasing linear Khalimsky index
/// `c₀ + (2n₀+1)(c₁ + (2n₁+1)c₂)` (first axis fastest). For a full grid this makes the top
/// cells row-major: pixel `(x, y)` of a `w × h` image is 2-cell `x + w·y`, and vertex `(i, j)`
/// is 0-cell `i + (w+1)j`.
///
/// **Orientation.** A k-cell spanning axes a₁ < … < aₖ is oriented by e_{a₁} ∧ … ∧ e_{aₖ};
/// ∂c = Σⱼ (−1)^(j−1) ([c + e_{aⱼ}] − [c − e_{aⱼ}]). So edges point along +axis, and a pixel's
/// boundary runs (+x, +y, −x, −y): counter-clockwise in the (x, y) frame, which with image rows
/// growing along +y is clockwise on screen.
///
/// ```
/// use stokes_complex::{CellComplex, CubicalComplex};
/// let g = CubicalComplex::grid(&[4, 3], 1.0).unwrap(); // a 4 × 3 pixel image
/// assert_eq!(g.cell_counts(), vec![20, 31, 12]);
/// assert_eq!(g.euler_characteristic(), 1);
/// ```
#[derive(Clone, Debug)]
pub struct CubicalComplex {
    axes: usize,
    size: [usize; 3],
    kext: [usize; 3],
    spacing: f64,
    origin: [f64; 3],
    index: Vec<u32>,
    cells: [Vec<u32>; 4],
    boundary: Vec<Incidence>,
}

impl CubicalComplex {
    /// The full grid of `size` top cells (1 to 3 axes) with the given spacing, origin 0.
    ///
    /// # Errors
    /// [`ComplexError::InvalidGrid`] for a zero or too large size, a non-positive spacing.
    pub fn grid(size: &[usize], spacing: f64) -> Result<Self, ComplexError> {
        let n: usize = size.iter().product();
        Self::from_mask(size, &vec![true; n], spacing)
    }

    /// The closure of the top cells where `mask` is true. `mask` is row-major with the first
    /// axis fastest (an image's pixels row by row; a volume's voxels slice by slice).
    ///
    /// # Errors
    /// [`ComplexError::InvalidGrid`] as for [`grid`](Self::grid);
    /// [`ComplexError::LengthMismatch`] if the mask does not have one entry per top cell;
    /// [`ComplexError::Empty`] if no top cell is selected.
    pub fn from_mask(size: &[usize], mask: &[bool], spacing: f64) -> Result<Self, ComplexError> {
        let axes = size.len();
        if !(1..=3).contains(&axes) {
            return Err(ComplexError::InvalidGrid(format!(
                "{axes} axes; 1, 2 or 3 are supported"
            )));
        }
        if size.contains(&0) {
            return Err(ComplexError::InvalidGrid(format!(
                "size {size:?} has a zero extent"
            )));
        }
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(ComplexError::InvalidGrid(format!(
                "spacing {spacing} must be positive and finite"
            )));
        }
        let mut sz = [1usize; 3];
        let mut kext = [1usize; 3];
        let mut total: usize = 1;
        for a in 0..axes {
            sz[a] = size[a];
            kext[a] = size[a]
                .checked_mul(2)
                .and_then(|v| v.checked_add(1))
                .ok_or_else(|| ComplexError::InvalidGrid("size overflows".into()))?;
            total = total
                .checked_mul(kext[a])
                .ok_or_else(|| ComplexError::InvalidGrid("size overflows".into()))?;
        }
        if total >= ABSENT as usize {
            return Err(ComplexError::TooLarge(total));
        }
        let ntop: usize = sz[..axes].iter().product();
        if mask.len() != ntop {
            return Err(ComplexError::LengthMismatch {
                what: "top-cell mask",
                expected: ntop,
                got: mask.len(),
            });
        }
        if !mask.iter().any(|&m| m) {
            return Err(ComplexError::Empty);
        }
        let lin = |c: [usize; 3]| c[0] + kext[0] * (c[1] + kext[1] * c[2]);
        // mark the closure of every selected top cell
        let mut present = vec![false; total];
        let span = |a: usize| if a < axes { 3 } else { 1 };
        for (p, &m) in mask.iter().enumerate() {
            if !m {
                continue;
            }
            let px = [p % sz[0], (p / sz[0]) % sz[1], p / (sz[0] * sz[1])];
            let base = [
                if axes > 0 { 2 * px[0] } else { 0 },
                if axes > 1 { 2 * px[1] } else { 0 },
                if axes > 2 { 2 * px[2] } else { 0 },
            ];
            for dz in 0..span(2) {
                for dy in 0..span(1) {
                    for dx in 0..span(0) {
                        present[lin([base[0] + dx, base[1] + dy, base[2] + dz])] = true;
                    }
                }
            }
        }
        let mut index = vec![ABSENT; total];
        let mut cells: [Vec<u32>; 4] = Default::default();
        for (l, &p) in present.iter().enumerate() {
            if !p {
                continue;
            }
            let c = [
                l % kext[0],
                (l / kext[0]) % kext[1],
                l / (kext[0] * kext[1]),
            ];
            let k = c.iter().filter(|&&x| x % 2 == 1).count();
            index[l] = cells[k].len() as u32;
            cells[k].push(l as u32);
        }
        drop(present);
        let stride = [1usize, kext[0], kext[0] * kext[1]];
        let mut boundary = Vec::with_capacity(axes);
        for k in 1..=axes {
            let mut rows = Vec::with_capacity(cells[k].len() * 2 * k);
            let mut signs = Vec::with_capacity(cells[k].len() * 2 * k);
            for &l in &cells[k] {
                let l = l as usize;
                let c = [
                    l % kext[0],
                    (l / kext[0]) % kext[1],
                    l / (kext[0] * kext[1]),
                ];
                let mut j = 0;
                for a in 0..axes {
                    if c[a] % 2 == 0 {
                        continue;
                    }
                    let s: i8 = if j % 2 == 0 { 1 } else { -1 };
                    rows.push(index[l - stride[a]]);
                    signs.push(-s);
                    rows.push(index[l + stride[a]]);
                    signs.push(s);
                    j += 1;
                }
            }
            boundary.push(Incidence::from_fixed_columns(
                cells[k - 1].len(),
                2 * k,
                rows,
                signs,
            ));
        }
        Ok(CubicalComplex {
            axes,
            size: sz,
            kext,
            spacing,
            origin: [0.0; 3],
            index,
            cells,
            boundary,
        })
    }

    /// Moves the embedding so that Khalimsky coordinate 0 sits at `origin`.
    pub fn with_origin(mut self, origin: [f64; 3]) -> Self {
        self.origin = origin;
        self
    }

    /// The number of axes of the grid.
    pub fn axes(&self) -> usize {
        self.axes
    }

    /// The grid size in top cells per axis (unused axes are 1).
    pub fn size(&self) -> [usize; 3] {
        self.size
    }

    /// The grid spacing h (the side of a top cell).
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// The embedding origin.
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }

    /// The Khalimsky coordinates of the k-cell `i`.
    ///
    /// # Panics
    /// If the cell does not exist.
    pub fn khalimsky(&self, k: usize, i: usize) -> [usize; 3] {
        let l = self.cells[k][i] as usize;
        let e = self.kext;
        [l % e[0], (l / e[0]) % e[1], l / (e[0] * e[1])]
    }

    /// The cell at Khalimsky coordinates `c` as `(degree, index)`, if present.
    pub fn cell_at(&self, c: [usize; 3]) -> Option<(usize, usize)> {
        if (0..3).any(|a| c[a] >= self.kext[a]) {
            return None;
        }
        let l = c[0] + self.kext[0] * (c[1] + self.kext[1] * c[2]);
        let i = self.index[l];
        (i != ABSENT).then(|| (c.iter().filter(|&&x| x % 2 == 1).count(), i as usize))
    }

    /// The top cell covering grid cell (pixel / voxel) `p`, if present.
    pub fn top_cell(&self, p: [usize; 3]) -> Option<usize> {
        let c = [2 * p[0] + 1, 2 * p[1] + 1, 2 * p[2] + 1];
        let c = [
            c[0],
            if self.axes > 1 { c[1] } else { 0 },
            if self.axes > 2 { c[2] } else { 0 },
        ];
        self.cell_at(c)
            .and_then(|(k, i)| (k == self.axes).then_some(i))
    }

    /// The position of vertex `v`.
    pub fn vertex_position(&self, v: usize) -> [f64; 3] {
        let c = self.khalimsky(0, v);
        [
            self.origin[0] + self.spacing * (c[0] / 2) as f64,
            self.origin[1] + self.spacing * (c[1] / 2) as f64,
            self.origin[2] + self.spacing * (c[2] / 2) as f64,
        ]
    }
}

impl CellComplex for CubicalComplex {
    fn cell_shape(&self) -> crate::CellShape {
        crate::CellShape::Cube
    }

    fn dim(&self) -> usize {
        self.axes
    }

    fn num_cells(&self, k: usize) -> usize {
        if k <= 3 { self.cells[k].len() } else { 0 }
    }

    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        if k == 0 || k > self.axes {
            return Err(ComplexError::DegreeOutOfRange { k, dim: self.axes });
        }
        Ok(&self.boundary[k - 1])
    }

    /// The 2ᵏ corners. For k = 2 the boundary loop in the cell's orientation
    /// (c−e₁−e₂, c+e₁−e₂, c+e₁+e₂, c−e₁+e₂); otherwise in binary order, bit j of the position
    /// choosing the + side of the j-th spanned axis (so an edge is `[tail, head]`).
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        let c = self.khalimsky(k, i);
        let odd: Vec<usize> = (0..3).filter(|&a| c[a] % 2 == 1).collect();
        let corner = |m: usize| {
            let mut q = c;
            for (j, &a) in odd.iter().enumerate() {
                if m >> j & 1 == 1 {
                    q[a] += 1;
                } else {
                    q[a] -= 1;
                }
            }
            self.cell_at(q).map(|(_, v)| v as u32).unwrap_or(ABSENT)
        };
        if k == 2 {
            vec![corner(0), corner(1), corner(3), corner(2)]
        } else {
            (0..1usize << k).map(corner).collect()
        }
    }
}
