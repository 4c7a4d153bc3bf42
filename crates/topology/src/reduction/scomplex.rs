//! The S-complex being reduced: the cells still present, with the number of faces and
//! cofaces each has among them, and the work queues of the two reductions.
//!
//! An S-complex (Mrozek & Batko 2009) is a set S of cells of a chain complex with the
//! boundary restricted to S: ∂_S x = the part of ∂x on cells of S. Removing a coreduction or
//! a collapse pair leaves again an S-complex whose restricted boundary squares to zero (see
//! the [parent module](super)); this file only keeps the books: which cells are present,
//! their counts, and which cells became candidates for either reduction.

use stokes_complex::{CellComplex, Incidence};

/// A cell as (degree, index in that degree).
pub(super) type Cell = (usize, u32);

/// The cell incidences as flat arrays, the present cells and their counts.
pub(super) struct SComplex<'a> {
    /// The top degree.
    dim: usize,
    /// `faces[k]` for 1 ≤ k ≤ dim: ∂ₖ (column = the faces of a k-cell with their signs);
    /// `faces[0]` is unused.
    faces: Vec<Option<&'a Incidence>>,
    /// `cofaces[k]` for k < dim: the cofaces of every k-cell in compressed form
    /// (`ptr`, `idx`), the transpose of ∂ₖ₊₁ without signs.
    cofaces: Vec<(Vec<u32>, Vec<u32>)>,
    /// `present[k][i]`: cell (k, i) is still in S.
    present: Vec<Vec<bool>>,
    /// `nf[k][i]`: the number of faces of (k, i) in S.
    nf: Vec<Vec<u32>>,
    /// `ncf[k][i]`: the number of cofaces of (k, i) in S.
    ncf: Vec<Vec<u32>>,
    /// Cells that had exactly one face in S when queued (candidates for a coreduction).
    pub(super) coreducible: std::collections::VecDeque<Cell>,
    /// Cells that had exactly one coface in S when queued (candidates for a collapse).
    pub(super) collapsible: Vec<Cell>,
}

impl<'a> SComplex<'a> {
    /// The whole complex as an S-complex; `None` if an incidence count does not fit `u32`.
    pub(super) fn new<C: CellComplex + ?Sized>(
        c: &'a C,
    ) -> Result<Option<Self>, stokes_complex::ComplexError> {
        let dim = c.dim();
        let mut faces = vec![None];
        for k in 1..=dim {
            faces.push(Some(c.boundary(k)?));
        }
        let mut nf = Vec::with_capacity(dim + 1);
        let mut ncf = Vec::with_capacity(dim + 1);
        let mut cofaces = Vec::with_capacity(dim);
        for k in 0..=dim {
            let n = c.num_cells(k);
            nf.push(match faces[k] {
                Some(b) => b
                    .col_ptr()
                    .windows(2)
                    .map(|w| (w[1] - w[0]) as u32)
                    .collect(),
                None => vec![0; n],
            });
            if k < dim {
                let Some(up) = faces[k + 1] else {
                    return Ok(None);
                };
                if u32::try_from(up.nnz()).is_err() {
                    return Ok(None);
                }
                let (ptr, idx) = transpose_pattern(n, up);
                ncf.push(ptr.windows(2).map(|w| w[1] - w[0]).collect());
                cofaces.push((ptr, idx));
            } else {
                ncf.push(vec![0; n]);
            }
        }
        let present = (0..=dim).map(|k| vec![true; c.num_cells(k)]).collect();
        let mut s = SComplex {
            dim,
            faces,
            cofaces,
            present,
            nf,
            ncf,
            coreducible: Default::default(),
            collapsible: Vec::new(),
        };
        for k in 0..=dim {
            for i in 0..s.nf[k].len() as u32 {
                if s.nf[k][i as usize] == 1 {
                    s.coreducible.push_back((k, i));
                }
                if s.ncf[k][i as usize] == 1 {
                    s.collapsible.push((k, i));
                }
            }
        }
        Ok(Some(s))
    }

    /// The number of k-cells of the whole complex (present or not).
    pub(super) fn num_cells(&self, k: usize) -> usize {
        self.present[k].len()
    }

    /// True when the cell is still in S.
    pub(super) fn is_present(&self, (k, i): Cell) -> bool {
        self.present[k][i as usize]
    }

    /// The number of faces of the cell in S.
    pub(super) fn num_faces(&self, (k, i): Cell) -> u32 {
        self.nf[k][i as usize]
    }

    /// The number of cofaces of the cell in S.
    pub(super) fn num_cofaces(&self, (k, i): Cell) -> u32 {
        self.ncf[k][i as usize]
    }

    /// The faces of a cell of degree ≥ 1 in the whole complex, with their signs.
    pub(super) fn faces(&self, (k, i): Cell) -> impl Iterator<Item = (u32, i8)> + '_ {
        let b = self.faces[k].expect("faces of a cell of degree ≥ 1");
        let r = b.col_ptr()[i as usize]..b.col_ptr()[i as usize + 1];
        b.row_indices()[r.clone()]
            .iter()
            .copied()
            .zip(b.signs()[r].iter().copied())
    }

    /// The cofaces of a cell of degree < dim in the whole complex.
    pub(super) fn cofaces(&self, (k, i): Cell) -> &[u32] {
        let (ptr, idx) = &self.cofaces[k];
        &idx[ptr[i as usize] as usize..ptr[i as usize + 1] as usize]
    }

    /// The one face of `cell` still in S, with its sign (the cell must have exactly one).
    pub(super) fn only_face(&self, cell: Cell) -> Option<(u32, i8)> {
        let k = cell.0;
        self.faces(cell)
            .find(|&(f, _)| self.present[k - 1][f as usize])
    }

    /// The one coface of `cell` still in S (the cell must have exactly one).
    pub(super) fn only_coface(&self, cell: Cell) -> Option<u32> {
        let k = cell.0;
        self.cofaces(cell)
            .iter()
            .copied()
            .find(|&c| self.present[k + 1][c as usize])
    }

    /// Removes the cells from S (each present), updating the counts of their faces and
    /// cofaces and queueing those that now have exactly one face or coface left.
    pub(super) fn remove(&mut self, cells: &[Cell]) {
        for &(k, i) in cells {
            debug_assert!(self.present[k][i as usize]);
            self.present[k][i as usize] = false;
        }
        for &(k, i) in cells {
            if k < self.dim {
                let (ptr, idx) = &self.cofaces[k];
                for &c in &idx[ptr[i as usize] as usize..ptr[i as usize + 1] as usize] {
                    let c = c as usize;
                    if self.present[k + 1][c] {
                        self.nf[k + 1][c] -= 1;
                        if self.nf[k + 1][c] == 1 {
                            self.coreducible.push_back((k + 1, c as u32));
                        }
                    }
                }
            }
            if let Some(b) = self.faces[k] {
                let r = b.col_ptr()[i as usize]..b.col_ptr()[i as usize + 1];
                for &f in &b.row_indices()[r] {
                    let f = f as usize;
                    if self.present[k - 1][f] {
                        self.ncf[k - 1][f] -= 1;
                        if self.ncf[k - 1][f] == 1 {
                            self.collapsible.push((k - 1, f as u32));
                        }
                    }
                }
            }
        }
    }

    /// The cells of degree k still in S, increasing.
    pub(super) fn remaining(&self, k: usize) -> Vec<u32> {
        (0..self.present[k].len() as u32)
            .filter(|&i| self.present[k][i as usize])
            .collect()
    }
}

/// The sparsity pattern of the transpose of `b` (`nrows` rows): for every row, the columns
/// where it has an entry, in increasing order, as compressed (`ptr`, `idx`).
fn transpose_pattern(nrows: usize, b: &Incidence) -> (Vec<u32>, Vec<u32>) {
    let mut ptr = vec![0u32; nrows + 1];
    for &r in b.row_indices() {
        ptr[r as usize + 1] += 1;
    }
    for i in 0..nrows {
        ptr[i + 1] += ptr[i];
    }
    let mut next = ptr.clone();
    let mut idx = vec![0u32; b.nnz()];
    let cp = b.col_ptr();
    let rows = b.row_indices();
    for j in 0..b.ncols() {
        for &r in &rows[cp[j]..cp[j + 1]] {
            let p = &mut next[r as usize];
            idx[*p as usize] = j as u32;
            *p += 1;
        }
    }
    (ptr, idx)
}
