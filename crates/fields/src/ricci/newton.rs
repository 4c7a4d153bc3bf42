//! The Newton system of the flow, assembled into a fixed pattern and refactorised in place.

use super::flow::Flow;
use super::ptolemy::Triangulation;
use crate::FieldsError;
use faer::sparse::{Pair, SparseColMat, SymbolicSparseColMat};
use stokes_dec::solve::SpdSolver;

/// The Newton system: the lower-triangle pattern of H over the free vertices, the CSC slot of
/// every (face, corner, corner) contribution, and the factorisation; the pattern and the
/// symbolic analysis are rebuilt only when the triangulation changed (a flip), else the
/// values are refilled in place and refactorised without allocation.
pub(super) struct Newton {
    pub(super) index: Vec<usize>,
    pub(super) n_free: usize,
    pub(super) built_for: Option<usize>,
    /// For face f and corners (x, y) with both vertices free and row ≥ column: the CSC slot,
    /// in the order the contributions are generated.
    pub(super) slots: Vec<usize>,
    pub(super) values: Vec<f64>,
    pub(super) solver: Option<SpdSolver>,
    pub(super) rhs: Vec<f64>,
}

impl Newton {
    pub(super) fn new(free: &[bool]) -> Self {
        let mut index = vec![usize::MAX; free.len()];
        let mut n = 0;
        for (v, &f) in free.iter().enumerate() {
            if f {
                index[v] = n;
                n += 1;
            }
        }
        Newton {
            index,
            n_free: n,
            built_for: None,
            slots: Vec::new(),
            values: Vec::new(),
            solver: None,
            rhs: Vec::new(),
        }
    }

    /// Calls `visit(x, y, row, col)` for every contribution of face `f` to the lower triangle.
    #[inline]
    pub(super) fn contributions(
        &self,
        t: &Triangulation,
        f: usize,
        mut visit: impl FnMut(usize, usize, usize, usize),
    ) {
        let idx = [0, 1, 2].map(|c| self.index[t.vert[3 * f + c] as usize]);
        for x in 0..3 {
            if idx[x] == usize::MAX {
                continue;
            }
            for y in 0..3 {
                if idx[y] != usize::MAX && idx[x] >= idx[y] {
                    visit(x, y, idx[x], idx[y]);
                }
            }
        }
    }

    /// Builds the pattern (lower triangle, row ≥ column) and the slot map.
    pub(super) fn build_pattern(
        &mut self,
        t: &Triangulation,
    ) -> Result<SparseColMat<usize, f64>, FieldsError> {
        let nf = t.num_faces();
        let mut pairs = Vec::with_capacity(6 * nf);
        for f in 0..nf {
            self.contributions(t, f, |_, _, r, c| pairs.push(Pair::new(r, c)));
        }
        let (sym, _) = SymbolicSparseColMat::try_new_from_indices(self.n_free, self.n_free, &pairs)
            .map_err(|e| stokes_dec::DecError::LinearAlgebra(format!("{e:?}")))?;
        let (cp, ri) = (sym.col_ptr(), sym.row_idx());
        self.slots = pairs
            .iter()
            .map(|p| {
                let (r, c) = (p.row, p.col);
                let col = &ri[cp[c]..cp[c + 1]];
                cp[c] + col.partition_point(|&x| x < r)
            })
            .collect();
        let nnz = ri.len();
        Ok(SparseColMat::new(sym, vec![0.0; nnz]))
    }

    /// Solves `H δ = −g` at `u`; returns δ on all vertices (0 at fixed ones).
    pub(super) fn step(
        &mut self,
        flow: &Flow,
        u: &[f64],
        g: &[f64],
        n_flips: usize,
        iteration: usize,
    ) -> Result<Vec<f64>, FieldsError> {
        let t = &flow.tri;
        let nf = t.num_faces();
        let mut fresh = None;
        if self.built_for != Some(n_flips) || self.solver.is_none() {
            fresh = Some(self.build_pattern(t)?);
            self.built_for = Some(n_flips);
            self.solver = None;
        }
        let nnz = match &fresh {
            Some(a) => a.val().len(),
            None => self.values.len(),
        };
        let mut values = std::mem::take(&mut self.values);
        values.clear();
        values.resize(nnz, 0.0);
        let mut k = 0;
        for f in 0..nf {
            let Some(j) = flow.face_jacobian(f, u) else {
                let l = flow.face_lengths(f, u);
                return Err(FieldsError::RicciTriangleInequality {
                    iteration,
                    face: f,
                    lengths: l,
                });
            };
            let slots = &self.slots;
            self.contributions(t, f, |x, y, _, _| {
                // H = ∂K/∂u = −∂Θ/∂u, symmetrised
                values[slots[k]] -= 0.5 * (j[x][y] + j[y][x]);
                k += 1;
            });
        }
        match fresh {
            Some(mut a) => {
                a.val_mut().copy_from_slice(&values);
                self.solver = Some(SpdSolver::new(&a)?);
            }
            None => {
                if let Some(s) = &mut self.solver {
                    s.refactor_values(&values)?;
                }
            }
        }
        self.values = values;
        self.rhs.clear();
        self.rhs.extend(
            (0..u.len())
                .filter(|&v| self.index[v] != usize::MAX)
                .map(|v| -g[v]),
        );
        if let Some(s) = &mut self.solver {
            s.solve_in_place(&mut self.rhs)?;
        }
        let mut delta = vec![0.0; u.len()];
        for v in 0..u.len() {
            if self.index[v] != usize::MAX {
                delta[v] = self.rhs[self.index[v]];
            }
        }
        Ok(delta)
    }
}
