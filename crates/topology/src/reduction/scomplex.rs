//! The S-complex being reduced: the cells still present, with the number of faces and
//! cofaces each has among them, and the work queues of the two reductions.
//!
//! An S-complex (Mrozek & Batko 2009) is a set S of cells of a chain complex with the
//! boundary restricted to S: ∂_S x = the part of ∂x on cells of S. Removing a coreduction or
//! a collapse pair leaves again an S-complex whose restricted boundary squares to zero (see
//! the [parent module](super)); this file only keeps the books: which cells are present,
//! their counts, and which cells became candidates for either reduction.

use stokes_complex::{CellComplex, Incidence};

/// The state of a removed cell.
const ABSENT: u64 = u64::MAX;

/// One coface, in the state word.
const COFACE: u64 = 1 << 32;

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
    /// `state[k][i]`: for a cell (k, i) in S, its number of faces in S (low 32 bits) and of
    /// cofaces in S (high 32 bits); [`ABSENT`] once removed. One word per cell, so that a
    /// neighbour's update is one memory access.
    state: Vec<Vec<u64>>,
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
        let state = nf
            .iter()
            .zip(&ncf)
            .map(|(f, cf)| {
                f.iter()
                    .zip(cf)
                    .map(|(&f, &cf)| f as u64 | (cf as u64) << 32)
                    .collect()
            })
            .collect();
        let mut s = SComplex {
            dim,
            faces,
            cofaces,
            state,
            coreducible: Default::default(),
            collapsible: Vec::new(),
        };
        for k in 0..=dim {
            for i in 0..nf[k].len() as u32 {
                if nf[k][i as usize] == 1 {
                    s.coreducible.push_back((k, i));
                }
                if ncf[k][i as usize] == 1 {
                    s.collapsible.push((k, i));
                }
            }
        }
        Ok(Some(s))
    }

    /// The number of k-cells of the whole complex (present or not).
    pub(super) fn num_cells(&self, k: usize) -> usize {
        self.state[k].len()
    }

    /// True when the cell is still in S.
    pub(super) fn is_present(&self, (k, i): Cell) -> bool {
        self.state[k][i as usize] != ABSENT
    }

    /// The number of faces of the cell in S (the cell must be present).
    pub(super) fn num_faces(&self, (k, i): Cell) -> u32 {
        self.state[k][i as usize] as u32
    }

    /// The number of cofaces of the cell in S (the cell must be present).
    pub(super) fn num_cofaces(&self, (k, i): Cell) -> u32 {
        (self.state[k][i as usize] >> 32) as u32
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
            .find(|&(f, _)| self.state[k - 1][f as usize] != ABSENT)
    }

    /// The one coface of `cell` still in S (the cell must have exactly one).
    pub(super) fn only_coface(&self, cell: Cell) -> Option<u32> {
        let k = cell.0;
        self.cofaces(cell)
            .iter()
            .copied()
            .find(|&c| self.state[k + 1][c as usize] != ABSENT)
    }

    /// Removes the cells from S (each present), updating the counts of their faces and
    /// cofaces and queueing those that now have exactly one face or coface left.
    pub(super) fn remove(&mut self, cells: &[Cell]) {
        for &(k, i) in cells {
            debug_assert!(self.state[k][i as usize] != ABSENT);
            self.state[k][i as usize] = ABSENT;
        }
        for &(k, i) in cells {
            if k < self.dim {
                let (ptr, idx) = &self.cofaces[k];
                let up = &mut self.state[k + 1];
                for &c in &idx[ptr[i as usize] as usize..ptr[i as usize + 1] as usize] {
                    let st = &mut up[c as usize];
                    if *st != ABSENT {
                        *st -= 1;
                        if *st as u32 == 1 {
                            self.coreducible.push_back((k + 1, c));
                        }
                    }
                }
            }
            if let Some(b) = self.faces[k] {
                let r = b.col_ptr()[i as usize]..b.col_ptr()[i as usize + 1];
                let down = &mut self.state[k - 1];
                for &f in &b.row_indices()[r] {
                    let st = &mut down[f as usize];
                    if *st != ABSENT {
                        *st -= COFACE;
                        if *st >> 32 == 1 {
                            self.collapsible.push((k - 1, f));
                        }
                    }
                }
            }
        }
    }

    /// The cells of degree k still in S, increasing.
    pub(super) fn remaining(&self, k: usize) -> Vec<u32> {
        (0..self.state[k].len() as u32)
            .filter(|&i| self.state[k][i as usize] != ABSENT)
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
