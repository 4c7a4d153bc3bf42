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
//! The matrix is stored with both triangles in a fixed-width ("ELLPACK") layout: every row
//! holds `width` entries (the largest row length; shorter rows are padded with zeros on the
//! diagonal), so the product `A x` and the preconditioners run branch-free loops. A
//! compressed-column copy of the pattern serves the sparse Cholesky factorisation.

use crate::{DecError, Matrix, par};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use std::ops::Range;

/// A fixed-pattern symmetric matrix `Σₖ Bₖᵀ diag(wₖ) Bₖ + diag(d)` (see the module
/// documentation).
#[derive(Clone, Debug)]
pub struct GramSystem {
    n: usize,
    /// Entries per row.
    width: usize,
    /// Column of each entry (`n × width`, rows sorted, padding = the row itself).
    idx: Vec<u32>,
    /// Value of each entry (padding: 0).
    val: Vec<f64>,
    /// Position of each row's diagonal entry.
    diag_pos: Vec<u32>,
    /// The weights of all terms, concatenated; term k's start at `offsets[k]`.
    weights: Vec<f64>,
    offsets: Vec<usize>,
    /// The slot map in gather form, fixed width: the entry at position s of `val` is
    /// `Σ weights[src[q]] · coef[q]` over the `off_width` contributions `q` of s, plus, for
    /// the diagonal of row j, over the `diag_width` contributions of j (padding points at
    /// the zero weight kept after the last one).
    off_width: usize,
    off_src: Vec<u32>,
    off_coef: Vec<f64>,
    diag_width: usize,
    diag_src: Vec<u32>,
    diag_coef: Vec<f64>,
    /// The compressed-column pattern (both triangles) and, per entry, its position in `val`.
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    csc_pos: Vec<u32>,
    /// Fixed values added to every assembly ([`from_sparse`](Self::from_sparse); empty
    /// otherwise), in the layout of `val`.
    base: Vec<f64>,
}

impl GramSystem {
    /// Analyses the pattern of `Σₖ BₖᵀBₖ + I` for matrices `Bₖ` with `n` columns each.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if a `Bₖ` does not have `n` columns,
    /// [`DecError::InvalidParameter`] if the pattern has more than 2³² entries.
    pub fn new(n: usize, terms: &[&Matrix]) -> Result<Self, DecError> {
        Self::build(n, terms, None)
    }

    /// The fixed symmetric matrix `a` (square; only its lower triangle is read, the upper one
    /// is taken as its mirror image) as a system without terms, so that any SPD matrix can be
    /// handed to a [`SystemSolver`](super::SystemSolver); [`assemble`](Self::assemble) then
    /// adds its diagonal to `a`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `a` is not square, [`DecError::NonFinite`] for a
    /// non-finite entry, [`DecError::InvalidParameter`] for more than 2³² entries.
    pub fn from_sparse(a: &SparseColMat<usize, f64>) -> Result<Self, DecError> {
        if a.nrows() != a.ncols() {
            return Err(DecError::LengthMismatch {
                what: "matrix rows",
                expected: a.ncols(),
                got: a.nrows(),
            });
        }
        if let Some(index) = a.val().iter().position(|v| !v.is_finite()) {
            return Err(DecError::NonFinite {
                what: "matrix",
                index,
            });
        }
        let mut s = Self::build(a.ncols(), &[], Some(a))?;
        s.assemble(&vec![0.0; s.n]);
        Ok(s)
    }

    fn build(
        n: usize,
        terms: &[&Matrix],
        base: Option<&SparseColMat<usize, f64>>,
    ) -> Result<Self, DecError> {
        // Rows of each B as (column, value) lists, by a counting sort of its triplets.
        let mut rows_of: Vec<(Vec<usize>, Vec<(usize, f64)>)> = Vec::with_capacity(terms.len());
        for b in terms {
            if b.ncols() != n {
                return Err(DecError::LengthMismatch {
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
        // The pattern: row j holds every i paired with j in some row of a B, and j itself.
        let mut rows: Vec<Vec<u32>> = (0..n).map(|j| vec![j as u32]).collect();
        for (ptr, entries) in &rows_of {
            for r in 0..ptr.len() - 1 {
                let row = &entries[ptr[r]..ptr[r + 1]];
                for &(i, _) in row {
                    for &(j, _) in row {
                        if i != j {
                            rows[j].push(i as u32);
                        }
                    }
                }
            }
        }
        if let Some(a) = base {
            for (i, j, _) in lower(a) {
                rows[j].push(i as u32);
                rows[i].push(j as u32);
            }
        }
        for c in &mut rows {
            c.sort_unstable();
            c.dedup();
        }
        let width = rows.iter().map(Vec::len).max().unwrap_or(1);
        let total = n.saturating_mul(width);
        if total > u32::MAX as usize {
            return Err(DecError::InvalidParameter {
                name: "system size",
                value: total as f64,
                reason: "more than 2³² stored entries",
            });
        }
        let mut idx = Vec::with_capacity(total);
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        let mut csc_pos = Vec::new();
        col_ptr.push(0);
        for (j, c) in rows.iter().enumerate() {
            for (s, &i) in c.iter().enumerate() {
                idx.push(i);
                row_idx.push(i as usize);
                csc_pos.push((j * width + s) as u32);
            }
            idx.extend(std::iter::repeat_n(j as u32, width - c.len()));
            col_ptr.push(row_idx.len());
        }
        let slot_of = |i: usize, j: usize| -> u32 {
            let k = rows[j]
                .binary_search(&(i as u32))
                .expect("entry in the analysed pattern");
            (j * width + k) as u32
        };
        let diag_pos: Vec<u32> = (0..n).map(|j| slot_of(j, j)).collect();
        // (slot, weight index, coefficient) of every contribution, sorted by slot
        let mut offsets = Vec::with_capacity(terms.len());
        let mut contrib: Vec<(u32, u32, f64)> = Vec::new();
        let mut off = 0usize;
        for (ptr, entries) in &rows_of {
            offsets.push(off);
            let m = ptr.len() - 1;
            for r in 0..m {
                let row = &entries[ptr[r]..ptr[r + 1]];
                for &(i, bi) in row {
                    for &(j, bj) in row {
                        contrib.push((slot_of(i, j), (off + r) as u32, bi * bj));
                    }
                }
            }
            off += m;
        }
        if off > u32::MAX as usize {
            return Err(DecError::InvalidParameter {
                name: "system size",
                value: off as f64,
                reason: "more than 2³² weights",
            });
        }
        // bucket the contributions by slot: off-diagonal slots, and diagonals by row
        let zero = off as u32; // the sentinel weight
        let mut is_diag = vec![false; total];
        for &p in &diag_pos {
            is_diag[p as usize] = true;
        }
        let mut count = vec![0usize; total];
        for c in &contrib {
            count[c.0 as usize] += 1;
        }
        let off_width = (0..total)
            .filter(|&s| !is_diag[s])
            .map(|s| count[s])
            .max()
            .unwrap_or(0);
        let diag_width = diag_pos
            .iter()
            .map(|&p| count[p as usize])
            .max()
            .unwrap_or(0);
        let mut off_src = vec![zero; total * off_width];
        let mut off_coef = vec![0.0; total * off_width];
        let mut diag_src = vec![zero; n * diag_width];
        let mut diag_coef = vec![0.0; n * diag_width];
        let mut fill = vec![0usize; total];
        for &(slot, src, coef) in &contrib {
            let s = slot as usize;
            let q = fill[s];
            fill[s] += 1;
            if is_diag[s] {
                let j = s / width;
                diag_src[j * diag_width + q] = src;
                diag_coef[j * diag_width + q] = coef;
            } else {
                off_src[s * off_width + q] = src;
                off_coef[s * off_width + q] = coef;
            }
        }
        drop(contrib);
        let mut base_val = Vec::new();
        if let Some(a) = base {
            base_val = vec![0.0; total];
            for (i, j, p) in lower(a) {
                let v = a.val()[p];
                base_val[slot_of(i, j) as usize] += v;
                if i != j {
                    base_val[slot_of(j, i) as usize] += v;
                }
            }
        }
        Ok(GramSystem {
            n,
            width,
            val: vec![0.0; idx.len()],
            idx,
            diag_pos,
            weights: vec![0.0; off + 1],
            offsets,
            off_width,
            off_src,
            off_coef,
            diag_width,
            diag_src,
            diag_coef,
            col_ptr,
            row_idx,
            csc_pos,
            base: base_val,
        })
    }

    /// The size.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The number of structurally nonzero entries (both triangles).
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// The weights of term `k` (one per row of `Bₖ`), to fill before
    /// [`assemble`](Self::assemble).
    pub fn weights_mut(&mut self, k: usize) -> &mut [f64] {
        let end = self
            .offsets
            .get(k + 1)
            .copied()
            .unwrap_or(self.weights.len() - 1);
        &mut self.weights[self.offsets[k]..end]
    }

    /// Refills the values from the current weights: `Σₖ Bₖᵀ diag(wₖ) Bₖ + diag(diag)` (plus the
    /// fixed matrix of [`from_sparse`](Self::from_sparse)).
    ///
    /// # Panics
    /// If `diag` does not have `n` values.
    pub fn assemble(&mut self, diag: &[f64]) {
        assert_eq!(diag.len(), self.n);
        let w = &self.weights;
        let ow = self.off_width;
        if !self.base.is_empty() {
            self.val.copy_from_slice(&self.base);
        } else if ow == 0 {
            self.val.fill(0.0);
        } else {
            for ((v, src), coef) in self
                .val
                .iter_mut()
                .zip(self.off_src.chunks_exact(ow))
                .zip(self.off_coef.chunks_exact(ow))
            {
                let mut acc = 0.0;
                for (&s, &c) in src.iter().zip(coef) {
                    acc += w[s as usize] * c;
                }
                *v = acc;
            }
        }
        let dw = self.diag_width;
        for (j, (&p, &d)) in self.diag_pos.iter().zip(diag).enumerate() {
            let mut acc = d + self.base.get(p as usize).copied().unwrap_or(0.0);
            for q in j * dw..(j + 1) * dw {
                acc += w[self.diag_src[q] as usize] * self.diag_coef[q];
            }
            self.val[p as usize] = acc;
        }
    }

    /// The diagonal's positions in the value array.
    pub fn diag_positions(&self) -> &[u32] {
        &self.diag_pos
    }

    /// Entries per row of the fixed-width layout.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The fixed-width layout: columns and values, `width` per row.
    pub fn ell(&self) -> (&[u32], &[f64]) {
        (&self.idx, &self.val)
    }

    /// The diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        self.diag_pos
            .iter()
            .map(|&s| self.val[s as usize])
            .collect()
    }

    /// The values in the order of the compressed-column pattern of
    /// [`to_sparse`](Self::to_sparse).
    pub fn csc_values(&self, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.csc_pos.iter().map(|&p| self.val[p as usize]));
    }

    /// `y = A x`.
    pub fn matvec(&self, x: &[f64], y: &mut [f64]) {
        let mut d = [0.0];
        self.matvec_dot::<1>(x, y, &mut d);
    }

    /// `y = A x` for `K` interleaved vectors (`x[i·K + c]` is entry i of vector c), and
    /// `dots[c] = Σᵢ x[i·K + c] y[i·K + c]` in the same pass.
    pub fn matvec_dot<const K: usize>(&self, x: &[f64], y: &mut [f64], dots: &mut [f64; K]) {
        let blocks = par::chunks(self.n, par::parts(self.n, 8192));
        let parts = par::for_blocks(&blocks, K, [y], |_, rows, [y]| {
            self.matvec_dot_rows::<K>(rows, x, y)
        });
        let mut dd = [0.0; K];
        for p in &parts {
            for c in 0..K {
                dd[c] += p[c];
            }
        }
        *dots = dd;
    }

    /// [`matvec_dot`](Self::matvec_dot) on the rows `rows` (`y`: their part); returns the
    /// partial dot products.
    fn matvec_dot_rows<const K: usize>(
        &self,
        rows: Range<usize>,
        x: &[f64],
        y: &mut [f64],
    ) -> [f64; K] {
        let w = self.width;
        let (idx, val) = (
            &self.idx[rows.start * w..rows.end * w],
            &self.val[rows.start * w..rows.end * w],
        );
        let (s, len) = (rows.start, rows.len());
        let mut dd = [0.0; K];
        if K == 1 {
            // two rows at a time: two independent accumulation chains
            let pairs = len / 2;
            for (j2, ((cols, vals), yj)) in idx[..2 * pairs * w]
                .chunks_exact(2 * w)
                .zip(val[..2 * pairs * w].chunks_exact(2 * w))
                .zip(y.chunks_exact_mut(2))
                .enumerate()
            {
                let (c0, c1) = cols.split_at(w);
                let (v0, v1) = vals.split_at(w);
                let (mut a0, mut a1) = (0.0, 0.0);
                for p in 0..w {
                    a0 += v0[p] * x[c0[p] as usize];
                    a1 += v1[p] * x[c1[p] as usize];
                }
                yj[0] = a0;
                yj[1] = a1;
                dd[0] += a0 * x[s + 2 * j2] + a1 * x[s + 2 * j2 + 1];
            }
            if len % 2 == 1 {
                let j = len - 1;
                let mut a = 0.0;
                for p in j * w..(j + 1) * w {
                    a += val[p] * x[idx[p] as usize];
                }
                y[j] = a;
                dd[0] += a * x[s + j];
            }
            return dd;
        }
        for (j, ((cols, vals), yj)) in idx
            .chunks_exact(w)
            .zip(val.chunks_exact(w))
            .zip(y.chunks_exact_mut(K))
            .enumerate()
        {
            let mut acc = [0.0; K];
            for (&i, &a) in cols.iter().zip(vals) {
                let xi = &x[K * i as usize..K * i as usize + K];
                for c in 0..K {
                    acc[c] += a * xi[c];
                }
            }
            let xj = &x[K * (s + j)..K * (s + j) + K];
            yj.copy_from_slice(&acc);
            for c in 0..K {
                dd[c] += acc[c] * xj[c];
            }
        }
        dd
    }

    /// The matrix as a faer sparse matrix (for the symbolic analysis of the factorisation).
    pub fn to_sparse(&self) -> SparseColMat<usize, f64> {
        let sym = SymbolicSparseColMat::new_checked(
            self.n,
            self.n,
            self.col_ptr.clone(),
            None,
            self.row_idx.clone(),
        );
        let mut v = Vec::new();
        self.csc_values(&mut v);
        SparseColMat::new(sym, v)
    }
}

/// The entries `(row, column, position)` of the lower triangle (row ≥ column) of `a`.
fn lower(a: &SparseColMat<usize, f64>) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
    let (cp, ri) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    (0..a.ncols())
        .flat_map(move |j| (cp[j]..cp[j + 1]).map(move |p| (ri[p], j, p)))
        .filter(|&(i, j, _)| i >= j)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(s: &GramSystem) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; s.n]; s.n];
        for j in 0..s.n {
            for p in 0..s.width {
                let q = j * s.width + p;
                d[s.idx[q] as usize][j] += s.val[q];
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
            &[
                (0, 0, 1.0),
                (0, 1, -1.0),
                (1, 1, 2.0),
                (1, 3, 0.5),
                (2, 2, 1.0),
            ],
        )
        .unwrap();
        let b2 = Matrix::from_triplets(2, 4, &[(0, 0, 0.5), (0, 1, 0.5), (1, 3, -3.0)]).unwrap();
        let mut s = GramSystem::new(4, &[&b1, &b2]).unwrap();
        let w1 = [2.0, 0.0, -1.0];
        let w2 = [3.0, 0.25];
        let d = [1.0, 2.0, 3.0, 4.0];
        s.weights_mut(0).copy_from_slice(&w1);
        s.weights_mut(1).copy_from_slice(&w2);
        s.assemble(&d);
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
        // the compressed-column copy holds the same matrix
        let sp = s.to_sparse();
        let (cp, ri) = (sp.symbolic().col_ptr(), sp.symbolic().row_idx());
        let mut from_csc = vec![vec![0.0; 4]; 4];
        for j in 0..4 {
            for p in cp[j]..cp[j + 1] {
                from_csc[ri[p]][j] += sp.val()[p];
            }
        }
        assert_eq!(from_csc, got);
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
        // the same matrix handed over as a sparse matrix, and its diagonal shifted
        let mut f = GramSystem::from_sparse(&sp).unwrap();
        assert_eq!(dense(&f), got);
        f.assemble(&[1.0; 4]);
        let shifted = dense(&f);
        for i in 0..4 {
            for j in 0..4 {
                let want = got[i][j] + if i == j { 1.0 } else { 0.0 };
                assert_eq!(shifted[i][j], want, "({i},{j})");
            }
        }
    }
}
