//! One interface for "solve `A x = b` with this `A`, refactor when its values change", which
//! the sparse Cholesky factorisation ([`SpdSolver`]) and the preconditioned conjugate
//! gradients ([`Pcg`](super::Pcg)) implement, and a user can implement for a solver of their
//! own (an algebraic multigrid, a GPU solver), to hand it to the algorithms that take one
//! (the Ambrosio–Tortorelli model's `SolverStrategy::Custom` in stokes-phasefield).
//!
//! The matrix is a [`GramSystem`]: a symmetric matrix with a fixed sparsity pattern whose
//! values are refilled in place (its [`to_sparse`](GramSystem::to_sparse) gives faer's
//! compressed columns, [`matvec`](GramSystem::matvec) the product). Any symmetric positive
//! definite sparse matrix becomes one by [`GramSystem::from_sparse`].

use super::SpdSolver;
use super::gram::GramSystem;
use super::pcg::{check_rhs, true_residual};
use crate::DecError;
use faer::MatMut;

/// What one [`SystemSolver::solve`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct SolveStats {
    /// Iterations of an iterative method (the most over the right-hand sides); 0 for a
    /// direct solve.
    pub iterations: usize,
    /// Whether the iterative method met its tolerance within its iteration cap (always
    /// `true` for a direct solve that returns).
    pub converged: bool,
    /// The true relative residual `max ‖bᵢ − A xᵢ‖₂ / ‖bᵢ‖₂` over the right-hand sides, when
    /// the solver measured it (`None`: not measured).
    pub relative_residual: Option<f64>,
    /// Whether the requested preconditioner could not be built and a simpler one was used
    /// (IC(0) broke down on a pivot ≤ 0 and Jacobi took its place).
    pub preconditioner_fallback: bool,
}

impl SolveStats {
    /// The statistics of a direct solve: converged, no iterations, the residual measured or
    /// not.
    pub fn direct(relative_residual: Option<f64>) -> Self {
        SolveStats {
            converged: true,
            relative_residual,
            ..SolveStats::default()
        }
    }
}

/// A solver of `A xᵢ = bᵢ` for a symmetric positive definite `A` of fixed sparsity pattern.
///
/// The caller refills `A`'s values, calls [`refactor`](Self::refactor), then
/// [`solve`](Self::solve) as often as it likes with that `A`; `x` holds a starting guess on
/// entry (an iterative solver warm-starts from it, a direct one ignores it) and the solution
/// on return. Every call passes the same pattern.
pub trait SystemSolver {
    /// `A`'s values changed: recompute what depends on them (a numeric factorisation, a
    /// preconditioner).
    ///
    /// # Errors
    /// A factorisation that fails (not positive definite), a pattern that changed.
    fn refactor(&mut self, a: &GramSystem) -> Result<(), DecError>;

    /// Solves `A xᵢ = bᵢ` for every right-hand side `bᵢ` with the `A` of the last
    /// [`refactor`](Self::refactor).
    ///
    /// # Errors
    /// Sizes that do not fit, non-finite input, a failed factorisation. Not meeting an
    /// iterative tolerance is not an error: see [`SolveStats::converged`].
    fn solve(
        &mut self,
        a: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<SolveStats, DecError>;
}

impl SystemSolver for SpdSolver {
    /// Numeric refactorisation with the values of `a` (same pattern as the matrix this
    /// solver was built for, else [`DecError::PatternMismatch`]).
    fn refactor(&mut self, a: &GramSystem) -> Result<(), DecError> {
        let mut v = Vec::new();
        a.csc_values(&mut v);
        if v.len() != self.nnz() {
            return Err(DecError::PatternMismatch);
        }
        self.refactor_values(&v)
    }

    /// One forward and backward substitution for all right-hand sides; the true residual is
    /// measured.
    fn solve(
        &mut self,
        a: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<SolveStats, DecError> {
        let n = a.n();
        check_rhs(n, b, x)?;
        if self.n() != n {
            return Err(DecError::PatternMismatch);
        }
        let mut buf: Vec<f64> = b.iter().flatten().copied().collect();
        self.solve_many(MatMut::from_column_major_slice_mut(&mut buf, n, b.len()))?;
        for (i, xi) in x.iter_mut().enumerate() {
            xi.copy_from_slice(&buf[i * n..(i + 1) * n]);
        }
        Ok(SolveStats::direct(Some(true_residual(
            a,
            b,
            x,
            &mut Vec::new(),
        ))))
    }
}
