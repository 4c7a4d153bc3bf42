//! The metric of the flow at conformal factors u: face lengths, angle sums, the energy and its
//! gradient, and the per-face Jacobian of the angles (the Hessian's blocks).

use super::Scheme;
use super::geometry::lobachevsky;
use super::ptolemy::Triangulation;
use std::f64::consts::PI;
use stokes_dec::triangle::angles_and_cotangents;

/// The metric of the flow: a triangulation with base lengths and the scheme's parameters.
pub(super) struct Flow {
    pub(super) tri: Triangulation,
    pub(super) scheme: Scheme,
    /// η per edge (circle packings).
    pub(super) eta: Vec<f64>,
    /// Θ̄ per vertex.
    pub(super) theta_target: Vec<f64>,
    pub(super) free: Vec<bool>,
}

/// Angle sums, energy and optionally the per-face Jacobian blocks at some `u`.
pub(super) struct Eval {
    /// Σ of corner angles per vertex.
    pub(super) theta: Vec<f64>,
    /// The closed-form energy (Yamabe) and the sum of the absolute values of its terms.
    pub(super) energy: f64,
    pub(super) energy_scale: f64,
}

pub(super) const FLIP_TOL: f64 = 1e-12;

impl Flow {
    pub(super) fn face_lengths(&self, f: usize, u: &[f64]) -> [f64; 3] {
        let t = &self.tri;
        match self.scheme {
            Scheme::Yamabe => [0, 1, 2].map(|c| (0.5 * t.lambda(3 * f + c, u)).exp()),
            _ => [0, 1, 2].map(|c| {
                let h = 3 * f + c;
                let (ri, rj) = (u[t.vert[h] as usize].exp(), u[t.head(h) as usize].exp());
                let eta = self.eta[t.edge[h] as usize];
                (ri * ri + rj * rj + 2.0 * ri * rj * eta).sqrt()
            }),
        }
    }

    /// Angle sums (and the Yamabe energy) at `u`; `Err(face)` at the first face violating
    /// the triangle inequality.
    pub(super) fn eval(&self, u: &[f64]) -> Result<Eval, (usize, [f64; 3])> {
        let t = &self.tri;
        let mut theta = vec![0.0; t.n_vertices];
        let mut energy = 0.0;
        let mut scale = 0.0;
        for f in 0..t.num_faces() {
            let l = self.face_lengths(f, u);
            let Some((a, _)) = angles_and_cotangents(l) else {
                return Err((f, l));
            };
            for c in 0..3 {
                theta[t.vert[3 * f + c] as usize] += a[(c + 1) % 3];
            }
            if self.scheme == Scheme::Yamabe {
                for c in 0..3 {
                    let lam = t.lambda(3 * f + c, u);
                    let term1 = (a[c] - 0.5 * PI) * lam;
                    let term2 = 2.0 * lobachevsky(a[c]);
                    energy += term1 + term2;
                    scale += term1.abs() + term2.abs();
                }
            }
        }
        if self.scheme == Scheme::Yamabe {
            for (v, &tt) in self.theta_target.iter().enumerate() {
                if self.free[v] {
                    energy += tt * u[v];
                    scale += (tt * u[v]).abs();
                }
            }
        }
        Ok(Eval {
            theta,
            energy,
            energy_scale: scale,
        })
    }

    /// The gradient `K − K̄ = Θ̄ − Θ` at the free vertices (0 at fixed ones).
    pub(super) fn gradient(&self, e: &Eval) -> Vec<f64> {
        (0..self.tri.n_vertices)
            .map(|v| {
                if self.free[v] {
                    self.theta_target[v] - e.theta[v]
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// `J[a][b] = ∂θ_a/∂u_b` of face `f` (corner angles by corner), or `None` if degenerate.
    pub(super) fn face_jacobian(&self, f: usize, u: &[f64]) -> Option<[[f64; 3]; 3]> {
        let l = self.face_lengths(f, u);
        let (a, cot) = angles_and_cotangents(l)?;
        let corner_cot = [cot[1], cot[2], cot[0]];
        let mut j = [[0.0; 3]; 3];
        match self.scheme {
            Scheme::Yamabe => {
                for x in 0..3 {
                    for y in 0..3 {
                        j[x][y] = if x == y {
                            -0.5 * (corner_cot[(x + 1) % 3] + corner_cot[(x + 2) % 3])
                        } else {
                            0.5 * corner_cot[3 - x - y]
                        };
                    }
                }
            }
            _ => {
                // ∂θ_x/∂ℓ_e: e opposite x: ℓ_e/(2A); else −ℓ_opp(x) cos θ_k /(2A), k the corner
                // opposite neither; ∂ℓ_e/∂u_p = (r_p² + r_p r_q η)/ℓ_e at its endpoints p, q
                let corner_angle = [a[1], a[2], a[0]];
                let area = stokes_dec::triangle::area(l)?;
                let t = &self.tri;
                let r: [f64; 3] = [0, 1, 2].map(|c| u[t.vert[3 * f + c] as usize].exp());
                let mut dtdl = [[0.0; 3]; 3]; // [corner][half-edge]
                for x in 0..3 {
                    let opp = (x + 1) % 3; // half-edge opposite corner x
                    for e in 0..3 {
                        dtdl[x][e] = if e == opp {
                            l[opp] / (2.0 * area)
                        } else {
                            // half-edge e is opposite corner (e + 2) % 3 =: y; k = the third
                            let y = (e + 2) % 3;
                            let k = 3 - x - y;
                            -l[opp] * corner_angle[k].cos() / (2.0 * area)
                        };
                    }
                }
                let mut dldu = [[0.0; 3]; 3]; // [half-edge][corner]
                for e in 0..3 {
                    let (p, q) = (e, (e + 1) % 3);
                    let eta = self.eta[t.edge[3 * f + e] as usize];
                    dldu[e][p] = (r[p] * r[p] + r[p] * r[q] * eta) / l[e];
                    dldu[e][q] = (r[q] * r[q] + r[p] * r[q] * eta) / l[e];
                }
                for x in 0..3 {
                    for y in 0..3 {
                        j[x][y] = (0..3).map(|e| dtdl[x][e] * dldu[e][y]).sum();
                    }
                }
            }
        }
        Some(j)
    }
}
