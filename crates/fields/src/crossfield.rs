//! Cross fields with prescribed singularities by the flat-metric method (Gu 2024, "Cross
//! Field Construction Algorithm"), and generator loops as dual loops of faces.
//!
//! # The flat-metric method
//!
//! Given cones `λᵢ` (quarter turns, integers `λᵢ ≤ 3`, `Σ λᵢ = 4χ` — the index theorem (14)
//! of the seed, checked with typed errors carrying the sum):
//!
//! 1. **Flat metric.** Ricci flow ([`crate::ricci::ricci_flow`], Yamabe scheme) to the target
//!    curvature `K̄ᵢ = λᵢ π/2` (0 elsewhere), on the input triangulation (no Ptolemy flips,
//!    so that the flat metric lives on the input faces; if the flow needs flips the call fails
//!    with [`FieldsError::FieldUnsupported`]).
//! 2. **Holonomy of the flat metric.** Its Levi-Civita connection ([`Connection`] of the flat
//!    lengths) has holonomy `λᵢπ/2 ≡ 0 (mod π/2)` around every vertex, so a cross is parallel
//!    around every contractible loop. Around the `2g` fundamental-group generators
//!    ([`stokes_topology::fundamental_group_generators`] from a base vertex, turned into dual
//!    loops by [`dual_loop`]) a transported cross comes back rotated by `βₖ`, taken in
//!    (−π/4, π/4] (counter-clockwise positive with respect to the surface orientation).
//! 3. **Harmonic correction.** The 1-form on dual edges of least norm that is closed (zero
//!    sum around every vertex) and has period `−βₖ` on the `k`-th generator — the harmonic
//!    1-form `ω = −Σ βₖ ω̃ₖ` of the dual basis `∫_{γᵢ} ω̃ⱼ = δᵢⱼ`, computed by the least-norm
//!    solve of [`crate::trivial`] — is added to the flat transport. (The seed rotates the
//!    transported cross clockwise by `∫_γ ω` with `ω = Σ βᵢ ω̃ᵢ`; adding `−ω` to a
//!    counter-clockwise transport angle is the same.) The holonomy of the corrected flat
//!    connection is then `≡ 0 (mod π/2)` around every loop.
//! 4. **The cross field.** The cross of face 0 (angle 0 in its frame) is transported along a
//!    breadth-first tree of the dual graph with the corrected connection. Each flat triangle
//!    is then mapped onto the input triangle by the rotation `δ_f` that best aligns their
//!    half-edges (the mean over the three half-edges of the difference of their directions in
//!    the two face frames): the input angle is `θ_f − δ_f`. Its indices recomputed with the
//!    input metric's connection are the prescribed `λᵢ` (tested), as long as the mapped field
//!    differs from the input metric's transport by less than an eighth of a turn across each
//!    dual edge ([`FlatCrossField::max_misfit`] reports it); this is verified, and a mesh too
//!    coarse for the conformal distortion near a cone gives a typed error.
//!
//! The same dual loops give [`trivial::trivial_connection`] its generators on surfaces of
//! positive genus ([`trivial_connection_any_genus`]).

use crate::FieldsError;
use crate::connection::{Connection, wrap_angle};
use crate::direction::DirectionField;
use crate::index::Singularity;
use crate::ricci::{Cone, FlatMetric, RicciOptions, ricci_flow};
use crate::trivial::{self, TrivialConnection};
use std::f64::consts::FRAC_PI_2;
use stokes_complex::{CellComplex, EdgeLengths, NONE, SurfaceMesh};
use stokes_topology::{EdgePath, fundamental_group_generators};

/// The closed dual loop of faces running along the left side of the closed edge path `path`
/// (homotopic to it): at every vertex `vᵢ` of the path, the faces met turning clockwise from
/// the face left of the incoming half-edge `vᵢ₋₁ → vᵢ` to the face left of the outgoing one
/// `vᵢ → vᵢ₊₁`, consecutive repeats removed.
///
/// # Errors
/// [`FieldsError::BrokenPath`] if the path is not closed, is empty, or has a step along no
/// half-edge of the mesh.
pub fn dual_loop(mesh: &SurfaceMesh, path: &EdgePath) -> Result<Vec<usize>, FieldsError> {
    let vs = &path.vertices;
    let broken = |step: usize| FieldsError::BrokenPath {
        what: "closed edge path",
        step,
        from: vs.get(step).copied().unwrap_or(0),
        to: vs.get(step + 1).copied().unwrap_or(0),
    };
    if vs.len() < 2 || !path.is_closed() {
        return Err(broken(0));
    }
    let k = vs.len() - 1;
    // half-edge v_i → v_{i+1}
    let mut he = Vec::with_capacity(k);
    for i in 0..k {
        let (a, b) = (vs[i], vs[i + 1]);
        if a >= mesh.num_vertices() || b >= mesh.num_vertices() {
            return Err(broken(i));
        }
        let h0 = mesh.vertex_halfedge(a);
        if h0 == NONE {
            return Err(broken(i));
        }
        let mut h = h0 as usize;
        let mut found = None;
        for _ in 0..mesh.num_halfedges() {
            if mesh.origin(mesh.next(h)) as usize == b {
                found = Some(h);
                break;
            }
            let t = mesh.twin(mesh.prev(h));
            if t == NONE || t == h0 {
                break;
            }
            h = t as usize;
        }
        he.push(found.ok_or_else(|| broken(i))?);
    }
    let mut faces: Vec<usize> = Vec::new();
    for i in 0..k {
        let h_in = he[(i + k - 1) % k];
        let h_out = he[i];
        // counter-clockwise from h_out until the face holding h_in, then reversed
        let mut sweep = Vec::new();
        let mut h = h_out;
        for _ in 0..mesh.num_halfedges() {
            sweep.push(mesh.face(h));
            if mesh.prev(h) == h_in {
                break;
            }
            let t = mesh.twin(mesh.prev(h));
            if t == NONE {
                return Err(broken(i));
            }
            h = t as usize;
        }
        for &f in sweep.iter().rev() {
            if faces.last() != Some(&f) {
                faces.push(f);
            }
        }
    }
    while faces.len() > 1 && faces.first() == faces.last() {
        faces.pop();
    }
    Ok(faces)
}

/// The dual loops ([`dual_loop`]) of the fundamental-group generators based at `base`
/// ([`stokes_topology::fundamental_group_generators`]): `2g` loops on a closed orientable
/// surface of genus `g`.
///
/// # Errors
/// [`FieldsError::Topology`] naming a bad base vertex; as [`dual_loop`].
pub fn generator_dual_loops(
    mesh: &SurfaceMesh,
    base: usize,
) -> Result<Vec<Vec<usize>>, FieldsError> {
    fundamental_group_generators(mesh, base)?
        .iter()
        .map(|p| dual_loop(mesh, p))
        .collect()
}

/// The first vertex used by a face that is not in `avoid` (the base of the generators).
fn base_vertex(mesh: &SurfaceMesh, avoid: &[Singularity]) -> usize {
    (0..mesh.num_vertices())
        .find(|&v| mesh.vertex_halfedge(v) != NONE && !avoid.iter().any(|s| s.vertex == v))
        .unwrap_or(0)
}

/// [`trivial::trivial_connection_with_loops`] with the generator loops computed from the
/// fundamental group ([`generator_dual_loops`]) on surfaces of positive genus; on a sphere
/// none are needed.
///
/// # Errors
/// As [`trivial::trivial_connection_with_loops`] and [`generator_dual_loops`].
///
/// ```
/// use stokes_complex::generators;
/// use stokes_fields::{connection::Connection, crossfield, index::Singularity};
/// let torus = generators::torus(2.0, 0.7, 24, 12).unwrap();
/// let conn = Connection::from_embedding(&torus).unwrap();
/// let s = [Singularity { vertex: 40, index: 1 }, Singularity { vertex: 200, index: -1 }];
/// let tc = crossfield::trivial_connection_any_genus(&conn, &s, 4).unwrap();
/// assert_eq!(tc.field.singularities(&conn).unwrap(), s.to_vec());
/// ```
pub fn trivial_connection_any_genus(
    conn: &Connection<'_>,
    singularities: &[Singularity],
    n: u32,
) -> Result<TrivialConnection, FieldsError> {
    let mesh = conn.mesh();
    let loops = if mesh.euler_characteristic() == 2 {
        Vec::new()
    } else {
        generator_dual_loops(mesh, base_vertex(mesh, singularities))?
    };
    trivial::trivial_connection_with_loops(conn, singularities, n, &loops)
}

/// The result of [`flat_metric_cross_field`].
#[derive(Clone, Debug)]
pub struct FlatCrossField {
    /// The cross field (n = 4) on the input faces, angles in the input metric's face frames.
    pub field: DirectionField,
    /// The flat metric (edge lengths of the input triangulation) from Ricci flow.
    pub flat_lengths: Vec<f64>,
    /// Newton steps of the Ricci flow.
    pub ricci_iterations: usize,
    /// The final `max |K − K̄|` of the flow.
    pub curvature_error: f64,
    /// The holonomy `βₖ ∈ (−π/4, π/4]` of the flat metric around each generator loop.
    pub generator_holonomy: Vec<f64>,
    /// The generator loops used (dual loops of faces).
    pub generator_loops: Vec<Vec<usize>>,
    /// The corrected flat transport per edge (orientation of [`Connection::dual_transport`]):
    /// the field is parallel for it.
    pub transport: Vec<f64>,
    /// The largest misfit of the field against the input metric's transport across an edge,
    /// `max_e |wrap(4(θ_g − θ_f − ρ_e))| / 4` ([`crate::index::edge_misfit`]); below π/4 the
    /// recomputed indices are the prescribed ones.
    pub max_misfit: f64,
}

/// `x` reduced modulo π/2 into (−π/4, π/4].
pub fn wrap_quarter(x: f64) -> f64 {
    let q = FRAC_PI_2;
    let mut y = x - q * (x / q).round();
    if y <= -q / 2.0 {
        y += q;
    }
    if y > q / 2.0 {
        y -= q;
    }
    y
}

/// Validates cross-field cones for the flat-metric method: as
/// [`trivial::prescribed_indices`] with n = 4 (vertices, repeats, `Σ λ = 4χ`), plus `λ ≤ 3`
/// (a cone angle `2π − λπ/2` must be positive).
///
/// # Errors
/// [`FieldsError::BadSingularity`] for `λ ≥ 4` and as [`trivial::prescribed_indices`].
pub fn check_cones(conn: &Connection<'_>, cones: &[Singularity]) -> Result<(), FieldsError> {
    if let Some(s) = cones.iter().find(|s| s.index > 3) {
        return Err(FieldsError::BadSingularity {
            vertex: s.vertex,
            reason: format!(
                "index {} quarter turns: the cone angle 2π − λπ/2 must be positive (λ ≤ 3)",
                s.index
            ),
        });
    }
    trivial::prescribed_indices(conn, cones, 4)?;
    Ok(())
}

fn flow(
    mesh: &SurfaceMesh,
    lengths: &EdgeLengths,
    cones: &[Cone],
    opts: &RicciOptions,
) -> Result<FlatMetric, FieldsError> {
    let mut o = opts.clone();
    o.flips = false;
    match ricci_flow(mesh, lengths, cones, &o, |_| {}) {
        Ok(f) => Ok(f),
        Err(
            FieldsError::RicciTriangleInequality { .. }
            | FieldsError::RicciLineSearch { .. }
            | FieldsError::RicciNoConvergence { .. },
        ) => {
            let mut o = opts.clone();
            o.flips = true;
            let f = ricci_flow(mesh, lengths, cones, &o, |_| {})?;
            if !f.is_input_triangulation() {
                return Err(FieldsError::FieldUnsupported {
                    what: "the flat-metric cross field",
                    reason: format!(
                        "the flat metric needs {} edge flips; the cross field lives on the input faces (refine the mesh or use the trivial-connection method)",
                        f.flips().len()
                    ),
                });
            }
            Ok(f)
        }
        Err(e) => Err(e),
    }
}

/// The cross field with cones `λᵢ` (quarter turns) at the given vertices by the flat-metric
/// method (see the [module documentation](self)). `conn` is the connection of the input metric
/// (whose lengths the Ricci flow starts from); `ricci` the flow's options (its `flips` is
/// managed here).
///
/// Cost: the Ricci flow (a few Newton steps, one sparse Cholesky each), then one Laplacian
/// solve (plus one per generator) and `O(n)` transport.
///
/// # Errors
/// The cone checks of [`check_cones`]; [`FieldsError::FieldNotClosed`] and
/// [`FieldsError::FieldUnsupported`] (several components, flips needed); the errors of the
/// Ricci flow and of [`generator_dual_loops`].
///
/// ```
/// use stokes_complex::generators;
/// use stokes_fields::{connection::Connection, crossfield, index::Singularity};
/// let s = generators::icosphere(2).unwrap();
/// let conn = Connection::from_embedding(&s).unwrap();
/// // λ ≤ 3 is required: 5 is refused with a typed error (though 3 + 5 = 4χ)
/// let cones = [Singularity { vertex: 0, index: 3 }, Singularity { vertex: 3, index: 5 }];
/// assert!(crossfield::flat_metric_cross_field(&conn, &cones, &Default::default()).is_err());
/// let cones = [Singularity { vertex: 0, index: 2 }, Singularity { vertex: 3, index: 2 },
///              Singularity { vertex: 5, index: 2 }, Singularity { vertex: 9, index: 2 }];
/// let cf = crossfield::flat_metric_cross_field(&conn, &cones, &Default::default()).unwrap();
/// assert_eq!(cf.field.singularities(&conn).unwrap(), cones.to_vec());
/// ```
pub fn flat_metric_cross_field(
    conn: &Connection<'_>,
    cones: &[Singularity],
    ricci: &RicciOptions,
) -> Result<FlatCrossField, FieldsError> {
    check_cones(conn, cones)?;
    let mesh = conn.mesh();
    // closedness and connectivity are checked by the trivial-connection solve below; check
    // the boundary here already so that the flow is not run in vain
    if let Some(e) = (0..mesh.num_edges()).find(|&e| mesh.is_boundary_edge(e)) {
        return Err(FieldsError::FieldNotClosed { edge: e });
    }
    let lengths = EdgeLengths::new(mesh, conn.lengths().to_vec())?;
    let targets: Vec<Cone> = cones
        .iter()
        .map(|s| Cone::quarter_turns(s.vertex, s.index))
        .collect();
    let flat = flow(mesh, &lengths, &targets, ricci)?;
    let mut cf = cross_field_from_flat_metric(conn, flat.edge_lengths(), cones)?;
    cf.ricci_iterations = flat.iterations();
    cf.curvature_error = flat.max_curvature_error();
    Ok(cf)
}

/// Steps 2–4 of the flat-metric method (see the [module documentation](self)) for a flat
/// metric already computed: `flat_lengths` (one per edge of the input triangulation) with
/// curvature `λᵢπ/2` at the cones and 0 elsewhere, e.g. the edge lengths of a converged
/// [`ricci_flow`] without flips. `ricci_iterations` of the result is 0 and `curvature_error`
/// the largest `|Kᵥ − K̄ᵥ|` of `flat_lengths`.
///
/// Cost: `O(n)` assembly, one sparse Cholesky factorisation of the vertex Laplacian, one solve
/// per generator plus one, and `O(n)` transport.
///
/// # Errors
/// As [`flat_metric_cross_field`] without the flow's; [`FieldsError::FieldLengthMismatch`]
/// and [`FieldsError::FieldDegenerateFace`] for bad flat lengths.
pub fn cross_field_from_flat_metric(
    conn: &Connection<'_>,
    flat_lengths: &[f64],
    cones: &[Singularity],
) -> Result<FlatCrossField, FieldsError> {
    check_cones(conn, cones)?;
    let mesh = conn.mesh();
    if let Some(e) = (0..mesh.num_edges()).find(|&e| mesh.is_boundary_edge(e)) {
        return Err(FieldsError::FieldNotClosed { edge: e });
    }
    let flat_conn = Connection::from_lengths(mesh, flat_lengths)?;
    let mut curvature_error = 0.0f64;
    for v in 0..mesh.num_vertices() {
        let want = cones
            .iter()
            .find(|s| s.vertex == v)
            .map_or(0.0, |s| s.index as f64 * FRAC_PI_2);
        curvature_error = curvature_error.max((flat_conn.angle_defect(v) - want).abs());
    }
    let loops = if mesh.euler_characteristic() == 2 {
        Vec::new()
    } else {
        generator_dual_loops(mesh, base_vertex(mesh, cones))?
    };
    let rho_flat = flat_conn.dual_transport();
    let mut beta = Vec::with_capacity(loops.len());
    for lp in &loops {
        let c = trivial::loop_crossings(conn, lp)?;
        let hol: f64 = c.iter().map(|&(e, s)| s * rho_flat[e]).sum();
        beta.push(wrap_quarter(hol));
    }
    // the least-norm closed correction with periods −β: the trivial-connection solve for the
    // flat connection with its own cone indices (b_v = 2πλ/4 − K̄ = 0 up to the flow's error)
    let tc = trivial::trivial_connection_with_loops(&flat_conn, cones, 4, &loops)?;
    // the flat triangle of f is mapped onto the input one by the rotation δ_f that best aligns
    // their half-edges (the mean of the three direction differences)
    let delta: Vec<f64> = (0..mesh.num_faces())
        .map(|f| {
            mesh.face_halfedges(f)
                .map(|h| wrap_angle(flat_conn.halfedge_angle(h) - conn.halfedge_angle(h)))
                .sum::<f64>()
                / 3.0
        })
        .collect();
    let angles = (0..mesh.num_faces())
        .map(|f| wrap_angle(tc.field.angles[f] - delta[f]))
        .collect();
    let transport = (0..mesh.num_edges())
        .map(|e| {
            let h = mesh.edge_halfedge(e);
            let t = mesh.twin(h);
            if t == NONE {
                return tc.transport[e];
            }
            tc.transport[e] + delta[mesh.face(h)] - delta[mesh.face(t as usize)]
        })
        .collect();
    let field = DirectionField { n: 4, angles };
    let k = trivial::prescribed_indices(conn, cones, 4)?;
    trivial::verify_indices(conn, &field, &k, "the flat-metric cross field")?;
    let max_misfit = crate::index::edge_misfit(conn, &field.angles, &conn.dual_transport(), 4)?
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    Ok(FlatCrossField {
        field,
        flat_lengths: flat_lengths.to_vec(),
        ricci_iterations: 0,
        curvature_error,
        generator_holonomy: beta,
        generator_loops: loops,
        transport,
        max_misfit,
    })
}

/// The holonomy of the closed dual loop `faces` for per-edge transport angles `transport`
/// (orientation of [`Connection::dual_transport`]), wrapped into (−π, π].
///
/// # Errors
/// [`FieldsError::BrokenPath`] for consecutive faces that share no edge.
pub fn loop_holonomy_of(
    conn: &Connection<'_>,
    transport: &[f64],
    faces: &[usize],
) -> Result<f64, FieldsError> {
    let c = trivial::loop_crossings(conn, faces)?;
    Ok(wrap_angle(
        c.iter()
            .map(|&(e, s)| s * transport.get(e).copied().unwrap_or(0.0))
            .sum(),
    ))
}
