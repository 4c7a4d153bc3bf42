//! Preconditioned conjugate gradients on a [`GramSystem`], several right-hand sides in
//! lockstep, warm-started from the current iterate: Jacobi, IC(0), IC(0) with Eisenstat's
//! trick, or a (stale) sparse Cholesky factor as the preconditioner.
//!
//! Every variant starts from the given `x`, so each iterate lowers the quadratic
//! `½ xᵀAx − bᵀx` it minimises: a CG stopped early never raises the energy it descends.
//!
//! # Stopping rule
//! An iteration stops when `rᵀM⁻¹r ≤ rtol² · bᵀM⁻¹b` for every right-hand side — the residual
//! in the norm of the preconditioner `M`, which conjugate gradients compute anyway. This is
//! *not* `‖b − Ax‖₂ ≤ rtol‖b‖₂`: the two differ by at most the condition number of `M`.
//! After the iteration the true relative residual `max ‖b − Ax‖₂ / ‖b‖₂` is measured (one
//! product with `A`) and reported in [`SolveStats::relative_residual`].
//!
//! References: M. R. Hestenes, E. Stiefel, "Methods of conjugate gradients for solving linear
//! systems" (1952); J. A. Meijerink, H. A. van der Vorst (1977) for IC(0); S. C. Eisenstat,
//! "Efficient implementation of a class of preconditioned conjugate gradient methods" (1981).

use super::gram::GramSystem;
use super::ic0::Ic0;
use super::{SolveStats, SpdSolver, SystemSolver};
use crate::{DecError, par};
use faer::MatMut;

/// Rows per thread below which the iteration does not split: smaller blocks cost more in
/// synchronisation than they gain.
const GRAIN: usize = 8192;

/// The preconditioner of [`Pcg`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Preconditioner {
    /// The inverse diagonal.
    Jacobi,
    /// The incomplete Cholesky factorisation IC(0) in the pattern of the matrix, refactored
    /// at every [`refactor`](SystemSolver::refactor) (`O(nnz)`); Jacobi for a matrix whose
    /// IC(0) breaks down (a pivot ≤ 0), recorded in
    /// [`SolveStats::preconditioner_fallback`]. With no fill interactions (5-point stencils
    /// on pixel grids) the iteration uses Eisenstat's trick: no product with `A` per step.
    #[default]
    IncompleteCholesky,
}

/// Conjugate gradients with a cheap preconditioner: a [`SystemSolver`] that keeps its
/// preconditioner and scratch between solves (see the [module documentation](self) for the
/// stopping rule).
#[derive(Default)]
pub struct Pcg {
    rtol: f64,
    max_iterations: usize,
    preconditioner: Preconditioner,
    ic0: Option<Ic0>,
    /// Whether the last IC(0) factorisation succeeded.
    ic0_ok: bool,
    inv_diag: Vec<f64>,
    work: Work,
    col: Vec<f64>,
    /// Rows per block of the block-Jacobi IC(0), at least ([`GRAIN`]; tests lower it).
    grain: usize,
}

impl std::fmt::Debug for Pcg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pcg")
            .field("rtol", &self.rtol)
            .field("max_iterations", &self.max_iterations)
            .field("preconditioner", &self.preconditioner)
            .field("ic0_ok", &self.ic0_ok)
            .finish()
    }
}

impl Pcg {
    /// Conjugate gradients stopping at `rᵀM⁻¹r ≤ rtol² bᵀM⁻¹b` or after `max_iterations`.
    pub fn new(rtol: f64, max_iterations: usize, preconditioner: Preconditioner) -> Self {
        Pcg {
            rtol,
            max_iterations,
            preconditioner,
            grain: GRAIN,
            ..Default::default()
        }
    }

    /// The relative tolerance.
    pub fn rtol(&self) -> f64 {
        self.rtol
    }

    /// Conjugate gradients preconditioned by `factor`, a Cholesky factorisation of an
    /// earlier matrix of the same pattern (a stale factor: exact for the matrix it was made
    /// for, a good preconditioner for nearby ones). The tolerance and iteration cap are this
    /// solver's; `converged` in the result tells whether they sufficed.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] for right-hand sides of the wrong size; the factor's
    /// errors.
    pub fn solve_preconditioned_by(
        &mut self,
        a: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
        factor: &mut SpdSolver,
    ) -> Result<SolveStats, DecError> {
        self.run(a, b, x, Kind::Cholesky, Some(factor))
    }

    fn run(
        &mut self,
        sys: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
        kind: Kind,
        mut chol: Option<&mut SpdSolver>,
    ) -> Result<SolveStats, DecError> {
        check_rhs(sys.n(), b, x)?;
        let mut stats = SolveStats {
            preconditioner_fallback: self.preconditioner == Preconditioner::IncompleteCholesky
                && matches!(kind, Kind::Jacobi),
            converged: true,
            ..SolveStats::default()
        };
        let mut start = 0;
        while start < b.len() {
            let k = (b.len() - start).min(3);
            let (bg, xg) = (&b[start..start + k], &mut x[start..start + k]);
            let pre = match kind {
                Kind::Jacobi => Precond::Jacobi(&self.inv_diag),
                Kind::Ic0 => Precond::Ic0(self.ic0.as_ref().expect("factorised"), &mut self.col),
                Kind::Cholesky => {
                    Precond::Cholesky(chol.as_deref_mut().expect("a factor"), &mut self.col)
                }
            };
            let eisenstat =
                matches!(kind, Kind::Ic0) && self.ic0.as_ref().is_some_and(Ic0::no_fill);
            let (rtol, cap, w) = (self.rtol, self.max_iterations, &mut self.work);
            let (it, ok) = if eisenstat {
                let f = self.ic0.as_ref().expect("factorised");
                match k {
                    1 => cg_eisenstat::<1>(sys, f, bg, xg, rtol, cap, w),
                    2 => cg_eisenstat::<2>(sys, f, bg, xg, rtol, cap, w),
                    _ => cg_eisenstat::<3>(sys, f, bg, xg, rtol, cap, w),
                }
            } else {
                match k {
                    1 => cg::<1>(sys, bg, xg, rtol, cap, pre, w)?,
                    2 => cg::<2>(sys, bg, xg, rtol, cap, pre, w)?,
                    _ => cg::<3>(sys, bg, xg, rtol, cap, pre, w)?,
                }
            };
            stats.iterations = stats.iterations.max(it);
            stats.converged &= ok;
            start += k;
        }
        stats.relative_residual = Some(true_residual(sys, b, x, &mut self.work.r));
        Ok(stats)
    }
}

impl SystemSolver for Pcg {
    fn refactor(&mut self, a: &GramSystem) -> Result<(), DecError> {
        let d = a.diagonal();
        if let Some(index) = d.iter().position(|v| !v.is_finite()) {
            return Err(DecError::NonFinite {
                what: "matrix diagonal",
                index,
            });
        }
        self.ic0_ok = false;
        if self.preconditioner == Preconditioner::IncompleteCholesky {
            let f = self
                .ic0
                .get_or_insert_with(|| Ic0::new(a, par::parts(a.n(), self.grain)));
            self.ic0_ok = f.factor(a);
        }
        self.inv_diag.clear();
        self.inv_diag
            .extend(d.iter().map(|&d| if d > 0.0 { 1.0 / d } else { 1.0 }));
        Ok(())
    }

    fn solve(
        &mut self,
        a: &GramSystem,
        b: &[Vec<f64>],
        x: &mut [Vec<f64>],
    ) -> Result<SolveStats, DecError> {
        if self.inv_diag.len() != a.n() {
            self.refactor(a)?;
        }
        let kind = if self.ic0_ok { Kind::Ic0 } else { Kind::Jacobi };
        self.run(a, b, x, kind, None)
    }
}

/// Checks that every right-hand side and iterate has `n` values and as many of each.
pub(super) fn check_rhs(n: usize, b: &[Vec<f64>], x: &[Vec<f64>]) -> Result<(), DecError> {
    if b.len() != x.len() {
        return Err(DecError::LengthMismatch {
            what: "solutions (one per right-hand side)",
            expected: b.len(),
            got: x.len(),
        });
    }
    for (what, v) in [("right-hand side", b), ("initial guess", x)] {
        if let Some(c) = v.iter().find(|c| c.len() != n) {
            return Err(DecError::LengthMismatch {
                what,
                expected: n,
                got: c.len(),
            });
        }
        for c in v {
            if let Some(index) = c.iter().position(|v| !v.is_finite()) {
                return Err(DecError::NonFinite { what, index });
            }
        }
    }
    Ok(())
}

/// `max ‖bᵢ − A xᵢ‖₂ / ‖bᵢ‖₂` (`‖bᵢ − A xᵢ‖₂` where `bᵢ = 0`); `y` is scratch.
pub(super) fn true_residual(
    sys: &GramSystem,
    b: &[Vec<f64>],
    x: &[Vec<f64>],
    y: &mut Vec<f64>,
) -> f64 {
    y.resize(sys.n(), 0.0);
    let mut worst = 0.0f64;
    for (bi, xi) in b.iter().zip(x) {
        sys.matvec(xi, y);
        let (mut rr, mut bb) = (0.0, 0.0);
        for (&yv, &bv) in y.iter().zip(bi) {
            rr += (bv - yv) * (bv - yv);
            bb += bv * bv;
        }
        let rel = if bb > 0.0 {
            (rr / bb).sqrt()
        } else {
            rr.sqrt()
        };
        worst = worst.max(rel);
    }
    worst
}

/// The preconditioner of one CG solve.
enum Precond<'a> {
    Jacobi(&'a [f64]),
    Ic0(&'a Ic0, &'a mut Vec<f64>),
    Cholesky(&'a mut SpdSolver, &'a mut Vec<f64>),
}

impl Precond<'_> {
    /// `z = M⁻¹ r`; returns `rᵀz` per channel.
    fn apply<const K: usize>(
        &mut self,
        r: &[f64],
        z: &mut [f64],
        n: usize,
    ) -> Result<[f64; K], DecError> {
        let mut rz = [0.0; K];
        match self {
            Precond::Jacobi(d) => {
                for ((zc, rc), &di) in z.chunks_exact_mut(K).zip(r.chunks_exact(K)).zip(d.iter()) {
                    for c in 0..K {
                        zc[c] = rc[c] * di;
                        rz[c] += rc[c] * zc[c];
                    }
                }
            }
            Precond::Ic0(f, y) => {
                rz = f.apply::<K>(r, z, y);
            }
            Precond::Cholesky(s, buf) => {
                buf.resize(n * K, 0.0);
                for i in 0..n {
                    for c in 0..K {
                        buf[c * n + i] = r[i * K + c];
                    }
                }
                s.solve_many(MatMut::from_column_major_slice_mut(buf, n, K))?;
                for i in 0..n {
                    for c in 0..K {
                        z[i * K + c] = buf[c * n + i];
                        rz[c] += r[i * K + c] * z[i * K + c];
                    }
                }
            }
        }
        Ok(rz)
    }
}

#[derive(Clone, Copy)]
enum Kind {
    Jacobi,
    Ic0,
    Cholesky,
}

#[derive(Default)]
struct Work {
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
}

/// Preconditioned conjugate gradients on `K` systems with one matrix, interleaved and in
/// lockstep (a channel that has converged stops moving); `x` holds the warm start and
/// receives the result. Converged when `rᵀM⁻¹r ≤ rtol² bᵀM⁻¹b` (the preconditioned residual
/// norm, the one conjugate gradients compute anyway). Returns the iterations and the largest
/// final relative residual in that norm.
fn cg<const K: usize>(
    sys: &GramSystem,
    b: &[Vec<f64>],
    x: &mut [Vec<f64>],
    rtol: f64,
    max_iterations: usize,
    mut pre: Precond<'_>,
    w: &mut Work,
) -> Result<(usize, bool), DecError> {
    let n = sys.n();
    for v in [&mut w.x, &mut w.b, &mut w.r, &mut w.z, &mut w.p, &mut w.q] {
        // every entry is written before it is read
        v.resize(n * K, 0.0);
    }
    let blocks = par::chunks(n, par::parts(n, GRAIN));
    interleave::<K>(x, &mut w.x);
    interleave::<K>(b, &mut w.b);
    let bmb = pre.apply::<K>(&w.b, &mut w.z, n)?;
    let mut scratch = [0.0; K];
    sys.matvec_dot::<K>(&w.x, &mut w.r, &mut scratch);
    for (rc, bc) in w.r.chunks_exact_mut(K).zip(w.b.chunks_exact(K)) {
        for c in 0..K {
            rc[c] = bc[c] - rc[c];
        }
    }
    let target: [f64; K] = std::array::from_fn(|c| rtol * rtol * bmb[c]);
    let mut rz = pre.apply::<K>(&w.r, &mut w.z, n)?;
    let mut active: [bool; K] = std::array::from_fn(|c| rz[c] > target[c]);
    let mut iterations = 0;
    if active.iter().any(|&a| a) {
        w.p.copy_from_slice(&w.z);
        let mut pq = [0.0; K];
        while iterations < max_iterations {
            iterations += 1;
            sys.matvec_dot::<K>(&w.p, &mut w.q, &mut pq);
            let step: [f64; K] = std::array::from_fn(|c| {
                if active[c] && pq[c] > 0.0 {
                    rz[c] / pq[c]
                } else {
                    0.0
                }
            });
            let (p, q) = (&w.p, &w.q);
            par::for_blocks(&blocks, K, [&mut w.x, &mut w.r], |_, rows, [x, r]| {
                let (p, q) = (
                    &p[rows.start * K..rows.end * K],
                    &q[rows.start * K..rows.end * K],
                );
                for (((xc, pc), rc), qc) in x
                    .chunks_exact_mut(K)
                    .zip(p.chunks_exact(K))
                    .zip(r.chunks_exact_mut(K))
                    .zip(q.chunks_exact(K))
                {
                    for c in 0..K {
                        xc[c] += step[c] * pc[c];
                        rc[c] -= step[c] * qc[c];
                    }
                }
            });
            let rz_new = pre.apply::<K>(&w.r, &mut w.z, n)?;
            for c in 0..K {
                if !(pq[c] > 0.0) || rz_new[c] <= target[c] {
                    active[c] = false;
                }
            }
            let beta: [f64; K] = std::array::from_fn(|c| {
                if active[c] && rz[c] > 0.0 {
                    rz_new[c] / rz[c]
                } else {
                    0.0
                }
            });
            for c in 0..K {
                if step[c] != 0.0 {
                    rz[c] = rz_new[c];
                }
            }
            if !active.iter().any(|&a| a) {
                break;
            }
            let on: [f64; K] = std::array::from_fn(|c| if active[c] { 1.0 } else { 0.0 });
            let z = &w.z;
            par::for_blocks(&blocks, K, [&mut w.p], |_, rows, [p]| {
                for (pc, zc) in p
                    .chunks_exact_mut(K)
                    .zip(z[rows.start * K..rows.end * K].chunks_exact(K))
                {
                    for c in 0..K {
                        pc[c] = on[c] * zc[c] + beta[c] * pc[c];
                    }
                }
            });
        }
    }
    deinterleave::<K>(&w.x, x);
    Ok((iterations, relative(&rz, &bmb) <= rtol))
}

/// The largest `√(ρ / ρ_b)` over the channels (`√ρ` where `ρ_b = 0`).
fn relative<const K: usize>(rho: &[f64; K], rho_b: &[f64; K]) -> f64 {
    (0..K)
        .map(|c| {
            if rho_b[c] > 0.0 {
                (rho[c].max(0.0) / rho_b[c]).sqrt()
            } else {
                rho[c].max(0.0).sqrt()
            }
        })
        .fold(0.0, f64::max)
}

fn interleave<const K: usize>(cols: &[Vec<f64>], out: &mut [f64]) {
    for (c, col) in cols.iter().enumerate() {
        for (o, &v) in out.chunks_exact_mut(K).zip(col) {
            o[c] = v;
        }
    }
}

fn deinterleave<const K: usize>(v: &[f64], cols: &mut [Vec<f64>]) {
    for (c, col) in cols.iter_mut().enumerate() {
        for (o, vc) in col.iter_mut().zip(v.chunks_exact(K)) {
            *o = vc[c];
        }
    }
}

/// Conjugate gradients preconditioned by IC(0) without fill (`M = P D⁻¹ Pᵀ`, P = D + the
/// strict lower triangle of A) with Eisenstat's trick: since `A = P + Pᵀ − (2D − diag A)`,
/// the preconditioned operator `P⁻¹ A P⁻ᵀ` applies with one backward and one forward
/// substitution and no product with A. Iterates on `ŷ = Pᵀ x`; the same iterates and
/// stopping rule as [`cg`] with IC(0), in exact arithmetic.
fn cg_eisenstat<const K: usize>(
    sys: &GramSystem,
    f: &Ic0,
    b: &[Vec<f64>],
    x: &mut [Vec<f64>],
    rtol: f64,
    max_iterations: usize,
    w: &mut Work,
) -> (usize, bool) {
    let n = sys.n();
    for v in [&mut w.x, &mut w.b, &mut w.r, &mut w.z, &mut w.p, &mut w.q] {
        v.resize(n * K, 0.0);
    }
    let (_, a) = sys.ell();
    let kdiag: Vec<f64> = sys
        .diag_positions()
        .iter()
        .zip(&f.d)
        .map(|(&p, &d)| 2.0 * d - a[p as usize])
        .collect();
    interleave::<K>(x, &mut w.x);
    interleave::<K>(b, &mut w.b);
    // ρ_b = bᵀM⁻¹b = (L⁻¹b)ᵀ D⁻¹ (L⁻¹b)
    let rho_b = f.forward_unit::<K>(&w.b, &mut w.z);
    // r₀ = b − A x₀; z̃ = L⁻¹ r₀, r̃ = D⁻¹ z̃, ρ = r̃ᵀ z̃
    let mut scratch = [0.0; K];
    sys.matvec_dot::<K>(&w.x, &mut w.r, &mut scratch);
    for (rc, bc) in w.r.chunks_exact_mut(K).zip(w.b.chunks_exact(K)) {
        for c in 0..K {
            rc[c] = bc[c] - rc[c];
        }
    }
    let mut rho = f.forward_unit::<K>(&w.r, &mut w.q); // z̃ = L⁻¹ r₀
    for ((rc, zc), &di) in
        w.r.chunks_exact_mut(K)
            .zip(w.q.chunks_exact(K))
            .zip(&f.inv_d)
    {
        for c in 0..K {
            rc[c] = zc[c] * di; // r̃ = D⁻¹ z̃
        }
    }
    // ŷ₀ = Pᵀ x₀ = D Lᵀ x₀, in w.b (b is no longer needed)
    f.dlt_mul::<K>(&w.x, &mut w.b);
    let target: [f64; K] = std::array::from_fn(|c| rtol * rtol * rho_b[c]);
    let mut active: [bool; K] = std::array::from_fn(|c| rho[c] > target[c]);
    let mut iterations = 0;
    let moved = active.iter().any(|&a| a);
    // the first direction is p̃ = D r̃ (= z̃): β = 0
    let mut on = [1.0; K];
    let mut beta = [0.0; K];
    while active.iter().any(|&a| a) && iterations < max_iterations {
        iterations += 1;
        // p̃ ← on·D r̃ + β p̃, then q̃ = P⁻¹ A P⁻ᵀ p̃ (z holds the backward substitution; x
        // is free until the end and holds the forward one)
        let pq = f.eisenstat_apply::<K>(
            &mut w.p, &w.r, on, beta, &kdiag, &mut w.z, &mut w.x, &mut w.q,
        );
        let step: [f64; K] = std::array::from_fn(|c| {
            if active[c] && pq[c] > 0.0 {
                rho[c] / pq[c]
            } else {
                0.0
            }
        });
        let (p, q) = (&w.p, &w.q);
        let parts = par::for_blocks(f.blocks(), K, [&mut w.b, &mut w.r], |_, rows, [y, r]| {
            let mut rho_new = [0.0; K];
            let (p, q) = (
                &p[rows.start * K..rows.end * K],
                &q[rows.start * K..rows.end * K],
            );
            for ((((yc, pc), rc), qc), &dk) in y
                .chunks_exact_mut(K)
                .zip(p.chunks_exact(K))
                .zip(r.chunks_exact_mut(K))
                .zip(q.chunks_exact(K))
                .zip(&f.d[rows])
            {
                for c in 0..K {
                    yc[c] += step[c] * pc[c];
                    let r = rc[c] - step[c] * qc[c];
                    rc[c] = r;
                    rho_new[c] += r * r * dk;
                }
            }
            rho_new
        });
        let rho_new = super::ic0::sum(&parts);
        for c in 0..K {
            if !(pq[c] > 0.0) || rho_new[c] <= target[c] {
                active[c] = false;
            }
        }
        beta = std::array::from_fn(|c| {
            if active[c] && rho[c] > 0.0 {
                rho_new[c] / rho[c]
            } else {
                0.0
            }
        });
        on = std::array::from_fn(|c| if active[c] { 1.0 } else { 0.0 });
        for c in 0..K {
            if step[c] != 0.0 {
                rho[c] = rho_new[c];
            }
        }
    }
    if moved {
        // x = P⁻ᵀ ŷ = L⁻ᵀ D⁻¹ ŷ
        f.backward_scaled::<K>(&w.b, &mut w.x);
        deinterleave::<K>(&w.x, x);
    }
    (iterations, relative(&rho, &rho_b) <= rtol)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::test_util::{from_triplets, grid, rhs};

    /// `‖b − A x‖₂ / ‖b‖₂` by a product over the compressed columns (independent of the
    /// fixed-width layout the solvers use).
    fn residual(a: &faer::sparse::SparseColMat<usize, f64>, x: &[f64], b: &[f64]) -> f64 {
        let y = crate::solve::test_util::matvec(a, x);
        let r: f64 = y.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum();
        (r / b.iter().map(|v| v * v).sum::<f64>()).sqrt()
    }

    #[test]
    fn every_preconditioner_matches_cholesky() {
        // a 5-point grid (IC(0) without fill: Eisenstat's trick) and a 9-point one (fill)
        let five = grid(23, 4.2);
        let mut t = Vec::new();
        let m = 15;
        for i in 0..m {
            for j in 0..m {
                let a = i * m + j;
                t.push((a, a, 9.0));
                for (di, dj) in [(1usize, 0usize), (0, 1), (1, 1), (1, usize::MAX)] {
                    let (p, q) = (i + di, j.wrapping_add(dj));
                    if p < m && q < m {
                        let b = p * m + q;
                        t.extend([(a, b, -1.0), (b, a, -1.0)]);
                    }
                }
            }
        }
        let nine = from_triplets(m * m, &t);
        for a in [five, nine] {
            let n = a.nrows();
            let sys = GramSystem::from_sparse(&a).unwrap();
            let b: Vec<Vec<f64>> = (0..3).map(|c| rhs(n, 7 + c as u64)).collect();
            let mut exact = vec![vec![0.0; n]; 3];
            let mut chol = SpdSolver::new(&a).unwrap();
            let s = SystemSolver::solve(&mut chol, &sys, &b, &mut exact).unwrap();
            assert!(s.relative_residual.unwrap() < 1e-12);
            for p in [Preconditioner::Jacobi, Preconditioner::IncompleteCholesky] {
                for k in 1..=3 {
                    let mut cg = Pcg::new(1e-10, 1000, p);
                    cg.refactor(&sys).unwrap();
                    let mut x = vec![vec![0.0; n]; k];
                    let s = cg.solve(&sys, &b[..k], &mut x).unwrap();
                    assert!(s.converged && !s.preconditioner_fallback);
                    assert!(s.iterations > 0);
                    let worst = (0..k)
                        .map(|c| residual(&a, &x[c], &b[c]))
                        .fold(0.0, f64::max);
                    // the reported residual is the true one
                    let rep = s.relative_residual.unwrap();
                    assert!((rep - worst).abs() <= 1e-12 + 1e-6 * worst, "{rep} {worst}");
                    assert!(worst < 1e-8, "{p:?} k={k}: {worst:e}");
                    for c in 0..k {
                        let e = x[c]
                            .iter()
                            .zip(&exact[c])
                            .map(|(u, v)| (u - v).abs())
                            .fold(0.0, f64::max);
                        assert!(e < 1e-7, "{p:?}: {e:e}");
                    }
                    // warm start at the solution: no iteration
                    let s = cg.solve(&sys, &b[..k], &mut x).unwrap();
                    assert_eq!(s.iterations, 0);
                }
            }
            // the stale-factor variant: exact factor, one iteration or none
            let mut cg = Pcg::new(1e-10, 10, Preconditioner::Jacobi);
            let mut x = vec![vec![0.0; n]; 2];
            let s = cg
                .solve_preconditioned_by(&sys, &b[..2], &mut x, &mut chol)
                .unwrap();
            assert!(s.converged && s.iterations <= 2);
            assert!(s.relative_residual.unwrap() < 1e-10);
        }
    }

    /// The iterates of `Pcg` on `sys` from zero (3 right-hand sides), `grain` rows per block.
    fn iterate(sys: &GramSystem, p: Preconditioner, grain: usize) -> (Vec<Vec<f64>>, SolveStats) {
        let n = sys.n();
        let b: Vec<Vec<f64>> = (0..3).map(|c| rhs(n, 40 + c as u64)).collect();
        let mut cg = Pcg::new(1e-9, 2000, p);
        cg.grain = grain;
        cg.refactor(sys).unwrap();
        let mut x = vec![vec![0.0; n]; 3];
        let s = cg.solve(sys, &b, &mut x).unwrap();
        assert!(s.converged);
        (x, s)
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn parallel_iterations_agree_with_the_sequential_ones() {
        let pool = |k| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .unwrap()
        };
        let five = GramSystem::from_sparse(&grid(150, 4.01)).unwrap();
        for p in [Preconditioner::IncompleteCholesky, Preconditioner::Jacobi] {
            // one thread: one block, the sequential code
            let (x1, s1) = pool(1).install(|| iterate(&five, p, 64));
            for threads in [2, 3] {
                let (x2, s2) = pool(threads).install(|| iterate(&five, p, 64));
                // reproducible bit for bit with a fixed thread count
                let (x3, _) = pool(threads).install(|| iterate(&five, p, 64));
                assert_eq!(x2, x3);
                // the block-Jacobi IC(0) needs a few more iterations, not many
                assert!(
                    s2.iterations <= s1.iterations + s1.iterations / 4 + 2,
                    "{s1:?} {s2:?}"
                );
                assert!(s2.relative_residual.unwrap() < 1e-7);
                for c in 0..3 {
                    let scale = x1[c].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let e = x1[c]
                        .iter()
                        .zip(&x2[c])
                        .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
                    assert!(e <= 1e-6 * scale, "{p:?} {threads}: {e:e}");
                }
            }
        }
    }

    #[test]
    fn block_jacobi_ic0_solves_with_and_without_fill() {
        // several blocks on one thread (the blocks, not the threads, change the method)
        let five = GramSystem::from_sparse(&grid(40, 4.3)).unwrap();
        let (x1, s1) = iterate(&five, Preconditioner::IncompleteCholesky, 1 << 20);
        let ic0 = Ic0::new(&five, 5);
        assert_eq!(ic0.blocks().len(), 5);
        assert!(ic0.no_fill());
        let n = five.n();
        let b: Vec<Vec<f64>> = (0..3).map(|c| rhs(n, 40 + c as u64)).collect();
        for parts in [2, 5] {
            let mut cg = Pcg::new(1e-9, 2000, Preconditioner::IncompleteCholesky);
            cg.ic0 = Some(Ic0::new(&five, parts));
            cg.refactor(&five).unwrap();
            let mut x = vec![vec![0.0; n]; 3];
            let s = cg.solve(&five, &b, &mut x).unwrap();
            assert!(s.converged && s.relative_residual.unwrap() < 1e-7);
            assert!(s.iterations >= s1.iterations);
            for c in 0..3 {
                let e = x[c]
                    .iter()
                    .zip(&x1[c])
                    .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
                assert!(e < 1e-6, "{parts}: {e:e}");
            }
        }
    }

    #[test]
    fn ic0_breakdown_falls_back_to_jacobi_and_says_so() {
        // Kershaw's matrix: symmetric positive definite, but IC(0) meets a negative pivot
        // (D. S. Kershaw, "The incomplete Cholesky–conjugate gradient method", 1978).
        let a = from_triplets(
            4,
            &[
                (0, 0, 3.0),
                (0, 1, -2.0),
                (0, 3, 2.0),
                (1, 0, -2.0),
                (1, 1, 3.0),
                (1, 2, -2.0),
                (2, 1, -2.0),
                (2, 2, 3.0),
                (2, 3, -2.0),
                (3, 0, 2.0),
                (3, 2, -2.0),
                (3, 3, 3.0),
            ],
        );
        assert!(SpdSolver::new(&a).is_ok(), "Kershaw's matrix is SPD");
        let sys = GramSystem::from_sparse(&a).unwrap();
        let b = vec![vec![1.0, -2.0, 0.5, 4.0]];
        let mut x = vec![vec![0.0; 4]];
        let mut cg = Pcg::new(1e-12, 100, Preconditioner::IncompleteCholesky);
        cg.refactor(&sys).unwrap();
        let s = cg.solve(&sys, &b, &mut x).unwrap();
        assert!(s.preconditioner_fallback && s.converged);
        assert!(residual(&a, &x[0], &b[0]) < 1e-10);
        // Jacobi by request is no fallback
        let mut cg = Pcg::new(1e-12, 100, Preconditioner::Jacobi);
        let mut x = vec![vec![0.0; 4]];
        assert!(!cg.solve(&sys, &b, &mut x).unwrap().preconditioner_fallback);
    }

    #[test]
    fn not_converging_is_reported_and_bad_input_is_an_error() {
        let a = grid(20, 4.0);
        let sys = GramSystem::from_sparse(&a).unwrap();
        let b = vec![rhs(400, 3)];
        let mut cg = Pcg::new(1e-14, 2, Preconditioner::Jacobi);
        let mut x = vec![vec![0.0; 400]];
        let s = cg.solve(&sys, &b, &mut x).unwrap();
        assert!(!s.converged && s.iterations == 2);
        assert!(s.relative_residual.unwrap() > 1e-6);
        let mut short = vec![vec![0.0; 399]];
        assert!(matches!(
            cg.solve(&sys, &b, &mut short),
            Err(DecError::LengthMismatch {
                expected: 400,
                got: 399,
                ..
            })
        ));
        let mut nan = vec![vec![f64::NAN; 400]];
        assert!(matches!(
            cg.solve(&sys, &b, &mut nan),
            Err(DecError::NonFinite { index: 0, .. })
        ));
        assert!(cg.solve(&sys, &b, &mut []).is_err());
    }
}
