//! Symmetric systems of the form `Σₖ Bₖᵀ diag(wₖ) Bₖ + diag(d)` with a fixed sparsity pattern.
//!
//! Both Ambrosio–Tortorelli systems are of this shape: the operators `Bₖ` (δ₂, M01, d₀, d₁,
//! δ₁) never change, only the weights `wₖ` (functions of the other unknown, ε and λ) and the
//! diagonal `d` do. The pattern — the union of the patterns of every `BₖᵀBₖ` and of the
//! diagonal — is computed once, symbolically, together with a *slot map*: for every row `r`
//! of `Bₖ` and every pair `(i, j)` of its nonzero columns, the position of entry `(i, j)` in
//! the value array and the product `Bₖ[r, i] Bₖ[r, j]`. Refilling the values is then one pass
//! over the slot maps, `O(Σₖ Σᵣ nnz(row r)²)`, without allocation.
//!
//! The matrix is stored in compressed sparse columns with **both** triangles (it is
//! symmetric, so a column is also a row: the product `A x` gathers), rows sorted within each
//! column and the diagonal always present — the form [`stokes_dec::solve::SpdSolver`] takes.

use crate::PhaseFieldError;
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use stokes_dec::Matrix;

/// The slot map of one term `Bᵀ diag(w) B`.
#[derive(Clone, Debug)]
struct Term {
    /// `row_ptr[r]..row_ptr[r + 1]` indexes the contributions of row `r` of `B`.
    row_ptr: Vec<usize>,
    /// The value slot each contribution adds to.
    slot: Vec<u32>,
    /// `B[r, i] B[r, j]` for the contribution's entry `(i, j)`.
    coef: Vec<f64>,
}

/// A fixed-pattern symmetric matrix `Σₖ Bₖᵀ diag(wₖ) Bₖ + diag(d)` (see the module
/// documentation).
#[derive(Clone, Debug)]
pub(crate) struct GramSystem {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
    diag_slot: Vec<u32>,
    terms: Vec<Term>,
}

impl GramSystem {
    /// Analyses the pattern of `Σₖ BₖᵀBₖ + I` for matrices `Bₖ` with `n` columns each.
    ///
    /// # Errors
    /// [`PhaseFieldError::LengthMismatch`] if a `Bₖ` does not have `n` columns.
    pub(crate) fn new(n: usize, terms: &[&Matrix]) -> Result<Self, PhaseFieldError> {
        // Rows of each B as (column, value) lists, by a counting sort of its triplets.
        let mut rows_of: Vec<(Vec<usize>, Vec<(usize, f64)>)> = Vec::with_capacity(terms.len());
        for b in terms {
            if b.ncols() != n {
                return Err(PhaseFieldError::LengthMismatch {
                    what: "operator columns",
                    expected: n,
                    got: b.ncols(),
                });
            }
            let t = b.triplets();
            let m = b.nrows();
            let mut ptr = vec![0usize; m + 1];
            for &(r, _, v) in &t {
                if v != 0.0 {
                    ptr[r + 1] += 1;
                }
            }
            for r in 0..m {
                ptr[r + 1] += ptr[r];
            }
            let mut fill = ptr.clone();
            let mut entries = vec![(0usize, 0.0f64); ptr[m]];
            for &(r, c, v) in &t {
                if v != 0.0 {
                    entries[fill[r]] = (c, v);
                    fill[r] += 1;
                }
            }
            rows_of.push((ptr, entries));
        }
        // The pattern: column j holds every i paired with j in some row, and j itself.
        let mut cols: Vec<Vec<usize>> = (0..n).map(|j| vec![j]).collect();
        for (ptr, entries) in &rows_of {
            for r in 0..ptr.len() - 1 {
                let row = &entries[ptr[r]..ptr[r + 1]];
                for &(i, _) in row {
                    for &(j, _) in row {
                        if i != j {
                            cols[j].push(i);
                        }
                    }
                }
            }
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for c in &mut cols {
            c.sort_unstable();
            c.dedup();
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len());
        }
        drop(cols);
        if row_idx.len() > u32::MAX as usize {
            return Err(PhaseFieldError::InvalidParameter {
                name: "system size",
                value: row_idx.len().to_string(),
                reason: "more than 2³² stored entries",
            });
        }
        let slot_of = |i: usize, j: usize| -> u32 {
            let col = &row_idx[col_ptr[j]..col_ptr[j + 1]];
            let k = col.binary_search(&i).expect("entry in the analysed pattern");
            (col_ptr[j] + k) as u32
        };
        let diag_slot: Vec<u32> = (0..n).map(|j| slot_of(j, j)).collect();
        let mut out_terms = Vec::with_capacity(terms.len());
        for (ptr, entries) in &rows_of {
            let m = ptr.len() - 1;
            let mut row_ptr = Vec::with_capacity(m + 1);
            let mut slot = Vec::new();
            let mut coef = Vec::new();
            row_ptr.push(0);
            for r in 0..m {
                let row = &entries[ptr[r]..ptr[r + 1]];
                for &(i, bi) in row {
                    for &(j, bj) in row {
                        slot.push(slot_of(i, j));
                        coef.push(bi * bj);
                    }
                }
                row_ptr.push(slot.len());
            }
            out_terms.push(Term {
                row_ptr,
                slot,
                coef,
            });
        }
        let nnz = row_idx.len();
        Ok(GramSystem {
            n,
            col_ptr,
            row_idx,
            values: vec![0.0; nnz],
            diag_slot,
            terms: out_terms,
        })
    }

    /// The size.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// The number of stored entries (both triangles).
    pub(crate) fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Refills the values: `Σₖ Bₖᵀ diag(weights[k]) Bₖ + diag(diag)`.
    ///
    /// # Panics
    /// If the number of weight vectors or a length does not match (internal use only).
    pub(crate) fn assemble(&mut self, weights: &[&[f64]], diag: &[f64]) {
        assert_eq!(weights.len(), self.terms.len());
        assert_eq!(diag.len(), self.n);
        self.values.fill(0.0);
        for (t, w) in self.terms.iter().zip(weights) {
            assert_eq!(w.len() + 1, t.row_ptr.len());
            for (r, &wr) in w.iter().enumerate() {
                if wr == 0.0 {
                    continue;
                }
                for p in t.row_ptr[r]..t.row_ptr[r + 1] {
                    self.values[t.slot[p] as usize] += wr * t.coef[p];
                }
            }
        }
        for (j, &d) in diag.iter().enumerate() {
            self.values[self.diag_slot[j] as usize] += d;
        }
    }

    /// The values, in the order of the pattern.
    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }

    /// The diagonal.
    pub(crate) fn diagonal(&self) -> Vec<f64> {
        self.diag_slot
            .iter()
            .map(|&s| self.values[s as usize])
            .collect()
    }

    /// `y = A x` (a gather over the columns: `A` is symmetric).
    pub(crate) fn matvec(&self, x: &[f64], y: &mut [f64]) {
        for (j, yj) in y.iter_mut().enumerate() {
            let mut acc = 0.0;
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                acc += self.values[p] * x[self.row_idx[p]];
            }
            *yj = acc;
        }
    }

    /// The matrix as a faer sparse matrix (for the symbolic analysis of the factorisation).
    pub(crate) fn to_sparse(&self) -> SparseColMat<usize, f64> {
        let sym = SymbolicSparseColMat::new_checked(
            self.n,
            self.n,
            self.col_ptr.clone(),
            None,
            self.row_idx.clone(),
        );
        SparseColMat::new(sym, self.values.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(s: &GramSystem) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; s.n]; s.n];
        for j in 0..s.n {
            for p in s.col_ptr[j]..s.col_ptr[j + 1] {
                d[s.row_idx[p]][j] += s.values[p];
            }
        }
        d
    }

    #[test]
    fn matches_the_dense_products() {
        // B1: 3×4, B2: 2×4 with a repeated column pair.
        let b1 = Matrix::from_triplets(
            3,
            4,
            &[(0, 0, 1.0), (0, 1, -1.0), (1, 1, 2.0), (1, 3, 0.5), (2, 2, 1.0)],
        )
        .unwrap();
        let b2 = Matrix::from_triplets(2, 4, &[(0, 0, 0.5), (0, 1, 0.5), (1, 3, -3.0)]).unwrap();
        let mut s = GramSystem::new(4, &[&b1, &b2]).unwrap();
        let w1 = [2.0, 0.0, -1.0];
        let w2 = [3.0, 0.25];
        let d = [1.0, 2.0, 3.0, 4.0];
        s.assemble(&[&w1, &w2], &d);
        let (b1d, b2d) = (b1.to_dense(), b2.to_dense());
        let mut want = vec![vec![0.0; 4]; 4];
        for i in 0..4 {
            want[i][i] += d[i];
            for j in 0..4 {
                for r in 0..3 {
                    want[i][j] += b1d[r][i] * w1[r] * b1d[r][j];
                }
                for r in 0..2 {
                    want[i][j] += b2d[r][i] * w2[r] * b2d[r][j];
                }
            }
        }
        let got = dense(&s);
        for i in 0..4 {
            for j in 0..4 {
                assert!((got[i][j] - want[i][j]).abs() < 1e-14, "({i},{j})");
            }
        }
        // the product gathers the same matrix
        let x = [1.0, -2.0, 0.5, 3.0];
        let mut y = [0.0; 4];
        s.matvec(&x, &mut y);
        for i in 0..4 {
            let yi: f64 = (0..4).map(|j| want[i][j] * x[j]).sum();
            assert!((y[i] - yi).abs() < 1e-13);
        }
        assert_eq!(s.diagonal(), (0..4).map(|i| want[i][i]).collect::<Vec<_>>());
        assert!(GramSystem::new(5, &[&b1]).is_err());
    }
}
