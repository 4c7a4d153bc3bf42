//! The linear solves of the alternation: the policy (direct refactorisation, a stale
//! Cholesky factor as preconditioner, or cheap-preconditioned conjugate gradients) over the
//! solvers of stokes-dec's solve layer ([`stokes_dec::solve`]), which also holds the fixed-
//! pattern assembler and the conjugate-gradient code.
//!
//! Every conjugate-gradient variant starts from the current state, so each of its iterates
//! lowers the quadratic it minimises: a stopped CG step never raises the AT energy.

use crate::PhaseFieldError;
use crate::gram::GramSystem;

use std::time::Instant;
pub use stokes_dec::solve::Preconditioner;
use stokes_dec::solve::{Pcg, SolveStats, SpdSolver, SystemSolver};

/// How the two linear systems of each alternation are solved.
///
/// Both systems keep their sparsity pattern for the whole run: the pattern, its slot map and
/// (for the factorisations) the symbolic analysis are computed once.
///
/// The conjugate-gradient variants stop when `rᵀM⁻¹r ≤ rtol² bᵀM⁻¹b` for every channel, the
/// residual in the norm of the preconditioner `M` (see [`stokes_dec::solve::pcg`]); the true
/// relative residual `‖b − Ax‖₂ / ‖b‖₂` reached is measured after each solve and its largest
/// value reported in [`SystemStats::max_relative_residual`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverStrategy {
    /// A numeric sparse Cholesky refactorisation of the new matrix at every solve (faer's,
    /// symbolic analysis once), then one forward/backward substitution for all channels at
    /// once: exact minimisation at each step, as in the reference implementation (which also
    /// redoes the symbolic analysis).
    Direct,
    /// Conjugate gradients warm-started from the previous solution and preconditioned by the
    /// most recent Cholesky factor (of an earlier matrix of the same system); the system is
    /// refactorised and solved directly at its first solve, after a change of ε or λ (which
    /// rescales whole terms of the v-system), when the previous solve needed more than
    /// `refactor_after` iterations, or when `max_iterations` are not enough.
    Pcg {
        /// Stop when `rᵀM⁻¹r ≤ rtol² bᵀM⁻¹b` for every channel (`M` the stale factor).
        rtol: f64,
        /// Refactorise before the next solve once a solve needed more iterations than this.
        refactor_after: usize,
        /// Give up on the stale factor after this many iterations: refactorise, solve
        /// directly.
        max_iterations: usize,
    },
    /// Conjugate gradients warm-started from the previous solution with a cheap
    /// preconditioner and no factorisation ([`stokes_dec::solve::Pcg`]): all channels iterate
    /// together, so each matrix product reads the matrix once for all of them. The default
    /// (`rtol` 1e-6, incomplete Cholesky): the fastest measured on images
    /// (docs/phasefield.md).
    Cg {
        /// Stop when `rᵀM⁻¹r ≤ rtol² bᵀM⁻¹b` for every channel.
        rtol: f64,
        /// At most this many iterations per solve; then [`PhaseFieldError::NotConverged`].
        max_iterations: usize,
        /// Which preconditioner.
        preconditioner: Preconditioner,
    },
    /// A solver of the user's ([`CustomSolver`]): any [`SystemSolver`], refactored at every
    /// solve; a solve that reports `converged: false` is [`PhaseFieldError::NotConverged`].
    Custom(CustomSolver),
}

impl Default for SolverStrategy {
    /// `Cg { rtol: 1e-6, max_iterations: 2000, preconditioner: IncompleteCholesky }`.
    fn default() -> Self {
        SolverStrategy::Cg {
            rtol: 1e-6,
            max_iterations: 2000,
            preconditioner: Preconditioner::IncompleteCholesky,
        }
    }
}

impl SolverStrategy {
    /// The relative residual tolerance (0 for [`Direct`](Self::Direct) and
    /// [`Custom`](Self::Custom)).
    pub fn rtol(&self) -> f64 {
        match *self {
            SolverStrategy::Direct | SolverStrategy::Custom(_) => 0.0,
            SolverStrategy::Pcg { rtol, .. } | SolverStrategy::Cg { rtol, .. } => rtol,
        }
    }
}

/// The builder of a user's [`SystemSolver`]: called once per system (u and v) with the
/// system's first assembled matrix. A `'static` reference, so that [`SolverStrategy`] stays
/// `Copy`: make one from a `static` function or with [`CustomSolver::leak`].
///
/// ```
/// use stokes_dec::solve::{GramSystem, Pcg, Preconditioner, SystemSolver};
/// use stokes_phasefield::{CustomSolver, SolverStrategy};
///
/// fn jacobi_cg(_: &GramSystem) -> Result<Box<dyn SystemSolver + Send>, stokes_dec::DecError> {
///     Ok(Box::new(Pcg::new(1e-8, 5000, Preconditioner::Jacobi)))
/// }
/// let strategy = SolverStrategy::Custom(CustomSolver::new(&jacobi_cg));
/// assert_eq!(strategy, strategy);
/// ```
#[derive(Clone, Copy)]
pub struct CustomSolver(&'static SolverBuilder);

/// The signature of a [`CustomSolver`]'s builder.
pub type SolverBuilder =
    dyn Fn(&GramSystem) -> Result<Box<dyn SystemSolver + Send>, stokes_dec::DecError> + Send + Sync;

impl CustomSolver {
    /// A builder that lives for the whole program (a function item or a `static`).
    pub fn new(builder: &'static SolverBuilder) -> Self {
        CustomSolver(builder)
    }

    /// A builder from a closure, leaked (a few bytes, once per strategy made).
    pub fn leak(
        builder: impl Fn(&GramSystem) -> Result<Box<dyn SystemSolver + Send>, stokes_dec::DecError>
        + Send
        + Sync
        + 'static,
    ) -> Self {
        CustomSolver(Box::leak(Box::new(builder)))
    }
}

impl PartialEq for CustomSolver {
    /// The same builder.
    fn eq(&self, other: &Self) -> bool {
        std::ptr::addr_eq(self.0, other.0)
    }
}

impl std::fmt::Debug for CustomSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CustomSolver({:p})", self.0)
    }
}

/// Counters of one system's solves.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SystemStats {
    /// Linear solves (one per alternation; all channels together count once).
    pub solves: usize,
    /// Numeric Cholesky factorisations (the first includes the symbolic analysis).
    pub factorizations: usize,
    /// Conjugate-gradient iterations, summed over the solves.
    pub cg_iterations: usize,
    /// Seconds spent factorising (complete or incomplete; symbolic analysis included).
    pub factor_seconds: f64,
    /// Seconds spent in substitutions and conjugate gradients.
    pub solve_seconds: f64,
    /// Solves whose IC(0) broke down (a pivot ≤ 0) and which used Jacobi instead.
    pub ic0_fallbacks: usize,
    /// The largest true relative residual `‖b − Ax‖₂ / ‖b‖₂` measured after a solve (0 when
    /// none was measured).
    pub max_relative_residual: f64,
}

impl SystemStats {
    /// The counters of the solves since `earlier` (a snapshot of the same system's counters);
    /// the largest residual is that of the whole run.
    pub fn since(&self, earlier: &SystemStats) -> SystemStats {
        SystemStats {
            solves: self.solves - earlier.solves,
            factorizations: self.factorizations - earlier.factorizations,
            cg_iterations: self.cg_iterations - earlier.cg_iterations,
            factor_seconds: self.factor_seconds - earlier.factor_seconds,
            solve_seconds: self.solve_seconds - earlier.solve_seconds,
            ic0_fallbacks: self.ic0_fallbacks - earlier.ic0_fallbacks,
            max_relative_residual: self.max_relative_residual,
        }
    }

    fn record(&mut self, s: &SolveStats) {
        self.cg_iterations += s.iterations;
        self.ic0_fallbacks += usize::from(s.preconditioner_fallback);
        if let Some(r) = s.relative_residual {
            self.max_relative_residual = self.max_relative_residual.max(r);
        }
    }
}

/// The solver of one system: its factor (if any), its policy and its counters.
pub(crate) struct LinearSolver {
    name: &'static str,
    strategy: SolverStrategy,
    chol: Option<SpdSolver>,
    pcg: Option<Pcg>,
    custom: Option<Box<dyn SystemSolver + Send>>,
    refactor_pending: bool,
    pub(crate) stats: SystemStats,
}

impl LinearSolver {
    pub(crate) fn new(name: &'static str, strategy: SolverStrategy) -> Self {
        LinearSolver {
            name,
            strategy,
            chol: None,
            pcg: None,
            custom: None,
            refactor_pending: true,
            stats: SystemStats::default(),
        }
    }

    /// The matrix changed in a way the old factor does not follow (ε or λ changed).
    pub(crate) fn invalidate(&mut self) {
        self.refactor_pending = true;
    }

    fn factorize(&mut self, sys: &GramSystem) -> Result<(), PhaseFieldError> {
        let t = Instant::now();
        match &mut self.chol {
            Some(c) => SystemSolver::refactor(c, sys)?,
            None => self.chol = Some(SpdSolver::new(&sys.to_sparse())?),
        }
        self.stats.factorizations += 1;
        self.stats.factor_seconds += t.elapsed().as_secs_f64();
        self.refactor_pending = false;
        Ok(())
    }

    /// Solves `A xᵢ = bᵢ` for every channel `i`, `x` holding the warm start on entry.
    pub(crate) fn solve(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<(), PhaseFieldError> {
        self.stats.solves += 1;
        match self.strategy {
            SolverStrategy::Direct => {
                self.factorize(sys)?;
                self.direct(sys, b, x)
            }
            SolverStrategy::Pcg {
                rtol,
                refactor_after,
                max_iterations,
            } => {
                if self.refactor_pending || self.chol.is_none() {
                    self.factorize(sys)?;
                    return self.direct(sys, b, x);
                }
                let t = Instant::now();
                let pcg = self
                    .pcg
                    .get_or_insert_with(|| Pcg::new(rtol, max_iterations, Preconditioner::Jacobi));
                let chol = self.chol.as_mut().expect("factorised");
                let s = pcg.solve_preconditioned_by(sys, b, x, chol)?;
                self.stats.solve_seconds += t.elapsed().as_secs_f64();
                self.stats.record(&s);
                if !s.converged {
                    self.factorize(sys)?;
                    return self.direct(sys, b, x);
                }
                if s.iterations > refactor_after {
                    self.refactor_pending = true;
                }
                Ok(())
            }
            SolverStrategy::Cg {
                rtol,
                max_iterations,
                preconditioner,
            } => {
                let pcg = self
                    .pcg
                    .get_or_insert_with(|| Pcg::new(rtol, max_iterations, preconditioner));
                Self::iterate(self.name, &mut self.stats, pcg, sys, b, x)
            }
            SolverStrategy::Custom(c) => {
                if self.custom.is_none() {
                    self.custom = Some((c.0)(sys)?);
                }
                let s = self.custom.as_deref_mut().expect("built");
                Self::iterate(self.name, &mut self.stats, s, sys, b, x)
            }
        }
    }

    /// Refactors `s` and solves; not converging is [`PhaseFieldError::NotConverged`].
    fn iterate(
        name: &'static str,
        stats: &mut SystemStats,
        s: &mut dyn SystemSolver,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<(), PhaseFieldError> {
        let t = Instant::now();
        s.refactor(sys)?;
        stats.factor_seconds += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let r = s.solve(sys, b, x)?;
        stats.solve_seconds += t.elapsed().as_secs_f64();
        stats.record(&r);
        if !r.converged {
            return Err(PhaseFieldError::NotConverged {
                system: name,
                iterations: r.iterations,
                residual: r.relative_residual.unwrap_or(f64::NAN),
            });
        }
        Ok(())
    }

    /// One substitution with the current (exact) factor, all channels at once.
    fn direct(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<(), PhaseFieldError> {
        let t = Instant::now();
        let chol = self.chol.as_mut().expect("factorised");
        let r = SystemSolver::solve(chol, sys, b, x);
        self.stats.solve_seconds += t.elapsed().as_secs_f64();
        self.stats.record(&r?);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stokes_dec::Matrix;

    /// A weighted grid Laplacian plus a diagonal, as a Gram system.
    fn system(m: usize) -> GramSystem {
        let n = m * m;
        let mut t = Vec::new();
        let mut r = 0;
        for j in 0..m {
            for i in 0..m {
                if i + 1 < m {
                    t.push((r, i + m * j, -1.0));
                    t.push((r, i + 1 + m * j, 1.0));
                    r += 1;
                }
                if j + 1 < m {
                    t.push((r, i + m * j, -1.0));
                    t.push((r, i + m * (j + 1), 1.0));
                    r += 1;
                }
            }
        }
        let d = Matrix::from_triplets(r, n, &t).unwrap();
        let mut s = GramSystem::new(n, &[&d]).unwrap();
        let w: Vec<f64> = (0..r).map(|e| 0.1 + (e % 7) as f64 * 0.3).collect();
        let diag: Vec<f64> = (0..n).map(|i| 0.05 + (i % 3) as f64 * 0.1).collect();
        s.weights_mut(0).copy_from_slice(&w);
        s.assemble(&diag);
        s
    }

    #[test]
    fn every_strategy_solves() {
        let sys = system(20);
        let n = sys.n();
        let b: Vec<Vec<f64>> = (0..3)
            .map(|c| (0..n).map(|i| ((i * (c + 3)) % 11) as f64 - 5.0).collect())
            .collect();
        let mut exact = vec![vec![0.0; n]; 3];
        let mut direct = LinearSolver::new("u", SolverStrategy::Direct);
        direct.solve(&sys, &b, &mut exact).unwrap();
        for c in 0..3 {
            let mut y = vec![0.0; n];
            sys.matvec(&exact[c], &mut y);
            let err = y
                .iter()
                .zip(&b[c])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-10);
        }
        for strategy in [
            SolverStrategy::Pcg {
                rtol: 1e-10,
                refactor_after: 5,
                max_iterations: 50,
            },
            SolverStrategy::Cg {
                rtol: 1e-10,
                max_iterations: 500,
                preconditioner: Preconditioner::Jacobi,
            },
            SolverStrategy::Cg {
                rtol: 1e-10,
                max_iterations: 500,
                preconditioner: Preconditioner::IncompleteCholesky,
            },
        ] {
            let mut s = LinearSolver::new("u", strategy);
            // twice: the second solve of Pcg uses the stale factor, starting from zero
            for _ in 0..2 {
                let mut x = vec![vec![0.0; n]; 3];
                s.solve(&sys, &b, &mut x).unwrap();
                for c in 0..3 {
                    let err = x[c]
                        .iter()
                        .zip(&exact[c])
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    assert!(err < 1e-7, "{strategy:?}: {err:e}");
                }
            }
        }
        // a user's solver through the trait: a Cholesky factor built by the user's builder
        fn user(a: &GramSystem) -> Result<Box<dyn SystemSolver + Send>, stokes_dec::DecError> {
            Ok(Box::new(SpdSolver::new(&a.to_sparse())?))
        }
        let mut s = LinearSolver::new("u", SolverStrategy::Custom(CustomSolver::new(&user)));
        let mut x = vec![vec![0.0; n]; 3];
        s.solve(&sys, &b, &mut x).unwrap();
        assert_eq!(x, exact);
        assert!(s.stats.max_relative_residual < 1e-12 && s.stats.ic0_fallbacks == 0);
        // IC(0) takes fewer iterations than Jacobi
        let count = |p| {
            let mut s = LinearSolver::new(
                "u",
                SolverStrategy::Cg {
                    rtol: 1e-10,
                    max_iterations: 500,
                    preconditioner: p,
                },
            );
            let mut x = vec![vec![0.0; n]];
            s.solve(&sys, &b[..1], &mut x).unwrap();
            s.stats.cg_iterations
        };
        assert!(count(Preconditioner::IncompleteCholesky) < count(Preconditioner::Jacobi));
        // too few iterations is an error
        let mut s = LinearSolver::new(
            "v",
            SolverStrategy::Cg {
                rtol: 1e-12,
                max_iterations: 2,
                preconditioner: Preconditioner::Jacobi,
            },
        );
        let mut x = vec![vec![0.0; n]];
        assert!(matches!(
            s.solve(&sys, &b[..1], &mut x),
            Err(PhaseFieldError::NotConverged { system: "v", .. })
        ));
    }
}
