//! The sparse Cholesky factorisation with its symbolic analysis done once per pattern.

use super::*;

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
    pub(super) pattern: SymbolicSparseColMat<usize>,
    /// The symbolic factor: ordering, elimination tree, supernodes.
    pub(super) symbolic: SymbolicCholesky<usize>,
    /// The numeric factor (L, or L and D), `symbolic.len_val()` values.
    l_values: Vec<f64>,
    /// Scratch for the numeric factorisation.
    factor_mem: MemBuffer,
    /// Scratch for in-place solves of up to `solve_cols` right-hand sides.
    solve_mem: MemBuffer,
    /// How many right-hand sides `solve_mem` is sized for.
    solve_cols: usize,
    /// The parallelism of the factorisations and solves (the thread count at analysis).
    pub(super) par: Par,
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
    pub(super) fn analyse(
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
        // the thread count at analysis is kept: the scratch is sized for it
        let par = crate::par::faer_par();
        let factor_req = match f {
            Factorization::Llt => {
                symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default())
            }
            Factorization::Ldlt => {
                symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default())
            }
        };
        let factor_mem = alloc(factor_req)?;
        let solve_mem = alloc(symbolic.solve_in_place_scratch::<f64>(1, par))?;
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
            par,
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
                    self.par,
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
                    self.par,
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
        let mut mem = alloc(self.symbolic.solve_in_place_scratch::<f64>(1, self.par))?;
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
            self.par,
        )
    }

    /// Grows the cached solve scratch to `k` right-hand sides.
    fn ensure_solve_cols(&mut self, k: usize) -> Result<(), DecError> {
        if k > self.solve_cols {
            self.solve_mem = alloc(self.symbolic.solve_in_place_scratch::<f64>(k, self.par))?;
            self.solve_cols = k;
        }
        Ok(())
    }

    /// The checks and the solve shared by all solve methods, on `b`'s columns in place; `mem`
    /// must hold the solve scratch for `b.ncols()` right-hand sides.
    pub(super) fn solve_with(
        &self,
        b: MatMut<'_, f64>,
        mem: &mut MemBuffer,
    ) -> Result<(), DecError> {
        solve_factor(
            &self.symbolic,
            &self.l_values,
            self.factorization,
            &self.state,
            b,
            mem,
            self.par,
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
    par: Par,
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
            par,
            stack,
        ),
        Factorization::Ldlt => LdltRef::new(symbolic, l_values).solve_in_place_with_conj(
            Conj::No,
            b.as_mut(),
            par,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::test_util::*;
    use faer::Mat;
    use faer::sparse::Triplet;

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
}
