//! Spectra of the discrete Laplacians: the smallest eigenpairs of `A x = λ M x`, the 1-form
//! eigenforms built from eigenfunctions, and heat kernels.
//!
//! # The eigensolver
//!
//! [`smallest_eigenpairs`] (real symmetric) and [`smallest_eigenpairs_complex`] (complex
//! Hermitian, e.g. connection Laplacians) return the `k` smallest eigenpairs of the pencil
//! `A x = λ M x`, `A` positive semidefinite, `M` positive definite (a [`MassMatrix`]: diagonal
//! or sparse), in ascending order, **kernel eigenvalues included**, with `M`-orthonormal
//! eigenvectors (`Xᴴ M X = I`).
//!
//! The method is shift-invert with a block Krylov–Schur iteration (thick-restart block
//! Lanczos with full reorthogonalisation):
//!
//! 1. `σ` is put slightly below the spectrum (by default `σ = −10⁻³ · tr A / (n tr M)`, about
//!    10⁻³ of the first nonzero eigenvalue by Weyl's law), so that `A − σM` is positive
//!    definite even when `A` is singular, and is factored once by sparse Cholesky
//!    ([`SpdSolver`] for real problems).
//! 2. The operator `C = (A − σM)⁻¹ M` is self-adjoint in the `M`-inner product and its
//!    largest eigenvalues `θ = 1/(λ − σ)` are the wanted ones, well separated. A block of `b`
//!    random vectors spans a block Krylov space (`b` right-hand sides per solve, which the
//!    supernodal triangular solves handle much faster than `b` single solves, and which finds
//!    every copy of an eigenvalue of multiplicity up to `b`). The basis is `M`-orthonormalised
//!    by two passes of block classical Gram–Schmidt (dense matrix products) and a modified
//!    Gram–Schmidt inside each block.
//! 3. The Rayleigh–Ritz step uses the projected matrix `Vᴴ M C V` (the Gram–Schmidt
//!    coefficients); when the basis is full it is restarted with the best Ritz vectors (thick
//!    restart, Stewart's Krylov–Schur). A Ritz pair counts as converged when its residual
//!    estimate is below 10⁻¹⁰ (or `tol / 100`) of its Ritz value.
//! 4. Every returned pair is checked against the original problem: `λ` is the Rayleigh
//!    quotient `xᴴAx / xᴴMx` and `‖Ax − λMx‖₂ ≤ tol · ‖A‖∞ · ‖x‖₂` (`tol` = 10⁻⁸ by default;
//!    `‖A‖∞`, the largest absolute row sum, bounds ‖A‖₂) or the call fails with
//!    [`DecError::NoConvergence`].
//!
//! Known kernel vectors (the constants on a closed surface) can be deflated
//! ([`EigenOptions::deflate`]): the iteration then runs in their `M`-orthogonal complement and
//! they are returned as eigenpairs with their Rayleigh quotients. Small problems (or those
//! too small for the Krylov basis) are solved densely.
//!
//! # On a calculus
//!
//! [`Calculus::laplace_spectrum`] solves `L φ = λ ⋆₀ φ` (Δ₀ with the calculus's ⋆₀),
//! [`Calculus::hodge_spectrum`] the Laplace–de Rham operator of any degree as the symmetric
//! pencil `(⋆ₖΔₖ) x = λ ⋆ₖ x`, where `⋆ₖΔₖ = ⋆ₖ dₖ₋₁ ⋆ₖ₋₁⁻¹ dₖ₋₁ᵀ ⋆ₖ + dₖᵀ ⋆ₖ₊₁ dₖ`
//! (the stars must be positive: a well-centred mesh for the circumcentric dual). For the
//! mixed Voronoi mass of libigl pass `L` and the mixed ⋆₀ to [`smallest_eigenpairs`].
//!
//! On a surface the nonzero spectrum of Δ₁ is that of Δ₀ and of Δ₂ together (MIT DEC lecture 2019,
//! "One-Form Laplacian Eigenforms"): [`Calculus::exact_eigenform`] turns an eigenfunction φ of Δ₀
//! into the eigenform dφ, [`Calculus::coexact_eigenform`] an eigenvector ψ of Δ₂ (a function on the
//! dual vertices) into δψ = ⋆₁⁻¹d₁ᵀ⋆₂ψ (the lecture's ⋆dφ̃), with the same eigenvalue;
//! [`Calculus::eigenform_residual`] checks it.
//!
//! # Heat kernels
//!
//! [`heat_kernel_signature`] and [`heat_kernel_apply`] use a computed spectrum (accurate when
//! `e^{−λₖt}` is negligible, i.e. for large `t`); [`HeatStepper`] takes implicit Euler steps
//! `(M + hA) uₙ₊₁ = M uₙ` with one factorisation (any `t`, first order in `h`), and
//! [`HeatStepper::heat_kernel_signature`] gives the signature from it at chosen vertices.
//!
//! ```
//! use stokes_complex::generators;
//! use stokes_dec::{Calculus, Dim2};
//! use stokes_dec::spectrum::EigenOptions;
//!
//! let sphere = generators::icosphere(3).unwrap();
//! let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
//! let pairs = calc.laplace_spectrum(9, &EigenOptions::default()).unwrap();
//! // l(l + 1) with multiplicity 2l + 1: 0, 2 (×3), 6 (×5)
//! assert!(pairs.values[0].abs() < 1e-9);
//! assert!(pairs.values[1..4].iter().all(|l| (l - 2.0).abs() < 1e-2));
//! assert!(pairs.values[4..9].iter().all(|l| (l - 6.0).abs() < 5e-2));
//! assert!(pairs.residuals.iter().all(|&r| r <= 1e-8));
//! ```

use crate::solve::SpdSolver;
use crate::{Calculus, D1, D2, DecError, Dimension, Form, Geometry, InDim, Matrix, Primal};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{LltError, LltRegularization};
use faer::linalg::matmul::matmul;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::{SparseColMat, SparseColMatRef, Triplet};
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par, Side, c64};
use std::ops::{Add, Mul, Neg, Sub};

/// Everything here runs on one thread (as the solve layer does).
const PAR: Par = Par::Seq;

/// Problems up to this size are solved densely by [`EigenMethod::Auto`].
const DENSE_BELOW: usize = 96;

fn la<E: std::fmt::Debug>(e: E) -> DecError {
    DecError::LinearAlgebra(format!("{e:?}"))
}

// ---------------------------------------------------------------------------------------------
// Scalars

mod sealed {
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl Sealed for faer::c64 {}
}

/// The scalars of the eigensolver: `f64` (symmetric problems) and `c64` (Hermitian ones).
trait Scalar:
    faer::traits::ComplexField<Real = f64>
    + Copy
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + std::ops::AddAssign
    + std::ops::SubAssign
    + sealed::Sealed
{
    fn from_re(x: f64) -> Self;
    fn re(self) -> f64;
    fn conjugate(self) -> Self;
    fn abs_sq(self) -> f64;
    fn random(rng: &mut Rng) -> Self;
    fn is_finite_value(self) -> bool;
}

impl Scalar for f64 {
    fn from_re(x: f64) -> Self {
        x
    }
    fn re(self) -> f64 {
        self
    }
    fn conjugate(self) -> Self {
        self
    }
    fn abs_sq(self) -> f64 {
        self * self
    }
    fn random(rng: &mut Rng) -> Self {
        rng.uniform()
    }
    fn is_finite_value(self) -> bool {
        self.is_finite()
    }
}

impl Scalar for c64 {
    fn from_re(x: f64) -> Self {
        c64::new(x, 0.0)
    }
    fn re(self) -> f64 {
        self.re
    }
    fn conjugate(self) -> Self {
        self.conj()
    }
    fn abs_sq(self) -> f64 {
        self.norm_sqr()
    }
    fn random(rng: &mut Rng) -> Self {
        c64::new(rng.uniform(), rng.uniform())
    }
    fn is_finite_value(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

/// SplitMix64: reproducible start vectors.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn one<T: Scalar>() -> T {
    T::from_re(1.0)
}

/// Σ conj(xᵢ) yᵢ.
fn dot<T: Scalar>(x: &[T], y: &[T]) -> T {
    let mut s = T::from_re(0.0);
    for (&a, &b) in x.iter().zip(y) {
        s += a.conjugate() * b;
    }
    s
}

fn norm2<T: Scalar>(x: &[T]) -> f64 {
    x.iter().map(|v| v.abs_sq()).sum::<f64>().sqrt()
}

/// y −= a x.
fn axpy_neg<T: Scalar>(a: T, x: &[T], y: &mut [T]) {
    for (yi, &xi) in y.iter_mut().zip(x) {
        *yi -= a * xi;
    }
}

fn scale_slice<T: Scalar>(s: f64, x: &mut [T]) {
    let s = T::from_re(s);
    for v in x {
        *v = s * *v;
    }
}

/// Column `j` of a column-major view as a slice.
fn col<'a, T>(m: MatRef<'a, T>, j: usize) -> &'a [T] {
    m.col(j)
        .try_as_col_major()
        .expect("columns of owned matrices are contiguous")
        .as_slice()
}

// ---------------------------------------------------------------------------------------------
// Public types

/// The mass matrix `M` of the pencil `A x = λ M x`: diagonal (a Hodge star, lumped masses) or
/// sparse symmetric positive definite (both triangles stored, e.g. a consistent P1 mass).
#[derive(Clone, Debug)]
pub enum MassMatrix {
    /// diag(values); every value must be positive.
    Diagonal(Vec<f64>),
    /// A sparse symmetric positive definite matrix, both triangles stored.
    Sparse(SparseColMat<usize, f64>),
}

impl MassMatrix {
    /// The identity of size `n` (the standard eigenvalue problem `A x = λ x`).
    pub fn identity(n: usize) -> Self {
        MassMatrix::Diagonal(vec![1.0; n])
    }

    /// The size.
    pub fn n(&self) -> usize {
        match self {
            MassMatrix::Diagonal(d) => d.len(),
            MassMatrix::Sparse(s) => s.nrows(),
        }
    }

    /// `M x`.
    ///
    /// # Panics
    /// If `x.len() != n`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.n(), "vector length must equal the mass size");
        match self {
            MassMatrix::Diagonal(d) => d.iter().zip(x).map(|(a, b)| a * b).collect(),
            MassMatrix::Sparse(s) => {
                let mut y = Mat::<f64>::zeros(s.nrows(), 1);
                sparse_dense_matmul(
                    y.as_mut(),
                    Accum::Replace,
                    s.as_ref(),
                    MatRef::from_column_major_slice(x, x.len(), 1),
                    1.0,
                    PAR,
                );
                y.col_as_slice(0).to_vec()
            }
        }
    }

    /// `⟨x, y⟩_M = xᵀ M y`.
    ///
    /// # Panics
    /// If a length differs from `n`.
    pub fn inner(&self, x: &[f64], y: &[f64]) -> f64 {
        assert_eq!(x.len(), self.n(), "vector length must equal the mass size");
        self.apply(y).iter().zip(x).map(|(a, b)| a * b).sum()
    }
}

impl From<Vec<f64>> for MassMatrix {
    fn from(d: Vec<f64>) -> Self {
        MassMatrix::Diagonal(d)
    }
}

impl From<&Matrix> for MassMatrix {
    fn from(m: &Matrix) -> Self {
        match m {
            Matrix::Diagonal(d) => MassMatrix::Diagonal(d.clone()),
            Matrix::Sparse(s) => MassMatrix::Sparse(s.clone()),
        }
    }
}

/// How [`smallest_eigenpairs`] computes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EigenMethod {
    /// Dense for small problems (n ≤ 96, or too small for the Krylov basis), else Krylov.
    #[default]
    Auto,
    /// Shift-invert block Krylov–Schur (falls back to dense when the basis would not fit).
    Krylov,
    /// A dense generalised eigendecomposition (`O(n³)`; for small problems and reference
    /// values). Ignores [`EigenOptions::deflate`]: the whole spectrum is computed.
    Dense,
}

/// Options of [`smallest_eigenpairs`] and [`smallest_eigenpairs_complex`].
#[derive(Clone, Debug)]
pub struct EigenOptions<T = f64> {
    /// The residual test of every returned pair: `‖Ax − λMx‖₂ ≤ tol · ‖A‖∞ · ‖x‖₂`
    /// (default 10⁻⁸).
    pub tol: f64,
    /// The shift σ (below the smallest eigenvalue, so that `A − σM` is positive definite);
    /// default `−10⁻³ · tr A / (n tr M)`.
    pub shift: Option<f64>,
    /// Known eigenvectors (typically the kernel: the constants of a closed surface) to
    /// deflate; they are returned as eigenpairs among the `k`. The dense path, which computes
    /// the whole spectrum, ignores them.
    pub deflate: Vec<Vec<T>>,
    /// The block size (default `min(k, 8)`). Every copy of an eigenvalue of multiplicity up
    /// to the block size is found; further copies (exact multiplicities of very symmetric
    /// meshes) enter the Krylov space only through rounding errors and can be missed, so set
    /// it to at least the largest multiplicity expected.
    pub block_size: Option<usize>,
    /// The largest Krylov basis before a restart (default `max(3k, k + 4b)` rounded up to
    /// whole blocks).
    pub basis_size: Option<usize>,
    /// The most restarts before [`DecError::NoConvergence`] (default 200).
    pub max_restarts: usize,
    /// Dense, Krylov or automatic.
    pub method: EigenMethod,
    /// The seed of the random start block.
    pub seed: u64,
}

impl<T> Default for EigenOptions<T> {
    fn default() -> Self {
        EigenOptions {
            tol: 1e-8,
            shift: None,
            deflate: Vec::new(),
            block_size: None,
            basis_size: None,
            max_restarts: 200,
            method: EigenMethod::Auto,
            seed: 0x5EED_0F57_0CE5,
        }
    }
}

impl<T> EigenOptions<T> {
    /// These options with one more known eigenvector to deflate.
    pub fn deflating(mut self, v: Vec<T>) -> Self {
        self.deflate.push(v);
        self
    }
}

/// The result of [`smallest_eigenpairs`]: `k` eigenpairs in ascending order.
#[derive(Clone, Debug)]
pub struct EigenPairs<T = f64> {
    /// The eigenvalues λ (Rayleigh quotients), ascending; the kernel's zeros (to round-off)
    /// included.
    pub values: Vec<f64>,
    /// The eigenvectors, one column per eigenvalue, `M`-orthonormal.
    pub vectors: Mat<T>,
    /// `‖Ax − λMx‖₂ / (‖A‖∞ ‖x‖₂)` of every pair (each ≤ the tolerance).
    pub residuals: Vec<f64>,
    /// `‖A‖∞`, the largest absolute row sum of `A`.
    pub norm_a: f64,
    /// The shift σ of the factorisation (`None` for a dense solve).
    pub shift: Option<f64>,
    /// Right-hand sides solved with `A − σM` (the dominant cost).
    pub solves: usize,
    /// Krylov–Schur restarts.
    pub restarts: usize,
}

impl<T: faer::traits::ComplexField> EigenPairs<T> {
    /// The number of pairs.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Eigenvector `j`.
    ///
    /// # Panics
    /// If `j >= len()`.
    pub fn vector(&self, j: usize) -> &[T] {
        self.vectors.col_as_slice(j)
    }
}

// ---------------------------------------------------------------------------------------------
// Operators

/// `M` in the scalar type of the problem.
enum MassOp<T> {
    Diag(Vec<f64>),
    Sparse(SparseColMat<usize, T>),
}

impl<T: Scalar> MassOp<T> {
    fn new(m: &MassMatrix) -> Result<Self, DecError> {
        match m {
            MassMatrix::Diagonal(d) => {
                if let Some(i) = d.iter().position(|&x| !(x > 0.0 && x.is_finite())) {
                    return Err(if d[i].is_finite() {
                        DecError::NotPositiveDefinite {
                            pivot: i,
                            n: d.len(),
                        }
                    } else {
                        DecError::NonFinite {
                            what: "mass matrix",
                            index: i,
                        }
                    });
                }
                Ok(MassOp::Diag(d.clone()))
            }
            MassMatrix::Sparse(s) => {
                hermitian_norm(s.as_ref(), "mass matrix")?;
                let n = s.nrows();
                let diag = sparse_diagonal(s.as_ref());
                if let Some(i) = diag.iter().position(|&x| !(x > 0.0)) {
                    return Err(DecError::NotPositiveDefinite { pivot: i, n });
                }
                let sym = s.symbolic().to_owned().map_err(la)?;
                let vals = s.val().iter().map(|&x| T::from_re(x)).collect();
                Ok(MassOp::Sparse(SparseColMat::new(sym, vals)))
            }
        }
    }

    fn diagonal(&self) -> Vec<f64> {
        match self {
            MassOp::Diag(d) => d.clone(),
            MassOp::Sparse(s) => sparse_diagonal(s.as_ref()),
        }
    }

    /// out = M x.
    fn apply(&self, x: MatRef<'_, T>, mut out: MatMut<'_, T>) {
        match self {
            MassOp::Diag(d) => {
                for j in 0..x.ncols() {
                    let xs = col(x, j);
                    let os = out
                        .rb_mut()
                        .col_mut(j)
                        .try_as_col_major_mut()
                        .expect("contiguous")
                        .as_slice_mut();
                    for ((o, &xi), &di) in os.iter_mut().zip(xs).zip(d) {
                        *o = T::from_re(di) * xi;
                    }
                }
            }
            MassOp::Sparse(s) => {
                sparse_dense_matmul(out, Accum::Replace, s.as_ref(), x, one(), PAR);
            }
        }
    }

    fn apply_owned(&self, x: MatRef<'_, T>) -> Mat<T> {
        let mut out = Mat::<T>::zeros(x.nrows(), x.ncols());
        self.apply(x, out.as_mut());
        out
    }
}

/// The diagonal entries of a square sparse matrix (real parts).
fn sparse_diagonal<T: Scalar>(a: SparseColMatRef<'_, usize, T>) -> Vec<f64> {
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    (0..a.ncols())
        .map(|j| {
            (cp[j]..cp[j + 1])
                .filter(|&p| ri[p] == j)
                .map(|p| v[p].re())
                .sum()
        })
        .collect()
}

/// Checks that `a` is square, finite and Hermitian (both triangles stored) and returns
/// `‖a‖∞`, its largest absolute row sum.
fn hermitian_norm<T: Scalar>(
    a: SparseColMatRef<'_, usize, T>,
    what: &'static str,
) -> Result<f64, DecError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(DecError::LengthMismatch {
            what: "matrix columns (the matrix must be square)",
            expected: n,
            got: a.ncols(),
        });
    }
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let nnz = cp[n];
    if let Some(index) = v[..nnz].iter().position(|x| !x.is_finite_value()) {
        return Err(DecError::NonFinite { what, index });
    }
    let mut rows = vec![0.0f64; n];
    let mut max_abs = 0.0f64;
    for p in 0..nnz {
        let x = v[p].abs_sq().sqrt();
        rows[ri[p]] += x;
        max_abs = max_abs.max(x);
    }
    let lookup = |i: usize, j: usize| -> T {
        // entry (i, j): row i of column j
        let (s, e) = (cp[j], cp[j + 1]);
        let r = &ri[s..e];
        let mut acc = T::from_re(0.0);
        for (q, &row) in r.iter().enumerate() {
            if row == i {
                acc += v[s + q];
            }
        }
        acc
    };
    let tol = 1e-10 * max_abs;
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            let i = ri[p];
            if i < j {
                continue;
            }
            // sum duplicates of (i, j) once, at their first occurrence
            if (cp[j]..p).any(|q| ri[q] == i) {
                continue;
            }
            let aij = lookup(i, j);
            let aji = lookup(j, i);
            let diff = (aij - aji.conjugate()).abs_sq().sqrt();
            if diff > tol {
                return Err(DecError::LinearAlgebra(format!(
                    "{what} is not {}: entries ({i}, {j}) and ({j}, {i}) differ by {diff:e} \
                     (both triangles must be stored)",
                    if T::IS_REAL { "symmetric" } else { "Hermitian" }
                )));
            }
        }
    }
    Ok(rows.into_iter().fold(0.0, f64::max))
}

/// `A − σM`, sorted, as a new matrix.
fn shifted<T: Scalar>(
    a: &SparseColMat<usize, T>,
    m: &MassOp<T>,
    sigma: f64,
) -> Result<SparseColMat<usize, T>, DecError> {
    let n = a.nrows();
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    if let MassOp::Diag(d) = m {
        // fast path: every diagonal entry stored exactly once
        let mut pos = Vec::with_capacity(n);
        for j in 0..n {
            let mut diag = (cp[j]..cp[j + 1]).filter(|&p| ri[p] == j);
            match (diag.next(), diag.next()) {
                (Some(p), None) => pos.push(p),
                _ => break,
            }
        }
        if pos.len() == n {
            let mut out = a.clone();
            let vals = out.val_mut();
            for (j, &p) in pos.iter().enumerate() {
                vals[p] -= T::from_re(sigma * d[j]);
            }
            return Ok(out);
        }
    }
    let mut t = Vec::with_capacity(cp[n] + n);
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            t.push(Triplet {
                row: ri[p],
                col: j,
                val: v[p],
            });
        }
    }
    match m {
        MassOp::Diag(d) => {
            for (j, &dj) in d.iter().enumerate() {
                t.push(Triplet {
                    row: j,
                    col: j,
                    val: T::from_re(-sigma * dj),
                });
            }
        }
        MassOp::Sparse(s) => {
            let (mp, mr, mv) = (s.symbolic().col_ptr(), s.symbolic().row_idx(), s.val());
            for j in 0..n {
                for p in mp[j]..mp[j + 1] {
                    t.push(Triplet {
                        row: mr[p],
                        col: j,
                        val: T::from_re(-sigma) * mv[p],
                    });
                }
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &t).map_err(la)
}

/// Solves with the factored `A − σM`, several right-hand sides at once, in place.
trait Factor<T> {
    fn solve(&mut self, x: MatMut<'_, T>) -> Result<(), DecError>;
}

impl Factor<f64> for SpdSolver {
    fn solve(&mut self, x: MatMut<'_, f64>) -> Result<(), DecError> {
        self.solve_many(x)
    }
}

/// A sparse Cholesky factorisation of a complex Hermitian positive definite matrix (faer's
/// supernodal LLᴴ, AMD ordering; only the lower triangle is read).
struct HermitianCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<c64>,
    mem: MemBuffer,
    cols: usize,
}

impl HermitianCholesky {
    fn new(a: &SparseColMat<usize, c64>) -> Result<Self, DecError> {
        let n = a.nrows();
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map_err(la)?;
        let mut values = vec![c64::new(0.0, 0.0); symbolic.len_val()];
        let mut fmem = MemBuffer::try_new(
            symbolic.factorize_numeric_llt_scratch::<c64>(PAR, Default::default()),
        )
        .map_err(|_| DecError::LinearAlgebra("out of memory".into()))?;
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                PAR,
                MemStack::new(&mut fmem),
                Default::default(),
            )
            .map_err(|e| match e {
                LltError::NonPositivePivot { index } => {
                    DecError::NotPositiveDefinite { pivot: index, n }
                }
            })?;
        let mem = MemBuffer::try_new(symbolic.solve_in_place_scratch::<c64>(1, PAR))
            .map_err(|_| DecError::LinearAlgebra("out of memory".into()))?;
        Ok(HermitianCholesky {
            symbolic,
            values,
            mem,
            cols: 1,
        })
    }
}

impl Factor<c64> for HermitianCholesky {
    fn solve(&mut self, mut x: MatMut<'_, c64>) -> Result<(), DecError> {
        if x.ncols() > self.cols {
            self.mem =
                MemBuffer::try_new(self.symbolic.solve_in_place_scratch::<c64>(x.ncols(), PAR))
                    .map_err(|_| DecError::LinearAlgebra("out of memory".into()))?;
            self.cols = x.ncols();
        }
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            x.rb_mut(),
            PAR,
            MemStack::new(&mut self.mem),
        );
        for j in 0..x.ncols() {
            if let Some(i) = (0..x.nrows()).find(|&i| !x[(i, j)].is_finite_value()) {
                return Err(DecError::NonFinite {
                    what: "solution",
                    index: i + x.nrows() * j,
                });
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// The eigensolver

/// Known eigenvectors, `M`-orthonormal.
struct Deflation<T> {
    k: Mat<T>,
}

impl<T: Scalar> Deflation<T> {
    fn new(vectors: &[Vec<T>], mass: &MassOp<T>, n: usize) -> Result<Self, DecError> {
        let p = vectors.len();
        let mut k = Mat::<T>::zeros(n, p);
        let mut mk = Mat::<T>::zeros(n, p);
        for (c, v) in vectors.iter().enumerate() {
            if v.len() != n {
                return Err(DecError::LengthMismatch {
                    what: "deflation vector",
                    expected: n,
                    got: v.len(),
                });
            }
            if let Some(index) = v.iter().position(|x| !x.is_finite_value()) {
                return Err(DecError::NonFinite {
                    what: "deflation vector",
                    index,
                });
            }
            let mut x = v.clone();
            let before = norm2(&x);
            for _ in 0..2 {
                for c2 in 0..c {
                    let r = dot(mk.col_as_slice(c2), &x);
                    axpy_neg(r, k.col_as_slice(c2), &mut x);
                }
            }
            let mx = mass.apply_owned(MatRef::from_column_major_slice(&x, n, 1));
            let nm = dot(&x, mx.col_as_slice(0)).re().max(0.0).sqrt();
            if !(norm2(&x) > 1e-10 * before) || nm == 0.0 {
                return Err(DecError::LinearAlgebra(
                    "the deflation vectors are zero or linearly dependent".into(),
                ));
            }
            scale_slice(1.0 / nm, &mut x);
            k.col_as_slice_mut(c).copy_from_slice(&x);
            let mut mxs = mx.col_as_slice(0).to_vec();
            scale_slice(1.0 / nm, &mut mxs);
            mk.col_as_slice_mut(c).copy_from_slice(&mxs);
        }
        Ok(Deflation { k })
    }

    fn len(&self) -> usize {
        self.k.ncols()
    }
}

/// Two passes of block classical Gram–Schmidt of `w` against the deflated vectors and the
/// basis `v` in the `M`-inner product (the coefficients `[K V]ᴴ M w` come from one product with
/// `M w`, so `M V` is never stored); the basis coefficients are added to `acc`.
fn project<T: Scalar>(
    v: MatRef<'_, T>,
    defl: &Deflation<T>,
    mass: &MassOp<T>,
    mut w: MatMut<'_, T>,
    mut acc: Option<MatMut<'_, T>>,
) {
    let (n, b) = (w.nrows(), w.ncols());
    if defl.len() == 0 && v.ncols() == 0 {
        return;
    }
    let mut mw = Mat::<T>::zeros(n, b);
    for _ in 0..2 {
        mass.apply(w.rb(), mw.as_mut());
        let cd = (defl.len() > 0).then(|| {
            let mut c = Mat::<T>::zeros(defl.len(), b);
            matmul(
                c.as_mut(),
                Accum::Replace,
                defl.k.adjoint(),
                mw.as_ref(),
                one(),
                PAR,
            );
            c
        });
        let cv = (v.ncols() > 0).then(|| {
            let mut c = Mat::<T>::zeros(v.ncols(), b);
            matmul(
                c.as_mut(),
                Accum::Replace,
                v.adjoint(),
                mw.as_ref(),
                one(),
                PAR,
            );
            c
        });
        if let Some(c) = cd {
            matmul(
                w.rb_mut(),
                Accum::Add,
                defl.k.as_ref(),
                c.as_ref(),
                -one::<T>(),
                PAR,
            );
        }
        if let Some(c) = cv {
            matmul(w.rb_mut(), Accum::Add, v, c.as_ref(), -one::<T>(), PAR);
            if let Some(acc) = acc.as_mut() {
                for jj in 0..b {
                    for ii in 0..v.ncols() {
                        acc[(ii, jj)] += c[(ii, jj)];
                    }
                }
            }
        }
    }
}

/// `M`-orthonormalises the columns of `w` by two passes of Cholesky QR (`G = wᴴMw = RᴴR`,
/// `w ← wR⁻¹`, all dense products), returning `R`, or `None` (and `w` unusable) when `G` is
/// too ill-conditioned for it.
fn cholesky_qr<T: Scalar>(w: &mut Mat<T>, mass: &MassOp<T>) -> Option<Mat<T>> {
    let (n, b) = (w.nrows(), w.ncols());
    let mut total = Mat::<T>::identity(b, b);
    let mut mw = Mat::<T>::zeros(n, b);
    let mut tmp = Mat::<T>::zeros(n, b);
    for _ in 0..2 {
        mass.apply(w.as_ref(), mw.as_mut());
        let mut g = Mat::<T>::zeros(b, b);
        matmul(
            g.as_mut(),
            Accum::Replace,
            w.adjoint(),
            mw.as_ref(),
            one(),
            PAR,
        );
        let g = Mat::<T>::from_fn(b, b, |i, j| {
            T::from_re(0.5) * (g[(i, j)] + g[(j, i)].conjugate())
        });
        let llt = g.llt(Side::Lower).ok()?;
        let l = llt.L();
        let d: Vec<f64> = (0..b).map(|i| l[(i, i)].re()).collect();
        let (lo, hi) = d
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, c), &x| (a.min(x), c.max(x)));
        if !(lo > 1e-6 * hi) || !hi.is_finite() {
            return None;
        }
        let r = l.adjoint().to_owned();
        let mut rinv = Mat::<T>::identity(b, b);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(
            r.as_ref(),
            rinv.as_mut(),
            PAR,
        );
        matmul(
            tmp.as_mut(),
            Accum::Replace,
            w.as_ref(),
            rinv.as_ref(),
            one(),
            PAR,
        );
        w.copy_from(&tmp);
        let mut t2 = Mat::<T>::zeros(b, b);
        matmul(
            t2.as_mut(),
            Accum::Replace,
            r.as_ref(),
            total.as_ref(),
            one(),
            PAR,
        );
        total = t2;
    }
    Some(total)
}

/// `M`-orthonormalises the columns of `w` (already orthogonal to `v`), returning the
/// triangular factor `R` (`w_in = w_out R`): by Cholesky QR when the block is well
/// conditioned, else by modified Gram–Schmidt with reorthogonalisation, where a column that is (numerically) in the span of the others or of `v` is
/// replaced by a random vector orthogonal to everything, with a zero diagonal in `R`.
fn orthonormalize<T: Scalar>(
    w: &mut Mat<T>,
    before: &[f64],
    v: MatRef<'_, T>,
    defl: &Deflation<T>,
    mass: &MassOp<T>,
    rng: &mut Rng,
) -> Mat<T> {
    let (n, b) = (w.nrows(), w.ncols());
    // the fast path when no column lost (almost) everything to the projection
    if (0..b).all(|c| norm2(w.col_as_slice(c)) > 1e-6 * before[c]) {
        let saved = w.clone();
        if let Some(r) = cholesky_qr(w, mass) {
            return r;
        }
        w.copy_from(&saved);
    }
    let mut mw = mass.apply_owned(w.as_ref());
    let mut r = Mat::<T>::zeros(b, b);
    for c in 0..b {
        let mut x = w.col_as_slice(c).to_vec();
        let mut mx = mw.col_as_slice(c).to_vec();
        let mut replaced = false;
        for _attempt in 0..4 {
            for _ in 0..2 {
                for c2 in 0..c {
                    let rr = dot(mw.col_as_slice(c2), &x);
                    axpy_neg(rr, w.col_as_slice(c2), &mut x);
                    axpy_neg(rr, mw.col_as_slice(c2), &mut mx);
                    if !replaced {
                        r[(c2, c)] += rr;
                    }
                }
            }
            let nm = dot(&x, &mx).re().max(0.0).sqrt();
            let reference = if replaced { 1.0 } else { before[c] };
            if norm2(&x) > 1e-8 * reference && nm > 0.0 && nm.is_finite() {
                if !replaced {
                    r[(c, c)] = T::from_re(nm);
                }
                scale_slice(1.0 / nm, &mut x);
                scale_slice(1.0 / nm, &mut mx);
                break;
            }
            // breakdown: a random direction orthogonal to the basis and the block so far
            replaced = true;
            let mut y = Mat::<T>::from_fn(n, 1, |_, _| T::random(rng));
            let s = 1.0 / norm2(y.col_as_slice(0));
            scale_slice(s, y.col_as_slice_mut(0));
            project(v, defl, mass, y.as_mut(), None);
            x = y.col_as_slice(0).to_vec();
            mx = mass.apply_owned(y.as_ref()).col_as_slice(0).to_vec();
        }
        w.col_as_slice_mut(c).copy_from_slice(&x);
        mw.col_as_slice_mut(c).copy_from_slice(&mx);
    }
    r
}

/// What the Krylov–Schur iteration found: the Ritz vectors of the largest eigenvalues of `C`.
struct KrylovResult<T> {
    x: Mat<T>,
    solves: usize,
    restarts: usize,
}

/// The projected matrix `P = sym(H[0..m, 0..m])`, its eigenvalues in descending order, the
/// eigenvectors in that order and the residual estimates ‖F qᵢ‖ with `F = H[m..m+b, 0..m]`.
fn rayleigh_ritz<T: Scalar>(
    h: &Mat<T>,
    m: usize,
    b: usize,
) -> Result<(Vec<f64>, Mat<T>, Vec<f64>), DecError> {
    let p = Mat::<T>::from_fn(m, m, |i, j| {
        T::from_re(0.5) * (h[(i, j)] + h[(j, i)].conjugate())
    });
    let evd = p.self_adjoint_eigen(Side::Lower).map_err(la)?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let theta: Vec<f64> = (0..m).rev().map(|i| s[i].re()).collect();
    let q = Mat::<T>::from_fn(m, m, |i, j| u[(i, m - 1 - j)]);
    let res = (0..m)
        .map(|j| {
            let mut s2 = 0.0;
            for r in 0..b {
                let mut acc = T::from_re(0.0);
                for i in 0..m {
                    acc += h[(m + r, i)] * q[(i, j)];
                }
                s2 += acc.abs_sq();
            }
            s2.sqrt()
        })
        .collect();
    Ok((theta, q, res))
}

/// The block Krylov–Schur iteration for the `nev` largest eigenvalues of `C = (A − σM)⁻¹M`
/// in the `M`-inner product (complement of the deflated vectors).
#[allow(clippy::too_many_arguments)]
fn krylov_schur<T: Scalar>(
    n: usize,
    factor: &mut dyn Factor<T>,
    mass: &MassOp<T>,
    defl: &Deflation<T>,
    nev: usize,
    b: usize,
    mmax: usize,
    ritz_tol: f64,
    max_restarts: usize,
    seed: u64,
) -> Result<KrylovResult<T>, DecError> {
    let cap = mmax + b;
    let mut rng = Rng(seed);
    let mut v = Mat::<T>::zeros(n, cap);
    let mut h = Mat::<T>::zeros(cap, cap);
    // the start block
    {
        let mut w = Mat::<T>::from_fn(n, b, |_, _| T::random(&mut rng));
        project(v.get(.., 0..0), defl, mass, w.as_mut(), None);
        let before: Vec<f64> = (0..b).map(|c| norm2(w.col_as_slice(c))).collect();
        orthonormalize(&mut w, &before, v.get(.., 0..0), defl, mass, &mut rng);
        v.get_mut(.., 0..b).copy_from(&w);
    }
    let mut j = 0usize;
    let mut solves = 0usize;
    let mut restarts = 0usize;
    loop {
        // expand the block j..j+b: W = C V_j, orthogonalised against V[0..j+b]
        let cur = j + b;
        let mut w = mass.apply_owned(v.get(.., j..cur));
        factor.solve(w.as_mut())?;
        solves += b;
        let before: Vec<f64> = (0..b).map(|c| norm2(w.col_as_slice(c))).collect();
        let mut coef = Mat::<T>::zeros(cur, b);
        project(
            v.get(.., 0..cur),
            defl,
            mass,
            w.as_mut(),
            Some(coef.as_mut()),
        );
        let r = orthonormalize(&mut w, &before, v.get(.., 0..cur), defl, mass, &mut rng);
        h.get_mut(0..cur, j..cur).copy_from(&coef);
        h.get_mut(cur..cur + b, j..cur).copy_from(&r);
        v.get_mut(.., cur..cur + b).copy_from(&w);
        j = cur;
        let m = j;
        if m < nev {
            continue;
        }
        let (theta, q, res) = rayleigh_ritz(&h, m, b)?;
        let worst = (0..nev)
            .map(|i| res[i] / theta[i].abs().max(f64::MIN_POSITIVE))
            .fold(0.0f64, f64::max);
        if worst <= ritz_tol {
            let mut x = Mat::<T>::zeros(n, nev);
            matmul(
                x.as_mut(),
                Accum::Replace,
                v.get(.., 0..m),
                q.get(.., 0..nev),
                one(),
                PAR,
            );
            return Ok(KrylovResult {
                x,
                solves,
                restarts,
            });
        }
        if m + b <= mmax {
            continue;
        }
        // thick restart with the p best Ritz vectors
        if restarts >= max_restarts {
            return Err(DecError::NoConvergence {
                what: format!(
                    "shift-invert Krylov–Schur ({nev} eigenpairs, {restarts} restarts, {solves} solves)"
                ),
                residual: worst,
                tolerance: ritz_tol,
            });
        }
        restarts += 1;
        let p = (nev + (m - nev) / 2).clamp(nev, mmax - b);
        let qp = q.get(.., 0..p);
        let mut tmp = Mat::<T>::zeros(n, p);
        matmul(
            tmp.as_mut(),
            Accum::Replace,
            v.get(.., 0..m),
            qp,
            one(),
            PAR,
        );
        v.get_mut(.., 0..p).copy_from(&tmp);
        let next = v.get(.., m..m + b).to_owned();
        v.get_mut(.., p..p + b).copy_from(&next);
        let mut s = Mat::<T>::zeros(b, p);
        matmul(
            s.as_mut(),
            Accum::Replace,
            h.get(m..m + b, 0..m),
            qp,
            one(),
            PAR,
        );
        h.fill(T::from_re(0.0));
        for i in 0..p {
            h[(i, i)] = T::from_re(theta[i]);
        }
        for r in 0..b {
            for i in 0..p {
                h[(p + r, i)] = s[(r, i)];
                h[(i, p + r)] = s[(r, i)].conjugate();
            }
        }
        j = p;
    }
}

/// All eigenpairs of the pencil, densely: `M = LLᴴ`, `L⁻¹AL⁻ᴴ = QΛQᴴ`, `X = L⁻ᴴQ`.
fn dense_eigen<T: Scalar>(
    a: &SparseColMat<usize, T>,
    mass: &MassOp<T>,
) -> Result<(Vec<f64>, Mat<T>), DecError> {
    let n = a.nrows();
    let mut ad = Mat::<T>::zeros(n, n);
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            ad[(ri[p], j)] += v[p];
        }
    }
    let md = mass.apply_owned(Mat::<T>::identity(n, n).as_ref());
    let llt = md
        .llt(Side::Lower)
        .map_err(|_| DecError::NotPositiveDefinite { pivot: 0, n })?;
    let l = llt.L().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l.as_ref(), ad.as_mut(), PAR);
    let mut c = ad.adjoint().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l.as_ref(), c.as_mut(), PAR);
    let c = Mat::<T>::from_fn(n, n, |i, j| {
        T::from_re(0.5) * (c[(i, j)] + c[(j, i)].conjugate())
    });
    let evd = c.self_adjoint_eigen(Side::Lower).map_err(la)?;
    let s = evd.S().column_vector();
    let values = (0..n).map(|i| s[i].re()).collect();
    let mut x = evd.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.adjoint(), x.as_mut(), PAR);
    Ok((values, x))
}

/// Rayleigh quotients, `M`-normalisation and the residual test of the columns of `x`.
fn finish<T: Scalar>(
    a: &SparseColMat<usize, T>,
    mass: &MassOp<T>,
    mut x: Mat<T>,
    norm_a: f64,
    tol: f64,
) -> Result<(Vec<f64>, Vec<f64>, Mat<T>), DecError> {
    let (n, k) = (x.nrows(), x.ncols());
    let mut ax = Mat::<T>::zeros(n, k);
    sparse_dense_matmul(
        ax.as_mut(),
        Accum::Replace,
        a.as_ref(),
        x.as_ref(),
        one(),
        PAR,
    );
    let mx = mass.apply_owned(x.as_ref());
    let mut values = Vec::with_capacity(k);
    let mut residuals = Vec::with_capacity(k);
    let scale = if norm_a > 0.0 { norm_a } else { 1.0 };
    for j in 0..k {
        let xs = x.col_as_slice(j);
        let den = dot(xs, mx.col_as_slice(j)).re();
        let num = dot(xs, ax.col_as_slice(j)).re();
        if !(den > 0.0) {
            return Err(DecError::NoConvergence {
                what: format!("eigenvector {j} (zero M-norm)"),
                residual: f64::INFINITY,
                tolerance: tol,
            });
        }
        let lambda = num / den;
        let r: Vec<T> = ax
            .col_as_slice(j)
            .iter()
            .zip(mx.col_as_slice(j))
            .map(|(&p, &q)| p - T::from_re(lambda) * q)
            .collect();
        let rel = norm2(&r) / (scale * norm2(xs));
        if !(rel <= tol) {
            return Err(DecError::NoConvergence {
                what: format!("eigenpair {j} (λ ≈ {lambda:.6e})"),
                residual: rel,
                tolerance: tol,
            });
        }
        scale_slice(1.0 / den.sqrt(), x.col_as_slice_mut(j));
        values.push(lambda);
        residuals.push(rel);
    }
    Ok((values, residuals, x))
}

/// The default shift −10⁻³ · tr A / (n tr M) (or −1 for a zero A).
fn default_shift<T: Scalar>(a: &SparseColMat<usize, T>, mass: &MassOp<T>) -> f64 {
    let n = a.nrows().max(1) as f64;
    let tr_a: f64 = sparse_diagonal(a.as_ref()).iter().sum();
    let tr_m: f64 = mass.diagonal().iter().sum();
    let s = tr_a / tr_m / n;
    if s > 0.0 && s.is_finite() {
        -1e-3 * s
    } else {
        -1.0
    }
}

fn smallest_generic<T: Scalar>(
    a: &SparseColMat<usize, T>,
    m: &MassMatrix,
    k: usize,
    opts: &EigenOptions<T>,
    factorize: fn(&SparseColMat<usize, T>) -> Result<Box<dyn Factor<T>>, DecError>,
) -> Result<EigenPairs<T>, DecError> {
    let norm_a = hermitian_norm(a.as_ref(), "matrix A")?;
    let n = a.nrows();
    if m.n() != n {
        return Err(DecError::LengthMismatch {
            what: "mass matrix",
            expected: n,
            got: m.n(),
        });
    }
    let mass = MassOp::<T>::new(m)?;
    if k > n {
        return Err(DecError::LengthMismatch {
            what: "eigenpairs asked for (at most the matrix size)",
            expected: n,
            got: k,
        });
    }
    if !(opts.tol > 0.0 && opts.tol.is_finite()) {
        return Err(DecError::LinearAlgebra(format!(
            "the eigenpair tolerance must be positive, not {}",
            opts.tol
        )));
    }
    if let Some(s) = opts.shift {
        if !s.is_finite() {
            return Err(DecError::NonFinite {
                what: "shift",
                index: 0,
            });
        }
    }
    let empty = |shift| EigenPairs {
        values: Vec::new(),
        vectors: Mat::<T>::zeros(n, 0),
        residuals: Vec::new(),
        norm_a,
        shift,
        solves: 0,
        restarts: 0,
    };
    if k == 0 {
        return Ok(empty(None));
    }
    let defl = Deflation::new(&opts.deflate, &mass, n)?;
    let p = defl.len().min(k);
    let nev = k - p;
    let b = opts.block_size.unwrap_or(8).clamp(1, nev.max(1));
    let mmax = {
        let want = opts
            .basis_size
            .unwrap_or((3 * nev).max(nev + 4 * b))
            .max(nev + b);
        want.div_ceil(b) * b
    };
    let fits = n >= defl.len() + mmax + b + 2;
    let dense = match opts.method {
        EigenMethod::Dense => true,
        EigenMethod::Krylov => !fits,
        EigenMethod::Auto => n <= DENSE_BELOW || !fits,
    };
    let (x, shift, solves, restarts) = if dense {
        let (_, x) = dense_eigen(a, &mass)?;
        (x.get(.., 0..k).to_owned(), None, 0, 0)
    } else {
        let sigma = opts.shift.unwrap_or_else(|| default_shift(a, &mass));
        let mut x = Mat::<T>::zeros(n, p + nev);
        x.get_mut(.., 0..p).copy_from(defl.k.get(.., 0..p));
        let (mut solves, mut restarts) = (0, 0);
        if nev > 0 {
            let mut factor = factorize(&shifted(a, &mass, sigma)?)?;
            let ritz_tol = (opts.tol * 1e-2).clamp(1e-14, 1e-10);
            let res = krylov_schur(
                n,
                factor.as_mut(),
                &mass,
                &defl,
                nev,
                b,
                mmax,
                ritz_tol,
                opts.max_restarts,
                opts.seed,
            )?;
            x.get_mut(.., p..p + nev).copy_from(&res.x);
            solves = res.solves;
            restarts = res.restarts;
        }
        (x, Some(sigma), solves, restarts)
    };
    let (values, residuals, x) = finish(a, &mass, x, norm_a, opts.tol)?;
    // ascending order
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    order.truncate(k);
    let vectors = Mat::<T>::from_fn(n, order.len(), |i, j| x[(i, order[j])]);
    Ok(EigenPairs {
        values: order.iter().map(|&i| values[i]).collect(),
        residuals: order.iter().map(|&i| residuals[i]).collect(),
        vectors,
        norm_a,
        shift,
        solves,
        restarts,
    })
}

fn real_factor(a: &SparseColMat<usize, f64>) -> Result<Box<dyn Factor<f64>>, DecError> {
    Ok(Box::new(SpdSolver::new(a)?))
}

fn complex_factor(a: &SparseColMat<usize, c64>) -> Result<Box<dyn Factor<c64>>, DecError> {
    Ok(Box::new(HermitianCholesky::new(a)?))
}

/// The `k` smallest eigenpairs of `A x = λ M x` for a symmetric positive semidefinite `A`
/// (both triangles stored) and a symmetric positive definite `M`, in ascending order, kernel
/// included, `M`-orthonormal (see the [module documentation](self) for the method).
///
/// # Errors
/// [`DecError::LengthMismatch`] for sizes that do not fit or `k > n`;
/// [`DecError::NonFinite`]; [`DecError::LinearAlgebra`] for a matrix that is not symmetric
/// or dependent deflation vectors; [`DecError::NotPositiveDefinite`] for a mass with a
/// non-positive diagonal, or when `A − σM` is not positive definite (`A` not semidefinite, or
/// a user shift above the smallest eigenvalue); [`DecError::NoConvergence`] when the
/// restart limit is reached or a pair fails the residual test.
pub fn smallest_eigenpairs(
    a: &SparseColMat<usize, f64>,
    m: &MassMatrix,
    k: usize,
    opts: &EigenOptions,
) -> Result<EigenPairs, DecError> {
    smallest_generic(a, m, k, opts, real_factor)
}

/// [`smallest_eigenpairs`] for a complex Hermitian positive semidefinite `A` (a connection or
/// magnetic Laplacian; both triangles stored) with a real mass; the eigenvectors are
/// `M`-orthonormal for `⟨x, y⟩ = xᴴ M y` and the eigenvalues real.
///
/// # Errors
/// As [`smallest_eigenpairs`].
pub fn smallest_eigenpairs_complex(
    a: &SparseColMat<usize, c64>,
    m: &MassMatrix,
    k: usize,
    opts: &EigenOptions<c64>,
) -> Result<EigenPairs<c64>, DecError> {
    smallest_generic(a, m, k, opts, complex_factor)
}

// ---------------------------------------------------------------------------------------------
// On a calculus

impl<G: Geometry, N: Dimension> Calculus<G, N> {
    /// The symmetric pencil of the Laplace–de Rham operator on primal k-forms,
    /// `(⋆ₖΔₖ, ⋆ₖ)` with `⋆ₖΔₖ = ⋆ₖ dₖ₋₁ ⋆ₖ₋₁⁻¹ dₖ₋₁ᵀ ⋆ₖ + dₖᵀ ⋆ₖ₊₁ dₖ` (exactly symmetric;
    /// for k = 0 the bare Laplacian `L = d₀ᵀ⋆₁d₀`). `(⋆ₖΔₖ) x = λ ⋆ₖ x` is `Δₖ x = λ x`.
    ///
    /// # Errors
    /// As [`star`](Self::star) and [`star_inv`](Self::star_inv).
    pub fn hodge_pencil<D: InDim<N>>(
        &self,
    ) -> Result<(SparseColMat<usize, f64>, MassMatrix), DecError> {
        let k = D::K;
        let n = N::N;
        let star = self.star_matrix(k)?;
        let mut total: Option<Matrix> = None;
        if k < n {
            let d = self.d_matrix(k)?;
            let t = d
                .transpose()?
                .compose(&*self.star_matrix(k + 1)?)?
                .compose(&d)?;
            total = Some(t);
        }
        if k > 0 {
            let d = self.d_matrix(k - 1)?;
            let sd = star.compose(&d)?;
            let t = sd
                .compose(&*self.star_inv_matrix(k - 1)?)?
                .compose(&sd.transpose()?)?;
            total = Some(match total {
                Some(a) => a.add(&t)?,
                None => t,
            });
        }
        let a = total.ok_or(DecError::LinearAlgebra("empty Laplacian".into()))?;
        let a = a.add(&a.transpose()?)?.scale(0.5);
        Ok((a.to_sparse()?, MassMatrix::from(&*star)))
    }

    /// The `k` smallest eigenpairs of Δ₀: `L φ = λ ⋆₀ φ` with this calculus's ⋆₀ (positive
    /// semidefinite convention: the smooth Laplace–Beltrami eigenvalues are −λ), kernel
    /// included.
    ///
    /// # Errors
    /// As [`hodge_spectrum`](Self::hodge_spectrum).
    pub fn laplace_spectrum(&self, k: usize, opts: &EigenOptions) -> Result<EigenPairs, DecError>
    where
        crate::D0: InDim<N>,
    {
        self.hodge_spectrum::<crate::D0>(k, opts)
    }

    /// The `k` smallest eigenpairs of the Laplace–de Rham operator Δ on primal `D`-forms, as
    /// `(⋆Δ) x = λ ⋆ x` ([`hodge_pencil`](Self::hodge_pencil)); eigenvectors
    /// ⋆-orthonormal.
    ///
    /// # Errors
    /// [`DecError::Unsupported`] where a star entry is not positive; as
    /// [`hodge_pencil`](Self::hodge_pencil) and [`smallest_eigenpairs`].
    pub fn hodge_spectrum<D: InDim<N>>(
        &self,
        k: usize,
        opts: &EigenOptions,
    ) -> Result<EigenPairs, DecError> {
        let (a, m) = self.hodge_pencil::<D>()?;
        if let MassMatrix::Diagonal(d) = &m {
            if let Some(i) = d.iter().position(|&x| !(x > 0.0)) {
                return Err(DecError::Unsupported {
                    operator: format!("the spectrum of Δ{}", D::K),
                    dual: self.dual_name().into(),
                    reason: format!(
                        "⋆{} of cell {i} is {:e}; the eigenproblem (⋆Δ) x = λ ⋆ x needs positive \
                         stars (a well-centred mesh, or the barycentric dual)",
                        D::K,
                        d[i]
                    ),
                });
            }
        }
        smallest_eigenpairs(&a, &m, k, opts)
    }

    /// The exact eigenform dφ of Δ₁ from an eigenfunction φ of Δ₀ (Δ₁dφ = dΔ₀φ), scaled to
    /// unit ⋆₁-norm.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`]; [`DecError::LinearAlgebra`] if dφ vanishes (below 10⁻⁸
    /// of |d| |φ|: φ constant on every component, and the kernel has no exact eigenform).
    pub fn exact_eigenform(&self, phi: &[f64]) -> Result<Form<D1, Primal>, DecError>
    where
        D1: InDim<N>,
    {
        let d = self.d_matrix(0)?;
        self.check_len(phi, 0)?;
        self.unit_one_form(d.apply(phi), apply_abs(&d, phi))
    }

    /// The coexact eigenform δψ = ⋆₁⁻¹ d₁ᵀ ⋆₂ ψ of Δ₁ from an eigenvector ψ of Δ₂ (Δ₁δψ =
    /// δΔ₂ψ; on a surface ψ is a function on the dual vertices, the MIT lecture's φ̃ = ⋆ψ, and δψ
    /// is its ⋆d̃φ̃ up to sign), scaled to unit ⋆₁-norm.
    ///
    /// # Errors
    /// As [`exact_eigenform`](Self::exact_eigenform), with [`codifferential`](Self::codifferential)'s.
    pub fn coexact_eigenform(&self, psi: &[f64]) -> Result<Form<D1, Primal>, DecError>
    where
        D1: InDim<N>,
        D2: InDim<N>,
    {
        let delta = self.codiff_matrix(2)?;
        self.check_len(psi, 2)?;
        self.unit_one_form(delta.apply(psi), apply_abs(&delta, psi))
    }

    /// `‖Δω − λω‖ / ‖ω‖` in the ⋆-norm of primal `D`-forms: how far `ω` is from being an
    /// eigenform of Δ with eigenvalue `λ`.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for a form of another calculus; as
    /// [`laplace_de_rham`](Self::laplace_de_rham).
    pub fn eigenform_residual<D: InDim<N>>(
        &self,
        lambda: f64,
        form: &Form<D, Primal>,
    ) -> Result<f64, DecError> {
        let x = form.values();
        let lap = self.laplacian_matrix(D::K)?;
        let r: Vec<f64> = lap
            .apply(x)
            .iter()
            .zip(x)
            .map(|(a, b)| a - lambda * b)
            .collect();
        let rf = self.form::<D, Primal>(r)?;
        let num = self.inner(&rf, &rf)?;
        let den = self.inner(form, form)?;
        Ok((num.max(0.0) / den).sqrt())
    }

    /// The Hodge energies of a primal `D`-form relative to its norm:
    /// `(‖δω‖² / ‖ω‖², ‖dω‖² / ‖ω‖²)`. An eigenform with eigenvalue λ > 0 is exact when the
    /// first is λ and the second 0, coexact the other way round; harmonic when both vanish.
    ///
    /// # Errors
    /// As [`eigenform_residual`](Self::eigenform_residual).
    pub fn hodge_energies<D: InDim<N>>(
        &self,
        form: &Form<D, Primal>,
    ) -> Result<(f64, f64), DecError> {
        let (k, n) = (D::K, N::N);
        let x = form.values();
        let den = self.inner(form, form)?;
        let exact = if k > 0 {
            let y = self.codiff_matrix(k)?.apply(x);
            let w = self.star_matrix(k - 1)?;
            let w = w.diagonal().expect("stars are diagonal");
            y.iter().zip(w).map(|(a, s)| a * a * s).sum::<f64>()
        } else {
            0.0
        };
        let coexact = if k < n {
            let y = self.d_matrix(k)?.apply(x);
            let w = self.star_matrix(k + 1)?;
            let w = w.diagonal().expect("stars are diagonal");
            y.iter().zip(w).map(|(a, s)| a * a * s).sum::<f64>()
        } else {
            0.0
        };
        Ok((exact / den, coexact / den))
    }

    fn check_len(&self, x: &[f64], k: usize) -> Result<(), DecError> {
        let want = self.num_cells(k);
        if x.len() != want {
            return Err(DecError::LengthMismatch {
                what: "eigenvector",
                expected: want,
                got: x.len(),
            });
        }
        Ok(())
    }

    /// `w / ‖w‖⋆`, or an error when `w` is zero up to the cancellation in computing it
    /// (`bound` = |D| |x| for `w = D x`).
    fn unit_one_form(&self, mut w: Vec<f64>, bound: Vec<f64>) -> Result<Form<D1, Primal>, DecError>
    where
        D1: InDim<N>,
    {
        let star = self.star_matrix(1)?;
        let s = star.diagonal().expect("stars are diagonal");
        let norm = |w: &[f64]| {
            w.iter()
                .zip(s)
                .map(|(a, b)| a * a * b.abs())
                .sum::<f64>()
                .sqrt()
        };
        let nm = norm(&w);
        if !(nm > 1e-8 * norm(&bound)) {
            return Err(DecError::LinearAlgebra(
                "the eigenform is zero (a kernel vector has no exact or coexact eigenform)".into(),
            ));
        }
        w.iter_mut().for_each(|v| *v /= nm);
        self.form::<D1, Primal>(w)
    }
}

/// `|D| |x|` (entrywise absolute values).
fn apply_abs(m: &Matrix, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; m.nrows()];
    for (i, j, v) in m.triplets() {
        y[i] += (v * x[j]).abs();
    }
    y
}

// ---------------------------------------------------------------------------------------------
// Heat kernels

/// The heat kernel signature HKS(x, t) = Σᵢ e^{−λᵢt} φᵢ(x)² of every vertex for each `t`
/// (`result[t][x]`), from `M`-orthonormal eigenpairs of `L φ = λ M φ` (the diagonal of the
/// heat kernel `e^{−tM⁻¹L}` for the measure `M`). Truncating to the computed pairs is
/// accurate when `e^{−λₖt}` is negligible, i.e. for `t ≫ 1/λₖ`.
pub fn heat_kernel_signature(pairs: &EigenPairs, times: &[f64]) -> Vec<Vec<f64>> {
    let n = pairs.vectors.nrows();
    times
        .iter()
        .map(|&t| {
            let mut h = vec![0.0; n];
            for (j, &l) in pairs.values.iter().enumerate() {
                let w = (-l * t).exp();
                for (hi, &p) in h.iter_mut().zip(pairs.vector(j)) {
                    *hi += w * p * p;
                }
            }
            h
        })
        .collect()
}

/// The heat flow `u(t) = e^{−tM⁻¹L} u₀ ≈ Σᵢ e^{−λᵢt} φᵢ ⟨φᵢ, u₀⟩_M` from a computed spectrum
/// (exact for `u₀` in the span of the pairs; else accurate for large `t`).
///
/// # Errors
/// [`DecError::LengthMismatch`] if `u0` or the mass does not fit the vectors;
/// [`DecError::NonFinite`].
pub fn heat_kernel_apply(
    pairs: &EigenPairs,
    mass: &MassMatrix,
    u0: &[f64],
    t: f64,
) -> Result<Vec<f64>, DecError> {
    let n = pairs.vectors.nrows();
    for (what, len) in [("initial values", u0.len()), ("mass matrix", mass.n())] {
        if len != n {
            return Err(DecError::LengthMismatch {
                what,
                expected: n,
                got: len,
            });
        }
    }
    if let Some(index) = u0.iter().position(|x| !x.is_finite()) {
        return Err(DecError::NonFinite {
            what: "initial values",
            index,
        });
    }
    let mu = mass.apply(u0);
    let mut u = vec![0.0; n];
    for (j, &l) in pairs.values.iter().enumerate() {
        let phi = pairs.vector(j);
        let c = (-l * t).exp() * phi.iter().zip(&mu).map(|(a, b)| a * b).sum::<f64>();
        for (ui, &p) in u.iter_mut().zip(phi) {
            *ui += c * p;
        }
    }
    Ok(u)
}

/// Implicit Euler for the heat equation `M u' = −A u`: `(M + hA) uₙ₊₁ = M uₙ`, with `M + hA`
/// factored once.
#[derive(Debug)]
pub struct HeatStepper {
    solver: SpdSolver,
    mass: MassMatrix,
    step: f64,
}

impl HeatStepper {
    /// Factors `M + hA` (`A` symmetric positive semidefinite, `M` a positive definite mass,
    /// `h > 0` the time step).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`], [`DecError::NonFinite`], [`DecError::NotPositiveDefinite`]
    /// as [`SpdSolver::new`].
    pub fn new(
        a: &SparseColMat<usize, f64>,
        mass: &MassMatrix,
        step: f64,
    ) -> Result<Self, DecError> {
        if !(step > 0.0 && step.is_finite()) {
            return Err(DecError::LinearAlgebra(format!(
                "the time step must be positive, not {step}"
            )));
        }
        let n = a.nrows();
        if mass.n() != n {
            return Err(DecError::LengthMismatch {
                what: "mass matrix",
                expected: n,
                got: mass.n(),
            });
        }
        // M + hA = −h (A − σM) with σ = −1/h
        let m = MassOp::<f64>::new(mass)?;
        let scaled = SparseColMat::new(
            a.symbolic().to_owned().map_err(la)?,
            a.val().iter().map(|v| step * v).collect(),
        );
        let sys = shifted(&scaled, &m, -1.0)?;
        Ok(HeatStepper {
            solver: SpdSolver::new(&sys)?,
            mass: mass.clone(),
            step,
        })
    }

    /// The time step h.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// `steps` implicit Euler steps on `u` in place (time `steps · h`).
    ///
    /// # Errors
    /// As [`SpdSolver::solve`].
    pub fn advance(&mut self, u: &mut [f64], steps: usize) -> Result<(), DecError> {
        let n = u.len();
        self.advance_many(MatMut::from_column_major_slice_mut(u, n, 1), steps)
    }

    /// [`advance`](Self::advance) on every column of `u` at once.
    ///
    /// # Errors
    /// As [`SpdSolver::solve_many`].
    pub fn advance_many(&mut self, mut u: MatMut<'_, f64>, steps: usize) -> Result<(), DecError> {
        let n = self.solver.n();
        if u.nrows() != n {
            return Err(DecError::LengthMismatch {
                what: "heat values",
                expected: n,
                got: u.nrows(),
            });
        }
        let m = MassOp::<f64>::new(&self.mass)?;
        let mut mu = Mat::<f64>::zeros(n, u.ncols());
        for _ in 0..steps {
            m.apply(u.rb(), mu.as_mut());
            self.solver.solve_many(mu.as_mut())?;
            u.copy_from(&mu);
        }
        Ok(())
    }

    /// The heat kernel signature `k_t(x, x)` at the given vertices by implicit Euler: the flow
    /// of the unit impulse `δₓ = M⁻¹eₓ` over `steps` steps (time `t = steps · h`), read at
    /// `x` (the first step solves `(M + hA) u₁ = eₓ`, so no solve with `M` is needed).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] for a vertex out of range; as
    /// [`advance_many`](Self::advance_many).
    pub fn heat_kernel_signature(
        &mut self,
        vertices: &[usize],
        steps: usize,
    ) -> Result<Vec<f64>, DecError> {
        let n = self.solver.n();
        if let Some(&bad) = vertices.iter().find(|&&v| v >= n) {
            return Err(DecError::LengthMismatch {
                what: "vertex index (at most n − 1)",
                expected: n,
                got: bad,
            });
        }
        if steps == 0 {
            return Err(DecError::LinearAlgebra(
                "the heat kernel needs at least one step".into(),
            ));
        }
        let mut u = Mat::<f64>::zeros(n, vertices.len());
        for (c, &v) in vertices.iter().enumerate() {
            u[(v, c)] = 1.0;
        }
        self.solver.solve_many(u.as_mut())?;
        self.advance_many(u.as_mut(), steps - 1)?;
        Ok(vertices
            .iter()
            .enumerate()
            .map(|(c, &v)| u[(v, c)])
            .collect())
    }
}
