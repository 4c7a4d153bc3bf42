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
//!
//! The factorisations are faer 0.24's: an approximate minimum degree (AMD) fill-reducing
//! ordering, then a supernodal or simplicial kernel as faer's automatic threshold chooses
//! (a 100 × 100 grid gets the simplicial one; the meshes of 50 000 unknowns and more that
//! were measured all got the supernodal one, 5–35× faster there than simplicial). Everything runs sequentially (`Par::Seq`):
//! faer parallelises sparse Cholesky only inside dense blocks, and on the machines measured
//! this was slower than one thread.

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

/// The parallelism of every factorisation and solve here (see the module documentation).
const PAR: Par = Par::Seq;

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

/// A sparse symmetric factorisation, analysed once per sparsity pattern and refactorised in
/// place.
///
/// Construction computes the AMD ordering and the symbolic factor of the pattern of `A`
/// (`Side::Lower`: only entries with row ≥ column are read), allocates the factor values and
/// all scratch memory, and factorises. [`refactor`](Self::refactor) and
/// [`refactor_values`](Self::refactor_values) redo only the numeric factorisation, without
/// allocating, for a matrix with exactly the same pattern (on meshes the symbolic analysis
/// costs 17–55 % of a numeric factorisation, so this saves that much per iteration). Solves cost `O(nnz(L))` per right-hand side, plus two permutations.
///
/// If a refactorisation fails, the solver keeps the error and every solve returns it until a
/// refactorisation succeeds.
pub struct SpdSolver {
    /// Which factorisation.
    factorization: Factorization,
    /// The (compacted) pattern the symbolic analysis was done for.
    pattern: SymbolicSparseColMat<usize>,
    /// The symbolic factor: ordering, elimination tree, supernodes.
    symbolic: SymbolicCholesky<usize>,
    /// The numeric factor (L, or L and D), `symbolic.len_val()` values.
    l_values: Vec<f64>,
    /// Scratch for the numeric factorisation.
    factor_mem: MemBuffer,
    /// Scratch for in-place solves of up to `solve_cols` right-hand sides.
    solve_mem: MemBuffer,
    /// How many right-hand sides `solve_mem` is sized for.
    solve_cols: usize,
    /// `Ok` while `l_values` holds a valid factor; else the error of the last factorisation.
    state: Result<(), DecError>,
}

impl fmt::Debug for SpdSolver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SpdSolver")
            .field("n", &self.n())
            .field("nnz", &self.pattern.row_idx().len())
            .field("factorization", &self.factorization)
            .field("supernodal", &self.is_supernodal())
            .field("factor_len", &self.l_values.len())
            .field("state", &self.state)
            .finish()
    }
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

impl SpdSolver {
    /// Analyses the pattern of `a` and computes its LLᵀ (Cholesky) factorisation.
    ///
    /// `a` is square and symmetric; only its lower triangle (row ≥ column) is read. The
    /// ordering is AMD; faer's automatic threshold picks the supernodal or the simplicial
    /// kernel ([`is_supernodal`](Self::is_supernodal) tells which). Cost: the symbolic
    /// analysis (roughly `O(nnz(A) + nnz(L))` plus the AMD ordering) and one numeric
    /// factorisation; memory `O(nnz(L))`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `a` is not square, [`DecError::NonFinite`] for a
    /// non-finite value, [`DecError::NotPositiveDefinite`] if a pivot is not positive,
    /// [`DecError::LinearAlgebra`] if faer fails otherwise (out of memory, index overflow).
    pub fn new(a: &SparseColMat<usize, f64>) -> Result<Self, DecError> {
        Self::with_factorization(a, Factorization::Llt)
    }

    /// Like [`new`](Self::new), with the factorisation chosen by `f`.
    ///
    /// # Errors
    /// As [`new`](Self::new); with [`Factorization::Ldlt`], an exactly zero (or non-finite)
    /// pivot gives [`DecError::Singular`] instead of `NotPositiveDefinite`.
    pub fn with_factorization(
        a: &SparseColMat<usize, f64>,
        f: Factorization,
    ) -> Result<Self, DecError> {
        Self::build(a.as_ref(), f, Ordering::Amd, SupernodalThreshold::AUTO)
    }

    /// Like [`with_factorization`](Self::with_factorization), with the fill-reducing
    /// ordering chosen by `ordering` ([`Ordering::Amd`] gives exactly
    /// [`with_factorization`](Self::with_factorization)).
    ///
    /// # Errors
    /// As [`with_factorization`](Self::with_factorization).
    pub fn with_ordering(
        a: &SparseColMat<usize, f64>,
        f: Factorization,
        ordering: Ordering,
    ) -> Result<Self, DecError> {
        Self::build(a.as_ref(), f, ordering, SupernodalThreshold::AUTO)
    }

    /// The constructor behind the public ones, with the ordering and the kernel choice open
    /// (the tests force both kernels).
    fn build(
        a: SparseColMatRef<'_, usize, f64>,
        f: Factorization,
        ordering: Ordering,
        threshold: SupernodalThreshold,
    ) -> Result<Self, DecError> {
        check_square(a.symbolic())?;
        let values = values_in_order(a);
        let mut solver = Self::analyse(compact_pattern(a.symbolic()), f, ordering, threshold)?;
        solver.refactor_values(&values)?;
        Ok(solver)
    }

    /// The symbolic analysis of a compact square `pattern` and all allocations, without a
    /// numeric factorisation (solves fail until [`refactor_values`](Self::refactor_values)
    /// succeeds).
    fn analyse(
        pattern: SymbolicSparseColMat<usize>,
        f: Factorization,
        ordering: Ordering,
        threshold: SupernodalThreshold,
    ) -> Result<Self, DecError> {
        // The natural order goes in as a custom identity permutation: faer's `Identity`
        // ordering skips the extraction of the lower triangle and would read both triangles.
        let n = pattern.ncols();
        let (fwd, inv): (Vec<usize>, Vec<usize>) = match ordering {
            Ordering::Amd => (Vec::new(), Vec::new()),
            Ordering::Natural => ((0..n).collect(), (0..n).collect()),
            Ordering::NestedDissection => {
                let fwd = crate::ordering::nested_dissection(pattern.as_ref())?;
                let inv = crate::ordering::inverse(&fwd);
                (fwd, inv)
            }
        };
        let symmetric_ordering = match ordering {
            Ordering::Amd => SymmetricOrdering::Amd,
            Ordering::Natural | Ordering::NestedDissection => {
                SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n))
            }
        };
        let symbolic = factorize_symbolic_cholesky(
            pattern.as_ref(),
            Side::Lower,
            symmetric_ordering,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: threshold,
                ..Default::default()
            },
        )
        .map_err(la)?;
        let factor_req = match f {
            Factorization::Llt => {
                symbolic.factorize_numeric_llt_scratch::<f64>(PAR, Default::default())
            }
            Factorization::Ldlt => {
                symbolic.factorize_numeric_ldlt_scratch::<f64>(PAR, Default::default())
            }
        };
        let factor_mem = alloc(factor_req)?;
        let solve_mem = alloc(symbolic.solve_in_place_scratch::<f64>(1, PAR))?;
        let mut l_values = Vec::new();
        l_values
            .try_reserve_exact(symbolic.len_val())
            .map_err(|_| DecError::LinearAlgebra("out of memory allocating the factor".into()))?;
        l_values.resize(symbolic.len_val(), 0.0);
        Ok(SpdSolver {
            factorization: f,
            pattern,
            symbolic,
            l_values,
            factor_mem,
            solve_mem,
            solve_cols: 1,
            state: Err(DecError::LinearAlgebra(
                "the matrix has not been factorised".into(),
            )),
        })
    }

    /// Numeric refactorisation of `a`, reusing the symbolic analysis and all memory.
    ///
    /// `a` must have exactly the pattern the solver was built for (the same row indices in the
    /// same order in every column; explicit zeros count as entries). The check is an `O(nnz)`
    /// comparison, negligible next to the factorisation.
    ///
    /// # Errors
    /// [`DecError::PatternMismatch`] for another pattern (the factor is then unchanged); else as
    /// [`refactor_values`](Self::refactor_values).
    pub fn refactor(&mut self, a: &SparseColMat<usize, f64>) -> Result<(), DecError> {
        if !same_pattern(&self.pattern, a.symbolic()) {
            return Err(DecError::PatternMismatch);
        }
        let values = values_in_order(a.as_ref());
        self.refactor_values(&values)
    }

    /// Numeric refactorisation from the values alone, given in the order of the pattern the
    /// solver was built for (column by column, as `SparseColMat::val` stores them). This is the
    /// hot path for loops that refill the values of a fixed pattern in place: no allocation,
    /// no pattern comparison.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `values.len()` is not the pattern's number of entries,
    /// [`DecError::NonFinite`] for a non-finite value (in both cases the factor is unchanged);
    /// [`DecError::NotPositiveDefinite`] (LLᵀ) or [`DecError::Singular`] (LDLᵀ) with the
    /// failed pivot's position in the fill-reducing order, after which solves return that error
    /// until a refactorisation succeeds.
    pub fn refactor_values(&mut self, values: &[f64]) -> Result<(), DecError> {
        check_len("matrix values", self.pattern.row_idx().len(), values.len())?;
        check_finite("matrix values", values)?;
        let n = self.n();
        let supernodal = self.is_supernodal();
        // faer's simplicial kernel reports the failed column plus one, the supernodal one the
        // column itself; report the column.
        let pivot = |index: usize| {
            let index = if supernodal {
                index
            } else {
                index.saturating_sub(1)
            };
            index.min(n.saturating_sub(1))
        };
        let a = SparseColMatRef::new(self.pattern.as_ref(), values);
        let stack = MemStack::new(&mut self.factor_mem);
        let result = match self.factorization {
            Factorization::Llt => self
                .symbolic
                .factorize_numeric_llt(
                    &mut self.l_values,
                    a,
                    Side::Lower,
                    LltRegularization::default(),
                    PAR,
                    stack,
                    Default::default(),
                )
                .map(|_| ())
                .map_err(
                    |LltError::NonPositivePivot { index }| DecError::NotPositiveDefinite {
                        pivot: pivot(index),
                        n,
                    },
                ),
            Factorization::Ldlt => self
                .symbolic
                .factorize_numeric_ldlt(
                    &mut self.l_values,
                    a,
                    Side::Lower,
                    LdltRegularization::default(),
                    PAR,
                    stack,
                    Default::default(),
                )
                .map(|_| ())
                .map_err(|LdltError::ZeroPivot { index }| DecError::Singular {
                    pivot: pivot(index),
                    n,
                }),
        };
        self.state = result.clone();
        result
    }

    /// The matrix size.
    pub fn n(&self) -> usize {
        self.pattern.ncols()
    }

    /// The number of stored entries of the analysed pattern (both triangles, as given).
    pub fn nnz(&self) -> usize {
        self.pattern.row_idx().len()
    }

    /// The number of stored values of the factor (`nnz(L)` plus supernodal padding): the
    /// memory and per-solve cost of the factorisation.
    pub fn factor_len(&self) -> usize {
        self.l_values.len()
    }

    /// Which factorisation this solver computes.
    pub fn factorization(&self) -> Factorization {
        self.factorization
    }

    /// Whether faer chose its supernodal kernel (dense blocks; the fast one on meshes) rather
    /// than the simplicial (column by column) one.
    pub fn is_supernodal(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    /// Solves `A x = b` and returns `x`. Allocates `x` and the solve scratch (`O(n)`); see
    /// [`solve_in_place`](Self::solve_in_place) for the allocation-free variant. Cost
    /// `O(nnz(L))`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `b.len() != n`, [`DecError::NonFinite`] for a
    /// non-finite entry of `b` (`what = "right-hand side"`) or of the result
    /// (`what = "solution"`: the factor was too ill-conditioned), or the error of the last
    /// failed factorisation.
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, DecError> {
        let mut x = b.to_vec();
        let mut mem = alloc(self.symbolic.solve_in_place_scratch::<f64>(1, PAR))?;
        self.solve_with(
            MatMut::from_column_major_slice_mut(&mut x, b.len(), 1),
            &mut mem,
        )?;
        Ok(x)
    }

    /// Solves `A x = b`, overwriting `b` with `x`, in the preallocated scratch memory. Cost
    /// `O(nnz(L))`.
    ///
    /// # Errors
    /// As [`solve`](Self::solve). `b` is untouched on a length, input or state error, and
    /// holds the non-finite result on a `NonFinite { what: "solution", .. }` error.
    pub fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), DecError> {
        let len = b.len();
        self.solve_many(MatMut::from_column_major_slice_mut(b, len, 1))
    }

    /// Solves `A X = B` for the `k` columns of `b` at once, in place. The scratch memory grows
    /// to the largest `k` seen and is kept. Cost `O(k · nnz(L))`, faster than `k` separate
    /// solves (the supernodal kernel works on blocks of right-hand sides).
    ///
    /// # Errors
    /// As [`solve`](Self::solve), with `b.nrows()` checked against `n`; a `NonFinite` index is
    /// the column-major position `row + n · column`.
    pub fn solve_many(&mut self, b: MatMut<'_, f64>) -> Result<(), DecError> {
        self.ensure_solve_cols(b.ncols())?;
        solve_factor(
            &self.symbolic,
            &self.l_values,
            self.factorization,
            &self.state,
            b,
            &mut self.solve_mem,
        )
    }

    /// Grows the cached solve scratch to `k` right-hand sides.
    fn ensure_solve_cols(&mut self, k: usize) -> Result<(), DecError> {
        if k > self.solve_cols {
            self.solve_mem = alloc(self.symbolic.solve_in_place_scratch::<f64>(k, PAR))?;
            self.solve_cols = k;
        }
        Ok(())
    }

    /// The checks and the solve shared by all solve methods, on `b`'s columns in place; `mem`
    /// must hold the solve scratch for `b.ncols()` right-hand sides.
    fn solve_with(&self, b: MatMut<'_, f64>, mem: &mut MemBuffer) -> Result<(), DecError> {
        solve_factor(
            &self.symbolic,
            &self.l_values,
            self.factorization,
            &self.state,
            b,
            mem,
        )
    }
}

/// The body of [`SpdSolver::solve_with`], on the solver's fields so that the `&mut self`
/// methods can lend their own scratch buffer: checks `b`, solves, checks the result.
fn solve_factor(
    symbolic: &SymbolicCholesky<usize>,
    l_values: &[f64],
    factorization: Factorization,
    state: &Result<(), DecError>,
    mut b: MatMut<'_, f64>,
    mem: &mut MemBuffer,
) -> Result<(), DecError> {
    let n = symbolic.nrows();
    check_len("right-hand side", n, b.nrows())?;
    state.clone()?;
    let k = b.ncols();
    let first_non_finite = |b: &MatMut<'_, f64>| {
        (0..k)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .find(|&(i, j)| !b[(i, j)].is_finite())
            .map(|(i, j)| i + n * j)
    };
    if let Some(index) = first_non_finite(&b) {
        return Err(DecError::NonFinite {
            what: "right-hand side",
            index,
        });
    }
    if n == 0 || k == 0 {
        return Ok(());
    }
    let stack = MemStack::new(mem);
    match factorization {
        Factorization::Llt => LltRef::new(symbolic, l_values).solve_in_place_with_conj(
            Conj::No,
            b.as_mut(),
            PAR,
            stack,
        ),
        Factorization::Ldlt => LdltRef::new(symbolic, l_values).solve_in_place_with_conj(
            Conj::No,
            b.as_mut(),
            PAR,
            stack,
        ),
    }
    if let Some(index) = first_non_finite(&b) {
        return Err(DecError::NonFinite {
            what: "solution",
            index,
        });
    }
    Ok(())
}

/// How to handle a known null space of a symmetric positive semidefinite matrix.
#[derive(Clone, Debug, PartialEq)]
pub enum NullSpace {
    /// None: the matrix is positive definite and is factorised as it is.
    None,
    /// The constants, `L 1 = 0` (the cotangent Laplacian of a closed surface, or any pure
    /// Neumann problem on a connected mesh). `weights` is the mass — the diagonal of the
    /// primal Hodge star ⋆₀ (vertex areas), or all ones — which defines the mean
    /// `x̄ = Σ wᵢ xᵢ / Σ wᵢ` and the regularisation. Weights must be finite and ≥ 0 with a
    /// positive sum.
    Constants {
        /// The mass of each unknown.
        weights: Vec<f64>,
    },
}

/// The result of [`PoissonSolver::solve_detailed`].
#[derive(Clone, Debug, PartialEq)]
pub struct PoissonSolution {
    /// The solution, normalised to `Σ wᵢ xᵢ = 0` with [`NullSpace::Constants`].
    pub x: Vec<f64>,
    /// `Σ bᵢ`, the part of the right-hand side outside the range of `L` that was removed
    /// (as `(Σb / Σw) · w`); exactly 0 with [`NullSpace::None`]. For a compatible problem it
    /// is round-off; callers can warn when it is large against
    /// [`b_abs_sum`](Self::b_abs_sum).
    pub incompatibility: f64,
    /// `Σ |bᵢ|`, the scale against which [`incompatibility`](Self::incompatibility) is judged.
    pub b_abs_sum: f64,
    /// `‖b' − L x‖₂ / ‖b'‖₂` for the projected right-hand side `b'` (0 when `b' = 0`).
    pub relative_residual: f64,
    /// How many steps of iterative refinement against the unregularised `L` were taken.
    pub refinement_steps: usize,
}

impl PoissonSolution {
    /// `|Σb| / Σ|b|`: 0 for a compatible right-hand side (up to round-off, ~1e-16), 1 when `b`
    /// lies entirely along the removed direction; 0 for `b = 0`.
    pub fn relative_incompatibility(&self) -> f64 {
        if self.b_abs_sum > 0.0 {
            self.incompatibility.abs() / self.b_abs_sum
        } else {
            0.0
        }
    }
}

/// Relative size of the regularisation: `ε = EPSILON_REL · trace(L) / trace(M)`.
const EPSILON_REL: f64 = 1e-10;
/// At most this many refinement steps per solve.
const MAX_REFINEMENT: usize = 4;

/// Solves `L x = b` for a symmetric positive semidefinite `L` whose kernel is the constants
/// (see [`NullSpace`]), such as the cotangent Laplacian of a closed surface.
///
/// With [`NullSpace::Constants`] and `M = diag(w)`:
///
/// 1. **Regularisation.** `L + εM` is factorised (LLᵀ, [`SpdSolver`]) with
///    `ε = 10⁻¹⁰ · trace(L) / trace(M)` (`ε = 10⁻¹⁰` if `trace(L) = 0`), which is positive
///    definite: `xᵀ(L + εM)x > 0` because `xᵀLx > 0` off the constants and
///    `ε·1ᵀM1 = ε Σw > 0` on them. The pattern of `L` gains its diagonal if it lacks one.
/// 2. **Projection onto the range.** `1ᵀL = 0`, so `L x = b` is solvable only if `Σ bᵢ = 0`.
///    `b' = b − (Σb / Σw) · w` satisfies this; the removed `Σb` is reported
///    ([`PoissonSolution::incompatibility`]). For `b = M f` this subtracts the weighted mean
///    of `f`.
/// 3. **Solve with refinement.** `x ← (L + εM)⁻¹ b'`, then up to 4 steps of iterative
///    refinement against `L` itself, `x ← x + (L + εM)⁻¹(b' − L x)`, which remove the
///    `O(ε/λ₁)` regularisation error (λ₁ the smallest nonzero eigenvalue of `M⁻¹L`)
///    geometrically; refinement stops when the residual no longer halves. The corrections
///    have zero weighted mean, as `Σ(b' − Lx) = 0`.
/// 4. **Normalisation.** The weighted mean is removed, so that `Σ wᵢ xᵢ = 0`: the solution is
///    defined up to a constant and this picks the one orthogonal to the constants in the
///    `M` inner product.
///
/// With [`NullSpace::None`], `L` is factorised as it is and solves are plain.
///
/// Costs: construction one symbolic analysis and one factorisation; a solve `O(nnz(L_factor))`
/// per refinement step (usually one or two) plus `O(nnz(L))` per residual.
#[derive(Debug)]
pub struct PoissonSolver {
    /// The factorisation of `L + εM` (or `L`).
    solver: SpdSolver,
    /// The null space handled.
    null_space: NullSpace,
    /// The current ε.
    epsilon: f64,
    /// The compact pattern of `L` as given.
    l_pattern: SymbolicSparseColMat<usize>,
    /// The current values of `L` (for the refinement residuals).
    l_values: Vec<f64>,
    /// The values of `L + εM` in the solver's pattern.
    reg_values: Vec<f64>,
    /// For each entry of `L`, its slot in `reg_values`.
    l_slot: Vec<usize>,
    /// For each unknown `i`, the slot of `(i, i)` in `reg_values`.
    diag_slot: Vec<usize>,
}

impl PoissonSolver {
    /// A solver for `L x = b` with the constants as null space and `weights` as the mass
    /// (`NullSpace::Constants { weights }`; see the type documentation).
    ///
    /// # Errors
    /// As [`with_null_space`](Self::with_null_space).
    pub fn new(l: &SparseColMat<usize, f64>, weights: &[f64]) -> Result<Self, DecError> {
        Self::with_null_space(
            l,
            NullSpace::Constants {
                weights: weights.to_vec(),
            },
        )
    }

    /// A solver for `L x = b` with the given null-space handling.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] for a non-square `L` or weights of the wrong length,
    /// [`DecError::NonFinite`] for a non-finite weight or matrix value,
    /// [`DecError::LinearAlgebra`] for a negative weight or weights summing to 0,
    /// [`DecError::NotPositiveDefinite`] if `L + εM` (or `L`) is not positive definite —
    /// `L` is not semidefinite, or its kernel is larger than the constants (a disconnected
    /// mesh) so that ε is too small to lift it robustly.
    pub fn with_null_space(
        l: &SparseColMat<usize, f64>,
        null_space: NullSpace,
    ) -> Result<Self, DecError> {
        check_square(l.symbolic())?;
        let n = l.ncols();
        if let NullSpace::Constants { weights } = &null_space {
            check_len("weights", n, weights.len())?;
            check_finite("weights", weights)?;
            if let Some(i) = weights.iter().position(|&w| w < 0.0) {
                return Err(DecError::LinearAlgebra(format!(
                    "weight {i} is {}; the mass weights must be >= 0",
                    weights[i]
                )));
            }
            if weights.iter().sum::<f64>() <= 0.0 {
                return Err(DecError::LinearAlgebra(
                    "the mass weights sum to 0; the mean is undefined".into(),
                ));
            }
        }
        let l_pattern = compact_pattern(l.symbolic());
        let l_values = values_in_order(l.as_ref()).into_owned();
        check_finite("matrix values", &l_values)?;

        // The pattern of L + εM: L's, with each missing diagonal entry inserted in order.
        let (cp, ri) = (l_pattern.col_ptr(), l_pattern.row_idx());
        let add_diag = matches!(null_space, NullSpace::Constants { .. });
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::with_capacity(ri.len() + n);
        let mut l_slot = Vec::with_capacity(ri.len());
        let mut diag_slot = vec![NONE; n];
        col_ptr.push(0);
        for j in 0..n {
            let rows = &ri[cp[j]..cp[j + 1]];
            let has_diag = rows.contains(&j);
            let mut placed = has_diag || !add_diag;
            for &i in rows {
                if !placed && i > j {
                    diag_slot[j] = row_idx.len();
                    row_idx.push(j);
                    placed = true;
                }
                if i == j {
                    diag_slot[j] = row_idx.len();
                }
                l_slot.push(row_idx.len());
                row_idx.push(i);
            }
            if !placed {
                diag_slot[j] = row_idx.len();
                row_idx.push(j);
            }
            col_ptr.push(row_idx.len());
        }
        let reg_pattern = SymbolicSparseColMat::new_unsorted_checked(n, n, col_ptr, None, row_idx);
        let reg_len = reg_pattern.row_idx().len();
        let solver = SpdSolver::analyse(
            reg_pattern,
            Factorization::Llt,
            Ordering::Amd,
            SupernodalThreshold::AUTO,
        )?;
        let mut this = PoissonSolver {
            solver,
            null_space,
            epsilon: 0.0,
            l_pattern,
            l_values,
            reg_values: vec![0.0; reg_len],
            l_slot,
            diag_slot,
        };
        this.factorize()?;
        Ok(this)
    }

    /// Numeric refactorisation for new values of `L` on the same pattern (ε is recomputed from
    /// the new trace; the weights are kept).
    ///
    /// # Errors
    /// [`DecError::PatternMismatch`] for another pattern, else as
    /// [`refactor_values`](Self::refactor_values).
    pub fn refactor(&mut self, l: &SparseColMat<usize, f64>) -> Result<(), DecError> {
        if !same_pattern(&self.l_pattern, l.symbolic()) {
            return Err(DecError::PatternMismatch);
        }
        let values = values_in_order(l.as_ref());
        self.refactor_values(&values)
    }

    /// Numeric refactorisation from the values of `L` alone, in the order of its pattern. `O(nnz)`
    /// to assemble `L + εM`, then one numeric factorisation; no allocation.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`], [`DecError::NonFinite`] (the solver is then unchanged), or
    /// [`DecError::NotPositiveDefinite`] as for [`SpdSolver::refactor_values`].
    pub fn refactor_values(&mut self, values: &[f64]) -> Result<(), DecError> {
        check_len("matrix values", self.l_values.len(), values.len())?;
        check_finite("matrix values", values)?;
        self.l_values.copy_from_slice(values);
        self.factorize()
    }

    /// Assembles `L + εM` into `reg_values` (recomputing ε) and factorises it.
    fn factorize(&mut self) -> Result<(), DecError> {
        self.reg_values.fill(0.0);
        for (&slot, &v) in self.l_slot.iter().zip(&self.l_values) {
            self.reg_values[slot] = v;
        }
        self.epsilon = 0.0;
        if let NullSpace::Constants { weights } = &self.null_space {
            let (cp, ri) = (self.l_pattern.col_ptr(), self.l_pattern.row_idx());
            let mut trace_l = 0.0;
            for j in 0..self.l_pattern.ncols() {
                for k in cp[j]..cp[j + 1] {
                    if ri[k] == j {
                        trace_l += self.l_values[k];
                    }
                }
            }
            let trace_m: f64 = weights.iter().sum();
            let ratio = trace_l / trace_m;
            self.epsilon = if ratio > 0.0 && ratio.is_finite() {
                EPSILON_REL * ratio
            } else {
                EPSILON_REL
            };
            for (&slot, &w) in self.diag_slot.iter().zip(weights) {
                self.reg_values[slot] += self.epsilon * w;
            }
        }
        self.solver.refactor_values(&self.reg_values)
    }

    /// The matrix size.
    pub fn n(&self) -> usize {
        self.l_pattern.ncols()
    }

    /// The regularisation ε of the factorised `L + εM` (0 with [`NullSpace::None`]).
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The null-space handling (with the weights).
    pub fn null_space(&self) -> &NullSpace {
        &self.null_space
    }

    /// The factorisation of `L + εM` (for its statistics, or for solves with it directly).
    pub fn factor(&self) -> &SpdSolver {
        &self.solver
    }

    /// Solves `L x = b` as described on the type and returns the normalised `x`, silently
    /// removing any incompatible part of `b`; use [`solve_detailed`](Self::solve_detailed) to
    /// see how much was removed.
    ///
    /// # Errors
    /// As [`solve_detailed`](Self::solve_detailed).
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, DecError> {
        self.solve_detailed(b).map(|s| s.x)
    }

    /// Solves `L x = b` (projection, regularised solve, refinement, normalisation: see the type
    /// documentation) and reports the removed incompatibility, the final residual and the
    /// refinement steps. Allocates `O(n)`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `b.len() != n`, [`DecError::NonFinite`] for a
    /// non-finite `b` or result, or the error of the last failed factorisation.
    pub fn solve_detailed(&self, b: &[f64]) -> Result<PoissonSolution, DecError> {
        let n = self.n();
        check_len("right-hand side", n, b.len())?;
        check_finite("right-hand side", b)?;
        let b_abs_sum: f64 = b.iter().map(|v| v.abs()).sum();
        let mut rhs = b.to_vec();
        let mut incompatibility = 0.0;
        let weights = match &self.null_space {
            NullSpace::Constants { weights } => Some(weights),
            NullSpace::None => None,
        };
        if let Some(w) = weights {
            incompatibility = b.iter().sum();
            let c = incompatibility / w.iter().sum::<f64>();
            for (r, wi) in rhs.iter_mut().zip(w) {
                *r -= c * wi;
            }
        }
        let mut mem = alloc(self.solver.symbolic.solve_in_place_scratch::<f64>(1, PAR))?;
        let mut x = rhs.clone();
        self.solver
            .solve_with(MatMut::from_column_major_slice_mut(&mut x, n, 1), &mut mem)?;
        let rhs_norm = norm2(&rhs);
        let mut r = vec![0.0; n];
        let residual = |x: &[f64], r: &mut [f64]| {
            sym_lower_matvec(&self.l_pattern, &self.l_values, x, r);
            for (ri, bi) in r.iter_mut().zip(&rhs) {
                *ri = bi - *ri;
            }
            norm2(r)
        };
        let mut res = residual(&x, &mut r);
        let mut steps = 0;
        if weights.is_some() {
            while steps < MAX_REFINEMENT && res > 0.0 {
                self.solver
                    .solve_with(MatMut::from_column_major_slice_mut(&mut r, n, 1), &mut mem)?;
                for (xi, di) in x.iter_mut().zip(&r) {
                    *xi += di;
                }
                steps += 1;
                let new = residual(&x, &mut r);
                let halved = new <= 0.5 * res;
                res = new;
                if !halved {
                    break;
                }
            }
        }
        if let Some(w) = weights {
            let mean = dot(w, &x) / w.iter().sum::<f64>();
            for xi in &mut x {
                *xi -= mean;
            }
        }
        check_finite("solution", &x)?;
        Ok(PoissonSolution {
            x,
            incompatibility,
            b_abs_sum,
            relative_residual: if rhs_norm > 0.0 { res / rhs_norm } else { 0.0 },
            refinement_steps: steps,
        })
    }
}

/// `A x = b` with Dirichlet conditions `x[fixed[k]] = values[k]`, by elimination.
///
/// With `I` the free unknowns and `B` the fixed ones, the rows of `B` are dropped and the known
/// columns moved to the right-hand side: `A_II x_I = b_I − A_IB g`, `x_B = g`. `A_II` is
/// symmetric positive definite whenever `A` is, and also for a semidefinite Laplacian once at
/// least one unknown per connected component is fixed.
///
/// `new` builds the index maps and the lower triangle of `A_II` in `O(n + nnz(A))` and
/// factorises it ([`SpdSolver`], LLᵀ); `refactor` refills the values in `O(nnz(A))` and
/// refactorises; `solve` costs `O(n + nnz(A_IB) + nnz(L))`. Only the lower triangle of `A` is
/// read, for `A_II` as well as for the coupling `A_IB` (whose entries above the diagonal are
/// taken from their mirror images).
#[derive(Debug)]
pub struct DirichletSystem {
    /// The size of `A`.
    n: usize,
    /// The compact pattern of `A`, for the refactorisation check.
    a_pattern: SymbolicSparseColMat<usize>,
    /// The fixed unknowns, in the order given (the order of `values`).
    fixed: Vec<usize>,
    /// The free unknowns, ascending: `free[local] = original`.
    free: Vec<usize>,
    /// `local[original]`: the index among the free unknowns, or `NONE` if fixed.
    local: Vec<usize>,
    /// For each entry of `A` (compact order), its slot in `A_II`'s values or `NONE`.
    ii_slot: Vec<usize>,
    /// The coupling entries: (entry of `A`, free local row, position in `fixed`).
    coupling: Vec<(usize, usize, usize)>,
    /// The current coupling values, parallel to `coupling`.
    coupling_val: Vec<f64>,
    /// The current values of `A_II` (lower triangle).
    ii_values: Vec<f64>,
    /// The factorisation of `A_II`, absent when every unknown is fixed.
    solver: Option<SpdSolver>,
}

impl DirichletSystem {
    /// Builds the reduced system for the unknowns `fixed` (any order, no duplicates) and
    /// factorises `A_II`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] for a non-square `a`; [`DecError::LinearAlgebra`] for a
    /// fixed index out of range or repeated; [`DecError::NonFinite`] for a non-finite value;
    /// [`DecError::NotPositiveDefinite`] if `A_II` is not positive definite.
    pub fn new(a: &SparseColMat<usize, f64>, fixed: &[usize]) -> Result<Self, DecError> {
        Self::with_ordering(a, fixed, Ordering::Amd)
    }

    /// Like [`new`](Self::new), with the fill-reducing ordering of `A_II` chosen by
    /// `ordering` ([`Ordering::Amd`] gives exactly [`new`](Self::new)).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_ordering(
        a: &SparseColMat<usize, f64>,
        fixed: &[usize],
        ordering: Ordering,
    ) -> Result<Self, DecError> {
        check_square(a.symbolic())?;
        let n = a.ncols();
        let mut local = vec![0usize; n];
        let mut fixed_pos = vec![NONE; n];
        for (k, &i) in fixed.iter().enumerate() {
            if i >= n {
                return Err(DecError::LinearAlgebra(format!(
                    "Dirichlet index {i} is out of range for {n} unknowns"
                )));
            }
            if fixed_pos[i] != NONE {
                return Err(DecError::LinearAlgebra(format!(
                    "Dirichlet index {i} is given twice"
                )));
            }
            fixed_pos[i] = k;
            local[i] = NONE;
        }
        let mut free = Vec::with_capacity(n - fixed.len());
        for i in 0..n {
            if fixed_pos[i] == NONE {
                local[i] = free.len();
                free.push(i);
            }
        }
        let a_pattern = compact_pattern(a.symbolic());
        let (cp, ri) = (a_pattern.col_ptr(), a_pattern.row_idx());
        let mut ii_slot = vec![NONE; ri.len()];
        let mut coupling = Vec::new();
        let mut col_ptr = Vec::with_capacity(free.len() + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for j in 0..n {
            for k in cp[j]..cp[j + 1] {
                let i = ri[k];
                if i < j {
                    continue;
                }
                match (local[i] != NONE, local[j] != NONE) {
                    (true, true) => {
                        ii_slot[k] = row_idx.len();
                        row_idx.push(local[i]);
                    }
                    (true, false) => coupling.push((k, local[i], fixed_pos[j])),
                    (false, true) => coupling.push((k, local[j], fixed_pos[i])),
                    (false, false) => {}
                }
            }
            if local[j] != NONE {
                col_ptr.push(row_idx.len());
            }
        }
        let m = free.len();
        let ii_len = row_idx.len();
        let solver = if m > 0 {
            let pattern = SymbolicSparseColMat::new_unsorted_checked(m, m, col_ptr, None, row_idx);
            Some(SpdSolver::analyse(
                pattern,
                Factorization::Llt,
                ordering,
                SupernodalThreshold::AUTO,
            )?)
        } else {
            None
        };
        let mut this = DirichletSystem {
            n,
            a_pattern,
            fixed: fixed.to_vec(),
            free,
            local,
            ii_slot,
            coupling_val: vec![0.0; coupling.len()],
            coupling,
            ii_values: vec![0.0; ii_len],
            solver,
        };
        let values = values_in_order(a.as_ref());
        this.refactor_values(&values)?;
        Ok(this)
    }

    /// Refills the reduced system from `a` (same pattern as at construction) and refactorises.
    ///
    /// # Errors
    /// [`DecError::PatternMismatch`] for another pattern, else as
    /// [`refactor_values`](Self::refactor_values).
    pub fn refactor(&mut self, a: &SparseColMat<usize, f64>) -> Result<(), DecError> {
        if !same_pattern(&self.a_pattern, a.symbolic()) {
            return Err(DecError::PatternMismatch);
        }
        let values = values_in_order(a.as_ref());
        self.refactor_values(&values)
    }

    /// Refills the reduced system from the values of `A` in the order of its pattern and
    /// refactorises; `O(nnz(A))` plus the factorisation, no allocation.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`], [`DecError::NonFinite`] (nothing changed), or
    /// [`DecError::NotPositiveDefinite`] if `A_II` is not positive definite.
    pub fn refactor_values(&mut self, values: &[f64]) -> Result<(), DecError> {
        check_len("matrix values", self.ii_slot.len(), values.len())?;
        check_finite("matrix values", values)?;
        for (&slot, &v) in self.ii_slot.iter().zip(values) {
            if slot != NONE {
                self.ii_values[slot] = v;
            }
        }
        for (&(k, _, _), cv) in self.coupling.iter().zip(&mut self.coupling_val) {
            *cv = values[k];
        }
        match &mut self.solver {
            Some(s) => s.refactor_values(&self.ii_values),
            None => Ok(()),
        }
    }

    /// The size of the full system.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The fixed unknowns, in the order of the `values` of [`solve`](Self::solve).
    pub fn fixed(&self) -> &[usize] {
        &self.fixed
    }

    /// The free unknowns in ascending order: row `k` of `A_II` is unknown `free()[k]`.
    pub fn free(&self) -> &[usize] {
        &self.free
    }

    /// For each unknown, its row in `A_II`, or `None` if it is fixed.
    pub fn local_index(&self, i: usize) -> Option<usize> {
        self.local.get(i).copied().filter(|&l| l != NONE)
    }

    /// The factorisation of `A_II` (`None` when every unknown is fixed).
    pub fn factor(&self) -> Option<&SpdSolver> {
        self.solver.as_ref()
    }

    /// The lower triangle of `A_II` (row ≥ column, rows and columns numbered as in
    /// [`free`](Self::free)), as a new matrix. `O(nnz(A_II))`.
    pub fn reduced_matrix(&self) -> SparseColMat<usize, f64> {
        let m = self.free.len();
        match &self.solver {
            Some(s) => SparseColMat::new(s.pattern.clone(), self.ii_values.clone()),
            None => SparseColMat::new(
                SymbolicSparseColMat::new_checked(m, m, vec![0; m + 1], None, Vec::new()),
                Vec::new(),
            ),
        }
    }

    /// Solves `A x = b` with `x[fixed[k]] = values[k]` and returns the full `x`. The entries of
    /// `b` at fixed unknowns are ignored. Allocates `O(n)`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] for `b` or `values` of the wrong length,
    /// [`DecError::NonFinite`] for a non-finite input or result, or the error of the last
    /// failed factorisation.
    pub fn solve(&self, b: &[f64], values: &[f64]) -> Result<Vec<f64>, DecError> {
        check_len("right-hand side", self.n, b.len())?;
        check_len("Dirichlet values", self.fixed.len(), values.len())?;
        check_finite("Dirichlet values", values)?;
        let mut rhs: Vec<f64> = self.free.iter().map(|&i| b[i]).collect();
        check_finite("right-hand side", &rhs)?;
        for (&(_, row, pos), &v) in self.coupling.iter().zip(&self.coupling_val) {
            rhs[row] -= v * values[pos];
        }
        let mut x = vec![0.0; self.n];
        if let Some(s) = &self.solver {
            let xi = s.solve(&rhs)?;
            for (&i, v) in self.free.iter().zip(xi) {
                x[i] = v;
            }
        }
        for (&i, &v) in self.fixed.iter().zip(values) {
            x[i] = v;
        }
        Ok(x)
    }
}

/// Solves `A x = b` with `x[fixed[k]] = values[k]` (any order, no duplicates) by elimination,
/// `A_II x_I = b_I − A_IB g`, and returns the full `x`; the entries of `b` at fixed unknowns
/// are ignored. A one-shot [`DirichletSystem`]: `O(n + nnz(A))` to reduce, plus one symbolic
/// analysis and factorisation of `A_II`.
///
/// # Errors
/// As [`DirichletSystem::new`] and [`DirichletSystem::solve`].
pub fn solve_dirichlet(
    a: &SparseColMat<usize, f64>,
    b: &[f64],
    fixed: &[usize],
    values: &[f64],
) -> Result<Vec<f64>, DecError> {
    check_len("right-hand side", a.nrows(), b.len())?;
    check_len("Dirichlet values", fixed.len(), values.len())?;
    DirichletSystem::new(a, fixed)?.solve(b, values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::sparse::Triplet;

    fn from_triplets(n: usize, t: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
        let t: Vec<_> = t
            .iter()
            .map(|&(row, col, val)| Triplet { row, col, val })
            .collect();
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// The 5-point Laplacian on an `m × m` grid with zero Dirichlet boundary (SPD), times
    /// `scale` on the diagonal part: diag `4·diag_scale`, off-diagonal −1.
    fn grid(m: usize, diag: f64) -> SparseColMat<usize, f64> {
        let id = |i: usize, j: usize| i * m + j;
        let mut t = Vec::new();
        for i in 0..m {
            for j in 0..m {
                t.push((id(i, j), id(i, j), diag));
                if i + 1 < m {
                    t.push((id(i, j), id(i + 1, j), -1.0));
                    t.push((id(i + 1, j), id(i, j), -1.0));
                }
                if j + 1 < m {
                    t.push((id(i, j), id(i, j + 1), -1.0));
                    t.push((id(i, j + 1), id(i, j), -1.0));
                }
            }
        }
        from_triplets(m * m, &t)
    }

    /// The graph Laplacian of a cycle of `n` vertices with edge weights `c(i)` on edge
    /// (i, i+1): symmetric PSD, kernel = constants.
    fn ring(n: usize, c: impl Fn(usize) -> f64) -> SparseColMat<usize, f64> {
        let mut t = Vec::new();
        for i in 0..n {
            let j = (i + 1) % n;
            let w = c(i);
            t.extend([(i, i, w), (j, j, w), (i, j, -w), (j, i, -w)]);
        }
        from_triplets(n, &t)
    }

    /// The graph Laplacian of an `m × m` torus grid (periodic 5-point stencil).
    fn torus(m: usize) -> SparseColMat<usize, f64> {
        let id = |i: usize, j: usize| (i % m) * m + (j % m);
        let mut t = Vec::new();
        for i in 0..m {
            for j in 0..m {
                for (a, b) in [(id(i, j), id(i + 1, j)), (id(i, j), id(i, j + 1))] {
                    t.extend([(a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)]);
                }
            }
        }
        from_triplets(m * m, &t)
    }

    /// `A x` with every stored entry (full storage), independent of the code under test.
    fn matvec(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; a.nrows()];
        for j in 0..a.ncols() {
            let r = a.symbolic().col_range(j);
            for (&i, &v) in a.symbolic().row_idx()[r.clone()].iter().zip(&a.val()[r]) {
                y[i] += v * x[j];
            }
        }
        y
    }

    fn rel_residual(a: &SparseColMat<usize, f64>, x: &[f64], b: &[f64]) -> f64 {
        let ax = matvec(a, x);
        let r: Vec<f64> = ax.iter().zip(b).map(|(p, q)| p - q).collect();
        norm2(&r) / norm2(b)
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    }

    /// A deterministic pseudo-random sequence in [-1, 1).
    fn lcg(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn rhs(n: usize, seed: u64) -> Vec<f64> {
        let mut r = lcg(seed);
        (0..n).map(|_| r()).collect()
    }

    #[test]
    fn grid_100_llt_and_ldlt_residual() {
        let a = grid(100, 4.0);
        let b = rhs(a.nrows(), 1);
        for f in [Factorization::Llt, Factorization::Ldlt] {
            let mut s = SpdSolver::with_factorization(&a, f).unwrap();
            assert_eq!(s.n(), 10_000);
            assert_eq!(s.factorization(), f);
            assert!(s.factor_len() >= s.n());
            // Whichever kernel faer picked, it is reported consistently.
            assert_eq!(
                s.is_supernodal(),
                matches!(s.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
            );
            let x = s.solve(&b).unwrap();
            let res = rel_residual(&a, &x, &b);
            assert!(res < 1e-12, "{f:?}: residual {res:e}");
            let mut y = b.clone();
            s.solve_in_place(&mut y).unwrap();
            assert!(max_diff(&x, &y) == 0.0);
        }
    }

    #[test]
    fn solve_many_equals_single_solves() {
        let a = grid(40, 4.0);
        let n = a.nrows();
        let mut s = SpdSolver::new(&a).unwrap();
        let cols: Vec<Vec<f64>> = (0..5).map(|k| rhs(n, 10 + k)).collect();
        let mut b = Mat::<f64>::from_fn(n, cols.len(), |i, j| cols[j][i]);
        s.solve_many(b.as_mut()).unwrap();
        for (j, c) in cols.iter().enumerate() {
            let x = s.solve(c).unwrap();
            let xm: Vec<f64> = (0..n).map(|i| b[(i, j)]).collect();
            assert!(max_diff(&x, &xm) < 1e-13 * x.iter().fold(1.0, |m, v| v.abs().max(m)));
            assert!(rel_residual(&a, &xm, c) < 1e-12);
        }
        // A second, narrower call reuses the grown scratch.
        let mut b1 = Mat::<f64>::from_fn(n, 1, |i, _| cols[0][i]);
        s.solve_many(b1.as_mut()).unwrap();
        assert!(
            rel_residual(
                &a,
                &(0..n).map(|i| b1[(i, 0)]).collect::<Vec<_>>(),
                &cols[0]
            ) < 1e-12
        );
        // Wrong number of rows.
        let mut bad = Mat::<f64>::zeros(n + 1, 2);
        assert_eq!(
            s.solve_many(bad.as_mut()),
            Err(DecError::LengthMismatch {
                what: "right-hand side",
                expected: n,
                got: n + 1
            })
        );
        // NaN in the second column, row 3.
        let mut nan = Mat::<f64>::zeros(n, 2);
        nan[(3, 1)] = f64::NAN;
        assert_eq!(
            s.solve_many(nan.as_mut()),
            Err(DecError::NonFinite {
                what: "right-hand side",
                index: 3 + n
            })
        );
    }

    #[test]
    fn both_kernels_and_orderings() {
        let a = grid(30, 4.0);
        let b = rhs(a.nrows(), 2);
        for f in [Factorization::Llt, Factorization::Ldlt] {
            for (th, sup) in [
                (SupernodalThreshold::FORCE_SIMPLICIAL, false),
                (SupernodalThreshold::FORCE_SUPERNODAL, true),
            ] {
                for ord in [Ordering::Amd, Ordering::Natural] {
                    let s = SpdSolver::build(a.as_ref(), f, ord, th).unwrap();
                    assert_eq!(s.is_supernodal(), sup);
                    let x = s.solve(&b).unwrap();
                    assert!(rel_residual(&a, &x, &b) < 1e-12);
                }
            }
        }
    }

    #[test]
    fn random_spd_dense_pattern() {
        for (n, seed) in [(1usize, 3u64), (7, 4), (25, 5)] {
            let mut r = lcg(seed);
            let g: Vec<f64> = (0..n * n).map(|_| r()).collect();
            // A = GᵀG + I, stored densely (both triangles).
            let mut t = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    let mut v: f64 = (0..n).map(|k| g[k * n + i] * g[k * n + j]).sum();
                    if i == j {
                        v += 1.0;
                    }
                    t.push((i, j, v));
                }
            }
            let a = from_triplets(n, &t);
            let b = rhs(n, seed + 100);
            for f in [Factorization::Llt, Factorization::Ldlt] {
                let x = SpdSolver::with_factorization(&a, f)
                    .unwrap()
                    .solve(&b)
                    .unwrap();
                assert!(rel_residual(&a, &x, &b) < 1e-12, "n = {n}, {f:?}");
            }
        }
    }

    #[test]
    fn only_the_lower_triangle_is_read() {
        let a = grid(10, 4.0);
        let n = a.nrows();
        // The same matrix with garbage (but finite) values in the strict upper triangle.
        let mut t = Vec::new();
        for j in 0..n {
            let r = a.symbolic().col_range(j);
            for (&i, &v) in a.symbolic().row_idx()[r.clone()].iter().zip(&a.val()[r]) {
                t.push((i, j, if i < j { 123.0 } else { v }));
            }
        }
        let garbage = from_triplets(n, &t);
        let b = rhs(n, 6);
        let x = SpdSolver::new(&garbage).unwrap().solve(&b).unwrap();
        assert!(rel_residual(&a, &x, &b) < 1e-12);
    }

    #[test]
    fn refactor_same_pattern_and_mismatches() {
        let a = grid(20, 4.0);
        let a2 = grid(20, 5.5);
        let b = rhs(a.nrows(), 7);
        for f in [Factorization::Llt, Factorization::Ldlt] {
            let mut s = SpdSolver::with_factorization(&a, f).unwrap();
            let x1 = s.solve(&b).unwrap();
            s.refactor(&a2).unwrap();
            let x2 = s.solve(&b).unwrap();
            assert!(rel_residual(&a2, &x2, &b) < 1e-12);
            assert!(
                rel_residual(&a, &x2, &b) > 1e-3,
                "the new matrix must be used"
            );
            s.refactor_values(a.val()).unwrap();
            assert!(max_diff(&s.solve(&b).unwrap(), &x1) < 1e-12);
            // Another pattern, even of the same size.
            let other = from_triplets(400, &(0..400).map(|i| (i, i, 1.0)).collect::<Vec<_>>());
            assert_eq!(s.refactor(&other), Err(DecError::PatternMismatch));
            assert_eq!(s.refactor(&grid(21, 4.0)), Err(DecError::PatternMismatch));
            // The factor is untouched by a rejected refactorisation.
            assert!(max_diff(&s.solve(&b).unwrap(), &x1) < 1e-12);
            assert_eq!(
                s.refactor_values(&a.val()[1..]),
                Err(DecError::LengthMismatch {
                    what: "matrix values",
                    expected: a.val().len(),
                    got: a.val().len() - 1
                })
            );
            let mut v = a.val().to_vec();
            v[5] = f64::INFINITY;
            assert_eq!(
                s.refactor_values(&v),
                Err(DecError::NonFinite {
                    what: "matrix values",
                    index: 5
                })
            );
            assert!(max_diff(&s.solve(&b).unwrap(), &x1) < 1e-12);
        }
    }

    #[test]
    fn indefinite_and_singular() {
        let indef = from_triplets(3, &[(0, 0, 1.0), (1, 1, -1.0), (2, 2, 1.0)]);
        match SpdSolver::new(&indef) {
            Err(DecError::NotPositiveDefinite { pivot, n: 3 }) => assert!(pivot < 3),
            other => panic!("{other:?}"),
        }
        // In the identity order the failing pivot is row 1, for both kernels.
        for th in [
            SupernodalThreshold::FORCE_SIMPLICIAL,
            SupernodalThreshold::FORCE_SUPERNODAL,
        ] {
            let e = SpdSolver::build(indef.as_ref(), Factorization::Llt, Ordering::Natural, th)
                .unwrap_err();
            assert_eq!(e, DecError::NotPositiveDefinite { pivot: 1, n: 3 });
            let sing = from_triplets(3, &[(0, 0, 1.0), (1, 1, 0.0), (2, 2, 1.0)]);
            let e = SpdSolver::build(sing.as_ref(), Factorization::Ldlt, Ordering::Natural, th)
                .unwrap_err();
            assert_eq!(e, DecError::Singular { pivot: 1, n: 3 });
        }
        // LDLᵀ handles the indefinite (nonsingular) diagonal.
        let s = SpdSolver::with_factorization(&indef, Factorization::Ldlt).unwrap();
        assert_eq!(s.solve(&[2.0, 3.0, 4.0]).unwrap(), vec![2.0, -3.0, 4.0]);
        // [[1, 1], [1, 1]] is singular: LLᵀ fails at the second pivot, LDLᵀ finds a zero one.
        let ones = from_triplets(2, &[(0, 0, 1.0), (1, 0, 1.0), (0, 1, 1.0), (1, 1, 1.0)]);
        assert!(matches!(
            SpdSolver::new(&ones),
            Err(DecError::NotPositiveDefinite { n: 2, .. })
        ));
        assert!(matches!(
            SpdSolver::with_factorization(&ones, Factorization::Ldlt),
            Err(DecError::Singular { n: 2, .. })
        ));
        // The singular Laplacian of a path graph (pure Neumann 1-D): in the natural order
        // every pivot is exactly 1 but the last, which is exactly 0.
        let mut t = Vec::new();
        for i in 0..49 {
            t.extend([
                (i, i, 1.0),
                (i + 1, i + 1, 1.0),
                (i, i + 1, -1.0),
                (i + 1, i, -1.0),
            ]);
        }
        let path = from_triplets(50, &t);
        for (f, e) in [
            (
                Factorization::Llt,
                DecError::NotPositiveDefinite { pivot: 49, n: 50 },
            ),
            (Factorization::Ldlt, DecError::Singular { pivot: 49, n: 50 }),
        ] {
            for th in [
                SupernodalThreshold::FORCE_SIMPLICIAL,
                SupernodalThreshold::FORCE_SUPERNODAL,
            ] {
                let got = SpdSolver::build(path.as_ref(), f, Ordering::Natural, th).unwrap_err();
                assert_eq!(got, e);
            }
        }
        // With round-off the ring's last pivot is tiny but need not be <= 0: LLᵀ of a singular
        // matrix may succeed (use PoissonSolver). Whatever happens, no NaN comes back.
        if let Ok(s) = SpdSolver::new(&ring(50, |_| 1.0)) {
            assert!(
                s.solve(&rhs(50, 15))
                    .map_or(true, |x| x.iter().all(|v| v.is_finite()))
            );
        }
        // Not square.
        let rect = SparseColMat::<usize, f64>::try_new_from_triplets(
            2,
            3,
            &[Triplet {
                row: 0,
                col: 0,
                val: 1.0,
            }],
        )
        .unwrap();
        assert!(matches!(
            SpdSolver::new(&rect),
            Err(DecError::LengthMismatch { .. })
        ));
        // NaN in the matrix.
        let nan = from_triplets(2, &[(0, 0, 1.0), (1, 1, f64::NAN)]);
        assert_eq!(
            SpdSolver::new(&nan).unwrap_err(),
            DecError::NonFinite {
                what: "matrix values",
                index: 1
            }
        );
    }

    #[test]
    fn failed_refactor_is_remembered() {
        let a = grid(5, 4.0);
        let mut s = SpdSolver::new(&a).unwrap();
        let b = rhs(25, 8);
        let neg: Vec<f64> = a.val().iter().map(|v| -v).collect();
        assert!(matches!(
            s.refactor_values(&neg),
            Err(DecError::NotPositiveDefinite { n: 25, .. })
        ));
        assert!(matches!(
            s.solve(&b),
            Err(DecError::NotPositiveDefinite { .. })
        ));
        let mut y = b.clone();
        assert!(s.solve_in_place(&mut y).is_err());
        assert_eq!(y, b);
        s.refactor(&a).unwrap();
        assert!(rel_residual(&a, &s.solve(&b).unwrap(), &b) < 1e-12);
    }

    #[test]
    fn rhs_checks() {
        let a = grid(4, 4.0);
        let mut s = SpdSolver::new(&a).unwrap();
        let mut b = rhs(16, 9);
        b[7] = f64::NAN;
        let e = DecError::NonFinite {
            what: "right-hand side",
            index: 7,
        };
        assert_eq!(s.solve(&b), Err(e.clone()));
        assert_eq!(s.solve_in_place(&mut b), Err(e));
        assert_eq!(
            s.solve(&[1.0; 15]),
            Err(DecError::LengthMismatch {
                what: "right-hand side",
                expected: 16,
                got: 15
            })
        );
    }

    #[test]
    fn non_finite_solution_is_an_error() {
        // A valid factorisation whose solve overflows.
        let a = from_triplets(2, &[(0, 0, 1e-300), (1, 1, 1.0)]);
        let s = SpdSolver::new(&a).unwrap();
        assert_eq!(
            s.solve(&[1e300, 1.0]),
            Err(DecError::NonFinite {
                what: "solution",
                index: 0
            })
        );
    }

    #[test]
    fn empty_matrix() {
        let a = from_triplets(0, &[]);
        let mut s = SpdSolver::new(&a).unwrap();
        assert_eq!(s.n(), 0);
        assert_eq!(s.solve(&[]).unwrap(), Vec::<f64>::new());
        s.solve_in_place(&mut []).unwrap();
    }

    /// Removes the `w`-weighted mean.
    fn demean(x: &[f64], w: &[f64]) -> Vec<f64> {
        let m = dot(x, w) / w.iter().sum::<f64>();
        x.iter().map(|v| v - m).collect()
    }

    #[test]
    fn poisson_ring_compatible_and_incompatible() {
        let n = 300;
        let l = ring(n, |i| 1.0 + 0.5 * (i as f64 * 0.1).sin());
        let w: Vec<f64> = (0..n)
            .map(|i| 1.0 + 0.3 * (i as f64 * 0.05).cos())
            .collect();
        let t = |i: usize| 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        let exact: Vec<f64> = (0..n)
            .map(|i| 5.0 + t(i).sin() + 0.3 * (3.0 * t(i)).cos())
            .collect();
        let b = matvec(&l, &exact);
        let p = PoissonSolver::new(&l, &w).unwrap();
        assert!(p.epsilon() > 0.0);
        let s = p.solve_detailed(&b).unwrap();
        let want = demean(&exact, &w);
        assert!(
            max_diff(&s.x, &want) < 1e-9,
            "error {:e}",
            max_diff(&s.x, &want)
        );
        assert!(dot(&s.x, &w).abs() < 1e-10);
        assert!(s.relative_incompatibility() < 1e-12);
        assert!(s.relative_residual < 1e-12);
        // The regularisation error (ε/λ₁ ≈ 5e-7 here) needed refinement.
        assert!(s.refinement_steps >= 1);
        // Incompatible: add c·w, which the projection removes entirely.
        let c = 0.25;
        let bad: Vec<f64> = b.iter().zip(&w).map(|(bi, wi)| bi + c * wi).collect();
        let s2 = p.solve_detailed(&bad).unwrap();
        let sum_w: f64 = w.iter().sum();
        assert!((s2.incompatibility - c * sum_w).abs() < 1e-9 * sum_w);
        assert!(s2.relative_incompatibility() > 0.1);
        assert!(max_diff(&s2.x, &want) < 1e-9);
        // An incompatible part along another direction: the result still solves the projected
        // problem.
        let mut bad2 = b.clone();
        bad2[0] += 1.0;
        let s3 = p.solve_detailed(&bad2).unwrap();
        assert!((s3.incompatibility - 1.0).abs() < 1e-12);
        let proj: Vec<f64> = bad2
            .iter()
            .zip(&w)
            .map(|(bi, wi)| bi - wi / sum_w)
            .collect();
        assert!(rel_residual(&l, &s3.x, &proj) < 1e-10);
        assert_eq!(p.solve(&b).unwrap(), s.x);
    }

    #[test]
    fn poisson_torus_refactor_and_errors() {
        let m = 30;
        let l = torus(m);
        let n = m * m;
        let w = vec![1.0; n];
        let exact = rhs(n, 11);
        let b = matvec(&l, &exact);
        let mut p = PoissonSolver::new(&l, &w).unwrap();
        let want = demean(&exact, &w);
        assert!(max_diff(&p.solve(&b).unwrap(), &want) < 1e-9);
        // 3L: the solution scales by 1/3.
        let l3 = SparseColMat::new(
            l.symbolic().to_owned().unwrap(),
            l.val().iter().map(|v| 3.0 * v).collect(),
        );
        p.refactor(&l3).unwrap();
        let x3 = p.solve(&b).unwrap();
        let want3: Vec<f64> = want.iter().map(|v| v / 3.0).collect();
        assert!(max_diff(&x3, &want3) < 1e-9);
        assert_eq!(p.refactor(&grid(m, 4.0)), Err(DecError::PatternMismatch));
        assert!(matches!(
            p.refactor_values(&[1.0]),
            Err(DecError::LengthMismatch { .. })
        ));
        assert!(matches!(
            PoissonSolver::new(&l, &w[1..]),
            Err(DecError::LengthMismatch {
                what: "weights",
                ..
            })
        ));
        let mut neg = w.clone();
        neg[4] = -1.0;
        assert!(matches!(
            PoissonSolver::new(&l, &neg),
            Err(DecError::LinearAlgebra(_))
        ));
        assert!(matches!(
            PoissonSolver::new(&l, &vec![0.0; n]),
            Err(DecError::LinearAlgebra(_))
        ));
        let mut nb = b.clone();
        nb[2] = f64::NAN;
        assert_eq!(
            p.solve(&nb),
            Err(DecError::NonFinite {
                what: "right-hand side",
                index: 2
            })
        );
    }

    #[test]
    fn poisson_missing_diagonal_and_no_null_space() {
        // A PSD matrix without a stored diagonal entry has a zero row, so the only Laplacian
        // with kernel = constants and a missing diagonal is the 1 × 1 zero matrix (a single
        // vertex): the diagonal of εM must be inserted into the empty pattern.
        let l = SparseColMat::<usize, f64>::try_new_from_triplets(1, 1, &[]).unwrap();
        let p = PoissonSolver::new(&l, &[2.0]).unwrap();
        let s = p.solve_detailed(&[3.0]).unwrap();
        assert_eq!(s.x, vec![0.0]);
        assert_eq!(s.incompatibility, 3.0);
        // NullSpace::None on an SPD matrix is a plain solve.
        let a = grid(10, 4.0);
        let b = rhs(100, 12);
        let p = PoissonSolver::with_null_space(&a, NullSpace::None).unwrap();
        assert_eq!(p.epsilon(), 0.0);
        let s = p.solve_detailed(&b).unwrap();
        assert_eq!(s.incompatibility, 0.0);
        assert!(rel_residual(&a, &s.x, &b) < 1e-12);
        assert!(s.relative_residual < 1e-12);
    }

    #[test]
    fn dirichlet_1d_poisson_is_exact_for_quadratics() {
        // −u'' = f on [0, 1], u = α + βx + γx², f = −2γ; the 3-point scheme is exact.
        let (alpha, beta, gamma) = (0.7, -1.3, 2.1);
        let u = |x: f64| alpha + beta * x + gamma * x * x;
        let nint = 64;
        let h = 1.0 / nint as f64;
        let n = nint + 1;
        let mut t = Vec::new();
        for i in 0..n {
            t.push((i, i, 2.0 / (h * h)));
            if i + 1 < n {
                t.push((i, i + 1, -1.0 / (h * h)));
                t.push((i + 1, i, -1.0 / (h * h)));
            }
        }
        let a = from_triplets(n, &t);
        let mut b = vec![-2.0 * gamma; n];
        b[0] = 1e9; // ignored: fixed
        let fixed = [nint, 0]; // unsorted on purpose
        let values = [u(1.0), u(0.0)];
        let x = solve_dirichlet(&a, &b, &fixed, &values).unwrap();
        let exact: Vec<f64> = (0..n).map(|i| u(i as f64 * h)).collect();
        assert!(
            max_diff(&x, &exact) < 1e-10,
            "error {:e}",
            max_diff(&x, &exact)
        );
        assert_eq!(x[0], u(0.0));
        assert_eq!(x[nint], u(1.0));

        // The reusable system: refactor with 2A gives the solution of 2A x = b.
        let mut sys = DirichletSystem::new(&a, &fixed).unwrap();
        assert_eq!(sys.free().len(), n - 2);
        assert_eq!(sys.local_index(0), None);
        assert_eq!(sys.local_index(1), Some(0));
        let rm = sys.reduced_matrix();
        assert_eq!(rm.nrows(), n - 2);
        assert!(max_diff(&sys.solve(&b, &values).unwrap(), &exact) < 1e-10);
        let a2 = SparseColMat::new(
            a.symbolic().to_owned().unwrap(),
            a.val().iter().map(|v| 2.0 * v).collect(),
        );
        sys.refactor(&a2).unwrap();
        let b2: Vec<f64> = b.iter().map(|v| 2.0 * v).collect();
        assert!(max_diff(&sys.solve(&b2, &values).unwrap(), &exact) < 1e-10);
        assert_eq!(sys.refactor(&grid(3, 4.0)), Err(DecError::PatternMismatch));

        // Errors.
        assert!(matches!(
            solve_dirichlet(&a, &b, &[0, 3, 0], &[0.0; 3]),
            Err(DecError::LinearAlgebra(_))
        ));
        assert!(matches!(
            solve_dirichlet(&a, &b, &[n], &[0.0]),
            Err(DecError::LinearAlgebra(_))
        ));
        assert!(matches!(
            solve_dirichlet(&a, &b, &[0], &[0.0, 1.0]),
            Err(DecError::LengthMismatch {
                what: "Dirichlet values",
                ..
            })
        ));
        assert!(matches!(
            sys.solve(&b, &[f64::NAN, 0.0]),
            Err(DecError::NonFinite {
                what: "Dirichlet values",
                index: 0
            })
        ));
        // Everything fixed.
        let all: Vec<usize> = (0..n).collect();
        assert_eq!(solve_dirichlet(&a, &b, &all, &exact).unwrap(), exact);
    }

    #[test]
    fn dirichlet_2d_matches_full_solve() {
        // Pinning a vertex of the singular torus Laplacian makes it SPD; and fixing values of a
        // grid system agrees with the full solve when the values are those of the full solution.
        let a = grid(15, 4.0);
        let n = a.nrows();
        let b = rhs(n, 13);
        let full = SpdSolver::new(&a).unwrap().solve(&b).unwrap();
        let fixed: Vec<usize> = (0..n).filter(|i| i % 7 == 3).collect();
        let values: Vec<f64> = fixed.iter().map(|&i| full[i]).collect();
        let x = solve_dirichlet(&a, &b, &fixed, &values).unwrap();
        assert!(max_diff(&x, &full) < 1e-12);

        let l = torus(12);
        let exact = rhs(144, 14);
        let bl = matvec(&l, &exact);
        let x = solve_dirichlet(&l, &bl, &[5], &[exact[5]]).unwrap();
        assert!(max_diff(&x, &exact) < 1e-10);
    }
}
