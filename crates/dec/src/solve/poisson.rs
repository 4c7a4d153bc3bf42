//! Poisson problems `L x = b` with a known null space (the constants).

use super::*;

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
        let mut mem = alloc(
            self.solver
                .symbolic
                .solve_in_place_scratch::<f64>(1, self.solver.par),
        )?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::test_util::*;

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
}
