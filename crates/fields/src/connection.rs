//! The discrete Levi-Civita connection of a triangle mesh with an intrinsic metric (edge
//! lengths): corner angles, tangent frames per face and per vertex, and the transport angles
//! across dual edges (face to face) and along primal edges (vertex to vertex).
//!
//! # Conventions
//!
//! * Angles are in radians and counter-clockwise with respect to the surface orientation (the
//!   faces' vertex order; the surface must be orientable).
//! * **Face frames.** A tangent direction in face `f` is an angle measured from the first
//!   half-edge of `f` (`mesh.face_halfedges(f).start`, running from the face's first vertex to
//!   its second). Half-edge `h` of `f` points at [`Connection::halfedge_angle`]`(h)`: 0 for the
//!   first, then `θ(next h) = θ(h) + π − α(next h)`, `α` the interior corner angle.
//! * **Transport across a dual edge.** Crossing the edge of half-edge `h` from `f = face(h)`
//!   into `g = face(twin h)` keeps the angle to the (shared, straight in the unfolding) edge:
//!   a direction at angle `φ` in `f` becomes `φ + ρ(h)` in `g` with
//!   `ρ(h) = θ(twin h) + π − θ(h)` (wrapped into (−π, π]); `ρ(twin h) = −ρ(h)`.
//! * **Vertex frames** (Knöppel et al. 2013, §5): at an interior vertex with angle sum `Θᵥ`
//!   the outgoing half-edges sit at the cumulated corner angles rescaled by `2π/Θᵥ` (so they
//!   span a full turn), counter-clockwise from the reference half-edge
//!   `mesh.vertex_halfedge(v)`; at a boundary vertex the angles are not rescaled and start at
//!   the outgoing boundary half-edge. Transport along an edge from `a` to `b` keeps the angle
//!   to the edge: `ρ_{a→b} = φ_b(b→a) + π − φ_a(a→b)`.
//! * **Holonomy.** Transporting counter-clockwise around the faces of an interior vertex `v`
//!   rotates a vector by the angle defect `Kᵥ = 2π − Θᵥ` (mod 2π); around a dual loop that
//!   bounds a disk, by the sum of the defects of the enclosed vertices (discrete
//!   Gauss–Bonnet; Crane, Desbrun, Schröder 2010, §2; Gu 2024, "Cross Fields on Surfaces").
//!
//! ```
//! use stokes_complex::generators;
//! use stokes_fields::connection::{Connection, wrap_angle};
//!
//! let sphere = generators::icosphere(1).unwrap();
//! let conn = Connection::from_embedding(&sphere).unwrap();
//! // holonomy around a vertex = its angle defect (mod 2π)
//! let v = 0;
//! assert!(wrap_angle(conn.vertex_holonomy(v).unwrap() - conn.angle_defect(v)).abs() < 1e-12);
//! // Gauss–Bonnet: the defects sum to 2πχ
//! let total: f64 = (0..sphere.num_vertices()).map(|v| conn.angle_defect(v)).sum();
//! assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-10);
//! ```

use crate::FieldsError;
use std::f64::consts::{PI, TAU};
use stokes_complex::{EdgeLengths, Embedded, NONE, SurfaceMesh};
use stokes_dec::triangle;

/// `x` wrapped into the principal interval (−π, π].
pub fn wrap_angle(x: f64) -> f64 {
    let mut y = x.rem_euclid(TAU);
    if y > PI {
        y -= TAU;
    }
    y
}

/// The interior angle opposite side `a` of a triangle with sides `a`, `b`, `c`, by Kahan's
/// half-angle formula ([`stokes_dec::triangle::angles`]); `None` unless the strict triangle
/// inequality holds.
#[deprecated(note = "use stokes_dec::triangle::angles, the workspace's one triangle module")]
pub fn corner_angle(a: f64, b: f64, c: f64) -> Option<f64> {
    triangle::angles([a, b, c]).map(|t| t[0])
}

/// The Levi-Civita connection of a triangle mesh with edge lengths (see the
/// [module documentation](self) for every convention).
///
/// Construction is `O(#half-edges)`; all queries are `O(1)` or `O(degree)`. The accessors
/// taking a half-edge, face or vertex id panic on an id out of range, as slice indexing (and
/// [`SurfaceMesh`]'s accessors) do; the path and loop functions return typed errors.
#[derive(Clone, Debug)]
pub struct Connection<'a> {
    mesh: &'a SurfaceMesh,
    lengths: Vec<f64>,
    /// Interior angle at the origin of each half-edge, in its face.
    corner: Vec<f64>,
    /// The cotangent of that angle.
    cot: Vec<f64>,
    /// Direction of each half-edge in its face's frame.
    he_angle: Vec<f64>,
    /// Direction of each half-edge at its origin in the vertex frame.
    he_vertex_angle: Vec<f64>,
    /// Angle sum Θᵥ.
    angle_sum: Vec<f64>,
    /// Face areas (Heron).
    area: Vec<f64>,
}

impl<'a> Connection<'a> {
    /// The connection of `mesh` with the metric `lengths`.
    ///
    /// # Errors
    /// [`FieldsError::FieldNotTriangle`] naming a face that is not a triangle,
    /// [`FieldsError::FieldNotOrientable`],
    /// [`FieldsError::FieldLengthMismatch`] if `lengths` is for another edge count,
    /// [`FieldsError::FieldDegenerateFace`] naming a face whose lengths violate the strict
    /// triangle inequality.
    pub fn new(mesh: &'a SurfaceMesh, lengths: &EdgeLengths) -> Result<Self, FieldsError> {
        Self::from_lengths(mesh, lengths.as_slice())
    }

    /// The connection of an embedded mesh, with the lengths of its embedding.
    ///
    /// # Errors
    /// As [`new`](Self::new); [`FieldsError::Complex`] for an edge of zero length.
    pub fn from_embedding(mesh: &'a Embedded<SurfaceMesh>) -> Result<Self, FieldsError> {
        let l = EdgeLengths::from_embedding(mesh)?;
        Self::new(mesh.complex(), &l)
    }

    /// The connection from a slice of edge lengths (in edge order).
    ///
    /// # Errors
    /// As [`new`](Self::new), plus [`FieldsError::FieldInvalidParameter`] for a length that
    /// is not positive and finite.
    pub fn from_lengths(mesh: &'a SurfaceMesh, lengths: &[f64]) -> Result<Self, FieldsError> {
        if lengths.len() != mesh.num_edges() {
            return Err(FieldsError::FieldLengthMismatch {
                what: "edge lengths",
                expected: mesh.num_edges(),
                got: lengths.len(),
            });
        }
        if let Some(e) = lengths.iter().position(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(FieldsError::FieldInvalidParameter {
                name: "edge length",
                value: format!("{} (edge {e})", lengths[e]),
                reason: "edge lengths must be positive and finite",
            });
        }
        if !mesh.is_orientable() {
            return Err(FieldsError::FieldNotOrientable);
        }
        let nf = mesh.num_faces();
        let nh = mesh.num_halfedges();
        let mut corner = vec![0.0; nh];
        let mut cot = vec![0.0; nh];
        let mut he_angle = vec![0.0; nh];
        let mut area = vec![0.0; nf];
        for f in 0..nf {
            let len = mesh.face_len(f);
            if len != 3 {
                return Err(FieldsError::FieldNotTriangle { face: f, len });
            }
            let h0 = mesh.face_halfedges(f).start;
            let l = [
                lengths[mesh.edge(h0)],
                lengths[mesh.edge(h0 + 1)],
                lengths[mesh.edge(h0 + 2)],
            ];
            let degenerate = FieldsError::FieldDegenerateFace {
                face: f,
                lengths: l,
            };
            let (angles, cots) = triangle::angles_and_cotangents(l).ok_or(degenerate)?;
            for k in 0..3 {
                // corner at origin(h_k): between h_k and h_{k-1}; opposite side h_{k+1}
                corner[h0 + k] = angles[(k + 1) % 3];
                cot[h0 + k] = cots[(k + 1) % 3];
            }
            he_angle[h0] = 0.0;
            he_angle[h0 + 1] = PI - corner[h0 + 1];
            he_angle[h0 + 2] = he_angle[h0 + 1] + PI - corner[h0 + 2];
            // valid lengths (checked above) have an area
            area[f] = triangle::area(l).unwrap_or(0.0);
        }
        let nv = mesh.num_vertices();
        let mut angle_sum = vec![0.0; nv];
        for h in 0..nh {
            angle_sum[mesh.origin(h) as usize] += corner[h];
        }
        let mut he_vertex_angle = vec![0.0; nh];
        for v in 0..nv {
            let r = mesh.vertex_halfedge(v);
            if r == NONE {
                continue;
            }
            let boundary = mesh.is_boundary_vertex(v);
            let scale = if boundary { 1.0 } else { TAU / angle_sum[v] };
            let mut h = r as usize;
            let mut phi = 0.0;
            for _ in 0..nh {
                he_vertex_angle[h] = phi;
                phi += scale * corner[h];
                let t = mesh.twin(mesh.prev(h));
                if t == NONE || t == r {
                    break;
                }
                h = t as usize;
            }
        }
        Ok(Connection {
            mesh,
            lengths: lengths.to_vec(),
            corner,
            cot,
            he_angle,
            he_vertex_angle,
            angle_sum,
            area,
        })
    }

    /// The mesh.
    pub fn mesh(&self) -> &'a SurfaceMesh {
        self.mesh
    }

    /// The edge lengths (the metric).
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// The interior angle of face `face(h)` at the origin of half-edge `h`.
    pub fn corner_angle(&self, h: usize) -> f64 {
        self.corner[h]
    }

    /// The cotangent of [`corner_angle`](Self::corner_angle)`(h)`, computed once with the angle
    /// from the lengths ([`stokes_dec::triangle::cotangents`]; negative at an obtuse corner).
    pub fn corner_cotangent(&self, h: usize) -> f64 {
        self.cot[h]
    }

    /// The direction of half-edge `h` in the frame of its face (see the module conventions).
    pub fn halfedge_angle(&self, h: usize) -> f64 {
        self.he_angle[h]
    }

    /// The direction of half-edge `h` at its origin in the vertex frame (cumulated corner
    /// angles from `vertex_halfedge(origin h)`, rescaled by `2π/Θ` at interior vertices).
    pub fn halfedge_vertex_angle(&self, h: usize) -> f64 {
        self.he_vertex_angle[h]
    }

    /// The area of face `f` (Heron's formula in Kahan's stable form, [`stokes_dec::triangle::area`]).
    pub fn face_area(&self, f: usize) -> f64 {
        self.area[f]
    }

    /// All face areas.
    pub fn face_areas(&self) -> &[f64] {
        &self.area
    }

    /// The angle sum Θᵥ of the corners at `v`.
    pub fn angle_sum(&self, v: usize) -> f64 {
        self.angle_sum[v]
    }

    /// The angle defect (discrete Gaussian curvature) `Kᵥ = 2π − Θᵥ` at an interior vertex,
    /// the geodesic curvature `π − Θᵥ` at a boundary vertex, 0 at an unreferenced vertex.
    pub fn angle_defect(&self, v: usize) -> f64 {
        if self.mesh.vertex_halfedge(v) == NONE {
            0.0
        } else if self.mesh.is_boundary_vertex(v) {
            PI - self.angle_sum[v]
        } else {
            TAU - self.angle_sum[v]
        }
    }

    /// The transport angle across the edge of half-edge `h`, from `face(h)` into
    /// `face(twin h)`: `ρ(h) = θ(twin h) + π − θ(h)` wrapped into (−π, π]; `None` on the
    /// boundary. A direction at angle `φ` in `face(h)` is parallel to the direction at
    /// `φ + ρ(h)` in `face(twin h)`.
    pub fn transport_across(&self, h: usize) -> Option<f64> {
        let t = self.mesh.twin(h);
        if t == NONE {
            return None;
        }
        Some(wrap_angle(
            self.he_angle[t as usize] + PI - self.he_angle[h],
        ))
    }

    /// The transport angle of every edge across its dual edge, from
    /// `face(edge_halfedge(e))` into the face on the other side (0 on boundary edges).
    pub fn dual_transport(&self) -> Vec<f64> {
        (0..self.mesh.num_edges())
            .map(|e| {
                self.transport_across(self.mesh.edge_halfedge(e))
                    .unwrap_or(0.0)
            })
            .collect()
    }

    /// The angle, in the vertex frame of `b = origin(next h)`, of the direction from `b` back
    /// along `h`: `φ(next h) + s·α(next h)` (`s` the frame's rescaling at `b`).
    fn reverse_vertex_angle(&self, h: usize) -> f64 {
        let n = self.mesh.next(h);
        let v = self.mesh.origin(n) as usize;
        let scale = if self.mesh.is_boundary_vertex(v) {
            1.0
        } else {
            TAU / self.angle_sum[v]
        };
        self.he_vertex_angle[n] + scale * self.corner[n]
    }

    /// The transport angle along the edge of half-edge `h`, from the vertex frame of
    /// `origin(h)` to that of `origin(next h)`: `ρ = φ_b(b→a) + π − φ_a(a→b)`, wrapped.
    pub fn transport_along(&self, h: usize) -> f64 {
        wrap_angle(self.reverse_vertex_angle(h) + PI - self.he_vertex_angle[h])
    }

    /// The transport angle along every edge, from its lower to its higher vertex.
    pub fn primal_transport(&self) -> Vec<f64> {
        (0..self.mesh.num_edges())
            .map(|e| {
                let h = self.mesh.edge_halfedge(e);
                let r = self.transport_along(h);
                if self.mesh.origin(h) == self.mesh.edge_vertices(e)[0] {
                    r
                } else {
                    -r
                }
            })
            .collect()
    }

    /// The half-edge of face `f` whose twin lies in face `g`.
    fn crossing(&self, f: usize, g: usize) -> Option<usize> {
        if f >= self.mesh.num_faces() {
            return None;
        }
        self.mesh.face_halfedges(f).find(|&h| {
            let t = self.mesh.twin(h);
            t != NONE && self.mesh.face(t as usize) == g
        })
    }

    /// The total transport angle along a dual path `faces[0] → faces[1] → …` (consecutive
    /// faces share an edge): the sum of [`transport_across`](Self::transport_across), not
    /// wrapped. A direction at angle `φ` in the first face arrives at `φ + result` in the last.
    ///
    /// # Errors
    /// [`FieldsError::BrokenPath`] naming the first step between faces that share no edge.
    pub fn transport_faces(&self, faces: &[usize]) -> Result<f64, FieldsError> {
        let mut total = 0.0;
        for (i, w) in faces.windows(2).enumerate() {
            let h = self.crossing(w[0], w[1]).ok_or(FieldsError::BrokenPath {
                what: "dual path of faces",
                step: i,
                from: w[0],
                to: w[1],
            })?;
            total += self.transport_across(h).unwrap_or(0.0);
        }
        Ok(total)
    }

    /// The holonomy of the closed dual loop `faces[0] → … → faces[k−1] → faces[0]`, wrapped
    /// into (−π, π]: the angle by which a vector comes back rotated. Counter-clockwise loops
    /// around a disk give the enclosed Gaussian curvature (mod 2π).
    ///
    /// # Errors
    /// As [`transport_faces`](Self::transport_faces).
    pub fn loop_holonomy(&self, faces: &[usize]) -> Result<f64, FieldsError> {
        let Some(&first) = faces.first() else {
            return Ok(0.0);
        };
        let mut closed = faces.to_vec();
        closed.push(first);
        Ok(wrap_angle(self.transport_faces(&closed)?))
    }

    /// The total transport angle along a primal path of vertices (consecutive vertices joined
    /// by an edge), in the vertex frames; not wrapped.
    ///
    /// # Errors
    /// [`FieldsError::BrokenPath`] naming the first step along no edge.
    pub fn transport_vertices(&self, vertices: &[usize]) -> Result<f64, FieldsError> {
        let mut total = 0.0;
        for (i, w) in vertices.windows(2).enumerate() {
            let broken = FieldsError::BrokenPath {
                what: "primal path of vertices",
                step: i,
                from: w[0],
                to: w[1],
            };
            let h = self.outgoing_to(w[0], w[1]).ok_or(broken)?;
            total += self.transport_along(h);
        }
        Ok(total)
    }

    /// A half-edge from `a` to `b`, or (on the boundary, where only `b → a` exists) `None`
    /// unless an `a → b` half-edge exists.
    fn outgoing_to(&self, a: usize, b: usize) -> Option<usize> {
        if a >= self.mesh.num_vertices() || b >= self.mesh.num_vertices() {
            return None;
        }
        self.outgoing(a)
            .into_iter()
            .find(|&h| self.mesh.origin(self.mesh.next(h)) as usize == b)
    }

    /// The outgoing half-edges of `v` in counter-clockwise order from the reference one.
    pub fn outgoing(&self, v: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let r = self.mesh.vertex_halfedge(v);
        if r == NONE {
            return out;
        }
        let mut h = r as usize;
        for _ in 0..self.mesh.num_halfedges() {
            out.push(h);
            let t = self.mesh.twin(self.mesh.prev(h));
            if t == NONE || t == r {
                break;
            }
            h = t as usize;
        }
        out
    }

    /// The faces around `v` counter-clockwise, each with the half-edge by which the loop
    /// leaves it into the next (`prev` of the outgoing half-edge); `None` for a boundary or
    /// unreferenced vertex.
    pub fn vertex_loop(&self, v: usize) -> Option<Vec<(usize, usize)>> {
        if v >= self.mesh.num_vertices()
            || self.mesh.vertex_halfedge(v) == NONE
            || self.mesh.is_boundary_vertex(v)
        {
            return None;
        }
        Some(
            self.outgoing(v)
                .into_iter()
                .map(|h| (self.mesh.face(h), self.mesh.prev(h)))
                .collect(),
        )
    }

    /// The holonomy of the counter-clockwise loop of faces around interior vertex `v`,
    /// wrapped into (−π, π]; equals the angle defect `Kᵥ` mod 2π.
    ///
    /// # Errors
    /// [`FieldsError::FieldInvalidParameter`] for a boundary, unreferenced or out-of-range
    /// vertex.
    pub fn vertex_holonomy(&self, v: usize) -> Result<f64, FieldsError> {
        let lp = self
            .vertex_loop(v)
            .ok_or_else(|| FieldsError::FieldInvalidParameter {
                name: "vertex",
                value: v.to_string(),
                reason: "holonomy around a vertex needs an interior vertex of the mesh",
            })?;
        let total: f64 = lp
            .iter()
            .map(|&(_, h)| self.transport_across(h).unwrap_or(0.0))
            .sum();
        Ok(wrap_angle(total))
    }

    /// The unit vector in 3-D of direction `angle` in the frame of face `f`, for an embedding
    /// with these lengths: `cos(angle)·e₀ + sin(angle)·(N × e₀)`, `e₀` along the face's first
    /// half-edge and `N` the unit normal of the face's orientation.
    ///
    /// # Errors
    /// [`FieldsError::FieldLengthMismatch`] unless there is one position per vertex,
    /// [`FieldsError::FieldInvalidParameter`] for a face out of range.
    pub fn face_vector(
        &self,
        positions: &[[f64; 3]],
        f: usize,
        angle: f64,
    ) -> Result<[f64; 3], FieldsError> {
        if positions.len() != self.mesh.num_vertices() {
            return Err(FieldsError::FieldLengthMismatch {
                what: "vertex positions",
                expected: self.mesh.num_vertices(),
                got: positions.len(),
            });
        }
        if f >= self.mesh.num_faces() {
            return Err(FieldsError::FieldInvalidParameter {
                name: "face",
                value: f.to_string(),
                reason: "no such face",
            });
        }
        let vs = self.mesh.face_vertices(f);
        let p = |i: usize| positions[vs[i] as usize];
        let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let norm = |a: [f64; 3]| {
            let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            if n > 0.0 {
                [a[0] / n, a[1] / n, a[2] / n]
            } else {
                a
            }
        };
        let e0 = norm(sub(p(1), p(0)));
        let nrm = norm(cross(sub(p(1), p(0)), sub(p(2), p(0))));
        let e1 = cross(nrm, e0);
        let (s, c) = angle.sin_cos();
        Ok([
            c * e0[0] + s * e1[0],
            c * e0[1] + s * e1[1],
            c * e0[2] + s * e1[2],
        ])
    }
}
