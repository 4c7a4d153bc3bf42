//! The matrices behind operators: diagonal ones stay diagonal, the rest are faer CSC.

use crate::DecError;
use faer::Par;
use faer::sparse::{SparseColMat, Triplet};
use stokes_complex::Incidence;

/// A real matrix, diagonal or sparse (compressed sparse columns, faer).
///
/// Products and sums of diagonal matrices stay diagonal; a diagonal times a sparse matrix
/// scales rows or columns without a general sparse product.
#[derive(Clone, Debug)]
pub enum Matrix {
    /// diag(values), square.
    Diagonal(Vec<f64>),
    /// A general sparse matrix.
    Sparse(SparseColMat<usize, f64>),
}

fn la<E: std::fmt::Debug>(e: E) -> DecError {
    DecError::LinearAlgebra(format!("{e:?}"))
}

impl Matrix {
    /// A sparse matrix from `(row, column, value)` triplets; duplicates are summed.
    ///
    /// # Errors
    /// [`DecError::LinearAlgebra`] for an index out of range.
    pub fn from_triplets(
        nrows: usize,
        ncols: usize,
        entries: &[(usize, usize, f64)],
    ) -> Result<Self, DecError> {
        let t: Vec<Triplet<usize, usize, f64>> = entries
            .iter()
            .map(|&(row, col, val)| Triplet { row, col, val })
            .collect();
        Ok(Matrix::Sparse(
            SparseColMat::try_new_from_triplets(nrows, ncols, &t).map_err(la)?,
        ))
    }

    /// The incidence matrix as reals (∂ₖ), or its transpose (the coboundary dₖ₋₁ = ∂ₖᵀ),
    /// times `scale`.
    pub fn from_incidence(b: &Incidence, transpose: bool, scale: f64) -> Self {
        let m = if transpose { b.transpose() } else { b.clone() };
        let col_ptr = m.col_ptr().to_vec();
        let mut row_idx: Vec<usize> = Vec::with_capacity(m.nnz());
        let mut val: Vec<f64> = Vec::with_capacity(m.nnz());
        for j in 0..m.ncols() {
            let mut col: Vec<(usize, i8)> = m.column(j).collect();
            col.sort_unstable();
            for (i, s) in col {
                row_idx.push(i);
                val.push(scale * s as f64);
            }
        }
        let sym = faer::sparse::SymbolicSparseColMat::new_checked(
            m.nrows(),
            m.ncols(),
            col_ptr,
            None,
            row_idx,
        );
        Matrix::Sparse(SparseColMat::new(sym, val))
    }

    /// The number of rows.
    pub fn nrows(&self) -> usize {
        match self {
            Matrix::Diagonal(d) => d.len(),
            Matrix::Sparse(s) => s.nrows(),
        }
    }

    /// The number of columns.
    pub fn ncols(&self) -> usize {
        match self {
            Matrix::Diagonal(d) => d.len(),
            Matrix::Sparse(s) => s.ncols(),
        }
    }

    /// The diagonal, if the matrix is stored as one.
    pub fn diagonal(&self) -> Option<&[f64]> {
        match self {
            Matrix::Diagonal(d) => Some(d),
            Matrix::Sparse(_) => None,
        }
    }

    /// y = A x.
    ///
    /// # Panics
    /// If `x.len() != ncols()`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(
            x.len(),
            self.ncols(),
            "vector length must equal the column count"
        );
        match self {
            Matrix::Diagonal(d) => d.iter().zip(x).map(|(a, b)| a * b).collect(),
            Matrix::Sparse(s) => {
                let mut y = vec![0.0; s.nrows()];
                let (cp, ri, v) = (s.symbolic().col_ptr(), s.symbolic().row_idx(), s.val());
                for j in 0..s.ncols() {
                    let xj = x[j];
                    if xj == 0.0 {
                        continue;
                    }
                    for p in cp[j]..cp[j + 1] {
                        y[ri[p]] += v[p] * xj;
                    }
                }
                y
            }
        }
    }

    /// The product `self · rhs`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if the inner dimensions differ.
    pub fn compose(&self, rhs: &Matrix) -> Result<Matrix, DecError> {
        if self.ncols() != rhs.nrows() {
            return Err(DecError::LengthMismatch {
                what: "operator composition (inner dimension)",
                expected: self.ncols(),
                got: rhs.nrows(),
            });
        }
        Ok(match (self, rhs) {
            (Matrix::Diagonal(a), Matrix::Diagonal(b)) => {
                Matrix::Diagonal(a.iter().zip(b).map(|(x, y)| x * y).collect())
            }
            (Matrix::Diagonal(a), Matrix::Sparse(s)) => {
                let mut s = s.clone();
                let ri: Vec<usize> = s.symbolic().row_idx().to_vec();
                for (v, &i) in s.val_mut().iter_mut().zip(&ri) {
                    *v *= a[i];
                }
                Matrix::Sparse(s)
            }
            (Matrix::Sparse(s), Matrix::Diagonal(b)) => {
                let mut s = s.clone();
                let cp: Vec<usize> = s.symbolic().col_ptr().to_vec();
                let v = s.val_mut();
                for j in 0..cp.len() - 1 {
                    for x in &mut v[cp[j]..cp[j + 1]] {
                        *x *= b[j];
                    }
                }
                Matrix::Sparse(s)
            }
            (Matrix::Sparse(a), Matrix::Sparse(b)) => Matrix::Sparse(
                faer::sparse::linalg::matmul::sparse_sparse_matmul(
                    a.as_ref(),
                    b.as_ref(),
                    1.0,
                    Par::Seq,
                )
                .map_err(la)?,
            ),
        })
    }

    /// The sum `self + rhs`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if the shapes differ.
    pub fn add(&self, rhs: &Matrix) -> Result<Matrix, DecError> {
        if self.nrows() != rhs.nrows() || self.ncols() != rhs.ncols() {
            return Err(DecError::LengthMismatch {
                what: "operator sum (shape)",
                expected: self.nrows() * self.ncols(),
                got: rhs.nrows() * rhs.ncols(),
            });
        }
        Ok(match (self, rhs) {
            (Matrix::Diagonal(a), Matrix::Diagonal(b)) => {
                Matrix::Diagonal(a.iter().zip(b).map(|(x, y)| x + y).collect())
            }
            _ => {
                let (a, b) = (self.to_sparse()?, rhs.to_sparse()?);
                Matrix::Sparse(faer::sparse::ops::add(a.as_ref(), b.as_ref()).map_err(la)?)
            }
        })
    }

    /// `c · self`.
    pub fn scale(&self, c: f64) -> Matrix {
        match self {
            Matrix::Diagonal(d) => Matrix::Diagonal(d.iter().map(|x| c * x).collect()),
            Matrix::Sparse(s) => {
                let mut s = s.clone();
                for v in s.val_mut() {
                    *v *= c;
                }
                Matrix::Sparse(s)
            }
        }
    }

    /// The transpose.
    ///
    /// # Errors
    /// [`DecError::LinearAlgebra`] if faer cannot allocate it.
    pub fn transpose(&self) -> Result<Matrix, DecError> {
        Ok(match self {
            Matrix::Diagonal(d) => Matrix::Diagonal(d.clone()),
            Matrix::Sparse(s) => Matrix::Sparse(s.as_ref().transpose().to_col_major().map_err(la)?),
        })
    }

    /// The matrix in sparse form (a diagonal is expanded).
    ///
    /// # Errors
    /// [`DecError::LinearAlgebra`] if faer cannot allocate it.
    pub fn to_sparse(&self) -> Result<SparseColMat<usize, f64>, DecError> {
        match self {
            Matrix::Sparse(s) => Ok(s.clone()),
            Matrix::Diagonal(d) => {
                let n = d.len();
                let sym = faer::sparse::SymbolicSparseColMat::new_checked(
                    n,
                    n,
                    (0..=n).collect(),
                    None,
                    (0..n).collect(),
                );
                Ok(SparseColMat::new(sym, d.clone()))
            }
        }
    }

    /// The stored entries `(row, column, value)`, column by column (explicit zeros of a
    /// sparse matrix included, zeros of a diagonal included).
    pub fn triplets(&self) -> Vec<(usize, usize, f64)> {
        match self {
            Matrix::Diagonal(d) => d.iter().enumerate().map(|(i, &v)| (i, i, v)).collect(),
            Matrix::Sparse(s) => {
                let (cp, ri, v) = (s.symbolic().col_ptr(), s.symbolic().row_idx(), s.val());
                let mut out = Vec::with_capacity(v.len());
                for j in 0..s.ncols() {
                    for p in cp[j]..cp[j + 1] {
                        out.push((ri[p], j, v[p]));
                    }
                }
                out
            }
        }
    }

    /// Dense copy, row-major (for small matrices in tests and examples).
    pub fn to_dense(&self) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; self.ncols()]; self.nrows()];
        for (i, j, v) in self.triplets() {
            d[i][j] += v;
        }
        d
    }

    /// Writes the matrix in Matrix Market coordinate format (1-based indices, values in
    /// shortest round-trip form).
    ///
    /// # Errors
    /// I/O errors of the writer.
    pub fn write_matrix_market(
        &self,
        w: &mut dyn std::io::Write,
    ) -> Result<(), stokes_complex::io::IoError> {
        stokes_complex::io::mtx::write_coordinate(
            w,
            self.nrows(),
            self.ncols(),
            self.triplets(),
            stokes_complex::io::mtx::Symmetry::General,
        )
    }

    /// The matrix as an `sprs` CSC matrix (feature `sprs`).
    #[cfg(feature = "sprs")]
    #[cfg_attr(docsrs, doc(cfg(feature = "sprs")))]
    pub fn to_sprs(&self) -> Result<sprs::CsMat<f64>, DecError> {
        let s = self.to_sparse()?;
        let (cp, ri) = (
            s.symbolic().col_ptr().to_vec(),
            s.symbolic().row_idx().to_vec(),
        );
        sprs::CsMat::try_new_csc((s.nrows(), s.ncols()), cp, ri, s.val().to_vec())
            .map_err(|(_, _, _, e)| DecError::LinearAlgebra(e.to_string()))
    }
}
