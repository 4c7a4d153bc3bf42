//! Hodge-optimised duals: vertex weights of the power dual chosen so that the diagonal Hodge
//! stars are accurate and ⋆₁ is positive (Mullen, Memari, de Goes, Desbrun, "HOT:
//! Hodge-optimized triangulations", ACM SIGGRAPH 2011, with the positions fixed).
//!
//! # The affine map w ↦ ⋆₁(w)
//!
//! On a triangle `t = (i, j, k)` the weighted circumcentre lies at the signed distance
//! `h_ij = |e_ij| cot θ_k / 2 + (cot θ_j (wᵢ − w_k) + cot θ_i (wⱼ − w_k)) / (2|e_ij|)` from the
//! line of `e_ij` (de Goes, Memari, Mullen, Desbrun 2014; see [`Weighted`]), and
//! `⋆₁[e] = Σ_{t ∋ e} h_e(t) / |e|`. Both are affine in the weights, so
//!
//! `⋆₁(w) = ⋆₁(0) + A w`,  `⋆₁(0)[e] = Σₜ ½ cot θ_k(t)` (the cotangent weights),
//!
//! with one row of `A` per edge `e = ij` and, for each triangle `t = (i, j, k)` at it,
//! `A[e, i] += cot θ_j / (2|e|²)`, `A[e, j] += cot θ_i / (2|e|²)`,
//! `A[e, k] −= (cot θ_i + cot θ_j) / (2|e|²)`: at most four non-zeros per row (the edge's ends and
//! its two opposite vertices), each row summing to zero (a constant added to every weight
//! changes nothing). [`star1_affine`] builds it.
//!
//! # The objective
//!
//! With `h̄` the mean edge length, `|M|` the total area, `n₁` the number of edges, `n₀` the
//! number of vertices, [`optimise_weights`] minimises over the weights `w` (positions fixed)
//!
//! `F(w) = (1 / (|M| h̄²)) Σₜ |t| |c_t(w) − b_t|²  +  (λ / n₁) Σₑ max(0, τ − ⋆₁[e](w))  +  (μ / n₀) Σᵢ (wᵢ / h̄²)²`
//!
//! * the first term is HOT's ⋆₂ star energy in its Wasserstein form: the squared 2-Wasserstein
//!   distance `Σₜ ∫ₜ |x − c_t|² dx` between the area measure of each triangle and a point mass
//!   at its dual vertex `c_t` (its weighted circumcentre), less the constant `Σₜ ∫ₜ |x − b_t|²`
//!   (parallel-axis theorem, `b_t` the barycentre), normalised by `|M| h̄²` to be dimensionless
//!   ([`star2_energy`] evaluates `Σₜ |t| |c_t − b_t|²`). HOT's energy alone does not make ⋆₁
//!   positive;
//! * the second is an **exact** (ℓ¹) penalty on the entries of ⋆₁ below the margin `τ`:
//!   `⋆₁(w) ≥ τ` is a *linear* feasibility problem (the map above), the penalty is its phase-one
//!   objective (zero exactly on the feasible set), and for λ above the largest Lagrange
//!   multiplier the minimiser of F is feasible whenever the feasible set is not empty (a
//!   squared penalty would only approach it, and spreads the violation over more edges);
//! * the third, `μ` small, makes `F` strictly convex (the weights are fixed up to one constant
//!   per connected component, which changes no star: the smallest vertex of each component
//!   keeps weight 0).
//!
//! **The circumcircle bound.** Negative entries of ⋆₁ can make the weighted Laplacian
//! `d₀ᵀ⋆₁d₀` indefinite (the cotangent Laplacian never is: it is the P1 stiffness matrix).
//! The part of a triangle in it, `Σ_{edges e of t} (h_e/|e|) (δ_e)(δ_e)ᵀ`, is positive
//! semidefinite exactly when the weighted circumcentre lies in the closed circumcircle
//! (`Σ_{i<j} λᵢλⱼ|e_ij|² ≥ 0`, λ its barycentric coordinates, is minus its power with
//! respect to the circumcircle). So the optimisation runs twice at most: first as stated; if
//! negative entries remain (positivity infeasible, as on tori whose diagonals are all near
//! right angles), again with the convex constraints `|c_t(w) − c_t(0)| ≤ κ R_t` for every
//! triangle (`c_t(0)` the circumcentre, `R_t` the circumradius, κ ≤ 1), which keep `L`
//! semidefinite with the constants as kernel. Either way `L` is semidefinite.
//!
//! **The solver.** The primal log-barrier interior-point method (Boyd and Vandenberghe,
//! "Convex optimization", 2004, §11.3) on the problem with one slack per edge (see
//! [`optimise_weights`]); each Newton system is a sparse vertex system factorised by the
//! crate's Cholesky ([`SpdSolver`]). The Newton steps are capped
//! ([`HotOptions::max_iterations`]); the [`HotReport`] says whether the duality gap reached
//! the tolerance, and counts the negative entries of ⋆₁ before and after.

use crate::DecError;
use crate::dual::{DualStructure, Volumes};
use crate::geometry::Geometry;
use crate::matrix::Matrix;
use crate::solve::SpdSolver;
use crate::weighted::{Corners, Weighted, triangle_corners};
use faer::sparse::{SparseColMat, Triplet};
use stokes_complex::CellShape;

/// ⋆₁ of the weighted (power) dual of a triangle mesh as an affine function of the vertex
/// weights: `⋆₁(w) = base + A w` (see the [module documentation](self) for the entries of `A`).
/// `A` is stored by rows (one per edge), its entries merged and sorted by vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct StarOneAffine {
    base: Vec<f64>,
    row_ptr: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    n_vertices: usize,
}

impl StarOneAffine {
    /// `⋆₁(0)`: the circumcentric ⋆₁ (the cotangent weights ½ Σₜ cot θₜ(e)), by edge.
    pub fn base(&self) -> &[f64] {
        &self.base
    }

    /// The number of edges (rows of `A`).
    pub fn num_edges(&self) -> usize {
        self.base.len()
    }

    /// The number of vertices (columns of `A`).
    pub fn num_vertices(&self) -> usize {
        self.n_vertices
    }

    /// Row `e` of `A`: `(vertex, ∂⋆₁[e]/∂w_vertex)`, at most four entries, by vertex.
    pub fn row(&self, e: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let r = self.row_ptr[e]..self.row_ptr[e + 1];
        self.cols[r.clone()]
            .iter()
            .copied()
            .zip(self.vals[r].iter().copied())
    }

    /// `⋆₁(w) = base + A w`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] unless `w` has one value per vertex.
    pub fn evaluate(&self, w: &[f64]) -> Result<Vec<f64>, DecError> {
        if w.len() != self.n_vertices {
            return Err(DecError::LengthMismatch {
                what: "vertex weights",
                expected: self.n_vertices,
                got: w.len(),
            });
        }
        Ok((0..self.num_edges())
            .map(|e| self.base[e] + self.row(e).map(|(v, a)| a * w[v]).sum::<f64>())
            .collect())
    }

    /// `A` as a sparse matrix (edges × vertices).
    ///
    /// # Errors
    /// [`DecError::LinearAlgebra`] if the sparse matrix cannot be built (out of memory).
    pub fn matrix(&self) -> Result<Matrix, DecError> {
        let mut t = Vec::with_capacity(self.vals.len());
        for e in 0..self.num_edges() {
            t.extend(self.row(e).map(|(v, a)| (e, v, a)));
        }
        Matrix::from_triplets(self.num_edges(), self.n_vertices, &t)
    }
}

fn unsupported(g: &dyn Geometry) -> DecError {
    DecError::Unsupported {
        operator: "Hodge-optimised weights".into(),
        dual: "hot".into(),
        reason: format!(
            "they are computed on triangle surfaces; this complex has dimension {} and {:?} cells",
            g.dim(),
            g.cell_shape()
        ),
    }
}

fn corners(g: &dyn Geometry) -> Result<Vec<Corners>, DecError> {
    if g.dim() != 2 || g.cell_shape() != CellShape::Simplex {
        return Err(unsupported(g));
    }
    triangle_corners(g, "hot")
}

/// The affine map `w ↦ ⋆₁(w)` of the weighted dual of a triangle mesh (intrinsic: from the
/// edge lengths alone).
///
/// # Errors
/// [`DecError::Unsupported`] unless `g` is a triangle surface; [`DecError::InvalidMetric`]
/// naming a triangle whose lengths violate the triangle inequality.
pub fn star1_affine(g: &dyn Geometry) -> Result<StarOneAffine, DecError> {
    affine_from(&corners(g)?, g.num_cells(0), g.num_cells(1))
}

fn affine_from(tris: &[Corners], nv: usize, ne: usize) -> Result<StarOneAffine, DecError> {
    let mut base = vec![0.0; ne];
    let mut trip: Vec<(usize, usize, f64)> = Vec::with_capacity(9 * tris.len());
    for t in tris {
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let e = t.opp[k];
            let s = 1.0 / (2.0 * t.l[k] * t.l[k]);
            base[e] += 0.5 * t.cot[k];
            trip.push((e, t.vtx[i], t.cot[j] * s));
            trip.push((e, t.vtx[j], t.cot[i] * s));
            trip.push((e, t.vtx[k], -(t.cot[i] + t.cot[j]) * s));
        }
    }
    trip.sort_unstable_by_key(|&(e, v, _)| (e, v));
    let mut row_ptr = vec![0usize; ne + 1];
    let (mut cols, mut vals) = (Vec::new(), Vec::new());
    let mut last: Option<(usize, usize)> = None;
    for (e, v, a) in trip {
        if last == Some((e, v)) {
            if let Some(x) = vals.last_mut() {
                *x += a;
            }
        } else {
            cols.push(v);
            vals.push(a);
            row_ptr[e + 1] += 1;
            last = Some((e, v));
        }
    }
    for e in 0..ne {
        row_ptr[e + 1] += row_ptr[e];
    }
    if let Some(i) = vals.iter().position(|x: &f64| !x.is_finite()) {
        return Err(DecError::NonFinite {
            what: "star1 weight derivatives",
            index: i,
        });
    }
    Ok(StarOneAffine {
        base,
        row_ptr,
        cols,
        vals,
        n_vertices: nv,
    })
}

/// The affine map `w ↦ c_t(w) − b_t` of one triangle in local coordinates (corner 0 at the
/// origin, corner 1 on the positive x axis): the weighted circumcentre's barycentric
/// coordinates are `λ_k = h_k |e_k| / (2|t|)` (h_k its signed distance to the edge opposite
/// corner k), so `c − b = Σ_k (λ_k − 1/3) q_k` with `∂λ_k/∂wᵢ = cot θⱼ / (4|t|)`,
/// `∂λ_k/∂wⱼ = cot θᵢ / (4|t|)`, `∂λ_k/∂w_k = −(cot θᵢ + cot θⱼ) / (4|t|)` ((i, j) the other
/// corners in cyclic order).
struct Offset {
    /// `c_t(0) − b_t`.
    at_zero: [f64; 2],
    /// `∂(c_t − b_t)/∂w_corner`, by corner.
    jac: [[f64; 2]; 3],
}

fn offset(t: &Corners) -> Offset {
    let [l0, l1, l2] = t.l;
    let x2 = (l2 * l2 + l1 * l1 - l0 * l0) / (2.0 * l2);
    let q = [[0.0, 0.0], [l2, 0.0], [x2, 2.0 * t.area / l2]];
    let mut at_zero = [0.0; 2];
    let mut jac = [[0.0; 2]; 3];
    let s = 1.0 / (4.0 * t.area);
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let mu0 = t.l[k] * t.l[k] * t.cot[k] * s - 1.0 / 3.0;
        let d = [
            (i, t.cot[j] * s),
            (j, t.cot[i] * s),
            (k, -(t.cot[i] + t.cot[j]) * s),
        ];
        for x in 0..2 {
            at_zero[x] += mu0 * q[k][x];
            for &(c, a) in &d {
                jac[c][x] += a * q[k][x];
            }
        }
    }
    Offset { at_zero, jac }
}

/// HOT's ⋆₂ star energy of the weighted dual of `w`, less its weight-independent part:
/// `Σₜ |t| |c_t(w) − b_t|²` (c_t the weighted circumcentre, b_t the barycentre of triangle t),
/// which equals `Σₜ ∫ₜ |x − c_t|² dx − Σₜ ∫ₜ |x − b_t|² dx` (parallel-axis theorem). In squared
/// length × area units; 0 exactly when every dual vertex is its triangle's barycentre.
///
/// # Errors
/// [`DecError::Unsupported`] unless `g` is a triangle surface; [`DecError::LengthMismatch`]
/// unless `w` has one value per vertex; [`DecError::InvalidMetric`] as [`star1_affine`].
pub fn star2_energy(g: &dyn Geometry, w: &[f64]) -> Result<f64, DecError> {
    let tris = corners(g)?;
    if w.len() != g.num_cells(0) {
        return Err(DecError::LengthMismatch {
            what: "vertex weights",
            expected: g.num_cells(0),
            got: w.len(),
        });
    }
    Ok(tris
        .iter()
        .map(|t| {
            let o = offset(t);
            let mut r = o.at_zero;
            for c in 0..3 {
                for (x, rx) in r.iter_mut().enumerate() {
                    *rx += o.jac[c][x] * w[t.vtx[c]];
                }
            }
            t.area * (r[0] * r[0] + r[1] * r[1])
        })
        .sum())
}

/// The parameters of [`optimise_weights`] (the objective `F` of the [module
/// documentation](self)).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct HotOptions {
    /// The margin τ below which an entry of ⋆₁ is penalised (dimensionless, like ⋆₁ on a
    /// surface). Default 0.01 (an equilateral triangle contributes cot 60° / 2 ≈ 0.29).
    pub margin: f64,
    /// The weight λ of the penalty Σₑ max(0, τ − ⋆₁ₑ) / n₁. Default 10³.
    pub penalty: f64,
    /// The regularisation μ of the weights (in units of h̄²). Default 10⁻⁶.
    pub regularisation: f64,
    /// κ ∈ (0, 1]: every weighted circumcentre is kept strictly within κ R_t of its triangle's
    /// circumcentre (R_t the circumradius), which keeps each triangle's part of the Laplacian
    /// positive semidefinite, and so L. Default 0.9.
    pub circumcircle: f64,
    /// The cap on Newton steps of the interior-point method, all barrier parameters together.
    /// Default 200.
    pub max_iterations: usize,
    /// Converged when the duality gap bound m / t of the barrier method is at most this
    /// fraction of F. Default 10⁻⁶.
    pub tolerance: f64,
}

impl Default for HotOptions {
    fn default() -> Self {
        HotOptions {
            margin: 0.01,
            penalty: 1e3,
            regularisation: 1e-6,
            circumcircle: 0.9,
            max_iterations: 200,
            tolerance: 1e-6,
        }
    }
}

impl HotOptions {
    fn check(&self) -> Result<(), DecError> {
        let bad = |name, value, reason| {
            Err(DecError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        if !(self.margin.is_finite() && self.margin >= 0.0) {
            return bad("margin", self.margin, "must be finite and >= 0");
        }
        if !(self.penalty.is_finite() && self.penalty > 0.0) {
            return bad("penalty", self.penalty, "must be finite and > 0");
        }
        if !(self.regularisation.is_finite() && self.regularisation > 0.0) {
            return bad(
                "regularisation",
                self.regularisation,
                "must be finite and > 0 (it makes the problem strictly convex)",
            );
        }
        if !(self.circumcircle > 0.0 && self.circumcircle <= 1.0) {
            return bad("circumcircle", self.circumcircle, "must be in (0, 1]");
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return bad("tolerance", self.tolerance, "must be finite and > 0");
        }
        Ok(())
    }
}

/// What [`optimise_weights`] computed.
#[derive(Clone, Debug, PartialEq)]
pub struct HotReport {
    /// The optimised weights, one per vertex (power distance `|x − pᵢ|² − wᵢ`, squared length
    /// units).
    pub weights: Vec<f64>,
    /// Whether the duality gap reached [`HotOptions::tolerance`] within the cap.
    pub converged: bool,
    /// The Newton steps taken (both solves together).
    pub iterations: usize,
    /// Whether the second solve, with every weighted circumcentre bounded to κ R_t of its
    /// circumcentre, was needed (the first left negative entries of ⋆₁).
    pub circumcircle_bound: bool,
    /// The negative entries of ⋆₁ at zero weights (the circumcentric dual): those below
    /// −10⁻⁹ max|⋆₁(0)| ([`negative_floor`]), so that the round-off zeros of cocircular
    /// quadrilaterals (cot α + cot β = 0 exactly) do not count.
    pub negative_before: usize,
    /// The negative entries of ⋆₁ at the optimised weights (below the same floor).
    pub negative_after: usize,
    /// The smallest entry of ⋆₁ before and after.
    pub min_star1: [f64; 2],
    /// `Σₜ |t| |c_t − b_t|² / (|M| h̄²)` before and after (the normalised ⋆₂ energy term).
    pub star2_energy: [f64; 2],
    /// The objective F before and after.
    pub objective: [f64; 2],
}

impl HotReport {
    /// The dual structure of these weights, named "hot" (no second optimisation).
    pub fn dual(&self) -> Hot {
        Hot {
            options: HotOptions::default(),
            weights: Some(self.weights.clone()),
        }
    }
}

/// The problem data, in the dimensionless unknowns `u = w / h̄²`.
struct Problem<'a> {
    star1: StarOneAffine,
    tris: &'a [Corners],
    offsets: Vec<Offset>,
    /// h̄², the unit of the weights.
    unit: f64,
    /// 1 / (|M| h̄²).
    energy_scale: f64,
    /// λ / n₁.
    c: f64,
    /// μ / n₀.
    rho: f64,
    margin: f64,
    /// κ² R_t² by triangle: the weighted circumcentre must stay within κ R_t of the
    /// circumcentre (R_t the circumradius).
    /// `None`: no circumcircle bound.
    disk: Option<Vec<f64>>,
}

impl Problem<'_> {
    fn weights(&self, u: &[f64]) -> Vec<f64> {
        u.iter().map(|x| x * self.unit).collect()
    }

    /// `c_t(w) − b_t` of triangle `t`.
    fn residual(&self, t: usize, w: &[f64]) -> [f64; 2] {
        let (tri, o) = (&self.tris[t], &self.offsets[t]);
        let mut r = o.at_zero;
        for c in 0..3 {
            for (x, rx) in r.iter_mut().enumerate() {
                *rx += o.jac[c][x] * w[tri.vtx[c]];
            }
        }
        r
    }

    /// `c_t(w) − c_t(0)`, the displacement of the weighted circumcentre from the circumcentre.
    fn shift(&self, t: usize, w: &[f64]) -> [f64; 2] {
        let (tri, o) = (&self.tris[t], &self.offsets[t]);
        let mut r = [0.0; 2];
        for c in 0..3 {
            for (x, rx) in r.iter_mut().enumerate() {
                *rx += o.jac[c][x] * w[tri.vtx[c]];
            }
        }
        r
    }

    /// `κ² R_t² − |c_t(w) − c_t(0)|²` by triangle (positive: inside the shrunk circumcircle).
    fn disk_slack(&self, u: &[f64]) -> Vec<f64> {
        let Some(disk) = &self.disk else {
            return Vec::new();
        };
        let w = self.weights(u);
        (0..self.tris.len())
            .map(|t| {
                let d = self.shift(t, &w);
                disk[t] - d[0] * d[0] - d[1] * d[1]
            })
            .collect()
    }

    /// The normalised ⋆₂ energy term and the regulariser at `u`.
    fn smooth_terms(&self, u: &[f64]) -> (f64, f64) {
        let w = self.weights(u);
        let e: f64 = (0..self.tris.len())
            .map(|t| {
                let r = self.residual(t, &w);
                self.tris[t].area * (r[0] * r[0] + r[1] * r[1])
            })
            .sum();
        (
            e * self.energy_scale,
            self.rho * u.iter().map(|x| x * x).sum::<f64>(),
        )
    }

    /// ⋆₁ at `u`.
    fn star1_at(&self, u: &[f64]) -> Vec<f64> {
        self.star1.evaluate(&self.weights(u)).unwrap_or_default()
    }

    /// F at `u`: (energy, penalty, regulariser).
    fn objective(&self, u: &[f64]) -> [f64; 3] {
        let (e, r) = self.smooth_terms(u);
        let p: f64 = self
            .star1_at(u)
            .iter()
            .map(|&s| (self.margin - s).max(0.0))
            .sum();
        [e, self.c * p, r]
    }

    /// The gradient of the smooth part (energy + regulariser) at `u`.
    fn smooth_gradient(&self, u: &[f64]) -> Vec<f64> {
        let w = self.weights(u);
        let mut g: Vec<f64> = u.iter().map(|x| 2.0 * self.rho * x).collect();
        for (t, tri) in self.tris.iter().enumerate() {
            let r = self.residual(t, &w);
            let c2 = 2.0 * self.energy_scale * tri.area * self.unit;
            let jac = &self.offsets[t].jac;
            for a in 0..3 {
                g[tri.vtx[a]] += c2 * (jac[a][0] * r[0] + jac[a][1] * r[1]);
            }
        }
        g
    }

    /// The (constant) Hessian of the smooth part, as lower-triangle triplets.
    fn smooth_hessian(&self, nv: usize) -> Vec<(usize, usize, f64)> {
        let mut h = Vec::with_capacity(9 * self.tris.len() + nv);
        for (t, tri) in self.tris.iter().enumerate() {
            let c2 = 2.0 * self.energy_scale * tri.area * self.unit * self.unit;
            let jac = &self.offsets[t].jac;
            for a in 0..3 {
                for b in 0..3 {
                    if tri.vtx[a] >= tri.vtx[b] {
                        let v = c2 * (jac[a][0] * jac[b][0] + jac[a][1] * jac[b][1]);
                        h.push((tri.vtx[a], tri.vtx[b], v));
                    }
                }
            }
        }
        h.extend((0..nv).map(|i| (i, i, 2.0 * self.rho)));
        h
    }
}

/// The three terms of the objective `F` of the [module documentation](self) at the weights `w`:
/// `[E(w) / (|M| h̄²), (λ / n₁) Σₑ max(0, τ − ⋆₁[e](w)), (μ / n₀) Σᵢ (wᵢ / h̄²)²]`, with λ, τ
/// and μ from `opts`; F is their sum. [`optimise_weights`] minimises it.
///
/// # Errors
/// [`DecError::InvalidParameter`] for an option out of range; [`DecError::LengthMismatch`]
/// unless `w` has one value per vertex; otherwise as [`star1_affine`].
pub fn objective(g: &dyn Geometry, w: &[f64], opts: &HotOptions) -> Result<[f64; 3], DecError> {
    opts.check()?;
    let tris = corners(g)?;
    let nv = g.num_cells(0);
    if w.len() != nv {
        return Err(DecError::LengthMismatch {
            what: "vertex weights",
            expected: nv,
            got: w.len(),
        });
    }
    let problem = problem(g, &tris, opts)?;
    let u: Vec<f64> = w.iter().map(|x| x / problem.unit).collect();
    Ok(problem.objective(&u))
}

/// The problem of [`optimise_weights`] on the triangles `tris` of `g`.
fn problem<'a>(
    g: &dyn Geometry,
    tris: &'a [Corners],
    opts: &HotOptions,
) -> Result<Problem<'a>, DecError> {
    let (nv, ne) = (g.num_cells(0), g.num_cells(1));
    let star1 = affine_from(tris, nv, ne)?;
    let mean_len = if ne > 0 {
        (0..ne).map(|e| g.edge_length(e)).sum::<f64>() / ne as f64
    } else {
        1.0
    };
    let area: f64 = tris.iter().map(|t| t.area).sum();
    let unit = mean_len * mean_len;
    Ok(Problem {
        star1,
        offsets: tris.iter().map(offset).collect(),
        tris,
        unit,
        energy_scale: if area > 0.0 { 1.0 / (area * unit) } else { 0.0 },
        c: opts.penalty / ne.max(1) as f64,
        rho: opts.regularisation / nv.max(1) as f64,
        margin: opts.margin,
        disk: Some(
            tris.iter()
                .map(|t| {
                    let r = t.l[0] * t.l[1] * t.l[2] / (4.0 * t.area);
                    (opts.circumcircle * r).powi(2)
                })
                .collect(),
        ),
    })
}

/// The threshold below which an entry of ⋆₁ counts as negative in a [`HotReport`]:
/// `−10⁻⁹ · max |star1|` for the circumcentric ⋆₁ `star1` (round-off zeros, as on
/// cocircular quadrilaterals, and the interior-point method's tolerance stay above it).
pub fn negative_floor(star1: &[f64]) -> f64 {
    -1e-9 * star1.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// For each vertex its index among the unknowns, `None` for the smallest vertex of each
/// connected component (vertices joined by triangles), whose weight stays 0.
fn free_vertices(tris: &[Corners], nv: usize) -> Vec<Option<usize>> {
    let mut parent: Vec<usize> = (0..nv).collect();
    fn root(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for t in tris {
        for c in 1..3 {
            let (a, b) = (root(&mut parent, t.vtx[0]), root(&mut parent, t.vtx[c]));
            // the smaller vertex becomes the root: the root of a component is its smallest
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            parent[hi] = lo;
        }
    }
    let mut next = 0;
    (0..nv)
        .map(|v| {
            if root(&mut parent, v) == v {
                None
            } else {
                next += 1;
                Some(next - 1)
            }
        })
        .collect()
}

/// Optimises the vertex weights of the power dual of a triangle surface for the objective `F`
/// of the [module documentation](self) (HOT's ⋆₂ star energy plus an exact penalty on entries
/// of ⋆₁ below the margin, plus a small regulariser), positions fixed. Intrinsic: only edge
/// lengths are used.
///
/// The penalty is written with one slack ξₑ per edge, `min E(w) + (λ/n₁) Σ ξₑ + (μ/n₀)‖w/h̄²‖²`
/// subject to `ξₑ ≥ 0`, `ξₑ ≥ τ − ⋆₁[e](w)` (linear constraints, the map of [`star1_affine`]),
/// and solved by the primal log-barrier method (Boyd and Vandenberghe, "Convex optimization",
/// 2004, §11.3): Newton's method on `t·f₀ − Σ log ξₑ − Σ log(ξₑ + ⋆₁[e] − τ)` for
/// t = t₀, 10 t₀, 100 t₀, … (t₀ = m / F(0)) until the duality gap bound `m / t` (m the number
/// of constraints) is at most [`HotOptions::tolerance`]·F. The slacks are eliminated from each
/// Newton system, which leaves the vertex system `t H₀ + Σₑ aₑ aₑᵀ / (ξₑ² + gₑ²)` (H₀ the
/// Hessian of the smooth part, aₑ row e of A, gₑ = ξₑ + ⋆₁ₑ − τ), factorised by
/// [`SpdSolver`] (one vertex per connected component pinned; a tiny diagonal shift is added
/// only if round-off makes a factorisation fail). Starts from zero weights (the circumcentric
/// dual), strictly feasible; every iterate is strictly feasible and decreases the barrier
/// function (Armijo line search), and the Newton steps are capped
/// ([`HotOptions::max_iterations`], per solve).
///
/// If negative entries of ⋆₁ remain, the problem is solved again from zero weights with the
/// circumcircle bound of the [module documentation](self) (barriers
/// `−log(κ²R_t² − |c_t(w) − c_t(0)|²)`, m = 2n₁ + n₂), and that result is returned
/// ([`HotReport::circumcircle_bound`]): the Laplacian of the result is always positive
/// semidefinite.
///
/// ```
/// use stokes_complex::generators;
/// use stokes_dec::hot::{HotOptions, optimise_weights, star1_affine};
/// let sphere = generators::icosphere(2).unwrap();
/// let r = optimise_weights(&sphere, &HotOptions::default()).unwrap();
/// assert!(r.converged && r.negative_after == 0);
/// assert!(r.objective[1] <= r.objective[0]);
/// // ⋆₁ of the optimised dual is affine in the weights
/// let s = star1_affine(&sphere).unwrap().evaluate(&r.weights).unwrap();
/// assert!(s.iter().all(|&x| x > 0.0));
/// ```
///
/// # Errors
/// [`DecError::InvalidParameter`] for an option out of range; [`DecError::Unsupported`]
/// unless `g` is a triangle surface; [`DecError::InvalidMetric`] naming a triangle whose
/// lengths violate the triangle inequality; [`DecError::NotPositiveDefinite`] or
/// [`DecError::NonFinite`] if the Newton systems break down numerically (degenerate
/// triangles).
pub fn optimise_weights(g: &dyn Geometry, opts: &HotOptions) -> Result<HotReport, DecError> {
    opts.check()?;
    let tris = corners(g)?;
    let nv = g.num_cells(0);
    let mut problem = problem(g, &tris, opts)?;
    let min = |s: &[f64]| s.iter().copied().fold(f64::INFINITY, f64::min);
    let zero = vec![0.0; nv];
    let s0 = problem.star1_at(&zero);
    let floor = negative_floor(&s0);
    let negatives = |s: &[f64]| s.iter().filter(|&&x| x < floor).count();
    let t0 = problem.objective(&zero);
    let f0: f64 = t0.iter().sum();
    // first without the circumcircle bound: if ⋆₁ ≥ 0 comes out, L is semidefinite anyway
    let disk = problem.disk.take();
    let (mut u, mut converged, mut iterations) = interior_point(&problem, opts, nv)?;
    let mut circumcircle_bound = false;
    if negatives(&problem.star1_at(&u)) > 0 {
        problem.disk = disk;
        let (u2, c2, i2) = interior_point(&problem, opts, nv)?;
        (u, converged, iterations) = (u2, c2, iterations + i2);
        circumcircle_bound = true;
    }
    let t1 = problem.objective(&u);
    let s1 = problem.star1_at(&u);
    Ok(HotReport {
        weights: problem.weights(&u),
        converged,
        iterations,
        circumcircle_bound,
        negative_before: negatives(&s0),
        negative_after: negatives(&s1),
        min_star1: [min(&s0), min(&s1)],
        star2_energy: [t0[0], t1[0]],
        objective: [f0, t1.iter().sum()],
    })
}

/// The log-barrier method of [`optimise_weights`] from zero weights, with the circumcircle
/// barriers if `problem.disk` is set: the unknowns `u`, whether the gap tolerance was reached,
/// the Newton steps.
fn interior_point(
    problem: &Problem,
    opts: &HotOptions,
    nv: usize,
) -> Result<(Vec<f64>, bool, usize), DecError> {
    let tris = problem.tris;
    let ne = problem.star1.num_edges();
    let unit = problem.unit;
    let mut u = vec![0.0; nv];
    let s0 = problem.star1_at(&u);
    let f0: f64 = problem.objective(&u).iter().sum();
    // strictly feasible start: ξ above both bounds by 1
    let mut xi: Vec<f64> = s0
        .iter()
        .map(|&s| (opts.margin - s).max(0.0) + 1.0)
        .collect();
    let mut s = s0;
    let h0 = problem.smooth_hessian(nv);
    // rows of A in u units
    let rows: Vec<Vec<(usize, f64)>> = (0..ne)
        .map(|e| problem.star1.row(e).map(|(v, a)| (v, a * unit)).collect())
        .collect();
    // one pinned vertex per connected component (the weights are defined up to a constant on
    // each): the unknowns of the Newton systems are the other vertices, `index[v]`
    let index = free_vertices(tris, nv);
    let nfree = index.iter().flatten().count();
    let nt = tris.len();
    let m = (2 * ne + if problem.disk.is_some() { nt } else { 0 }) as f64;
    let barrier_value = |u: &[f64], xi: &[f64], s: &[f64], q: &[f64], t: f64| -> f64 {
        let (e, r) = problem.smooth_terms(u);
        let mut v = t * (e + r + problem.c * xi.iter().sum::<f64>());
        for (x, sv) in xi.iter().zip(s) {
            v -= x.ln() + (x + sv - opts.margin).ln();
        }
        v - q.iter().map(|x| x.ln()).sum::<f64>()
    };
    let mut q = problem.disk_slack(&u);
    let mut t = if f0 > 0.0 { (m / f0).max(1.0) } else { 1.0 };
    let mut solver: Option<SpdSolver> = None;
    let mut converged = false;
    let mut iterations = 0;
    'outer: while iterations < opts.max_iterations {
        // centre: Newton on the barrier function for this t
        let mut last_decrement = f64::INFINITY;
        loop {
            if iterations >= opts.max_iterations {
                break 'outer;
            }
            let gs = problem.smooth_gradient(&u);
            let gap: Vec<f64> = xi
                .iter()
                .zip(&s)
                .map(|(x, sv)| x + sv - opts.margin)
                .collect();
            // gradient: r_u = t ∇f_s − Σ aₑ / gₑ, r_ξ = t c − 1/ξ − 1/g
            let mut ru: Vec<f64> = gs.iter().map(|x| t * x).collect();
            let mut rxi = vec![0.0; ne];
            let mut trip: Vec<Triplet<usize, usize, f64>> = h0
                .iter()
                .filter_map(|&(a, b, v)| Some(Triplet::new(index[a]?, index[b]?, t * v)))
                .collect();
            // the circumcircle barriers −log q_t, q_t = κ²R² − |J_t w|²: gradient 2 J_tᵀ d / q,
            // Hessian 2 J_tᵀJ_t / q + (2 J_tᵀ d)(2 J_tᵀ d)ᵀ / q² (d = J_t w; u units)
            let w = problem.weights(&u);
            for (k, tri) in tris.iter().enumerate().take(q.len()) {
                let d = problem.shift(k, &w);
                let jac = &problem.offsets[k].jac;
                let gq: [f64; 3] =
                    std::array::from_fn(|a| 2.0 * (jac[a][0] * d[0] + jac[a][1] * d[1]) * unit);
                for a in 0..3 {
                    ru[tri.vtx[a]] += gq[a] / q[k];
                    for b in 0..3 {
                        if let (Some(ia), Some(ib)) = (index[tri.vtx[a]], index[tri.vtx[b]]) {
                            if ia >= ib {
                                let jj =
                                    (jac[a][0] * jac[b][0] + jac[a][1] * jac[b][1]) * unit * unit;
                                let v = 2.0 * jj / q[k] + gq[a] * gq[b] / (q[k] * q[k]);
                                trip.push(Triplet::new(ia, ib, v));
                            }
                        }
                    }
                }
            }
            let mut rhs_extra = vec![0.0; nv];
            for e in 0..ne {
                let (x, ge) = (xi[e], gap[e]);
                rxi[e] = t * problem.c - 1.0 / x - 1.0 / ge;
                let d = 1.0 / (x * x) + 1.0 / (ge * ge);
                let coef = 1.0 / (x * x + ge * ge);
                let back = rxi[e] / (ge * ge * d);
                for &(a, da) in &rows[e] {
                    ru[a] -= da / ge;
                    rhs_extra[a] += da * back;
                    for &(b, db) in &rows[e] {
                        if let (Some(ia), Some(ib)) = (index[a], index[b]) {
                            if ia >= ib {
                                trip.push(Triplet::new(ia, ib, coef * da * db));
                            }
                        }
                    }
                }
            }
            // degenerate constraints (ξₑ and gₑ both → 0) give entries growing like t²; when
            // round-off makes the factorisation fail, a diagonal shift of 10⁻¹⁴, 10⁻¹², … of the
            // largest diagonal entry is added (still a descent direction; the line search
            // decides the step)
            let big = trip
                .iter()
                .filter(|x| x.row == x.col)
                .fold(0.0f64, |m, x| m.max(x.val.abs()));
            let mut shift = 0.0;
            let sv = loop {
                if shift > 0.0 {
                    trip.extend((0..nfree).map(|i| Triplet::new(i, i, shift)));
                }
                let hess = SparseColMat::try_new_from_triplets(nfree, nfree, &trip)
                    .map_err(|e| DecError::LinearAlgebra(format!("{e:?}")))?;
                let ok = match solver.as_mut() {
                    Some(sv) => sv.refactor(&hess).is_ok(),
                    None => false,
                };
                if !ok {
                    match SpdSolver::new(&hess) {
                        Ok(sv) => solver = Some(sv),
                        Err(DecError::NotPositiveDefinite { .. }) if shift < 1e-4 * big => {
                            trip.truncate(trip.len() - if shift > 0.0 { nfree } else { 0 });
                            shift = if shift > 0.0 {
                                100.0 * shift
                            } else {
                                1e-14 * big
                            };
                            continue;
                        }
                        Err(e) => return Err(e),
                    }
                }
                break solver
                    .as_ref()
                    .ok_or_else(|| DecError::LinearAlgebra("no factorisation".into()))?;
            };
            let mut rhs = vec![0.0; nfree];
            for v in 0..nv {
                if let Some(i) = index[v] {
                    rhs[i] = rhs_extra[v] - ru[v];
                }
            }
            let reduced = sv.solve(&rhs)?;
            let du: Vec<f64> = index
                .iter()
                .map(|i| i.map_or(0.0, |i| reduced[i]))
                .collect();
            iterations += 1;
            // back-substitute the slacks: Δξ = −(r_ξ + (aₑ·Δu)/g²)/d; Δg = Δξ + aₑ·Δu
            let mut dxi = vec![0.0; ne];
            let mut dgap = vec![0.0; ne];
            for e in 0..ne {
                let (x, ge) = (xi[e], gap[e]);
                let d = 1.0 / (x * x) + 1.0 / (ge * ge);
                let ad: f64 = rows[e].iter().map(|&(a, da)| da * du[a]).sum();
                dxi[e] = -(rxi[e] + ad / (ge * ge)) / d;
                dgap[e] = dxi[e] + ad;
            }
            let slope: f64 = ru.iter().zip(&du).map(|(a, b)| a * b).sum::<f64>()
                + rxi.iter().zip(&dxi).map(|(a, b)| a * b).sum::<f64>();
            // centred: the Newton decrement is small, or has stopped decreasing (round-off)
            let decrement = -slope / 2.0;
            if decrement <= 1e-7 || (decrement < 1e-3 && decrement > 0.5 * last_decrement) {
                break;
            }
            last_decrement = decrement;
            // the largest step keeping ξ > 0 and g > 0, then Armijo backtracking
            let mut alpha: f64 = 1.0;
            for e in 0..ne {
                if dxi[e] < 0.0 {
                    alpha = alpha.min(-0.99 * xi[e] / dxi[e]);
                }
                if dgap[e] < 0.0 {
                    alpha = alpha.min(-0.99 * gap[e] / dgap[e]);
                }
            }
            let phi = barrier_value(&u, &xi, &s, &q, t);
            let mut accepted = false;
            for _ in 0..50 {
                let ut: Vec<f64> = u.iter().zip(&du).map(|(a, b)| a + alpha * b).collect();
                let xt: Vec<f64> = xi.iter().zip(&dxi).map(|(a, b)| a + alpha * b).collect();
                let st = problem.star1_at(&ut);
                let qt = problem.disk_slack(&ut);
                let feasible = xt
                    .iter()
                    .zip(&st)
                    .all(|(x, sv)| *x > 0.0 && x + sv - opts.margin > 0.0)
                    && qt.iter().all(|&x| x > 0.0);
                if feasible && barrier_value(&ut, &xt, &st, &qt, t) <= phi + 1e-4 * alpha * slope {
                    (u, xi, s, q) = (ut, xt, st, qt);
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                break; // no decrease along a descent direction: centred to round-off
            }
        }
        let f: f64 = problem.objective(&u).iter().sum();
        if m / t <= opts.tolerance * f.max(f64::MIN_POSITIVE) {
            converged = true;
            break;
        }
        t *= 10.0;
    }
    Ok((u, converged, iterations))
}

/// The Hodge-optimised (HOT) dual: the power dual ([`Weighted`]) of the weights that
/// [`optimise_weights`] computes from the mesh (HOT's ⋆₂ star energy plus a penalty on entries
/// of ⋆₁ below a margin; Mullen, Memari, de Goes, Desbrun, "HOT: Hodge-optimized
/// triangulations", 2011). Its stars are those of [`Weighted`] with these weights: signed,
/// orthogonal to the primal edges, with the linear precision of every power dual on planar
/// meshes; ⋆₁ has far fewer negative entries than the circumcentric one on irregular meshes,
/// none where the margin is feasible and the penalty large enough, and the Laplacian
/// d₀ᵀ⋆₁d₀ is positive semidefinite either way (the circumcircle bound of the [module
/// documentation](self)). It is computed once per [`Calculus`](crate::Calculus), when the
/// volumes are first needed; [`optimise_weights`] returns the report (counts, convergence),
/// and [`HotReport::dual`] a `Hot` with those weights. Triangle surfaces only.
///
/// ```
/// use stokes_complex::{Embedded, SurfaceMesh, generators};
/// use stokes_dec::{Calculus, Circumcentric, Dim2, D1, DualStructure, Hot};
/// // a sheared grid: the long diagonals have negative cotangent weights
/// let (mesh, pos) = generators::grid(8, 8, 1.0, 1.0).unwrap().into_parts();
/// let pos = pos.iter().map(|p| [p[0] + 0.8 * p[1], p[1], 0.0]).collect();
/// let grid = Embedded::new(mesh, pos).unwrap();
/// fn negatives(g: &Embedded<SurfaceMesh>, dual: impl DualStructure + 'static) -> usize {
///     let calc = Calculus::<_, Dim2>::with_dual(g, dual).unwrap();
///     let s = calc.star::<D1>().unwrap();
///     s.matrix().diagonal().unwrap().iter().filter(|&&x| x < 0.0).count()
/// }
/// assert_eq!(negatives(&grid, Circumcentric), 64);
/// assert_eq!(negatives(&grid, Hot::default()), 0);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Hot {
    options: HotOptions,
    weights: Option<Vec<f64>>,
}

impl Hot {
    /// The HOT dual optimised with `options` when its volumes are first computed.
    pub fn new(options: HotOptions) -> Self {
        Hot {
            options,
            weights: None,
        }
    }

    /// The options of the optimisation.
    pub fn options(&self) -> &HotOptions {
        &self.options
    }

    /// The weights, if they were computed already ([`HotReport::dual`]).
    pub fn weights(&self) -> Option<&[f64]> {
        self.weights.as_deref()
    }
}

impl DualStructure for Hot {
    fn name(&self) -> &str {
        "hot"
    }
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
        let w = match &self.weights {
            Some(w) => w.clone(),
            None => optimise_weights(g, &self.options)?.weights,
        };
        if g.dim() != 2 || g.cell_shape() != CellShape::Simplex {
            return Err(unsupported(g));
        }
        Weighted::new(w)?.volumes(g)
    }
}
