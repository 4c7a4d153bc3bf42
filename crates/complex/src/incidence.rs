//! Sparse signed incidence matrices: the boundary operators ∂ₖ.

use crate::ComplexError;

/// A sparse integer matrix with entries in {−1, +1}, stored by columns.
///
/// As the boundary operator ∂ₖ : Cₖ → Cₖ₋₁ it has one column per k-cell, holding the
/// (k−1)-faces of that cell with the sign +1 where the face's stored orientation agrees with
/// the orientation the cell induces on it and −1 where it disagrees. Its transpose is the
/// coboundary (the discrete exterior derivative on primal cochains), dₖ₋₁ = ∂ₖᵀ.
///
/// Invariants (checked by [`Incidence::from_columns`]): row indices are `< nrows`, no row
/// repeats inside a column, signs are ±1. Equality compares the matrices, not the order in
/// which a column's entries happen to be stored.
#[derive(Clone, Debug)]
pub struct Incidence {
    nrows: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<u32>,
    sign: Vec<i8>,
}

impl PartialEq for Incidence {
    fn eq(&self, other: &Self) -> bool {
        if self.nrows != other.nrows || self.col_ptr != other.col_ptr {
            return false;
        }
        let mut a = Vec::new();
        let mut b = Vec::new();
        (0..self.ncols()).all(|j| {
            a.clear();
            b.clear();
            a.extend(self.column(j));
            b.extend(other.column(j));
            a.sort_unstable();
            b.sort_unstable();
            a == b
        })
    }
}

impl Eq for Incidence {}

impl Incidence {
    /// Builds a matrix from its columns in compressed form: column `j` holds the entries
    /// `col_ptr[j]..col_ptr[j+1]` of `row_idx` and `sign`.
    ///
    /// # Errors
    /// [`ComplexError::InvalidGrid`] if the arrays are inconsistent (lengths, a row index out of
    /// range, a row repeated in a column, a sign not ±1).
    pub fn from_columns(
        nrows: usize,
        col_ptr: Vec<usize>,
        row_idx: Vec<u32>,
        sign: Vec<i8>,
    ) -> Result<Self, ComplexError> {
        let bad = |m: &str| Err(ComplexError::InvalidGrid(format!("incidence matrix: {m}")));
        if col_ptr.is_empty() || col_ptr[0] != 0 || *col_ptr.last().unwrap_or(&0) != row_idx.len() {
            return bad("column pointers do not span the entries");
        }
        if row_idx.len() != sign.len() {
            return bad("row indices and signs differ in length");
        }
        for w in col_ptr.windows(2) {
            if w[1] < w[0] {
                return bad("column pointers decrease");
            }
            let rows = &row_idx[w[0]..w[1]];
            for (i, &r) in rows.iter().enumerate() {
                if r as usize >= nrows {
                    return bad("row index out of range");
                }
                if rows[..i].contains(&r) {
                    return bad("row repeated in a column");
                }
            }
        }
        if sign.iter().any(|&s| s != 1 && s != -1) {
            return bad("sign not ±1");
        }
        Ok(Self::from_parts_unchecked(nrows, col_ptr, row_idx, sign))
    }

    /// Crate-internal constructor for arrays built correctly by construction.
    pub(crate) fn from_parts_unchecked(
        nrows: usize,
        col_ptr: Vec<usize>,
        row_idx: Vec<u32>,
        sign: Vec<i8>,
    ) -> Self {
        debug_assert_eq!(row_idx.len(), sign.len());
        debug_assert_eq!(col_ptr.last().copied(), Some(row_idx.len()));
        Incidence {
            nrows,
            col_ptr,
            row_idx,
            sign,
        }
    }

    /// Builds a matrix in which every column has exactly `per_col` entries.
    pub(crate) fn from_fixed_columns(
        nrows: usize,
        per_col: usize,
        row_idx: Vec<u32>,
        sign: Vec<i8>,
    ) -> Self {
        let ncols = row_idx.len().checked_div(per_col).unwrap_or(0);
        let col_ptr = (0..=ncols).map(|j| j * per_col).collect();
        Self::from_parts_unchecked(nrows, col_ptr, row_idx, sign)
    }

    /// An `nrows × ncols` matrix with no entries.
    pub fn zero(nrows: usize, ncols: usize) -> Self {
        Self::from_parts_unchecked(nrows, vec![0; ncols + 1], Vec::new(), Vec::new())
    }

    /// Number of rows (the (k−1)-cells).
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// Number of columns (the k-cells).
    pub fn ncols(&self) -> usize {
        self.col_ptr.len() - 1
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// The entries `(row, sign)` of column `j`: the faces of cell `j` with their signs.
    ///
    /// # Panics
    /// If `j >= ncols()`.
    pub fn column(&self, j: usize) -> impl ExactSizeIterator<Item = (usize, i8)> + '_ {
        let r = self.col_ptr[j]..self.col_ptr[j + 1];
        self.row_idx[r.clone()]
            .iter()
            .zip(&self.sign[r])
            .map(|(&i, &s)| (i as usize, s))
    }

    /// The compressed column pointers (length `ncols + 1`).
    pub fn col_ptr(&self) -> &[usize] {
        &self.col_ptr
    }

    /// The row index of every entry, column by column.
    pub fn row_indices(&self) -> &[u32] {
        &self.row_idx
    }

    /// The sign of every entry, column by column.
    pub fn signs(&self) -> &[i8] {
        &self.sign
    }

    /// All entries as `(row, column, sign)`, column by column.
    pub fn triplets(&self) -> impl Iterator<Item = (usize, usize, i8)> + '_ {
        (0..self.ncols()).flat_map(move |j| self.column(j).map(move |(i, s)| (i, j, s)))
    }

    /// The transpose, in O(nnz). For ∂ₖ this is the coboundary dₖ₋₁ (one column per
    /// (k−1)-cell, listing its cofaces with signs).
    pub fn transpose(&self) -> Incidence {
        let mut count = vec![0usize; self.nrows + 1];
        for &r in &self.row_idx {
            count[r as usize + 1] += 1;
        }
        for i in 0..self.nrows {
            count[i + 1] += count[i];
        }
        let col_ptr = count.clone();
        let mut next = count;
        let mut row_idx = vec![0u32; self.nnz()];
        let mut sign = vec![0i8; self.nnz()];
        for j in 0..self.ncols() {
            for (i, s) in self.column(j) {
                let p = next[i];
                next[i] += 1;
                row_idx[p] = j as u32;
                sign[p] = s;
            }
        }
        Self::from_parts_unchecked(self.ncols(), col_ptr, row_idx, sign)
    }

    /// y = A x for integer x (exact, with checked arithmetic; `None` on overflow).
    ///
    /// # Panics
    /// If `x.len() != ncols()`.
    pub fn apply_i64(&self, x: &[i64]) -> Option<Vec<i64>> {
        assert_eq!(
            x.len(),
            self.ncols(),
            "vector length must equal the column count"
        );
        let mut y = vec![0i64; self.nrows];
        for (j, &xj) in x.iter().enumerate() {
            if xj == 0 {
                continue;
            }
            for (i, s) in self.column(j) {
                y[i] = y[i].checked_add(xj.checked_mul(s as i64)?)?;
            }
        }
        Some(y)
    }

    /// y = A x for real x.
    ///
    /// # Panics
    /// If `x.len() != ncols()`.
    pub fn apply_f64(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(
            x.len(),
            self.ncols(),
            "vector length must equal the column count"
        );
        let mut y = vec![0.0; self.nrows];
        for (j, &xj) in x.iter().enumerate() {
            for (i, s) in self.column(j) {
                y[i] += s as f64 * xj;
            }
        }
        y
    }

    /// The exact integer product `self · rhs` as sorted `(row, col, value)` triplets with
    /// non-zero value. `∂ₖ · ∂ₖ₊₁` must be empty.
    ///
    /// # Panics
    /// If the inner dimensions differ.
    pub fn product(&self, rhs: &Incidence) -> Vec<(usize, usize, i64)> {
        assert_eq!(self.ncols(), rhs.nrows(), "inner dimensions differ");
        let mut out = Vec::new();
        let mut acc: Vec<i64> = vec![0; self.nrows];
        let mut touched: Vec<usize> = Vec::new();
        for j in 0..rhs.ncols() {
            for (m, s) in rhs.column(j) {
                for (i, t) in self.column(m) {
                    if acc[i] == 0 {
                        touched.push(i);
                    }
                    acc[i] += (s as i64) * (t as i64);
                    if acc[i] == 0 {
                        // keep it in `touched`; zero entries are filtered below
                    }
                }
            }
            touched.sort_unstable();
            touched.dedup();
            for &i in &touched {
                if acc[i] != 0 {
                    out.push((i, j, acc[i]));
                }
                acc[i] = 0;
            }
            touched.clear();
        }
        out
    }

    /// The number of entries in each row (for ∂ₖ: the number of cofaces of each (k−1)-cell).
    pub fn row_counts(&self) -> Vec<u32> {
        let mut c = vec![0u32; self.nrows];
        for &r in &self.row_idx {
            c[r as usize] += 1;
        }
        c
    }

    /// Dense copy, row-major, for small matrices in tests and examples.
    pub fn to_dense(&self) -> Vec<Vec<i8>> {
        let mut d = vec![vec![0i8; self.ncols()]; self.nrows];
        for (i, j, s) in self.triplets() {
            d[i][j] = s;
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transpose_and_product() {
        // ∂ of a single triangle [0,1,2] with edges [0,1],[0,2],[1,2].
        let d1 = Incidence::from_columns(
            3,
            vec![0, 2, 4, 6],
            vec![0, 1, 0, 2, 1, 2],
            vec![-1, 1, -1, 1, -1, 1],
        )
        .unwrap();
        let d2 = Incidence::from_columns(3, vec![0, 3], vec![0, 1, 2], vec![1, -1, 1]).unwrap();
        assert!(d1.product(&d2).is_empty());
        let t = d1.transpose();
        assert_eq!(t.nrows(), 3);
        assert_eq!(t.ncols(), 3);
        assert_eq!(t.transpose(), d1);
        assert_eq!(d1.apply_i64(&[1, 1, 1]), Some(vec![-2, 0, 2]));
        // a wrong sign must show up in the product
        let bad = Incidence::from_columns(3, vec![0, 3], vec![0, 1, 2], vec![1, 1, 1]).unwrap();
        assert!(!d1.product(&bad).is_empty());
    }

    #[test]
    fn rejects_bad_arrays() {
        assert!(Incidence::from_columns(2, vec![0, 2], vec![0, 2], vec![1, 1]).is_err());
        assert!(Incidence::from_columns(2, vec![0, 2], vec![0, 0], vec![1, 1]).is_err());
        assert!(Incidence::from_columns(2, vec![0, 2], vec![0, 1], vec![1, 2]).is_err());
        assert!(Incidence::from_columns(2, vec![1, 2], vec![0, 1], vec![1, 1]).is_err());
    }
}
