//! Tracing an intrinsic edge over the input surface: a straight line (a geodesic) from its
//! tail in the direction of its signpost, unfolded into the plane one input triangle at a
//! time (Sharp, Soliman & Crane 2019, §4).

use super::signpost::Reference;
use super::{IntrinsicTriangulation, next, prev};
use crate::DecError;
use crate::triangle;
use stokes_complex::NONE;

/// Where a traced intrinsic edge crosses an input edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// The input half-edge crossed, the one of the input face the trace leaves (half-edge
    /// `3f + c` of the input runs from its face's corner `c` to corner `c + 1`).
    pub input_halfedge: u32,
    /// The crossing's position along that half-edge: `0` at its tail, `1` at its head.
    pub t: f64,
    /// The distance from the trace's start along the intrinsic edge.
    pub s: f64,
}

/// An intrinsic edge traced over the input surface.
///
/// The trace runs along intrinsic half-edge `halfedge` from its tail to its head, through
/// the input faces `faces[0], …, faces[m]` (`m` = `crossings.len()`), leaving `faces[j]`
/// across `crossings[j]`. It starts in the corner of input half-edge `start_corner` (whose
/// tail is the intrinsic edge's tail) and ends in the corner of `end_corner` (whose tail is
/// its head, in `faces[m]`). An edge that was never flipped is *shared* with the input: then
/// it is input half-edge `start_corner` itself, `faces` is that half-edge's face and
/// `crossings` is empty.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeTrace {
    /// The intrinsic half-edge traced.
    pub halfedge: u32,
    /// The input corner the trace leaves from.
    pub start_corner: u32,
    /// The input corner the trace arrives in.
    pub end_corner: u32,
    /// The input faces passed through, in order.
    pub faces: Vec<u32>,
    /// The input edges crossed, in order.
    pub crossings: Vec<Crossing>,
    /// True for an edge shared with the input (never flipped).
    pub shared: bool,
}

/// The relative distance (to the edge length) within which a trace meets its end vertex: the
/// unfolding loses about `ulp · ℓ² / area` per needle triangle crossed.
const END_TOLERANCE: f64 = 1e-7;

type P = [f64; 2];

#[inline(always)]
fn cross(a: P, b: P) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline(always)]
fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1]]
}

/// The third corner `c` of a triangle laid out left of the directed side `a → b`, with side
/// lengths `|ab| = lab`, `|bc| = lbc`, `|ca| = lca` (law of cosines for the foot, the area for
/// the height).
pub(crate) fn third_corner(a: P, b: P, lab: f64, lbc: f64, lca: f64) -> Option<P> {
    let area = triangle::area([lab, lbc, lca])?;
    let ab = sub(b, a);
    let n = (ab[0] * ab[0] + ab[1] * ab[1]).sqrt();
    let x = [ab[0] / n, ab[1] / n];
    let u = (lab * lab + lca * lca - lbc * lbc) / (2.0 * lab);
    let w = 2.0 * area / lab;
    Some([a[0] + u * x[0] - w * x[1], a[1] + u * x[1] + w * x[0]])
}

/// Where the ray `s·d` (from the origin) meets the line `p + t(q − p)`: `(s, t)`.
#[inline]
fn ray_hits(d: P, p: P, q: P) -> (f64, f64) {
    let r = sub(q, p);
    let den = cross(d, r);
    (cross(p, r) / den, cross(p, d) / den)
}

impl IntrinsicTriangulation {
    /// Traces intrinsic edge `e` (from its stored half-edge's tail to its head) over the input
    /// surface: a shared edge is its input edge, a flipped one is unfolded from its tail's
    /// signpost across the input triangles until it meets its head, which it must reach
    /// within `10⁻⁷·ℓₑ` and in the input corner its head's signpost names.
    ///
    /// # Errors
    /// [`DecError::Correspondence`] naming the edge if the trace leaves the surface, misses its
    /// head or crosses more than `#input faces + 16` edges; the errors of
    /// [`signposts`](Self::signposts).
    pub fn trace_edge(&self, e: usize) -> Result<EdgeTrace, DecError> {
        let r = self.reference()?;
        self.trace_halfedge(&r, self.edge_he[e] as usize)
    }

    pub(crate) fn trace_halfedge(&self, r: &Reference, h: usize) -> Result<EdgeTrace, DecError> {
        let e = self.he_edge[h] as usize;
        let fail = |reason: &'static str| DecError::Correspondence {
            edge: e,
            vertices: self.edge_vertices[e],
            reason,
        };
        let (v, w) = (
            self.faces[h / 3][h % 3] as usize,
            self.faces[h / 3][next(h) % 3] as usize,
        );
        if self.original[e] {
            // the input half-edge of edge e leaving v
            let x = r.edge_he[e] as usize;
            let x = if r.tail(x) == v {
                x
            } else {
                r.twin[x] as usize
            };
            return Ok(EdgeTrace {
                halfedge: h as u32,
                start_corner: x as u32,
                end_corner: next(x) as u32,
                faces: vec![(x / 3) as u32],
                crossings: Vec::new(),
                shared: true,
            });
        }
        let tw = self.twin[h];
        if tw == NONE {
            return Err(fail("a flipped edge lies on the boundary"));
        }
        let phi = r.wrap(v, self.signpost_of(r, h));
        let start = r.corner_at(v, phi);
        let end_corner = r.corner_at(w, self.signpost_of(r, tw as usize));
        let alpha = (phi - r.signpost[start]).clamp(0.0, r.corner_angle[start]);
        let d = [alpha.cos(), alpha.sin()];
        let len = self.lengths[e];
        let end = [len * d[0], len * d[1]];
        let degenerate = || fail("an input triangle on its way is degenerate");
        // the start face: v at the origin, start's head on the x axis
        let (pa, pb) = ([0.0, 0.0], [r.len(start), 0.0]);
        let pc = third_corner(pa, pb, r.len(start), r.len(next(start)), r.len(prev(start)))
            .ok_or_else(degenerate)?;
        let (mut x, mut p, mut q) = (next(start), pb, pc);
        let mut faces = vec![(start / 3) as u32];
        let mut crossings = Vec::new();
        let cap = r.faces.len() + 16;
        loop {
            let (s, t) = ray_hits(d, p, q);
            if !(s.is_finite() && t.is_finite()) || s >= len {
                return Err(fail("the trace misses its end vertex"));
            }
            if crossings.len() >= cap {
                return Err(fail(
                    "the trace crosses more input edges than there are faces",
                ));
            }
            crossings.push(Crossing {
                input_halfedge: x as u32,
                t: t.clamp(0.0, 1.0),
                s,
            });
            let k = r.twin[x];
            if k == NONE {
                return Err(fail("the trace leaves the surface across a boundary edge"));
            }
            // the next face, entered across k = (a → b) = (head of x → tail of x)
            let k = k as usize;
            faces.push((k / 3) as u32);
            let (pa, pb) = (q, p);
            let pc = third_corner(pa, pb, r.len(k), r.len(next(k)), r.len(prev(k)))
                .ok_or_else(degenerate)?;
            // exit across the side whose ends lie on both sides of the ray
            let (nx, np, nq) = if cross(d, pa) * cross(d, pc) > 0.0 {
                (next(k), pb, pc)
            } else {
                (prev(k), pc, pa)
            };
            if r.tail(prev(k)) == w {
                // the end: the straight line reaches w (within rounding, which is ~10⁻⁹ of
                // the length across needles), or would leave the face only beyond w
                let gap = sub(end, pc);
                let near = (gap[0] * gap[0] + gap[1] * gap[1]).sqrt() <= END_TOLERANCE * len;
                let (s_exit, _) = ray_hits(d, np, nq);
                if near || !(s_exit < len * (1.0 - 1e-9)) {
                    if !near {
                        return Err(fail("the trace misses its end vertex"));
                    }
                    if prev(k) != end_corner {
                        return Err(fail(
                            "the trace reaches its end vertex in another corner than its signpost",
                        ));
                    }
                    return Ok(EdgeTrace {
                        halfedge: h as u32,
                        start_corner: start as u32,
                        end_corner: end_corner as u32,
                        faces,
                        crossings,
                        shared: false,
                    });
                }
            }
            (x, p, q) = (nx, np, nq);
        }
    }
}
