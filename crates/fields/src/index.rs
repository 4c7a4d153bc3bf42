//! Signed singularity indices of n-direction fields on faces, at the interior vertices.
//!
//! An n-direction field assigns to each face `f` the set of `n` directions
//! `{θ_f + 2πj/n}` (angles in the face frames of [`Connection`]). Around an interior vertex
//! `v`, with the faces `f₁ … f_k` counter-clockwise and `ρᵢ` the transport angle from `fᵢ` to
//! `fᵢ₊₁`, the index in `1/n` turns is
//!
//! ```text
//! k_v = ( Σᵢ wrap(n (θ_{fᵢ₊₁} − θ_{fᵢ} − ρᵢ)) + n K_v ) / 2π
//! ```
//!
//! with `wrap` the principal value in (−π, π] and `K_v = 2π − Θᵥ` the angle defect (Gu 2024,
//! index theorem (14); Crane, Desbrun, Schröder 2010, §3). It is an integer, **signed**
//! (a source or a vortex of a vector field, n = 1, has index +1; a saddle −1), and the
//! indices of a closed surface sum to `n χ` (Poincaré–Hopf): every dual edge is crossed by
//! the loops of its two endpoints in opposite directions, so the wrapped differences cancel
//! and `Σ K_v = 2πχ` remains.

use crate::FieldsError;
use crate::connection::{Connection, wrap_angle};
use std::f64::consts::TAU;

/// A singular vertex and its index in `1/n` turns (a quarter turn for a cross field).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Singularity {
    /// The vertex.
    pub vertex: usize,
    /// The index in `1/n` turns (signed).
    pub index: i32,
}

fn check(conn: &Connection<'_>, angles: &[f64], n: u32) -> Result<(), FieldsError> {
    if n == 0 {
        return Err(FieldsError::FieldInvalidParameter {
            name: "n",
            value: "0".into(),
            reason: "the symmetry order of a direction field is at least 1",
        });
    }
    let nf = conn.mesh().num_faces();
    if angles.len() != nf {
        return Err(FieldsError::FieldLengthMismatch {
            what: "face field angles",
            expected: nf,
            got: angles.len(),
        });
    }
    if let Some(f) = angles.iter().position(|a| !a.is_finite()) {
        return Err(FieldsError::FieldInvalidParameter {
            name: "field angle",
            value: format!("{} (face {f})", angles[f]),
            reason: "field angles must be finite",
        });
    }
    Ok(())
}

/// The index in `1/n` turns at vertex `v` of the face field `angles` (see the
/// [module documentation](self)); 0 at boundary and unreferenced vertices.
fn index_at(conn: &Connection<'_>, angles: &[f64], n: u32, v: usize) -> i32 {
    let Some(lp) = conn.vertex_loop(v) else {
        return 0;
    };
    let nf = n as f64;
    let mesh = conn.mesh();
    let mut d = 0.0;
    for &(f, h) in &lp {
        let g = mesh.face(mesh.twin(h) as usize);
        let rho = conn.transport_across(h).unwrap_or(0.0);
        d += wrap_angle(nf * (angles[g] - angles[f] - rho));
    }
    ((d + nf * conn.angle_defect(v)) / TAU).round() as i32
}

/// The index in `1/n` turns of the n-direction face field `angles` at every vertex (0 at
/// boundary and unreferenced vertices). Cost `O(#half-edges)`.
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for `n = 0` or a non-finite angle (naming the face),
/// [`FieldsError::FieldLengthMismatch`] unless there is one angle per face.
///
/// ```
/// use stokes_complex::generators;
/// use stokes_fields::{connection::Connection, index};
/// let sphere = generators::icosphere(1).unwrap();
/// let conn = Connection::from_embedding(&sphere).unwrap();
/// // any field: the indices sum to n χ = 4 · 2
/// let field = vec![0.0; sphere.num_faces()];
/// let k = index::vertex_indices(&conn, &field, 4).unwrap();
/// assert_eq!(k.iter().sum::<i32>(), 8);
/// ```
pub fn vertex_indices(
    conn: &Connection<'_>,
    angles: &[f64],
    n: u32,
) -> Result<Vec<i32>, FieldsError> {
    check(conn, angles, n)?;
    Ok((0..conn.mesh().num_vertices())
        .map(|v| index_at(conn, angles, n, v))
        .collect())
}

/// The singular vertices (nonzero index) of the face field, in vertex order, with their
/// indices in `1/n` turns.
///
/// # Errors
/// As [`vertex_indices`].
pub fn singularities(
    conn: &Connection<'_>,
    angles: &[f64],
    n: u32,
) -> Result<Vec<Singularity>, FieldsError> {
    Ok(vertex_indices(conn, angles, n)?
        .into_iter()
        .enumerate()
        .filter(|&(_, k)| k != 0)
        .map(|(vertex, index)| Singularity { vertex, index })
        .collect())
}

/// The misfit of the face field across every edge with respect to the transport angles
/// `transport` (one per edge, from `face(edge_halfedge(e))` to the other face, as
/// [`Connection::dual_transport`]): `wrap(n (θ_g − θ_f − ρ_e)) / n`, in (−π/n, π/n]; 0 on
/// boundary edges. A field parallel for `transport` has misfit 0 (up to round-off) on every
/// edge.
///
/// # Errors
/// As [`vertex_indices`], and [`FieldsError::FieldLengthMismatch`] unless `transport` has
/// one angle per edge.
pub fn edge_misfit(
    conn: &Connection<'_>,
    angles: &[f64],
    transport: &[f64],
    n: u32,
) -> Result<Vec<f64>, FieldsError> {
    check(conn, angles, n)?;
    let mesh = conn.mesh();
    if transport.len() != mesh.num_edges() {
        return Err(FieldsError::FieldLengthMismatch {
            what: "transport angles",
            expected: mesh.num_edges(),
            got: transport.len(),
        });
    }
    let nf = n as f64;
    Ok((0..mesh.num_edges())
        .map(|e| {
            let h = mesh.edge_halfedge(e);
            let t = mesh.twin(h);
            if t == stokes_complex::NONE {
                return 0.0;
            }
            let (f, g) = (mesh.face(h), mesh.face(t as usize));
            wrap_angle(nf * (angles[g] - angles[f] - transport[e])) / nf
        })
        .collect())
}

/// A singular face of an n-direction field on vertices and its index in `1/n` turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FaceSingularity {
    /// The face.
    pub face: usize,
    /// The index in `1/n` turns (signed).
    pub index: i32,
}

/// The curvature term of face `f` for fields on vertices: the holonomy of the vertex-frame
/// transport ([`Connection::transport_along`]) around the face, as a real number,
/// `Ω_f = Σ_{corners c of f} s_v α_c − π` with `α_c` the corner angle at vertex `v` and
/// `s_v = 2π/Θ_v` the frame rescaling (1 at a boundary vertex). Counter-clockwise transport
/// around `f` rotates by `Ω_f` (mod 2π); on a closed surface `Σ_f Ω_f = 2πV − πF = 2πχ`
/// (Knöppel et al. 2013, §5: the vertex frames spread each vertex's curvature over its faces in
/// proportion to their angles).
pub fn face_curvature(conn: &Connection<'_>, f: usize) -> f64 {
    let mesh = conn.mesh();
    let mut s = -std::f64::consts::PI;
    for h in mesh.face_halfedges(f) {
        let v = mesh.origin(h) as usize;
        let scale = if mesh.is_boundary_vertex(v) {
            1.0
        } else {
            TAU / conn.angle_sum(v)
        };
        s += scale * conn.corner_angle(h);
    }
    s
}

fn check_vertex(conn: &Connection<'_>, angles: &[f64], n: u32) -> Result<(), FieldsError> {
    if n == 0 {
        return Err(FieldsError::FieldInvalidParameter {
            name: "n",
            value: "0".into(),
            reason: "the symmetry order of a direction field is at least 1",
        });
    }
    let nv = conn.mesh().num_vertices();
    if angles.len() != nv {
        return Err(FieldsError::FieldLengthMismatch {
            what: "vertex field angles",
            expected: nv,
            got: angles.len(),
        });
    }
    if let Some(v) = angles.iter().position(|a| !a.is_finite()) {
        return Err(FieldsError::FieldInvalidParameter {
            name: "field angle",
            value: format!("{} (vertex {v})", angles[v]),
            reason: "field angles must be finite",
        });
    }
    Ok(())
}

/// The index in `1/n` turns at every face of the n-direction **vertex** field `angles` (one
/// angle per vertex, in the vertex frames of [`Connection`]): with the face's half-edges
/// `i → j` counter-clockwise and `ρ_ij` = [`Connection::transport_along`],
///
/// ```text
/// k_f = ( Σ_{i→j} wrap(n (ψ_j − ψ_i − ρ_ij)) + n Ω_f ) / 2π
/// ```
///
/// (`Ω_f` of [`face_curvature`]). It is an integer, signed as [`vertex_indices`] (a source
/// +n), and on a closed surface the indices sum to `n χ`: each edge's two wrapped terms cancel
/// and `Σ Ω_f = 2πχ`. Cost `O(#half-edges)`.
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for `n = 0` or a non-finite angle (naming the
/// vertex), [`FieldsError::FieldLengthMismatch`] unless there is one angle per vertex.
pub fn face_indices(
    conn: &Connection<'_>,
    angles: &[f64],
    n: u32,
) -> Result<Vec<i32>, FieldsError> {
    check_vertex(conn, angles, n)?;
    let mesh = conn.mesh();
    let nf = n as f64;
    Ok((0..mesh.num_faces())
        .map(|f| {
            let mut d = nf * face_curvature(conn, f);
            for h in mesh.face_halfedges(f) {
                let i = mesh.origin(h) as usize;
                let j = mesh.origin(mesh.next(h)) as usize;
                d += wrap_angle(nf * (angles[j] - angles[i] - conn.transport_along(h)));
            }
            (d / TAU).round() as i32
        })
        .collect())
}

/// The singular faces (nonzero index) of the vertex field, in face order, with their indices
/// in `1/n` turns ([`face_indices`]).
///
/// # Errors
/// As [`face_indices`].
pub fn face_singularities(
    conn: &Connection<'_>,
    angles: &[f64],
    n: u32,
) -> Result<Vec<FaceSingularity>, FieldsError> {
    Ok(face_indices(conn, angles, n)?
        .into_iter()
        .enumerate()
        .filter(|&(_, k)| k != 0)
        .map(|(face, index)| FaceSingularity { face, index })
        .collect())
}
