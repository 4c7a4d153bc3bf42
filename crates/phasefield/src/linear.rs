//! The linear solves of the alternation: direct refactorisation, or conjugate gradients
//! preconditioned by the last Cholesky factor.

use crate::PhaseFieldError;
use crate::gram::GramSystem;
use faer::MatMut;
use std::time::Instant;
use stokes_dec::solve::SpdSolver;

/// How the two linear systems of each alternation are solved.
///
/// Both systems keep their sparsity pattern for the whole run: the symbolic analysis (AMD
/// ordering, elimination tree, supernodes) of each is done once, at its first solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverStrategy {
    /// A numeric Cholesky refactorisation of the new matrix at every solve (in the analysed
    /// pattern), then one forward/backward substitution per channel. What the reference
    /// implementation does, minus its symbolic analysis per solve.
    Direct,
    /// Conjugate gradients warm-started from the previous solution and preconditioned by the
    /// most recent Cholesky factor (of an earlier matrix of the same system); the system is
    /// refactorised (and then solved directly) at its first solve, after a change of ε or λ
    /// (which rescales whole terms of the v-system), when the previous solve needed more than
    /// `refactor_after` iterations, or when `max_iterations` are not enough. All channels
    /// iterate in lockstep, so each preconditioner application is one multi-column
    /// substitution.
    Pcg {
        /// Stop when `‖b − A x‖₂ ≤ rtol · ‖b‖₂` for every channel.
        rtol: f64,
        /// Refactorise before the next solve once a solve needed more iterations than this.
        refactor_after: usize,
        /// Give up on the stale preconditioner after this many iterations: refactorise and
        /// solve directly.
        max_iterations: usize,
    },
    /// Conjugate gradients with the Jacobi (diagonal) preconditioner, warm-started, no
    /// factorisation at all: the least memory, and (measured) the slowest on images.
    Jacobi {
        /// As for [`Pcg`](Self::Pcg).
        rtol: f64,
        /// Fail with [`PhaseFieldError::NotConverged`] after this many iterations.
        max_iterations: usize,
    },
}

impl Default for SolverStrategy {
    /// `Pcg { rtol: 1e-9, refactor_after: 12, max_iterations: 40 }`.
    fn default() -> Self {
        SolverStrategy::Pcg {
            rtol: 1e-9,
            refactor_after: 12,
            max_iterations: 40,
        }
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
    /// Seconds spent factorising (symbolic analysis included).
    pub factor_seconds: f64,
    /// Seconds spent in substitutions and conjugate gradients.
    pub solve_seconds: f64,
}

/// The solver of one system: its factor (if any), its policy and its counters.
pub(crate) struct LinearSolver {
    name: &'static str,
    strategy: SolverStrategy,
    chol: Option<SpdSolver>,
    refactor_pending: bool,
    pub(crate) stats: SystemStats,
    /// Scratch: n × k column-major blocks.
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
}

impl LinearSolver {
    pub(crate) fn new(name: &'static str, strategy: SolverStrategy) -> Self {
        LinearSolver {
            name,
            strategy,
            chol: None,
            refactor_pending: true,
            stats: SystemStats::default(),
            r: Vec::new(),
            z: Vec::new(),
            p: Vec::new(),
            q: Vec::new(),
        }
    }

    /// The matrix changed in a way the old factor does not follow (ε or λ changed).
    pub(crate) fn invalidate(&mut self) {
        self.refactor_pending = true;
    }

    fn factorize(&mut self, sys: &GramSystem) -> Result<(), PhaseFieldError> {
        let t = Instant::now();
        match &mut self.chol {
            Some(c) => c.refactor_values(sys.values())?,
            None => self.chol = Some(SpdSolver::new(&sys.to_sparse())?),
        }
        self.stats.factorizations += 1;
        self.stats.factor_seconds += t.elapsed().as_secs_f64();
        self.refactor_pending = false;
        Ok(())
    }

    /// `x ← A⁻¹ b` by the current factor, for the k columns (n × k column-major).
    fn substitute(&mut self, n: usize, k: usize, x: &mut [f64]) -> Result<(), PhaseFieldError> {
        let chol = self.chol.as_mut().expect("factorised");
        chol.solve_many(MatMut::from_column_major_slice_mut(x, n, k))?;
        Ok(())
    }

    /// Solves `A xᵢ = bᵢ` for every channel `i`, `x` holding the warm start on entry.
    pub(crate) fn solve(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<(), PhaseFieldError> {
        let n = sys.n();
        let k = b.len();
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
                let (it, res) = self.cg(sys, b, x, rtol, max_iterations, true)?;
                self.stats.cg_iterations += it;
                self.stats.solve_seconds += t.elapsed().as_secs_f64();
                if res > rtol {
                    self.factorize(sys)?;
                    return self.direct(sys, b, x);
                }
                if it > refactor_after {
                    self.refactor_pending = true;
                }
                let _ = (n, k);
                Ok(())
            }
            SolverStrategy::Jacobi {
                rtol,
                max_iterations,
            } => {
                let t = Instant::now();
                let (it, res) = self.cg(sys, b, x, rtol, max_iterations, false)?;
                self.stats.cg_iterations += it;
                self.stats.solve_seconds += t.elapsed().as_secs_f64();
                if res > rtol {
                    return Err(PhaseFieldError::NotConverged {
                        system: self.name,
                        iterations: it,
                        residual: res,
                    });
                }
                Ok(())
            }
        }
    }

    /// One substitution with the current (exact) factor.
    fn direct(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<(), PhaseFieldError> {
        let t = Instant::now();
        let n = sys.n();
        let k = b.len();
        let mut buf = std::mem::take(&mut self.z);
        buf.clear();
        for bi in b {
            buf.extend_from_slice(bi);
        }
        let r = self.substitute(n, k, &mut buf);
        if r.is_ok() {
            for (i, xi) in x.iter_mut().enumerate() {
                xi.copy_from_slice(&buf[i * n..(i + 1) * n]);
            }
        }
        self.z = buf;
        self.stats.solve_seconds += t.elapsed().as_secs_f64();
        r
    }

    /// Lockstep preconditioned conjugate gradients on all columns; returns the iterations
    /// and the largest final relative residual.
    fn cg(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
        rtol: f64,
        max_iterations: usize,
        cholesky: bool,
    ) -> Result<(usize, f64), PhaseFieldError> {
        let n = sys.n();
        let k = b.len();
        let mut r = std::mem::take(&mut self.r);
        let mut z = std::mem::take(&mut self.z);
        let mut p = std::mem::take(&mut self.p);
        let mut q = std::mem::take(&mut self.q);
        for v in [&mut r, &mut z, &mut p, &mut q] {
            v.clear();
            v.resize(n * k, 0.0);
        }
        let inv_diag: Vec<f64> = if cholesky {
            Vec::new()
        } else {
            sys.diagonal()
                .iter()
                .map(|&d| if d > 0.0 { 1.0 / d } else { 1.0 })
                .collect()
        };
        let bnorm: Vec<f64> = b.iter().map(|bi| norm(bi)).collect();
        // r = b − A x
        for i in 0..k {
            let ri = &mut r[i * n..(i + 1) * n];
            sys.matvec(&x[i], ri);
            for (rv, bv) in ri.iter_mut().zip(&b[i]) {
                *rv = bv - *rv;
            }
        }
        let rel = |r: &[f64], i: usize| {
            if bnorm[i] > 0.0 {
                norm(&r[i * n..(i + 1) * n]) / bnorm[i]
            } else {
                norm(&r[i * n..(i + 1) * n])
            }
        };
        let mut active: Vec<bool> = (0..k).map(|i| rel(&r, i) > rtol).collect();
        let mut rz = vec![0.0; k];
        let mut iterations = 0;
        let result = (|| {
            let precondition = |this: &mut Self, r: &[f64], z: &mut [f64]| {
                z.copy_from_slice(r);
                if cholesky {
                    this.substitute(n, k, z)
                } else {
                    for i in 0..k {
                        for (zv, d) in z[i * n..(i + 1) * n].iter_mut().zip(&inv_diag) {
                            *zv *= d;
                        }
                    }
                    Ok(())
                }
            };
            if active.iter().any(|&a| a) {
                precondition(self, &r, &mut z)?;
                p.copy_from_slice(&z);
                for i in 0..k {
                    rz[i] = dot(&r[i * n..(i + 1) * n], &z[i * n..(i + 1) * n]);
                }
            }
            while active.iter().any(|&a| a) && iterations < max_iterations {
                iterations += 1;
                for i in 0..k {
                    if !active[i] {
                        continue;
                    }
                    let s = i * n..(i + 1) * n;
                    sys.matvec(&p[s.clone()], &mut q[s.clone()]);
                    let pq = dot(&p[s.clone()], &q[s.clone()]);
                    if !(pq > 0.0) {
                        // breakdown (the matrix is not positive definite, or p = 0)
                        active[i] = false;
                        continue;
                    }
                    let a = rz[i] / pq;
                    for ((xv, pv), (rv, qv)) in x[i]
                        .iter_mut()
                        .zip(&p[s.clone()])
                        .zip(r[s.clone()].iter_mut().zip(&q[s.clone()]))
                    {
                        *xv += a * pv;
                        *rv -= a * qv;
                    }
                    if rel(&r, i) <= rtol {
                        active[i] = false;
                    }
                }
                if !active.iter().any(|&a| a) {
                    break;
                }
                precondition(self, &r, &mut z)?;
                for i in 0..k {
                    if !active[i] {
                        continue;
                    }
                    let s = i * n..(i + 1) * n;
                    let rz_new = dot(&r[s.clone()], &z[s.clone()]);
                    let beta = rz_new / rz[i];
                    rz[i] = rz_new;
                    for (pv, zv) in p[s.clone()].iter_mut().zip(&z[s]) {
                        *pv = zv + beta * *pv;
                    }
                }
            }
            Ok::<(), PhaseFieldError>(())
        })();
        // the true residual decides (the recurrence drifts a little)
        let mut worst: f64 = 0.0;
        for i in 0..k {
            let ri = &mut r[i * n..(i + 1) * n];
            sys.matvec(&x[i], ri);
            for (rv, bv) in ri.iter_mut().zip(&b[i]) {
                *rv = bv - *rv;
            }
            worst = worst.max(rel(&r, i));
        }
        self.r = r;
        self.z = z;
        self.p = p;
        self.q = q;
        result?;
        Ok((iterations, worst))
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}
