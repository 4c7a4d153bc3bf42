//! `A x = b` with prescribed entries of `x`, by elimination of the fixed rows and columns.

use super::*;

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
    use crate::solve::test_util::*;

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
