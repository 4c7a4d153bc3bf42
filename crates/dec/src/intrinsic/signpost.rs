//! Signposts: the direction of every half-edge at its tail vertex, as an angle (Sharp,
//! Soliman & Crane, "Navigating intrinsic triangulations", ACM TOG 2019).
//!
//! At a vertex v the input's corners are walked counter-clockwise (in the orientation of the
//! faces: from half-edge `v → b` of a triangle `(v, b, c)` to `v → c`), starting at an
//! arbitrary outgoing half-edge of an interior vertex, or at the outgoing boundary half-edge of
//! a boundary vertex. The signpost of an outgoing half-edge is the sum of the corner angles
//! passed before it, so signposts lie in `[0, Θᵥ)` with `Θᵥ` the cone angle (the sum of all
//! corner angles at v; `2π` at a flat interior vertex), taken modulo `Θᵥ` at interior
//! vertices and not wrapped at boundary vertices (their fan is open). The intrinsic
//! triangulation starts as a copy of the input with the same signposts, and a flip gives the
//! new diagonal `k → l` the signpost of `k → i` plus the angle at k of the new triangle
//! `(k, i, l)`: both triangulations then measure directions in the same frame at every vertex,
//! which is what tracing needs.

use super::{IntrinsicTriangulation, prev};
use crate::DecError;
use crate::triangle;
use std::borrow::Cow;
use stokes_complex::NONE;

/// Whether the correspondence with the input is tracked.
#[derive(Clone, Debug)]
pub(crate) enum Correspondence {
    /// Not yet: no flip was done since construction or mollification (the input is the
    /// triangulation itself).
    NotBuilt,
    /// Tracked: the input surface and the signposts are kept.
    Tracked(Box<Reference>),
    /// The input cannot carry signposts (a vertex whose corners form no single fan).
    Unavailable(DecError),
}

impl Correspondence {
    /// The reference surface when it is tracked.
    pub(crate) fn reference(&self) -> Option<&Reference> {
        match self {
            Correspondence::Tracked(r) => Some(r),
            _ => None,
        }
    }
}

/// The input surface as the correspondence sees it: its triangles, edge lengths and
/// signposts, and at every vertex its corners in counter-clockwise order.
#[derive(Clone, Debug)]
pub(crate) struct Reference {
    pub(crate) faces: Vec<[u32; 3]>,
    pub(crate) twin: Vec<u32>,
    pub(crate) he_edge: Vec<u32>,
    pub(crate) edge_he: Vec<u32>,
    pub(crate) edge_vertices: Vec<[u32; 2]>,
    pub(crate) lengths: Vec<f64>,
    /// Direction of every input half-edge at its tail.
    pub(crate) signpost: Vec<f64>,
    /// The angle of the corner at every half-edge's tail, in its triangle.
    pub(crate) corner_angle: Vec<f64>,
    /// Θᵥ, the cone angle at every vertex.
    pub(crate) cone_angle: Vec<f64>,
    pub(crate) on_boundary: Vec<bool>,
    /// CSR: the corners (outgoing half-edges) of vertex v, in increasing signpost order, are
    /// `fan[fan_start[v]..fan_start[v + 1]]`.
    pub(crate) fan_start: Vec<u32>,
    pub(crate) fan: Vec<u32>,
}

impl Reference {
    /// The input surface = the current state of `t` (called before any flip).
    fn build(t: &IntrinsicTriangulation) -> Result<Self, DecError> {
        let nh = t.he_edge.len();
        let nv = t.n_vertices;
        let mut corner_angle = vec![0.0; nh];
        for f in 0..t.faces.len() {
            let a = triangle::angles(t.face_lengths(f))
                .ok_or(DecError::InvalidMetric { simplex: f, dim: 2 })?;
            corner_angle[3 * f..3 * f + 3].copy_from_slice(&a);
        }
        let tail = |h: usize| t.faces[h / 3][h % 3] as usize;
        // a start corner per vertex: an outgoing half-edge without twin if there is one
        let mut start = vec![NONE; nv];
        let mut count = vec![0u32; nv + 1];
        for h in 0..nh {
            let v = tail(h);
            count[v + 1] += 1;
            if start[v] == NONE || t.twin[h] == NONE {
                start[v] = h as u32;
            }
        }
        for v in 0..nv {
            count[v + 1] += count[v];
        }
        let fan_start = count;
        let mut fan = vec![0u32; nh];
        let mut signpost = vec![0.0; nh];
        let mut cone_angle = vec![0.0; nv];
        let mut on_boundary = vec![false; nv];
        for v in 0..nv {
            if start[v] == NONE {
                continue;
            }
            let (first, end) = (fan_start[v] as usize, fan_start[v + 1] as usize);
            let mut slot = first;
            let mut h = start[v] as usize;
            let mut phi = 0.0;
            loop {
                if slot == end {
                    break;
                }
                fan[slot] = h as u32;
                slot += 1;
                signpost[h] = phi;
                phi += corner_angle[h];
                let back = t.twin[prev(h)];
                if back == NONE {
                    on_boundary[v] = true;
                    break;
                }
                h = back as usize;
                if h == start[v] as usize {
                    break;
                }
            }
            cone_angle[v] = phi;
            if slot != end {
                return Err(DecError::Unsupported {
                    operator: "intrinsic correspondence".into(),
                    dual: "intrinsic-delaunay".into(),
                    reason: format!(
                        "the corners at vertex {v} form more than one fan (a non-manifold vertex)"
                    ),
                });
            }
        }
        Ok(Reference {
            faces: t.faces.clone(),
            twin: t.twin.clone(),
            he_edge: t.he_edge.clone(),
            edge_he: t.edge_he.clone(),
            edge_vertices: t.edge_vertices.clone(),
            lengths: t.lengths.clone(),
            signpost,
            corner_angle,
            cone_angle,
            on_boundary,
            fan_start,
            fan,
        })
    }

    /// `phi` reduced to `[0, Θᵥ)` at an interior vertex (unchanged at a boundary vertex).
    #[inline]
    pub(crate) fn wrap(&self, v: usize, phi: f64) -> f64 {
        if self.on_boundary[v] {
            phi
        } else {
            let r = phi.rem_euclid(self.cone_angle[v]);
            if r >= self.cone_angle[v] { 0.0 } else { r }
        }
    }

    /// The input corner at v (its outgoing half-edge) whose wedge
    /// `[signpost, signpost + corner angle]` contains the direction `phi`.
    pub(crate) fn corner_at(&self, v: usize, phi: f64) -> usize {
        let fan = &self.fan[self.fan_start[v] as usize..self.fan_start[v + 1] as usize];
        let phi = self.wrap(v, phi);
        // the last corner starting at or before phi
        let i = fan.partition_point(|&h| self.signpost[h as usize] <= phi);
        fan[i.saturating_sub(1)] as usize
    }

    /// The length of the input edge of half-edge `h`.
    #[inline]
    pub(crate) fn len(&self, h: usize) -> f64 {
        self.lengths[self.he_edge[h] as usize]
    }

    /// The tail vertex of input half-edge `h`.
    #[inline]
    pub(crate) fn tail(&self, h: usize) -> usize {
        self.faces[h / 3][h % 3] as usize
    }

    /// The area of input face `f`.
    pub(crate) fn area(&self, f: usize) -> Option<f64> {
        let h = 3 * f;
        triangle::area([self.len(h + 1), self.len(h + 2), self.len(h)])
    }
}

impl IntrinsicTriangulation {
    /// Starts tracking the correspondence (before the first flip): the input surface is the
    /// current triangulation. A no-op when it is tracked already.
    pub(crate) fn track_correspondence(&mut self) {
        if let Correspondence::NotBuilt = self.correspondence {
            match Reference::build(self) {
                Ok(r) => {
                    self.signpost = r.signpost.clone();
                    self.correspondence = Correspondence::Tracked(Box::new(r));
                }
                Err(e) => self.correspondence = Correspondence::Unavailable(e),
            }
        }
    }

    /// The input surface of the correspondence (built on the fly when no flip was done yet).
    pub(crate) fn reference(&self) -> Result<Cow<'_, Reference>, DecError> {
        match &self.correspondence {
            Correspondence::Tracked(r) => Ok(Cow::Borrowed(r)),
            Correspondence::Unavailable(e) => Err(e.clone()),
            Correspondence::NotBuilt => Reference::build(self).map(Cow::Owned),
        }
    }

    /// The signpost of half-edge `h` (its direction at its tail, in the tail's angle
    /// coordinate), given the reference from [`reference`](Self::reference).
    #[inline]
    pub(crate) fn signpost_of(&self, r: &Reference, h: usize) -> f64 {
        if self.signpost.is_empty() {
            r.signpost[h]
        } else {
            self.signpost[h]
        }
    }

    /// The signpost of every half-edge `3f + c` (from `triangles()[f][c]` to the next corner):
    /// its direction at its tail vertex v as an angle in `[0, Θᵥ)`, counter-clockwise (in the
    /// faces' orientation) from the reference direction of v, the same frame as the input's
    /// half-edges (Sharp, Soliman & Crane, "Navigating intrinsic triangulations", 2019; see the
    /// [module documentation](crate::intrinsic)).
    ///
    /// # Errors
    /// [`DecError::InvalidMetric`] naming a triangle its lengths cannot realise;
    /// [`DecError::Unsupported`] for a non-manifold vertex.
    pub fn signposts(&self) -> Result<Vec<f64>, DecError> {
        let r = self.reference()?;
        Ok((0..self.he_edge.len())
            .map(|h| self.signpost_of(&r, h))
            .collect())
    }

    /// The cone angle Θᵥ of every vertex: the sum of its corner angles (the same on the input
    /// and after any metric-preserving flip); `2π − Θᵥ` is the angle defect (Gaussian
    /// curvature) at an interior vertex.
    ///
    /// # Errors
    /// As [`signposts`](Self::signposts).
    pub fn cone_angles(&self) -> Result<Vec<f64>, DecError> {
        Ok(self.reference()?.cone_angle.clone())
    }
}
