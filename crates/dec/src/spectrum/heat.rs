//! Heat kernels: from a computed spectrum, and by implicit Euler steps with one factorisation.

use super::*;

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
