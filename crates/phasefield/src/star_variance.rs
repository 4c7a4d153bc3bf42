//! The orientation-free regularity of an edge field v for AT^{0,1} off cubical grids.
//!
//! On a pixel or voxel grid the v-regularity of AT^{0,1} is the Hodge energy
//! |d₁v|² + |δ₁v|² of v read as a 1-form, which vanishes on the constant v = 1 because the
//! grid's edges are coherently oriented. On a graph, a tetrahedral mesh or any complex whose
//! edges are oriented arbitrarily, the constant 1-form is neither closed nor co-closed, so
//! v, a *function* on edges, needs a regularity that does not see orientations. Here it is
//! the variance of v over the edges of each vertex star:
//!
//! ```text
//! R(v) = Σₚ cₚ Σ_{e ∋ p} ⋆₁(e) (vₑ − v̄ₚ)²,   v̄ₚ = Σ_{e∋p} ⋆₁(e) vₑ / Σ_{e∋p} ⋆₁(e),
//! cₚ = Σ_{e∋p} ⋆₁(e) / ⋆₀(p)
//! ```
//!
//! By the identity W Σₑ wₑ(vₑ − v̄)² = Σ_{e<e'} wₑ wₑ' (vₑ − vₑ')², R is
//! Σₚ ⋆₀(p)⁻¹ Σ_{e<e' at p} ⋆₁(e)⋆₁(e')(vₑ − vₑ')²: the term ⟨δ₁v, δ₁v⟩₀ = Σₚ ⋆₀(p)⁻¹
//! (Σₑ ±⋆₁(e)vₑ)² with the product of two signs replaced by the one that makes constants
//! cost nothing. On a path with unit lengths, oriented along the path, R equals
//! ⟨δ₁v, diag(c)δ₁v⟩₀ with c = 0 on its two ends exactly (tested), and a leaf vertex
//! contributes nothing, as the natural boundary condition wants.
//!
//! R(v) = min_z Σₚ Σ_{e∋p} cₚ⋆₁(e) (vₑ − zₚ)² (the minimiser is zₚ = v̄ₚ), so the v-step
//! minimises a quadratic in (v, z) whose matrix has one row per edge and per vertex and two
//! off-diagonal entries per incidence: it is solved matrix-free by conjugate gradients with
//! the Jacobi preconditioner, to ‖b − Ax‖₂ ≤ rtol‖b‖₂ (the true residual), warm-started from
//! the last (v, z). The dense alternative, R's own matrix, couples every two edges at a
//! vertex (Σₚ deg(p)² entries).

use crate::PhaseFieldError;
use crate::linear::SystemStats;
use std::time::Instant;

/// The star-variance term and its solver state (module documentation).
#[derive(Clone, Debug)]
pub(crate) struct StarVariance {
    n_edges: usize,
    /// Per vertex p, its incidences `ptr[p]..ptr[p+1]` into `edge` and `weight` (cₚ⋆₁(e)).
    ptr: Vec<usize>,
    edge: Vec<u32>,
    weight: Vec<f64>,
    /// Σ_{e∋p} cₚ⋆₁(e) per vertex and Σ_{p∈e} cₚ⋆₁(e) per edge.
    vertex_sum: Vec<f64>,
    edge_sum: Vec<f64>,
    /// The warm start of z.
    z: Vec<f64>,
    rtol: f64,
    max_iterations: usize,
    pub(crate) stats: SystemStats,
}

impl StarVariance {
    /// The term on a complex with `d0` (edges × vertices, from its incidence) and the stars.
    pub(crate) fn new(
        d0: &stokes_dec::Matrix,
        star0: &[f64],
        star1: &[f64],
        rtol: f64,
        max_iterations: usize,
    ) -> Self {
        let (ne, nv) = (star1.len(), star0.len());
        let mut count = vec![0usize; nv + 1];
        let inc: Vec<(usize, usize)> = d0
            .triplets()
            .into_iter()
            .filter(|t| t.2 != 0.0)
            .map(|(e, p, _)| (p, e))
            .collect();
        for &(p, _) in &inc {
            count[p + 1] += 1;
        }
        for p in 0..nv {
            count[p + 1] += count[p];
        }
        let ptr = count.clone();
        let mut fill = count;
        let mut edge = vec![0u32; inc.len()];
        for &(p, e) in &inc {
            edge[fill[p]] = e as u32;
            fill[p] += 1;
        }
        let mut weight = vec![0.0; inc.len()];
        let mut vertex_sum = vec![0.0; nv];
        let mut edge_sum = vec![0.0; ne];
        for p in 0..nv {
            let range = ptr[p]..ptr[p + 1];
            let w: f64 = edge[range.clone()].iter().map(|&e| star1[e as usize]).sum();
            let c = if star0[p] > 0.0 { w / star0[p] } else { 0.0 };
            for q in range {
                let e = edge[q] as usize;
                weight[q] = c * star1[e];
                vertex_sum[p] += weight[q];
                edge_sum[e] += weight[q];
            }
        }
        StarVariance {
            n_edges: ne,
            ptr,
            edge,
            weight,
            vertex_sum,
            edge_sum,
            z: Vec::new(),
            rtol,
            max_iterations,
            stats: SystemStats::default(),
        }
    }

    /// R(v).
    pub(crate) fn energy(&self, v: &[f64]) -> f64 {
        let mut total = 0.0;
        for p in 0..self.vertex_sum.len() {
            if self.vertex_sum[p] <= 0.0 {
                continue;
            }
            let r = self.ptr[p]..self.ptr[p + 1];
            let mean: f64 = r
                .clone()
                .map(|q| self.weight[q] * v[self.edge[q] as usize])
                .sum::<f64>()
                / self.vertex_sum[p];
            total += r
                .map(|q| {
                    let d = v[self.edge[q] as usize] - mean;
                    self.weight[q] * d * d
                })
                .sum::<f64>();
        }
        total
    }

    /// y = A x for x = (v, z): A = [[diag(d + le·Sₑ), −le·C], [−le·Cᵀ, le·S_z]].
    fn apply(&self, d: &[f64], le: f64, x: &[f64], y: &mut [f64]) {
        let ne = self.n_edges;
        for e in 0..ne {
            y[e] = (d[e] + le * self.edge_sum[e]) * x[e];
        }
        for p in 0..self.vertex_sum.len() {
            let zp = x[ne + p];
            let mut acc = le * self.vertex_sum[p] * zp;
            for q in self.ptr[p]..self.ptr[p + 1] {
                let e = self.edge[q] as usize;
                let w = le * self.weight[q];
                acc -= w * x[e];
                y[e] -= w * zp;
            }
            y[ne + p] = if self.vertex_sum[p] > 0.0 { acc } else { zp };
        }
    }

    /// Minimises Σₑ dₑvₑ² − 2Σₑ bₑvₑ + le·R(v) over v (and z): `d` the diagonal of the other
    /// v-terms, `b` their right-hand side, `v` the warm start on entry.
    ///
    /// # Errors
    /// [`PhaseFieldError::NotConverged`] after `max_iterations`.
    pub(crate) fn solve(
        &mut self,
        d: &[f64],
        b: &[f64],
        le: f64,
        v: &mut [f64],
    ) -> Result<(), PhaseFieldError> {
        let t = Instant::now();
        let (ne, nv) = (self.n_edges, self.vertex_sum.len());
        let n = ne + nv;
        if self.z.len() != nv {
            self.z = vec![1.0; nv];
        }
        let mut x: Vec<f64> = v.iter().chain(&self.z).copied().collect();
        let mut rhs = b.to_vec();
        rhs.resize(n, 0.0);
        let inv: Vec<f64> = (0..n)
            .map(|i| {
                let a = if i < ne {
                    d[i] + le * self.edge_sum[i]
                } else if self.vertex_sum[i - ne] > 0.0 {
                    le * self.vertex_sum[i - ne]
                } else {
                    1.0
                };
                1.0 / a
            })
            .collect();
        let mut r = vec![0.0; n];
        self.apply(d, le, &x, &mut r);
        for (ri, bi) in r.iter_mut().zip(&rhs) {
            *ri = bi - *ri;
        }
        let bnorm = rhs
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt()
            .max(f64::MIN_POSITIVE);
        let mut z: Vec<f64> = r.iter().zip(&inv).map(|(a, b)| a * b).collect();
        let mut p = z.clone();
        let mut q = vec![0.0; n];
        let mut rz: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
        let mut it = 0;
        let mut res = r.iter().map(|x| x * x).sum::<f64>().sqrt() / bnorm;
        while res > self.rtol {
            if it == self.max_iterations {
                self.stats.solves += 1;
                self.stats.cg_iterations += it;
                return Err(PhaseFieldError::NotConverged {
                    system: "v",
                    iterations: it,
                    residual: res,
                });
            }
            self.apply(d, le, &p, &mut q);
            let pq: f64 = p.iter().zip(&q).map(|(a, b)| a * b).sum();
            let a = rz / pq;
            for i in 0..n {
                x[i] += a * p[i];
                r[i] -= a * q[i];
                z[i] = r[i] * inv[i];
            }
            let rz_new: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
            it += 1;
            res = r.iter().map(|x| x * x).sum::<f64>().sqrt() / bnorm;
        }
        v.copy_from_slice(&x[..ne]);
        self.z.copy_from_slice(&x[ne..]);
        self.stats.solves += 1;
        self.stats.cg_iterations += it;
        self.stats.solve_seconds += t.elapsed().as_secs_f64();
        Ok(())
    }
}
