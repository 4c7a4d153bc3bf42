//! Sparse symmetric positive definite solves: the linear algebra behind Poisson, Hodge and
//! heat problems.
//!
//! Everything here works on square `faer::sparse::SparseColMat<usize, f64>` matrices in
//! compressed sparse columns. The operators of the calculus are stored with **both
//! triangles** present, but only the **lower triangle** (row ≥ column) is ever read: the
//! factorisations, the matrix–vector products of [`PoissonSolver`]'s refinement and the
//! elimination of [`DirichletSystem`] all take the upper triangle to be its mirror image.
//!
//! * [`SpdSolver`] — a sparse Cholesky factorisation (LLᵀ, or LDLᵀ on request) with the
//!   symbolic analysis done once per sparsity pattern and numeric refactorisation in
//!   preallocated storage, for loops (Ambrosio–Tortorelli, Newton, time stepping) that
//!   refill the values of a fixed pattern.
//! * [`PoissonSolver`] — `L x = b` for a symmetric positive *semi*definite `L` whose kernel
//!   is the constants (the cotangent Laplacian of a closed surface, pure Neumann problems).
//! * [`DirichletSystem`] and [`solve_dirichlet`] — `A x = b` with some entries of `x`
//!   prescribed, by elimination of the fixed rows and columns.
//! * [`GramSystem`] — a symmetric matrix `Σₖ Bₖᵀ diag(wₖ) Bₖ + diag(d)` (or any fixed SPD
//!   matrix) whose values are refilled in place on a fixed pattern, and [`SystemSolver`], the
//!   one interface "solve `A x = b` with this `A`, refactor when its values change" that
//!   [`SpdSolver`] and the preconditioned conjugate gradients [`Pcg`] (Jacobi, IC(0),
//!   Eisenstat's trick) implement, and that a user can implement.
//!
//! The factorisations are faer 0.24's: an approximate minimum degree (AMD) fill-reducing
//! ordering, then a supernodal or simplicial kernel as faer's automatic threshold chooses
//! (a 100 × 100 grid gets the simplicial one; the meshes of 50 000 unknowns and more that
//! were measured all got the supernodal one, 5–35× faster there than simplicial). With the
//! `parallel` feature and more than one thread ([`crate::par`]) the factorisations and solves
//! use faer's `Par::rayon` (parallel inside the dense supernodal blocks); with one thread,
//! `Par::Seq`, the sequential code. A solver keeps the thread count of its analysis.

use crate::DecError;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltError, LdltRegularization};
use faer::linalg::cholesky::llt::factor::{LltError, LltRegularization};
use faer::perm::PermRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, LltRef, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use std::borrow::Cow;
use std::fmt;

/// "No index" in the index maps.
const NONE: usize = usize::MAX;

/// The fill-reducing elimination order of a factorisation ([`SpdSolver::new`] and the other
/// constructors use AMD; [`SpdSolver::with_ordering`] chooses).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Ordering {
    /// Approximate minimum degree (faer's AMD), fill-reducing. The default.
    #[default]
    Amd,
    /// Nested dissection by BFS level-set separators
    /// ([`crate::ordering::nested_dissection`]): less fill than AMD on long or periodic
    /// meshes (tori), computed in `O(nnz log n)`.
    NestedDissection,
    /// The natural order 0, 1, …, n − 1 (pivots keep their row numbers; much fill).
    Natural,
}

/// Which symmetric factorisation [`SpdSolver`] computes.
///
/// Both cost the same (one symbolic analysis, then `O(flops)` per numeric factorisation).
/// Neither pivots for stability: the order is the fill-reducing one, fixed at the symbolic
/// analysis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Factorization {
    /// `A = P L Lᵀ Pᵀ` (Cholesky). Fails with [`DecError::NotPositiveDefinite`] at the first
    /// pivot that is not > 0, so it doubles as a positive-definiteness test. The default.
    #[default]
    Llt,
    /// `A = P L D Lᵀ Pᵀ` with unit lower triangular `L` and diagonal `D`. Accepts symmetric
    /// matrices that are semidefinite or indefinite as long as no pivot is exactly zero
    /// (else [`DecError::Singular`]). Without pivoting this is only stable for matrices close
    /// to definite (quasi-definite, or a semidefinite Laplacian with a compatible right-hand
    /// side); on a singular matrix the solution carries an arbitrary, possibly large,
    /// kernel component.
    Ldlt,
}

fn la<E: fmt::Debug>(e: E) -> DecError {
    DecError::LinearAlgebra(format!("{e:?}"))
}

fn alloc(req: StackReq) -> Result<MemBuffer, DecError> {
    MemBuffer::try_new(req).map_err(|_| {
        DecError::LinearAlgebra("out of memory allocating factorisation scratch".into())
    })
}

/// `Err(NonFinite)` at the first non-finite value.
fn check_finite(what: &'static str, v: &[f64]) -> Result<(), DecError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(DecError::NonFinite { what, index }),
        None => Ok(()),
    }
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), DecError> {
    if expected == got {
        Ok(())
    } else {
        Err(DecError::LengthMismatch {
            what,
            expected,
            got,
        })
    }
}

fn check_square(a: SymbolicSparseColMatRef<'_, usize>) -> Result<(), DecError> {
    check_len(
        "matrix columns (the matrix must be square)",
        a.nrows(),
        a.ncols(),
    )
}

/// The pattern of `a` with the columns stored contiguously from 0 (faer matrices may carry
/// per-column counts and gaps). `O(nnz)`.
fn compact_pattern(a: SymbolicSparseColMatRef<'_, usize>) -> SymbolicSparseColMat<usize> {
    let n = a.ncols();
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(a.compute_nnz());
    col_ptr.push(0);
    for j in 0..n {
        row_idx.extend_from_slice(&a.row_idx()[a.col_range(j)]);
        col_ptr.push(row_idx.len());
    }
    SymbolicSparseColMat::new_unsorted_checked(a.nrows(), n, col_ptr, None, row_idx)
}

/// Whether `a` has exactly the compact pattern `p`: same shape and, column by column, the same
/// row indices in the same order. `O(n + nnz)` comparisons, no allocation.
fn same_pattern(p: &SymbolicSparseColMat<usize>, a: SymbolicSparseColMatRef<'_, usize>) -> bool {
    if a.nrows() != p.nrows() || a.ncols() != p.ncols() {
        return false;
    }
    let (pc, pr) = (p.col_ptr(), p.row_idx());
    (0..p.ncols()).all(|j| a.row_idx()[a.col_range(j)] == pr[pc[j]..pc[j + 1]])
}

/// The values of `a` in the order of its compact pattern: borrowed when `a` is already
/// compact, else gathered (`O(nnz)`).
fn values_in_order<'a>(a: SparseColMatRef<'a, usize, f64>) -> Cow<'a, [f64]> {
    let s = a.symbolic();
    let n = s.ncols();
    let val = a.val();
    if s.col_nnz().is_none() {
        let cp = s.col_ptr();
        Cow::Borrowed(&val[cp[0]..cp[n]])
    } else {
        let mut out = Vec::with_capacity(s.compute_nnz());
        for j in 0..n {
            out.extend_from_slice(&val[s.col_range(j)]);
        }
        Cow::Owned(out)
    }
}

/// `y = A x` for the symmetric `A` given by the lower triangle of the compact pattern `p`
/// with `values` (upper-triangle entries are skipped). `O(nnz)`.
fn sym_lower_matvec(p: &SymbolicSparseColMat<usize>, values: &[f64], x: &[f64], y: &mut [f64]) {
    y.fill(0.0);
    let (cp, ri) = (p.col_ptr(), p.row_idx());
    for j in 0..p.ncols() {
        let xj = x[j];
        let mut acc = 0.0;
        for k in cp[j]..cp[j + 1] {
            let i = ri[k];
            let v = values[k];
            if i > j {
                y[i] += v * xj;
                acc += v * x[i];
            } else if i == j {
                acc += v * xj;
            }
        }
        y[j] += acc;
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm2(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

mod cholesky;
mod dirichlet;
pub mod gram;
mod ic0;
pub mod pcg;
mod poisson;
mod system;
#[cfg(test)]
mod test_util;

pub use cholesky::SpdSolver;
pub use dirichlet::{DirichletSystem, solve_dirichlet};
pub use gram::GramSystem;
pub use pcg::{Pcg, Preconditioner};
pub use poisson::{NullSpace, PoissonSolution, PoissonSolver};
pub use system::{SolveStats, SystemSolver};
