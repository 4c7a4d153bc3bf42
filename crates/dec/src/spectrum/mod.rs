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

/// The parallelism of the dense products and the complex factorisation: faer's `Par::rayon`
/// with several threads ([`crate::par`]), `Par::Seq` with one.
fn par() -> Par {
    crate::par::faer_par()
}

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
                    par(),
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

mod heat;
mod krylov_schur;
mod pencil;
mod shift_invert;

pub use heat::{HeatStepper, heat_kernel_apply, heat_kernel_signature};
use krylov_schur::smallest_generic;
use shift_invert::{Factor, MassOp, hermitian_norm, shifted, sparse_diagonal};
use shift_invert::{complex_factor, real_factor};
