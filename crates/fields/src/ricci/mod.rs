//! Discrete surface Ricci flow to prescribed cone curvature, and the flat layout.
//!
//! Seed 000 ("Cross Field Construction Algorithm", steps 1–2): given target curvatures
//! `K̄ᵢ` (zero except at the cones, `K̄ = λπ/2` for λ quarter turns), find a flat metric in
//! the conformal class of the input with exactly those curvatures, and lay it out in the plane.
//!
//! **Curvature.** `Kᵢ = 2π − Θᵢ` at an interior vertex and `Kᵢ = π − Θᵢ` (the geodesic
//! curvature) at a boundary vertex, `Θᵢ` the sum of the corner angles at `i`.
//!
//! **The default scheme, [`Scheme::Yamabe`]** (discrete conformal equivalence by vertex
//! scaling, Springborn, Schröder, Pinkall 2008, with the Ptolemy flips of Gu, Luo, Sun, Wu 2018
//! and Gillespie, Springborn, Crane 2021): a conformal factor `uᵢ` per vertex scales the
//! lengths as `ℓ̃ᵢⱼ = e^{(uᵢ+uⱼ)/2} ℓᵢⱼ`. With `λ = 2 ln ℓ̃` and `αₑ` the angle opposite edge
//! `e` in a face, the energy is
//!
//! `E(u) = Σ_faces Σ_{e ∈ f} [(αₑ − π/2) λₑ + 2 Л(αₑ)] + Σᵢ Θ̄ᵢ uᵢ`, `Θ̄ᵢ = 2π − K̄ᵢ`
//! (`π − K̄ᵢ` on the boundary), `Л(x) = −∫₀ˣ ln|2 sin t| dt` (Lobachevsky),
//!
//! whose gradient is `∂E/∂uᵢ = Kᵢ − K̄ᵢ` and whose Hessian is the cotangent Laplacian of the
//! current metric in the **½ cot convention**, positive semidefinite:
//! `Hᵢⱼ = −wᵢⱼ`, `Hᵢᵢ = Σⱼ wᵢⱼ`, `wᵢⱼ = ½ (cot α + cot β)` over the angles opposite `ij`
//! (the matrix `L = d₀ᵀ⋆₁d₀` of stokes-dec on that metric). E is convex; it is minimised by
//! Newton's method, `H δ = −(K − K̄)`, one sparse Cholesky solve per step
//! ([`stokes_dec::solve::SpdSolver`], symbolic analysis reused while no edge flips), with a
//! backtracking Armijo line search `E(u + tδ) ≤ E(u) + c t ∇E·δ`, `t = 1, ½, ¼, …`. Before
//! every energy evaluation the triangulation is made intrinsically Delaunay for the metric at
//! the trial `u` by edge flips whose new length follows **Ptolemy's relation**
//! `ℓ_kl ℓ_ij = ℓ_ik ℓ_jl + ℓ_il ℓ_jk` (the flip stays in the discrete conformal class), so
//! triangles never degenerate and the flow reaches any admissible target.
//!
//! **Circle packings** ([`Scheme::Tangential`], [`Scheme::Inversive`]; Zhang, Guo, Zeng, Luo,
//! Yau, Gu 2014): radii `rᵢ = e^{uᵢ}` and `ℓᵢⱼ² = rᵢ² + rⱼ² + 2 rᵢ rⱼ ηᵢⱼ` with `η = 1`
//! (tangential: initial radii the mean incircle tangent lengths, so the initial metric only
//! approximates the input) or the inversive distances of the input with `rᵢ` a third of the
//! shortest edge at `i` (the initial metric is the input's). Same Newton iteration, Hessian
//! `∂K/∂u` by the chain rule through `∂θ/∂ℓ` (symmetric), the energy `∫ (K − K̄)·du` by 8-point
//! Gauss–Legendre quadrature along each step. No flips: where a step would break a triangle
//! inequality the line search backtracks, and if no step is possible the flow fails with
//! [`FieldsError::RicciTriangleInequality`] naming the face — angles are never clamped.
//!
//! **Boundary.** [`BoundaryCondition::FixedLengths`] (the default): `u = 0` on the boundary
//! (Dirichlet), so boundary edges keep their lengths; targets apply at interior vertices and
//! Gauss–Bonnet is not required. [`BoundaryCondition::GeodesicCurvature`]: boundary vertices
//! are free and their targets are geodesic curvatures `π − Θ̄`; then `Σ K̄ = 2πχ` is
//! required, as on closed surfaces. On a surface without fixed vertices the kernel of H (the
//! constants) is removed by pinning `u = 0` at the first vertex used by a face.
//!
//! ```
//! use stokes_complex::{generators, EdgeLengths};
//! use stokes_fields::ricci::{ricci_flow, Cone, RicciOptions};
//! // a sphere flattened to a cube-like metric: 8 cones of a quarter turn (K̄ = π/2), Σ K̄ = 4π
//! let s = generators::icosphere(2).unwrap();
//! let lengths = EdgeLengths::from_embedding(&s).unwrap();
//! let mut cones: Vec<Cone> = (0..7).map(|v| Cone::quarter_turns(v, 1)).collect();
//! cones.push(Cone::quarter_turns(100, 1));
//! let flat = ricci_flow(s.complex(), &lengths, &cones, &RicciOptions::default(), |_| {}).unwrap();
//! assert!(flat.max_curvature_error() < 1e-10);
//! let k = flat.curvature();
//! assert!((k[100] - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
//! let layout = flat.layout().unwrap();
//! assert_eq!(layout.uv().len(), 3 * flat.faces().len());
//! ```

mod flow;
mod geometry;
mod layout;
mod newton;
mod ptolemy;
mod search;

pub use layout::Layout;
pub use ptolemy::Flip;

use crate::FieldsError;
use flow::{FLIP_TOL, Flow};
use newton::Newton;
use ptolemy::Triangulation;
use search::{Point, Rule, line_search};
use std::f64::consts::PI;
use stokes_complex::{CellComplex, EdgeLengths, NONE, SurfaceMesh};
use stokes_dec::Intrinsic;
use stokes_dec::triangle::angles_and_cotangents;

/// Which discrete conformal structure the flow uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// Vertex scaling `ℓ̃ᵢⱼ = e^{(uᵢ+uⱼ)/2} ℓᵢⱼ` (discrete Yamabe flow) with Ptolemy flips:
    /// the robust default.
    #[default]
    Yamabe,
    /// Tangential circle packing, `ℓᵢⱼ = rᵢ + rⱼ`.
    Tangential,
    /// Inversive-distance circle packing, `ℓᵢⱼ² = rᵢ² + rⱼ² + 2rᵢrⱼIᵢⱼ`.
    Inversive,
}

/// What the flow does at boundary vertices (see the module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BoundaryCondition {
    /// `u = 0` on the boundary: boundary lengths are kept (Dirichlet).
    #[default]
    FixedLengths,
    /// Boundary vertices are free; their targets are geodesic curvatures `π − Θ̄`.
    GeodesicCurvature,
}

/// Options of [`ricci_flow`].
#[derive(Clone, Debug)]
pub struct RicciOptions {
    /// The conformal scheme (default [`Scheme::Yamabe`]).
    pub scheme: Scheme,
    /// The boundary condition (default [`BoundaryCondition::FixedLengths`]).
    pub boundary: BoundaryCondition,
    /// Stop when `max |K − K̄| < tolerance` (radians; default 1e-10).
    pub tolerance: f64,
    /// At most this many Newton steps (default 50).
    pub max_iterations: usize,
    /// Ptolemy flips to keep the triangulation intrinsically Delaunay (default true; only the
    /// Yamabe scheme flips).
    pub flips: bool,
    /// The Armijo constant `c` of the line search (default 1e-4).
    pub armijo: f64,
}

impl Default for RicciOptions {
    fn default() -> Self {
        RicciOptions {
            scheme: Scheme::Yamabe,
            boundary: BoundaryCondition::FixedLengths,
            tolerance: 1e-10,
            max_iterations: 50,
            flips: true,
            armijo: 1e-4,
        }
    }
}

/// A prescribed cone: target curvature `K̄` (angle defect, radians) at a vertex; the cone
/// angle is `2π − K̄` (interior). Vertices without a cone get `K̄ = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// The vertex id (0-based, file order).
    pub vertex: usize,
    /// The target curvature `K̄` in radians.
    pub curvature: f64,
}

impl Cone {
    /// A cone of `quarter_turns` quarter turns: `K̄ = λπ/2` (λ = 1: cone angle 3π/2, a cube
    /// corner; λ = −1: cone angle 5π/2).
    pub fn quarter_turns(vertex: usize, quarter_turns: i32) -> Cone {
        Cone {
            vertex,
            curvature: f64::from(quarter_turns) * PI / 2.0,
        }
    }

    /// A cone with target curvature `curvature` radians.
    pub fn radians(vertex: usize, curvature: f64) -> Cone {
        Cone { vertex, curvature }
    }
}

/// Progress of [`ricci_flow`], reported once per Newton iteration (before the step).
#[derive(Clone, Copy, Debug)]
pub struct RicciEvent {
    /// The number of Newton steps done so far.
    pub iteration: usize,
    /// `max |Kᵢ − K̄ᵢ|` over the free vertices.
    pub max_curvature_error: f64,
    /// The energy E(u) (for the circle packings: relative to the start, by quadrature).
    pub energy: f64,
    /// The step length `t` accepted by the last line search (0 before the first step).
    pub step: f64,
    /// The number of edge flips done so far.
    pub flips: usize,
}

/// The result of [`ricci_flow`]: a flat metric with cone singularities on an intrinsic
/// triangulation of the input's vertices.
///
/// The triangulation is the input's after [`flips`](Self::flips) (replaying them in order on
/// the input reproduces it; with no flips it is the input itself, faces and half-edges in the
/// same order). Half-edge `3f + c` runs from corner `c` to corner `c + 1` of face `f`.
///
/// **Corner angles for fields on the original mesh.** With no flips
/// ([`is_input_triangulation`](Self::is_input_triangulation)), [`corner_angles`](Self::corner_angles)
/// are the flat metric's angles at the corners of the input faces (corner `c` of face `f` at
/// `3f + c`, the input's half-edge numbering). After flips the angles belong to the flipped
/// faces; [`to_intrinsic`](Self::to_intrinsic) gives a complex that stokes-dec runs on, and
/// the flat metric is then described on that triangulation, with the same vertices (to get
/// angles on the input faces one would overlay the two triangulations, which is not provided
/// here). A caller that needs the input faces can run with [`RicciOptions::flips`] = false:
/// that converges whenever the input triangulation can carry the target metric and fails with
/// a typed error ([`FieldsError::RicciTriangleInequality`], …) otherwise.
#[derive(Clone, Debug)]
pub struct FlatMetric {
    n_vertices: usize,
    faces: Vec<[u32; 3]>,
    twin: Vec<u32>,
    halfedge_edge: Vec<u32>,
    lengths: Vec<f64>,
    u: Vec<f64>,
    target: Vec<f64>,
    boundary_vertex: Vec<bool>,
    flips: Vec<Flip>,
    iterations: usize,
    max_error: f64,
    energy: f64,
    scheme: Scheme,
}

impl FlatMetric {
    /// The conformal factors `uᵢ` on the input's vertices: `ℓ̃ᵢⱼ = e^{(uᵢ+uⱼ)/2} ℓᵢⱼ` for the
    /// edges of the input (Yamabe); for the circle packings `ln(rᵢ / rᵢ⁰)`, the log radius
    /// change.
    pub fn conformal_factors(&self) -> &[f64] {
        &self.u
    }

    /// The faces of the intrinsic triangulation (input vertex ids, counter-clockwise).
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// The final edge lengths, by edge id (the input's ids; a flipped edge keeps its id).
    pub fn edge_lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// The edge of half-edge `3f + c`.
    pub fn halfedge_edges(&self) -> &[u32] {
        &self.halfedge_edge
    }

    /// The twin of each half-edge (`u32::MAX` on the boundary).
    pub fn twins(&self) -> &[u32] {
        &self.twin
    }

    /// The edge flips done, in order.
    pub fn flips(&self) -> &[Flip] {
        &self.flips
    }

    /// True when no flip was done: the triangulation is the input's, face for face.
    pub fn is_input_triangulation(&self) -> bool {
        self.flips.is_empty()
    }

    /// The number of Newton steps taken.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The final `max |K − K̄|` over the free vertices.
    pub fn max_curvature_error(&self) -> f64 {
        self.max_error
    }

    /// The final energy (see [`RicciEvent::energy`]).
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// The scheme that produced the metric.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// The target curvature `K̄` by vertex.
    pub fn target_curvature(&self) -> &[f64] {
        &self.target
    }

    /// The corner angles of the metric, `3f + c` for corner `c` of face `f` (radians), from
    /// the lengths by the half-angle formula. `NaN` where a face violates the triangle
    /// inequality (never for a converged metric).
    pub fn corner_angles(&self) -> Vec<f64> {
        let mut out = vec![f64::NAN; 3 * self.faces.len()];
        for f in 0..self.faces.len() {
            let l = [0, 1, 2].map(|c| self.lengths[self.halfedge_edge[3 * f + c] as usize]);
            if let Some((a, _)) = angles_and_cotangents(l) {
                for c in 0..3 {
                    out[3 * f + c] = a[(c + 1) % 3];
                }
            }
        }
        out
    }

    /// The curvature of the metric by vertex: `2π − Θᵢ` inside, `π − Θᵢ` on the boundary,
    /// 0 at vertices no face uses.
    pub fn curvature(&self) -> Vec<f64> {
        let ang = self.corner_angles();
        let mut theta = vec![0.0; self.n_vertices];
        let mut used = vec![false; self.n_vertices];
        for (f, face) in self.faces.iter().enumerate() {
            for c in 0..3 {
                theta[face[c] as usize] += ang[3 * f + c];
                used[face[c] as usize] = true;
            }
        }
        (0..self.n_vertices)
            .map(|v| {
                if !used[v] {
                    0.0
                } else if self.boundary_vertex[v] {
                    PI - theta[v]
                } else {
                    2.0 * PI - theta[v]
                }
            })
            .collect()
    }

    /// The metric as a complex stokes-dec runs on: the intrinsic triangulation as a
    /// [`SurfaceMesh`] (edges renumbered by its convention) with the final lengths.
    ///
    /// # Errors
    /// [`FieldsError::Complex`] if the flipped triangulation is not a simplicial surface
    /// (a face with a repeated vertex, two edges between the same vertices) — possible after
    /// many flips on coarse meshes.
    pub fn to_intrinsic(&self) -> Result<Intrinsic<SurfaceMesh>, FieldsError> {
        let mesh = SurfaceMesh::from_triangles(self.n_vertices, &self.faces)?;
        let lengths: Vec<f64> = (0..mesh.num_edges())
            .map(|e| self.lengths[self.halfedge_edge[mesh.edge_halfedge(e)] as usize])
            .collect();
        let lengths = EdgeLengths::new(&mesh, lengths)?;
        Ok(Intrinsic::new(mesh, lengths)?)
    }

    /// The isometric layout in the plane of the surface cut open (see [`Layout`]).
    ///
    /// # Errors
    /// [`FieldsError::RicciTriangleInequality`] for a face violating the triangle inequality.
    pub fn layout(&self) -> Result<Layout, FieldsError> {
        layout::layout(self)
    }
}

/// Validates the cones and returns the target curvature `K̄` by vertex (0 away from cones).
///
/// Checks, each a typed error with the numbers: the mesh is a connected, orientable triangle
/// mesh; every cone vertex exists and is used by a face ([`FieldsError::RicciBadCone`], also
/// for a cone given twice, a non-finite value, a cone on a boundary with fixed lengths, and a
/// cone angle `2π − K̄ ≤ 0` — λ ≥ 4 quarter turns — or `π − K̄ ≤ 0` on a free boundary); and
/// Gauss–Bonnet `Σ K̄ = 2πχ` (to 1e-9 relative) where the boundary does not absorb the
/// difference ([`FieldsError::RicciGaussBonnet`]).
///
/// # Errors
/// As listed; [`FieldsError::FieldNotTriangle`], [`FieldsError::FieldNotOrientable`],
/// [`FieldsError::FieldUnsupported`] (several components) for unsuitable meshes.
pub fn target_curvature(
    mesh: &SurfaceMesh,
    cones: &[Cone],
    boundary: BoundaryCondition,
) -> Result<Vec<f64>, FieldsError> {
    check_mesh(mesh)?;
    let n = mesh.num_vertices();
    let used = used_vertices(mesh);
    let mut target = vec![0.0; n];
    let mut given = vec![false; n];
    for c in cones {
        let bad = |reason: String| FieldsError::RicciBadCone {
            vertex: c.vertex,
            curvature: c.curvature,
            reason,
        };
        if c.vertex >= n {
            return Err(bad(format!("no such vertex (the mesh has {n} vertices)")));
        }
        if !used[c.vertex] {
            return Err(bad("the vertex is used by no face".into()));
        }
        if given[c.vertex] {
            return Err(bad("the vertex is given twice".into()));
        }
        if !c.curvature.is_finite() {
            return Err(bad("the curvature is not finite".into()));
        }
        let on_boundary = mesh.is_boundary_vertex(c.vertex);
        if on_boundary && boundary == BoundaryCondition::FixedLengths {
            return Err(bad(
                "the vertex lies on the boundary, whose lengths are fixed".into(),
            ));
        }
        let full = if on_boundary { PI } else { 2.0 * PI };
        if full - c.curvature <= 0.0 {
            return Err(bad(format!(
                "the cone angle {} − K̄ = {} is not positive (at most 3 quarter turns inside)",
                if on_boundary { "π" } else { "2π" },
                full - c.curvature
            )));
        }
        given[c.vertex] = true;
        target[c.vertex] = c.curvature;
    }
    let has_boundary = (0..mesh.num_edges()).any(|e| mesh.is_boundary_edge(e));
    if !has_boundary || boundary == BoundaryCondition::GeodesicCurvature {
        let chi = mesh.euler_characteristic() - mesh.unreferenced_vertices().len() as i64;
        let sum: f64 = target.iter().sum();
        let expected = 2.0 * PI * chi as f64;
        let scale = target.iter().map(|k| k.abs()).sum::<f64>().max(1.0);
        if (sum - expected).abs() > 1e-9 * scale {
            return Err(FieldsError::RicciGaussBonnet {
                sum,
                expected,
                euler_characteristic: chi,
            });
        }
    }
    Ok(target)
}

fn used_vertices(mesh: &SurfaceMesh) -> Vec<bool> {
    let mut used = vec![false; mesh.num_vertices()];
    for h in 0..mesh.num_halfedges() {
        used[mesh.origin(h) as usize] = true;
    }
    used
}

fn check_mesh(mesh: &SurfaceMesh) -> Result<(), FieldsError> {
    if let Some(f) = (0..mesh.num_faces()).find(|&f| mesh.face_len(f) != 3) {
        return Err(FieldsError::FieldNotTriangle {
            face: f,
            len: mesh.face_len(f),
        });
    }
    if !mesh.is_orientable() {
        return Err(FieldsError::FieldNotOrientable);
    }
    // connected: BFS over faces
    let nf = mesh.num_faces();
    let mut seen = vec![false; nf];
    let mut stack = vec![0usize];
    seen[0] = true;
    let mut count = 1;
    while let Some(f) = stack.pop() {
        for h in mesh.face_halfedges(f) {
            let t = mesh.twin(h);
            if t != NONE {
                let g = mesh.face(t as usize);
                if !seen[g] {
                    seen[g] = true;
                    count += 1;
                    stack.push(g);
                }
            }
        }
    }
    if count != nf {
        return Err(FieldsError::FieldUnsupported {
            what: "Ricci flow",
            reason: format!(
                "the surface is not connected (face {} is not reachable from face 0)",
                seen.iter().position(|s| !s).unwrap_or(0)
            ),
        });
    }
    Ok(())
}

/// Ricci flow of `mesh` with input lengths `lengths` to the curvatures of `cones` (0
/// elsewhere): Newton's method on the convex energy of the chosen [`Scheme`] (see the module
/// documentation), calling `observer` once per iteration with the curvature error, energy,
/// accepted step and flip count.
///
/// # Errors
/// The validation errors of [`target_curvature`]; [`FieldsError::RicciTriangleInequality`]
/// if the input metric or (without flips / for circle packings) every trial step breaks a
/// triangle inequality; [`FieldsError::RicciLineSearch`] if no step decreases the energy;
/// [`FieldsError::RicciFlipLimit`] if a Delaunay pass does not terminate;
/// [`FieldsError::RicciNoConvergence`] at the iteration cap, with the final `max |K − K̄|`
/// (and the face whose triangle inequality cut the last step short, if one did);
/// [`FieldsError::FieldInvalidParameter`] for a non-positive tolerance or Armijo constant
/// outside (0, 1); [`FieldsError::FieldLengthMismatch`] if the lengths are not one per edge;
/// [`FieldsError::Dec`] if a linear solve fails.
pub fn ricci_flow(
    mesh: &SurfaceMesh,
    lengths: &EdgeLengths,
    cones: &[Cone],
    options: &RicciOptions,
    mut observer: impl FnMut(&RicciEvent),
) -> Result<FlatMetric, FieldsError> {
    validate(mesh, lengths, options)?;
    let target = target_curvature(mesh, cones, options.boundary)?;
    let n = mesh.num_vertices();
    let boundary_vertex: Vec<bool> = (0..n).map(|v| mesh.is_boundary_vertex(v)).collect();
    let free = free_vertices(mesh, &boundary_vertex, options.boundary);
    let theta_target: Vec<f64> = (0..n)
        .map(|v| {
            if boundary_vertex[v] {
                PI - target[v]
            } else {
                2.0 * PI - target[v]
            }
        })
        .collect();
    let l = lengths.as_slice();
    let (u0, eta) = initial_factors(mesh, l, options.scheme);
    let mut flow = Flow {
        tri: Triangulation::new(mesh, l),
        scheme: options.scheme,
        eta,
        theta_target,
        free: free.clone(),
    };
    let rule = Rule {
        armijo: options.armijo,
        flips: options.flips && options.scheme == Scheme::Yamabe,
        flip_limit: 50 * mesh.num_edges() + 1000,
    };
    let mut flip_log: Vec<Flip> = Vec::new();
    let mut u = u0.clone();
    if rule.flips {
        flow.tri
            .make_delaunay(&u, FLIP_TOL, rule.flip_limit, &mut flip_log)
            .map_err(|limit| FieldsError::RicciFlipLimit { limit })?;
    }
    let mut newton = Newton::new(&free);
    let mut ev = flow
        .eval(&u)
        .map_err(|(face, lengths)| FieldsError::RicciTriangleInequality {
            iteration: 0,
            face,
            lengths,
        })?;
    // circle packings: the energy relative to the start
    let mut energy = if options.scheme == Scheme::Yamabe {
        ev.energy
    } else {
        0.0
    };
    let mut step = 0.0;
    // the face that cut the last line search short (a trial step broke its triangle
    // inequality), if any
    let mut blocked: Option<usize> = None;
    let mut iteration = 0;
    loop {
        let g = flow.gradient(&ev);
        let err = g.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        observer(&RicciEvent {
            iteration,
            max_curvature_error: err,
            energy,
            step,
            flips: flip_log.len(),
        });
        if err < options.tolerance {
            break;
        }
        if iteration >= options.max_iterations {
            // the current metric is valid (every accepted step keeps every face Euclidean):
            // the cap is a non-convergence, whatever cut the last line search short; a flow
            // that stalled against a degenerating triangle names that triangle
            return Err(FieldsError::RicciNoConvergence {
                iterations: iteration,
                max_error: err,
                tolerance: options.tolerance,
                limiting_face: blocked,
            });
        }
        let delta = newton.step(&flow, &u, &g, flip_log.len(), iteration)?;
        let gd: f64 = g.iter().zip(&delta).map(|(a, b)| a * b).sum();
        let at = Point {
            u: &u,
            eval: &ev,
            energy,
        };
        match line_search(&mut flow, &at, &delta, gd, &rule, &mut flip_log)? {
            Ok(accepted) => {
                ev = accepted.eval;
                energy = accepted.energy;
                u = accepted.u;
                step = accepted.step;
                iteration += 1;
                blocked = accepted.blocked.map(|(face, _)| face);
            }
            Err((t, last_bad)) => {
                return Err(match last_bad {
                    Some((face, lengths)) => FieldsError::RicciTriangleInequality {
                        iteration,
                        face,
                        lengths,
                    },
                    None => FieldsError::RicciLineSearch {
                        iteration,
                        step: t,
                        max_error: err,
                    },
                });
            }
        }
    }
    let err = flow
        .gradient(&ev)
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let uf: Vec<f64> = u.iter().zip(&u0).map(|(a, b)| a - b).collect();
    Ok(flat_metric(
        &flow,
        &u,
        FlatMetric {
            n_vertices: n,
            faces: Vec::new(),
            twin: Vec::new(),
            halfedge_edge: Vec::new(),
            lengths: Vec::new(),
            u: uf,
            target,
            boundary_vertex,
            flips: flip_log,
            iterations: iteration,
            max_error: err,
            energy,
            scheme: options.scheme,
        },
    ))
}

/// The options, the number of lengths and the input metric (every face Euclidean).
fn validate(
    mesh: &SurfaceMesh,
    lengths: &EdgeLengths,
    options: &RicciOptions,
) -> Result<(), FieldsError> {
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        return Err(FieldsError::FieldInvalidParameter {
            name: "tolerance",
            value: options.tolerance.to_string(),
            reason: "must be positive and finite",
        });
    }
    if !(options.armijo > 0.0 && options.armijo < 1.0) {
        return Err(FieldsError::FieldInvalidParameter {
            name: "armijo",
            value: options.armijo.to_string(),
            reason: "must lie in (0, 1)",
        });
    }
    if lengths.as_slice().len() != mesh.num_edges() {
        return Err(FieldsError::FieldLengthMismatch {
            what: "edge lengths",
            expected: mesh.num_edges(),
            got: lengths.as_slice().len(),
        });
    }
    let l = lengths.as_slice();
    for f in 0..mesh.num_faces() {
        let fl = [0, 1, 2].map(|c| l[mesh.edge(3 * f + c)]);
        if stokes_dec::triangle::area(fl).is_none() {
            return Err(FieldsError::RicciTriangleInequality {
                iteration: 0,
                face: f,
                lengths: fl,
            });
        }
    }
    Ok(())
}

/// The vertices whose conformal factor moves: the used ones, boundary vertices only with the
/// geodesic-curvature condition; one pinned if that leaves every vertex free (the constant
/// kernel).
fn free_vertices(
    mesh: &SurfaceMesh,
    boundary_vertex: &[bool],
    boundary: BoundaryCondition,
) -> Vec<bool> {
    let n = mesh.num_vertices();
    let used = used_vertices(mesh);
    let mut free: Vec<bool> = (0..n)
        .map(|v| {
            used[v] && (!boundary_vertex[v] || boundary == BoundaryCondition::GeodesicCurvature)
        })
        .collect();
    if (0..n).all(|v| free[v] || !used[v]) {
        if let Some(v) = (0..n).find(|&v| used[v]) {
            free[v] = false; // pin: removes the constant kernel
        }
    }
    free
}

/// The starting conformal factors u₀ and the η of each edge for the circle-packing schemes
/// (Yamabe: u₀ = 0 and no η).
fn initial_factors(mesh: &SurfaceMesh, l: &[f64], scheme: Scheme) -> (Vec<f64>, Vec<f64>) {
    let n = mesh.num_vertices();
    let mut u0 = vec![0.0; n];
    let mut eta = Vec::new();
    match scheme {
        Scheme::Yamabe => {}
        Scheme::Tangential => {
            // r_i = mean over the faces at i of the incircle tangent length s − ℓ_opp
            let mut sum = vec![0.0; n];
            let mut cnt = vec![0usize; n];
            for f in 0..mesh.num_faces() {
                let fl = [0, 1, 2].map(|c| l[mesh.edge(3 * f + c)]);
                let s = 0.5 * (fl[0] + fl[1] + fl[2]);
                for c in 0..3 {
                    let v = mesh.origin(3 * f + c) as usize;
                    sum[v] += s - fl[(c + 1) % 3];
                    cnt[v] += 1;
                }
            }
            for v in 0..n {
                if cnt[v] > 0 {
                    u0[v] = (sum[v] / cnt[v] as f64).ln();
                }
            }
            eta = vec![1.0; mesh.num_edges()];
        }
        Scheme::Inversive => {
            let mut rmin = vec![f64::INFINITY; n];
            for (e, &le) in l.iter().enumerate() {
                for v in mesh.edge_vertices(e) {
                    rmin[v as usize] = rmin[v as usize].min(le / 3.0);
                }
            }
            for v in 0..n {
                if rmin[v].is_finite() {
                    u0[v] = rmin[v].ln();
                }
            }
            eta = (0..mesh.num_edges())
                .map(|e| {
                    let [a, b] = mesh.edge_vertices(e);
                    let (ra, rb) = (rmin[a as usize], rmin[b as usize]);
                    (l[e] * l[e] - ra * ra - rb * rb) / (2.0 * ra * rb)
                })
                .collect();
        }
    }
    (u0, eta)
}

/// `metric` with the final triangulation of the flow and its lengths at `u` filled in.
fn flat_metric(flow: &Flow, u: &[f64], metric: FlatMetric) -> FlatMetric {
    let t = &flow.tri;
    let nf = t.num_faces();
    let faces: Vec<[u32; 3]> = (0..nf)
        .map(|f| [t.vert[3 * f], t.vert[3 * f + 1], t.vert[3 * f + 2]])
        .collect();
    let mut lengths = vec![0.0; t.num_edges()];
    for f in 0..nf {
        let fl = flow.face_lengths(f, u);
        for c in 0..3 {
            lengths[t.edge[3 * f + c] as usize] = fl[c];
        }
    }
    FlatMetric {
        faces,
        twin: t.twin.clone(),
        halfedge_edge: t.edge.clone(),
        lengths,
        ..metric
    }
}

/// The edge endpoints of the current triangulation (for tests of the flip bookkeeping).
#[cfg(test)]
fn endpoints(t: &Triangulation) -> Vec<[u32; 2]> {
    (0..t.num_edges()).map(|e| t.edge_endpoints(e)).collect()
}

#[cfg(test)]
mod tests {
    use super::search::GAUSS8;
    use super::*;
    use stokes_complex::generators;

    #[test]
    fn hessian_matches_finite_differences_of_the_gradient_for_all_schemes() {
        let s = generators::icosphere(1).unwrap();
        let mesh = s.complex();
        let l = EdgeLengths::from_embedding(&s).unwrap();
        for scheme in [Scheme::Yamabe, Scheme::Tangential, Scheme::Inversive] {
            let n = mesh.num_vertices();
            let tri = Triangulation::new(mesh, l.as_slice());
            let eta = vec![1.3; mesh.num_edges()];
            let flow = Flow {
                tri,
                scheme,
                eta,
                theta_target: vec![2.0 * PI; n],
                free: vec![true; n],
            };
            let u: Vec<f64> = (0..n).map(|v| -1.0 + 0.01 * (v as f64).sin()).collect();
            let f = 7;
            let j = flow.face_jacobian(f, &u).unwrap();
            let verts = [0, 1, 2].map(|c| flow.tri.vert[3 * f + c] as usize);
            let angles = |u: &[f64]| {
                let (a, _) = angles_and_cotangents(flow.face_lengths(f, u)).unwrap();
                [a[1], a[2], a[0]]
            };
            for y in 0..3 {
                let h = 1e-6;
                let mut up = u.clone();
                let mut um = u.clone();
                up[verts[y]] += h;
                um[verts[y]] -= h;
                let (ap, am) = (angles(&up), angles(&um));
                for x in 0..3 {
                    let fd = (ap[x] - am[x]) / (2.0 * h);
                    assert!(
                        (fd - j[x][y]).abs() < 1e-7,
                        "{scheme:?} J[{x}][{y}] = {} vs {fd}",
                        j[x][y]
                    );
                    assert!(
                        (j[x][y] - j[y][x]).abs() < 1e-10,
                        "{scheme:?} not symmetric"
                    );
                }
            }
        }
    }

    #[test]
    fn yamabe_energy_gradient_is_the_curvature_error_and_flips_keep_it_continuous() {
        let s = generators::icosphere(1).unwrap();
        let mesh = s.complex();
        let l = EdgeLengths::from_embedding(&s).unwrap();
        let n = mesh.num_vertices();
        let mut flow = Flow {
            tri: Triangulation::new(mesh, l.as_slice()),
            scheme: Scheme::Yamabe,
            eta: Vec::new(),
            theta_target: (0..n).map(|v| 2.0 * PI - 0.1 * (v % 3) as f64).collect(),
            free: vec![true; n],
        };
        let u: Vec<f64> = (0..n).map(|v| 0.2 * (v as f64 * 0.7).sin()).collect();
        let mut log = Vec::new();
        flow.tri
            .make_delaunay(&u, FLIP_TOL, 10_000, &mut log)
            .unwrap();
        let e0 = flow.eval(&u).unwrap();
        let g = flow.gradient(&e0);
        for v in [0, 5, 17] {
            let h = 1e-6;
            let mut up = u.clone();
            let mut um = u.clone();
            up[v] += h;
            um[v] -= h;
            let fd = (flow.eval(&up).unwrap().energy - flow.eval(&um).unwrap().energy) / (2.0 * h);
            assert!((fd - g[v]).abs() < 1e-7, "vertex {v}: {fd} vs {}", g[v]);
        }
        // a big change of u forces flips; the energy is a function of u alone: evaluating it
        // on the Delaunay triangulation reached from two different starts agrees
        let u2: Vec<f64> = (0..n).map(|v| 1.5 * (v as f64 * 1.3).cos()).collect();
        let before = endpoints(&flow.tri);
        flow.tri
            .make_delaunay(&u2, FLIP_TOL, 10_000, &mut log)
            .unwrap();
        assert_ne!(before, endpoints(&flow.tri), "the test should flip");
        let ea = flow.eval(&u2).unwrap().energy;
        let mut fresh = Flow {
            tri: Triangulation::new(mesh, l.as_slice()),
            ..flow
        };
        let mut log2 = Vec::new();
        fresh
            .tri
            .make_delaunay(&u2, FLIP_TOL, 10_000, &mut log2)
            .unwrap();
        let eb = fresh.eval(&u2).unwrap().energy;
        assert!((ea - eb).abs() < 1e-9 * ea.abs().max(1.0), "{ea} vs {eb}");
    }

    #[test]
    fn yamabe_hessian_is_the_dec_cotan_laplacian_half_cot_convention() {
        let s = generators::icosphere(1).unwrap();
        let mesh = s.complex();
        let l = EdgeLengths::from_embedding(&s).unwrap();
        let n = mesh.num_vertices();
        let mut flow = Flow {
            tri: Triangulation::new(mesh, l.as_slice()),
            scheme: Scheme::Yamabe,
            eta: Vec::new(),
            theta_target: vec![2.0 * PI; n],
            free: vec![true; n],
        };
        let u: Vec<f64> = (0..n).map(|v| 0.3 * (v as f64 * 0.9).sin()).collect();
        flow.tri
            .make_delaunay(&u, FLIP_TOL, 10_000, &mut Vec::new())
            .unwrap();
        let nf = flow.tri.num_faces();
        let mut h = vec![vec![0.0; n]; n];
        let mut tris = Vec::new();
        let mut opp = Vec::new();
        for f in 0..nf {
            let j = flow.face_jacobian(f, &u).unwrap();
            let vs = [0, 1, 2].map(|c| flow.tri.vert[3 * f + c] as usize);
            for x in 0..3 {
                for y in 0..3 {
                    h[vs[x]][vs[y]] -= j[x][y];
                }
            }
            let fl = flow.face_lengths(f, &u);
            tris.push(vs.map(|v| v as u32));
            opp.push([fl[1], fl[2], fl[0]]);
        }
        let c = stokes_dec::cotan::assemble_intrinsic(n, &tris, &opp).unwrap();
        let lap = &c.laplacian;
        let (cp, ri, val) = (
            lap.symbolic().col_ptr(),
            lap.symbolic().row_idx(),
            lap.val(),
        );
        let mut dense = vec![vec![0.0; n]; n];
        for col in 0..n {
            for p in cp[col]..cp[col + 1] {
                dense[ri[p]][col] += val[p];
            }
        }
        for a in 0..n {
            for b in 0..n {
                assert!(
                    (h[a][b] - dense[a][b]).abs() < 1e-12,
                    "H[{a}][{b}] = {} vs L = {}",
                    h[a][b],
                    dense[a][b]
                );
            }
        }
    }

    #[test]
    fn gauss_legendre_rule_is_exact_to_degree_15() {
        for k in 0..=15 {
            let q: f64 = GAUSS8.iter().map(|&(x, w)| w * x.powi(k)).sum();
            assert!((q - 1.0 / (k + 1) as f64).abs() < 1e-15, "degree {k}");
        }
    }
}
