//! Ambrosio–Tortorelli on triangle meshes: denoising, segmentation and inpainting of the
//! face normals (Bonneel, Coeurjolly, Gueth, Lachaud 2018: denoising, segmentation, inpainting).
//!
//! **Denoising** ([`denoise_mesh`]), Bonneel et al.'s loop: from positions x⁽⁰⁾, k = 0,
//! 1. g = the unit face normals of x⁽ᵏ⁾, Hodge stars from x⁽ᵏ⁾;
//! 2. AT^{2,0} on g as 3-channel data ([`crate::surfaces::regularize_face_field`]): u a
//!    piecewise smooth normal field, v per vertex low along the sharp edges;
//! 3. positions updated to align the face normals with n = u/|u|: `vertex_iterations` steps
//!    (`first_vertex_iterations` in the first round)
//!    of the vertex update of Sun, Rosin, Martin and Langbein (2007, "Fast and effective
//!    feature-preserving mesh denoising", eq. 5; Taubin's least-squares update):
//!    `xᵢ ← xᵢ + (1/|Fᵢ|) Σ_{f ∋ i} n_f (n_f · (c_f − xᵢ))`, Fᵢ the faces at vertex i, c_f the
//!    centroid of face f recomputed every step. Each step moves every vertex towards the
//!    planes through its faces' centroids with normals n_f (the gradient step of
//!    Σ_f Σ_{i∈f} (n_f·(c_f − xᵢ))²). A face touching the discontinuity set (a corner
//!    with v < ½) has a u tied weakly or not at all to its neighbours — at a cube's corner
//!    all three edges of a triangle may be cut, and its u is its own noisy datum; from round
//!    `snap_from` on such a face aims instead at the normal of the face off the set, near
//!    it, whose plane its corners fit best (it joins the side its corners lie on);
//! 4. k ← k + 1, until the largest vertex move of a round is below `tol` mean edge lengths
//!    or `outer_iterations` rounds are done.
//!
//! The first round runs the whole ε schedule; later rounds start from the previous u and v
//! and run the last ε only (the stars changed little). Only positions move: the vertex
//! count, the vertex order and the face list are kept.
//!
//! **Units.** Every AT step runs on the mesh scaled by 1/h, h the mean edge length of the
//! input, so ε (and α, λ, `tol`) are in units of the mean edge length and the defaults do not
//! depend on the size of the object: they were tuned on a cube meshed with 12 edges per side
//! and Gaussian vertex noise of σ = 0.5%–2% of its side (tests/surfaces.rs).
//!
//! **Hodge stars.** The cross term couples the faces across edge e with weight
//! |e|/|⋆e| = 1/⋆₁(e), which must be positive. The circumcentric ⋆₁ = ½(cot α + cot β) is
//! zero on the diagonal of a square split in two right triangles and negative where the two
//! opposite angles sum past 180°, as they do all over a noisy mesh; so the default is the
//! barycentric dual ([`MeshDual::Barycentric`]: ⋆₁(e) = Σₜ 2|t|/(3|e|²) > 0, ⋆₂ = 1/|t|), and
//! [`MeshDual::Circumcentric`] (Bonneel et al.'s choice) is checked and refused with
//! [`PhaseFieldError::NonPositiveStar`] naming the first bad edge.
//!
//! **Segmentation** ([`segment_mesh`]): v (per vertex, averaged on edges) as the merge
//! probability of the two faces of each edge: faces joined across edges with v ≥ the
//! threshold are regions, and regions under a minimum size are merged
//! ([`crate::segment::segment`]).
//!
//! **Inpainting** ([`inpaint_mesh`]): the faces of a mask are unknown: α = 0 there, so AT
//! fills u in from the known faces around, with a discontinuity where the cheapest cut runs
//! (continuing a sharp edge straight across the hole); the vertices that touch only unknown
//! faces start from the plain hole filling of [`fill_hole`] (a membrane: each the mean of its
//! neighbours) and are then moved by the vertex update, the others stay. Plain filling
//! rounds a sharp edge off; the AT normals restore it (tested).
//!
//! **Inpainting against plain hole filling**, measured on the built-in problem of
//! `stokes mesh-inpaint` (the cube with 12 squares per side, the 40 faces within 0.22 of the
//! midpoint of one edge unknown and their inner vertices scrambled): the worst face-normal
//! error over the hole is 50.9° after the membrane filling — the edge becomes a smooth
//! bulge — and 0.55° after AT inpainting (4 rounds), the edge continued straight across.
//!
//! **Measured denoising** (tests/surfaces.rs, the 12-per-side cube, default options, seeds
//! 1–5): mean face-normal error 6.2° → 0.15° at σ = 0.5% of the side, 12° → 0.2° at 1%,
//! 25–27° → 0.95–1.7° at 2%, in 4 to 8 rounds; at 0.5% and 1% every dihedral angle at the
//! cube's edges is within 1° of 90°, at 2% within 2° for four seeds of five. With the fifth
//! (σ ≈ ¼ of the mean edge length) the crease near one corner ends up one row of faces away
//! from the original mesh edges (AT's discontinuity set cuts across the corner, as the
//! length term of Mumford–Shah favours): the surface is a sharp cube again, but its crease
//! there runs along other mesh edges.

use crate::model::{DEFAULT_EPSILONS, Event, Schedule};
use crate::segment::{SegmentOptions, Segmentation, segment};
use crate::surfaces::{
    FaceField, WarmStart, angle_deg, face_mean, from_channels_unit, norm, regularize_face_field,
    to_channels,
};
use crate::{PhaseFieldError, SolverStrategy};
use faer::sparse::{SparseColMat, Triplet};
use std::sync::Arc;
use stokes_complex::{Embedded, SurfaceMesh};
use stokes_dec::solve::DirichletSystem;
use stokes_dec::{
    Barycentric, Calculus, Circumcentric, D1, Dim2, DualStructure, IntrinsicDelaunay,
};

/// The dual structure (so the Hodge stars) of the AT steps on a mesh. Any
/// [`DualStructure`] can be used ([`MeshDual::Custom`]); every dual but the barycentric one is
/// checked for a positive ⋆₁ on interior edges first.
#[derive(Clone, Default)]
pub enum MeshDual {
    /// Barycentric dual: every star positive, on any mesh. The default.
    #[default]
    Barycentric,
    /// Circumcentric dual (Bonneel et al. 2018's): refused where an interior ⋆₁ is not positive.
    Circumcentric,
    /// The intrinsic Delaunay dual of stokes-dec ([`stokes_dec::IntrinsicDelaunay`]): ⋆₀ of
    /// the intrinsic Delaunay triangulation, its documented positive ⋆₁ rule on the input's
    /// edges, the input's ⋆₂.
    IntrinsicDelaunay,
    /// Any other dual structure.
    Custom(Arc<dyn DualStructure>),
}

impl MeshDual {
    /// The dual structure itself.
    pub fn structure(&self) -> Arc<dyn DualStructure> {
        match self {
            MeshDual::Barycentric => Arc::new(Barycentric),
            MeshDual::Circumcentric => Arc::new(Circumcentric),
            MeshDual::IntrinsicDelaunay => Arc::new(IntrinsicDelaunay::default()),
            MeshDual::Custom(d) => d.clone(),
        }
    }

    /// Its name (`"barycentric"`, `"circumcentric"`, `"intrinsic-delaunay"`, or the custom
    /// structure's [`DualStructure::name`]).
    pub fn name(&self) -> String {
        self.structure().name().to_string()
    }
}

impl std::fmt::Debug for MeshDual {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MeshDual::Custom(d) => write!(f, "Custom({:?})", d.name()),
            other => write!(f, "{}", other.name()),
        }
    }
}

/// Equal variants; two custom duals are equal when they are the same shared structure.
impl PartialEq for MeshDual {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (MeshDual::Custom(a), MeshDual::Custom(b)) => Arc::ptr_eq(a, b),
            (a, b) => std::mem::discriminant(a) == std::mem::discriminant(b),
        }
    }
}

/// The parameters of the mesh methods; lengths in units of the mean edge length.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshOptions {
    /// The fidelity weight α. Default 0.02.
    pub alpha: f64,
    /// λ. Default 0.05.
    pub lambda: f64,
    /// The ε schedule of the first round. Default `[2, 1, 0.5, 0.25]`.
    pub epsilons: Vec<f64>,
    /// Per ε, the stopping tolerance on the change of v and the maximum alternations
    /// (defaults 1e-2 and 10).
    pub at_tol: f64,
    /// See `at_tol`.
    pub at_max_iter: usize,
    /// The most rounds (normals → AT → positions). Default 8.
    pub outer_iterations: usize,
    /// Vertex-update steps per round. Default 20.
    pub vertex_iterations: usize,
    /// Vertex-update steps of the first round, whose normals come from the noisiest data.
    /// Default 5.
    pub first_vertex_iterations: usize,
    /// The first round whose faces inside the discontinuity set aim at a neighbour's
    /// normal (module documentation, step 3); before it they aim at their own u. The
    /// choice fits planes to the current positions, so it waits until two rounds have
    /// denoised them. Default 3.
    pub snap_from: usize,
    /// Stop when no vertex moved more than this (mean edge lengths) in a round. Default 0.01.
    pub tol: f64,
    /// The dual structure.
    pub dual: MeshDual,
    /// The linear solver of the AT systems. Default: conjugate gradients with incomplete
    /// Cholesky to a relative residual of 1e-4 (the normals need no more digits: 1e-6, the
    /// image default, changes the mean normal errors of the test cubes by under 0.05°).
    pub solver: SolverStrategy,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            alpha: 0.02,
            lambda: 0.05,
            epsilons: DEFAULT_EPSILONS.to_vec(),
            at_tol: 1e-2,
            at_max_iter: 10,
            outer_iterations: 8,
            vertex_iterations: 20,
            first_vertex_iterations: 5,
            snap_from: 3,
            tol: 0.01,
            dual: MeshDual::Barycentric,
            solver: SolverStrategy::Cg {
                rtol: 1e-4,
                max_iterations: 2000,
                preconditioner: crate::Preconditioner::IncompleteCholesky,
            },
        }
    }
}

/// What one round did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoundRecord {
    /// The round, from 1.
    pub round: usize,
    /// AT alternations in this round.
    pub alternations: usize,
    /// The largest vertex move of the round, in mean edge lengths.
    pub max_move: f64,
    /// Whether every ε stage of the round's AT alternation converged (the change of v fell
    /// below [`MeshOptions::at_tol`]) rather than stopping at [`MeshOptions::at_max_iter`].
    pub at_converged: bool,
    /// Faces whose regularised normal u was (numerically) zero in this round, so without a
    /// direction: they kept their current face normal
    /// ([`crate::surfaces::from_channels_unit`]).
    pub zero_normals: usize,
}

/// Progress of the mesh methods.
#[derive(Debug)]
pub enum MeshEvent<'a> {
    /// An event of the AT model in round `round` (from 1) of at most `rounds`.
    At {
        /// The round.
        round: usize,
        /// The most rounds.
        rounds: usize,
        /// The model's event.
        event: Event<'a>,
    },
    /// A round is done.
    Round(&'a RoundRecord),
}

/// The result of [`denoise_mesh`] and [`inpaint_mesh`].
#[derive(Clone, Debug, PartialEq)]
pub struct MeshRestoration {
    /// The new positions (same vertex order).
    pub positions: Vec<[f64; 3]>,
    /// The regularised unit normal u/|u| per face, from the last round.
    pub normals: Vec<[f64; 3]>,
    /// v per vertex from the last round: low on sharp edges.
    pub v: Vec<f64>,
    /// v per face (the mean over its corners).
    pub face_v: Vec<f64>,
    /// Rounds done.
    pub iterations: usize,
    /// Whether the loop stopped because no vertex moved more than [`MeshOptions::tol`] in
    /// the last round (false: it stopped at [`MeshOptions::outer_iterations`]).
    pub converged: bool,
    /// The faces (increasing) whose regularised normal was (numerically) zero in the last
    /// round and kept the face normal instead (see [`RoundRecord::zero_normals`]).
    pub zero_normals: Vec<usize>,
    /// One record per round.
    pub rounds: Vec<RoundRecord>,
    /// The mean edge length of the input, the length unit of the parameters.
    pub mean_edge_length: f64,
}

/// The triangles of a surface mesh.
///
/// # Errors
/// [`PhaseFieldError::NotTriangle`] naming the first face that is not a triangle.
pub fn triangles(mesh: &SurfaceMesh) -> Result<Vec<[usize; 3]>, PhaseFieldError> {
    (0..mesh.num_faces())
        .map(|f| {
            let v = mesh.face_vertices(f);
            if v.len() != 3 {
                return Err(PhaseFieldError::NotTriangle {
                    face: f,
                    vertices: v.len(),
                });
            }
            Ok([v[0] as usize, v[1] as usize, v[2] as usize])
        })
        .collect()
}

/// The mean edge length h = (1/|E|) Σₑ |e|.
pub fn mean_edge_length(mesh: &SurfaceMesh, positions: &[[f64; 3]]) -> f64 {
    let ne = mesh.num_edges();
    let s: f64 = (0..ne)
        .map(|e| {
            let [a, b] = mesh.edge_vertices(e);
            norm(sub(positions[b as usize], positions[a as usize]))
        })
        .sum();
    s / ne.max(1) as f64
}

/// Unit normals n = (b − a) × (c − a)/|…| of triangles [a, b, c] (counter-clockwise seen
/// from the side n points to) and their areas |…|/2.
///
/// # Errors
/// [`PhaseFieldError::DegenerateFace`] for a face of area ≤ 10⁻¹² h² (h the mean of its
/// edge lengths) or a non-finite one.
pub fn face_normals(
    tris: &[[usize; 3]],
    positions: &[[f64; 3]],
) -> Result<(Vec<[f64; 3]>, Vec<f64>), PhaseFieldError> {
    let mut normals = Vec::with_capacity(tris.len());
    let mut areas = Vec::with_capacity(tris.len());
    for (f, t) in tris.iter().enumerate() {
        let (a, b, c) = (positions[t[0]], positions[t[1]], positions[t[2]]);
        let n = cross(sub(b, a), sub(c, a));
        let l = norm(n);
        let h = (norm(sub(b, a)) + norm(sub(c, b)) + norm(sub(a, c))) / 3.0;
        if !(l.is_finite() && l > 2e-12 * h * h) {
            return Err(PhaseFieldError::DegenerateFace {
                face: f,
                area: l / 2.0,
            });
        }
        normals.push([n[0] / l, n[1] / l, n[2] / l]);
        areas.push(l / 2.0);
    }
    Ok((normals, areas))
}

/// A cube `[0, 1]³` meshed with `n × n` squares per side, each split in two triangles along
/// the diagonal from its (0, 0) to its (1, 1) corner (in the side's (b, c) axes, with
/// e_b × e_c the outward normal), oriented outward: 6n² + 2 vertices (the lattice points on the
/// surface, x fastest), 12n² faces (side by side: −x, +x, −y, +y, −z, +z).
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] for `n = 0` or `n > 1000`.
pub fn cube_mesh(n: usize) -> Result<Embedded<SurfaceMesh>, PhaseFieldError> {
    if n == 0 || n > 1000 {
        return Err(PhaseFieldError::InvalidParameter {
            name: "subdivisions",
            value: n.to_string(),
            reason: "must be 1 to 1000",
        });
    }
    let m = n + 1;
    let mut id = vec![u32::MAX; m * m * m];
    let mut positions = Vec::new();
    for k in 0..m {
        for j in 0..m {
            for i in 0..m {
                if [i, j, k].iter().any(|&c| c == 0 || c == n) {
                    id[i + m * (j + m * k)] = positions.len() as u32;
                    let s = 1.0 / n as f64;
                    positions.push([i as f64 * s, j as f64 * s, k as f64 * s]);
                }
            }
        }
    }
    let mut tris = Vec::with_capacity(12 * n * n);
    for a in 0..3 {
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        for side in [0, n] {
            for q in 0..n {
                for p in 0..n {
                    let at = |dp: usize, dq: usize| {
                        let mut x = [0usize; 3];
                        x[a] = side;
                        x[b] = p + dp;
                        x[c] = q + dq;
                        id[x[0] + m * (x[1] + m * x[2])]
                    };
                    let (p00, p10, p11, p01) = (at(0, 0), at(1, 0), at(1, 1), at(0, 1));
                    if side == n {
                        tris.push([p00, p10, p11]);
                        tris.push([p00, p11, p01]);
                    } else {
                        tris.push([p00, p11, p10]);
                        tris.push([p00, p01, p11]);
                    }
                }
            }
        }
    }
    let sm = SurfaceMesh::from_triangles(positions.len(), &tris)?;
    Ok(Embedded::new(sm, positions)?)
}

/// The mesh with independent Gaussian noise N(0, σ²) added to every vertex coordinate
/// (deterministic for a seed, [`crate::synthetic::Rng`]).
///
/// # Errors
/// [`PhaseFieldError::NonPositive`] for σ < 0 or non-finite.
pub fn add_vertex_noise(
    mesh: &Embedded<SurfaceMesh>,
    sigma: f64,
    seed: u64,
) -> Result<Embedded<SurfaceMesh>, PhaseFieldError> {
    if !(sigma.is_finite() && sigma >= 0.0) {
        return Err(PhaseFieldError::NonPositive {
            name: "noise sigma",
            value: sigma,
        });
    }
    let mut rng = crate::synthetic::Rng::new(seed);
    let p: Vec<[f64; 3]> = mesh
        .positions()
        .iter()
        .map(|x| {
            [
                x[0] + sigma * rng.normal(),
                x[1] + sigma * rng.normal(),
                x[2] + sigma * rng.normal(),
            ]
        })
        .collect();
    Ok(Embedded::new(mesh.complex().clone(), p)?)
}

/// The faces at each vertex, as offsets and face ids (CSR).
fn vertex_faces(nv: usize, tris: &[[usize; 3]]) -> (Vec<usize>, Vec<usize>) {
    let mut ptr = vec![0usize; nv + 1];
    for t in tris {
        for &i in t {
            ptr[i + 1] += 1;
        }
    }
    for i in 0..nv {
        ptr[i + 1] += ptr[i];
    }
    let mut fill = ptr.clone();
    let mut idx = vec![0usize; ptr[nv]];
    for (f, t) in tris.iter().enumerate() {
        for &i in t {
            idx[fill[i]] = f;
            fill[i] += 1;
        }
    }
    (ptr, idx)
}

/// `steps` vertex updates (Sun et al. 2007, see the module documentation) towards the face
/// normals `n`, moving only the vertices with `movable[i]`; returns the largest total move.
pub fn align_positions(
    tris: &[[usize; 3]],
    positions: &mut [[f64; 3]],
    n: &[[f64; 3]],
    movable: Option<&[bool]>,
    steps: usize,
) -> f64 {
    let nv = positions.len();
    let (ptr, idx) = vertex_faces(nv, tris);
    let start = positions.to_vec();
    let mut centroid = vec![[0.0; 3]; tris.len()];
    for _ in 0..steps {
        for (c, t) in centroid.iter_mut().zip(tris) {
            let (a, b, d) = (positions[t[0]], positions[t[1]], positions[t[2]]);
            *c = std::array::from_fn(|k| (a[k] + b[k] + d[k]) / 3.0);
        }
        for (i, x) in positions.iter_mut().enumerate() {
            if movable.is_some_and(|m| !m[i]) || ptr[i] == ptr[i + 1] {
                continue;
            }
            let mut d = [0.0; 3];
            for &f in &idx[ptr[i]..ptr[i + 1]] {
                let nf = n[f];
                let s = dot(nf, sub(centroid[f], *x));
                for k in 0..3 {
                    d[k] += s * nf[k];
                }
            }
            let w = 1.0 / (ptr[i + 1] - ptr[i]) as f64;
            for k in 0..3 {
                x[k] += w * d[k];
            }
        }
    }
    positions
        .iter()
        .zip(&start)
        .map(|(a, b)| norm(sub(*a, *b)))
        .fold(0.0, f64::max)
}

/// The normals the vertex update aims at: u/|u|, except on the faces touching the
/// discontinuity set (a corner with v < ½), whose u is weakly tied to the neighbours or
/// not at all. Such a face takes the normal u_g of a settled face g sharing a vertex with
/// it, the one whose plane (through its centroid c_g, normal u_g) its corners fit best —
/// the least Σ_{i ∈ f} (u_g · (xᵢ − c_g))² (it joins the side its corners lie on). The faces
/// off the set are settled first; the others settle in passes outwards from them (at most
/// four), each taking its normal from faces settled before.
fn snap_crack_faces(
    tris: &[[usize; 3]],
    x: &[[f64; 3]],
    n: &[[f64; 3]],
    v: &[f64],
) -> Vec<[f64; 3]> {
    // a face is uncertain when a corner lies on the discontinuity set
    let crack: Vec<bool> = tris.iter().map(|t| t.iter().any(|&i| v[i] < 0.5)).collect();
    let mut out = n.to_vec();
    if !crack.iter().any(|&c| c) {
        return out;
    }
    let (ptr, idx) = vertex_faces(x.len(), tris);
    let centroid = |g: usize| -> [f64; 3] {
        std::array::from_fn(|k| (x[tris[g][0]][k] + x[tris[g][1]][k] + x[tris[g][2]][k]) / 3.0)
    };
    // passes outwards from the certain faces: a face is settled once a settled face shares
    // a vertex with it
    let mut settled: Vec<bool> = crack.iter().map(|&c| !c).collect();
    for _ in 0..4 {
        let mut next = settled.clone();
        let mut changed = false;
        for f in 0..tris.len() {
            if settled[f] {
                continue;
            }
            let mut best: Option<(f64, usize)> = None;
            for &i in &tris[f] {
                for &g in &idx[ptr[i]..ptr[i + 1]] {
                    if !settled[g] {
                        continue;
                    }
                    // how far the corners of f are from the plane of g
                    let c = centroid(g);
                    let d: f64 = tris[f]
                        .iter()
                        .map(|&p| dot(out[g], sub(x[p], c)).powi(2))
                        .sum();
                    if best.is_none_or(|(bd, _)| d < bd) {
                        best = Some((d, g));
                    }
                }
            }
            if let Some((_, g)) = best {
                out[f] = out[g];
                next[f] = true;
                changed = true;
            }
        }
        settled = next;
        if !changed {
            break;
        }
    }
    out
}

fn check_options(o: &MeshOptions) -> Result<(), PhaseFieldError> {
    crate::error::positive("alpha", o.alpha)?;
    crate::error::positive("lambda", o.lambda)?;
    crate::error::positive("tol", o.tol)?;
    if o.outer_iterations == 0 {
        return Err(PhaseFieldError::InvalidParameter {
            name: "iterations",
            value: "0".into(),
            reason: "at least one round is needed",
        });
    }
    Ok(())
}

/// One AT step on the mesh with positions `x` scaled by 1/h.
#[allow(clippy::too_many_arguments)]
fn at_round(
    mesh: &SurfaceMesh,
    x: &[[f64; 3]],
    h: f64,
    normals: &[[f64; 3]],
    known: Option<&[bool]>,
    o: &MeshOptions,
    schedule: &Schedule,
    start: Option<WarmStart<'_>>,
    mut observer: impl FnMut(Event<'_>),
) -> Result<FaceField, PhaseFieldError> {
    let scaled: Vec<[f64; 3]> = x.iter().map(|p| [p[0] / h, p[1] / h, p[2] / h]).collect();
    let emb = Embedded::new(mesh.clone(), scaled)?;
    let data = to_channels(normals);
    let calc = Calculus::<_, Dim2>::with_dual(&emb, o.dual.structure())?;
    if o.dual != MeshDual::Barycentric {
        check_positive_star1(mesh, &calc)?;
    }
    regularize_face_field(
        &calc,
        &data,
        known,
        o.alpha,
        schedule,
        o.solver,
        start,
        &mut observer,
    )
}

/// [`PhaseFieldError::NonPositiveStar`] naming the first interior edge whose ⋆₁ is not
/// positive (below 1e-9 of the largest).
fn check_positive_star1<G: stokes_dec::Geometry>(
    mesh: &SurfaceMesh,
    calc: &Calculus<G, Dim2>,
) -> Result<(), PhaseFieldError> {
    let star = calc.star::<D1>()?;
    let d = star
        .matrix()
        .diagonal()
        .map(<[f64]>::to_vec)
        .unwrap_or_default();
    let big = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (e, &s) in d.iter().enumerate() {
        if !mesh.is_boundary_edge(e) && !(s > 1e-9 * big) {
            return Err(PhaseFieldError::NonPositiveStar {
                dual: calc.dual_name().into(),
                edge: e,
                value: s,
            });
        }
    }
    Ok(())
}

/// The shared loop of denoising and inpainting.
fn restore(
    mesh: &Embedded<SurfaceMesh>,
    known: Option<&[bool]>,
    movable: Option<&[bool]>,
    positions: Vec<[f64; 3]>,
    o: &MeshOptions,
    mut observer: impl FnMut(MeshEvent<'_>),
) -> Result<MeshRestoration, PhaseFieldError> {
    check_options(o)?;
    let sm = mesh.complex();
    let tris = triangles(sm)?;
    let h = mean_edge_length(sm, &positions);
    crate::error::positive("mean edge length", h)?;
    let mut x = positions;
    let full = Schedule {
        epsilons: o.epsilons.clone(),
        lambdas: vec![o.lambda],
        tol: o.at_tol,
        max_iter: o.at_max_iter,
    };
    full.validate()?;
    let last = Schedule {
        epsilons: vec![*o.epsilons.last().unwrap_or(&0.25)],
        ..full.clone()
    };
    let mut state: Option<FaceField> = None;
    let mut rounds = Vec::new();
    let mut normals = Vec::new();
    let mut zero_normals = Vec::new();
    let mut converged = false;
    for round in 1..=o.outer_iterations {
        let (g, _) = face_normals(&tris, &x)?;
        let schedule = if state.is_some() { &last } else { &full };
        let start = state.as_ref().map(|s| WarmStart { u: &s.u, v: &s.v });
        let r = at_round(sm, &x, h, &g, known, o, schedule, start, |event| {
            observer(MeshEvent::At {
                round,
                rounds: o.outer_iterations,
                event,
            })
        })?;
        let unit = from_channels_unit(&r.u, &g)?;
        normals = unit.vectors;
        zero_normals = unit.zero;
        let target = if round >= o.snap_from {
            snap_crack_faces(&tris, &x, &normals, &r.v)
        } else {
            normals.clone()
        };
        let steps = if round == 1 {
            o.first_vertex_iterations
        } else {
            o.vertex_iterations
        };
        let moved = align_positions(&tris, &mut x, &target, movable, steps) / h;
        let rec = RoundRecord {
            round,
            alternations: r.report.iterations,
            max_move: moved,
            at_converged: r.report.stages.iter().all(|s| s.converged),
            zero_normals: zero_normals.len(),
        };
        observer(MeshEvent::Round(&rec));
        rounds.push(rec);
        state = Some(r);
        if moved < o.tol {
            converged = true;
            break;
        }
    }
    let v = state.map(|s| s.v).unwrap_or_default();
    let face_v = face_mean(sm, &v)?;
    Ok(MeshRestoration {
        positions: x,
        normals,
        v,
        face_v,
        iterations: rounds.len(),
        converged,
        zero_normals,
        rounds,
        mean_edge_length: h,
    })
}

/// Denoises a triangle mesh by Bonneel et al.'s loop (module documentation): only positions move.
///
/// # Errors
/// [`PhaseFieldError::NotTriangle`], [`PhaseFieldError::DegenerateFace`],
/// [`PhaseFieldError::NonPositiveStar`] (circumcentric dual), invalid options, the model's
/// errors; [`PhaseFieldError::NonFiniteResult`] naming a face whose regularised normal is not
/// finite.
pub fn denoise_mesh(
    mesh: &Embedded<SurfaceMesh>,
    options: &MeshOptions,
    observer: impl FnMut(MeshEvent<'_>),
) -> Result<MeshRestoration, PhaseFieldError> {
    restore(
        mesh,
        None,
        None,
        mesh.positions().to_vec(),
        options,
        observer,
    )
}

/// The known-face flags of a mask given as unknown face ids.
///
/// # Errors
/// [`PhaseFieldError::FaceOutOfRange`] for an id ≥ the face count.
pub fn known_faces(faces: usize, unknown: &[usize]) -> Result<Vec<bool>, PhaseFieldError> {
    let mut known = vec![true; faces];
    for &f in unknown {
        if f >= faces {
            return Err(PhaseFieldError::FaceOutOfRange { face: f, faces });
        }
        known[f] = false;
    }
    Ok(known)
}

/// The vertices all of whose faces are unknown (the inside of the holes).
fn inner_vertices(tris: &[[usize; 3]], nv: usize, known: &[bool]) -> Vec<bool> {
    let mut inner = vec![true; nv];
    let mut used = vec![false; nv];
    for (t, &k) in tris.iter().zip(known) {
        for &i in t {
            used[i] = true;
            if k {
                inner[i] = false;
            }
        }
    }
    inner.iter().zip(&used).map(|(a, b)| *a && *b).collect()
}

/// Plain hole filling: the vertices that touch only `unknown` faces get the membrane
/// positions, the solution of Σ_{j ~ i} (xⱼ − xᵢ) = 0 (each the mean of its edge neighbours,
/// uniform weights) with every other vertex fixed — one sparse Cholesky solve
/// ([`DirichletSystem`]) for the three coordinates. It interpolates smoothly and so rounds a
/// sharp edge off.
///
/// # Errors
/// [`PhaseFieldError::FaceOutOfRange`], [`PhaseFieldError::NotTriangle`],
/// [`PhaseFieldError::Dec`] when a hole has no known vertex around it.
pub fn fill_hole(
    mesh: &Embedded<SurfaceMesh>,
    unknown: &[usize],
) -> Result<Vec<[f64; 3]>, PhaseFieldError> {
    let sm = mesh.complex();
    let tris = triangles(sm)?;
    let nv = sm.num_vertices();
    let known = known_faces(tris.len(), unknown)?;
    let inner = inner_vertices(&tris, nv, &known);
    let mut x = mesh.positions().to_vec();
    if !inner.iter().any(|&b| b) {
        return Ok(x);
    }
    let mut trips = Vec::with_capacity(4 * sm.num_edges() + nv);
    let mut deg = vec![0.0; nv];
    for e in 0..sm.num_edges() {
        let [a, b] = sm.edge_vertices(e);
        let (a, b) = (a as usize, b as usize);
        trips.push(Triplet::new(a, b, -1.0));
        trips.push(Triplet::new(b, a, -1.0));
        deg[a] += 1.0;
        deg[b] += 1.0;
    }
    for (i, d) in deg.iter().enumerate() {
        // an isolated vertex gets 1 so that the matrix stays definite (it is fixed anyway)
        trips.push(Triplet::new(i, i, if *d > 0.0 { *d } else { 1.0 }));
    }
    let a = SparseColMat::<usize, f64>::try_new_from_triplets(nv, nv, &trips).map_err(|e| {
        PhaseFieldError::Dec(stokes_dec::DecError::LinearAlgebra(format!(
            "membrane matrix: {e:?}"
        )))
    })?;
    let fixed: Vec<usize> = (0..nv).filter(|&i| !inner[i]).collect();
    let sys = DirichletSystem::new(&a, &fixed)?;
    let zero = vec![0.0; nv];
    for k in 0..3 {
        let values: Vec<f64> = fixed.iter().map(|&i| x[i][k]).collect();
        let s = sys.solve(&zero, &values)?;
        for (p, xs) in x.iter_mut().zip(s) {
            p[k] = xs;
        }
    }
    Ok(x)
}

/// Inpaints a triangle mesh over the `unknown` faces (module documentation): plain hole
/// filling first ([`fill_hole`]), then the denoising loop with α = 0 on the unknown faces,
/// moving only the vertices that touch unknown faces alone.
///
/// # Errors
/// [`PhaseFieldError::FaceOutOfRange`]; [`PhaseFieldError::InvalidParameter`] when every
/// face is unknown; as [`denoise_mesh`] and [`fill_hole`].
pub fn inpaint_mesh(
    mesh: &Embedded<SurfaceMesh>,
    unknown: &[usize],
    options: &MeshOptions,
    observer: impl FnMut(MeshEvent<'_>),
) -> Result<MeshRestoration, PhaseFieldError> {
    let sm = mesh.complex();
    let tris = triangles(sm)?;
    let known = known_faces(tris.len(), unknown)?;
    if !known.iter().any(|&k| k) {
        return Err(PhaseFieldError::InvalidParameter {
            name: "mask",
            value: format!("all {} faces", tris.len()),
            reason: "some faces must be known",
        });
    }
    let inner = inner_vertices(&tris, sm.num_vertices(), &known);
    let x = fill_hole(mesh, unknown)?;
    restore(mesh, Some(&known), Some(&inner), x, options, observer)
}

/// The parameters of [`segment_mesh`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshSegmentOptions {
    /// Faces are joined across edges whose v (mean of the endpoints) is at least this.
    /// Default 0.5.
    pub threshold: f64,
    /// Regions with fewer faces than this fraction of all faces (and at least 16 faces) are
    /// merged into the neighbour they share most edges with. Default 0.01.
    pub min_fraction: f64,
}

impl Default for MeshSegmentOptions {
    fn default() -> Self {
        MeshSegmentOptions {
            threshold: 0.5,
            min_fraction: 0.01,
        }
    }
}

/// Segments a mesh: denoises it ([`denoise_mesh`]), then labels the faces by v
/// ([`MeshSegmentOptions`]). Returns both results.
///
/// # Errors
/// As [`denoise_mesh`]; [`PhaseFieldError::InvalidParameter`] for a non-finite threshold or
/// a fraction outside [0, 1].
pub fn segment_mesh(
    mesh: &Embedded<SurfaceMesh>,
    options: &MeshOptions,
    seg: &MeshSegmentOptions,
    observer: impl FnMut(MeshEvent<'_>),
) -> Result<(MeshRestoration, Segmentation), PhaseFieldError> {
    if !(0.0..=1.0).contains(&seg.min_fraction) {
        return Err(PhaseFieldError::InvalidParameter {
            name: "min-fraction",
            value: seg.min_fraction.to_string(),
            reason: "must be in [0, 1]",
        });
    }
    let r = denoise_mesh(mesh, options, observer)?;
    let nf = mesh.complex().num_faces();
    let min_size = ((seg.min_fraction * nf as f64).ceil() as usize).max(16);
    let s = segment(
        mesh.complex(),
        crate::Variant::U2V0,
        &r.v,
        &SegmentOptions {
            threshold: seg.threshold,
            min_size,
        },
    )?;
    Ok((r, s))
}

/// The mean angle (degrees) between two lists of unit normals.
pub fn mean_angle_deg(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let s: f64 = a.iter().zip(b).map(|(x, y)| angle_deg(*x, *y)).sum();
    s / a.len().max(1) as f64
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
