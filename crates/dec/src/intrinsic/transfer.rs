//! Moving points and data between the input and the intrinsic triangulation through their
//! [`CommonSubdivision`]: point location both ways, P1 0-forms (shared vertices carry the
//! same values; the subdivision's other vertices get the P1 interpolant of either side) and
//! face data by L² projection, exact on constants; tangent vectors (and so n-direction
//! fields) by the rigid motion that maps each polygon of one side onto the other.

use super::IntrinsicTriangulation;
use super::subdivision::{CommonSubdivision, SubdivisionVertex};
use super::trace::third_corner;
use crate::DecError;

/// A point of a triangulated surface: a face and barycentric coordinates in it (`bary[c]`
/// the weight of the face's corner `c`, summing to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The face.
    pub face: usize,
    /// The barycentric coordinates.
    pub bary: [f64; 3],
}

/// The barycentric coordinates of `p` in the plane triangle `(a, b, c)` given by
/// barycentric coordinates of one face (affine, so any two of the three suffice).
fn weights(p: [f64; 3], a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<[f64; 3]> {
    let (u1, u2) = (b[1] - a[1], b[2] - a[2]);
    let (v1, v2) = (c[1] - a[1], c[2] - a[2]);
    let (w1, w2) = (p[1] - a[1], p[2] - a[2]);
    let det = u1 * v2 - u2 * v1;
    if det.abs() <= 1e-300 {
        return None;
    }
    let lb = (w1 * v2 - w2 * v1) / det;
    let lc = (u1 * w2 - u2 * w1) / det;
    Some([1.0 - lb - lc, lb, lc])
}

impl CommonSubdivision {
    /// Maps `bary` from the `from` coordinates of one of `polygons` to its `to` coordinates:
    /// the polygon and the triangle of its fan that contain the point best (largest least
    /// weight), then the same weights of the corresponding corners (the correspondence is
    /// affine on each polygon: an isometry for metric-preserving flips).
    fn map_point<'a>(
        &'a self,
        polygons: impl Iterator<Item = usize>,
        bary: [f64; 3],
        coords: impl Fn(usize) -> (&'a [[f64; 3]], &'a [[f64; 3]]),
    ) -> Option<(usize, [f64; 3])> {
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        for i in polygons {
            let (from, to) = coords(i);
            for j in 1..from.len().saturating_sub(1) {
                let Some(w) = weights(bary, from[0], from[j], from[j + 1]) else {
                    continue;
                };
                let least = w[0].min(w[1]).min(w[2]);
                if best.is_none_or(|b| least > b.0) {
                    let mut out = [0.0; 3];
                    for (k, x) in out.iter_mut().enumerate() {
                        *x = w[0] * to[0][k] + w[1] * to[j][k] + w[2] * to[j + 1][k];
                    }
                    best = Some((least, i, out));
                }
            }
        }
        best.map(|(_, i, b)| (i, b))
    }

    fn check_point(p: SurfacePoint, faces: usize) -> Result<(), DecError> {
        if p.face >= faces {
            return Err(DecError::LengthMismatch {
                what: "surface point face",
                expected: faces,
                got: p.face,
            });
        }
        if let Some(i) = p.bary.iter().position(|x| !x.is_finite()) {
            return Err(DecError::NonFinite {
                what: "barycentric coordinates",
                index: i,
            });
        }
        Ok(())
    }

    /// The intrinsic face and barycentric coordinates of a point of the input surface
    /// (input face `p.face`, barycentric `p.bary`).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] for a face out of range, [`DecError::NonFinite`] for a
    /// non-finite coordinate.
    pub fn locate_on_intrinsic(&self, p: SurfacePoint) -> Result<SurfacePoint, DecError> {
        Ok(self.polygon_on_intrinsic(p)?.1)
    }

    /// The intrinsic face and barycentric coordinates of an input point, with the polygon
    /// that contains it.
    fn polygon_on_intrinsic(&self, p: SurfacePoint) -> Result<(usize, SurfacePoint), DecError> {
        Self::check_point(p, self.num_input_faces())?;
        let (i, bary) = self
            .map_point(self.faces_in_input_face(p.face), p.bary, |i| {
                (self.input_barycentric(i), self.intrinsic_barycentric(i))
            })
            .ok_or(DecError::InvalidMetric {
                simplex: p.face,
                dim: 2,
            })?;
        let face = self.intrinsic_face(i);
        Ok((i, SurfacePoint { face, bary }))
    }

    /// The input face and barycentric coordinates of a point of the intrinsic triangulation
    /// (intrinsic face `p.face`, barycentric `p.bary`).
    ///
    /// # Errors
    /// As [`locate_on_intrinsic`](Self::locate_on_intrinsic).
    pub fn locate_on_input(&self, p: SurfacePoint) -> Result<SurfacePoint, DecError> {
        Ok(self.polygon_on_input(p)?.1)
    }

    fn polygon_on_input(&self, p: SurfacePoint) -> Result<(usize, SurfacePoint), DecError> {
        Self::check_point(p, self.num_intrinsic_faces())?;
        let polygons = self
            .faces_in_intrinsic_face(p.face)
            .iter()
            .map(|&i| i as usize);
        let (i, bary) = self
            .map_point(polygons, p.bary, |i| {
                (self.intrinsic_barycentric(i), self.input_barycentric(i))
            })
            .ok_or(DecError::InvalidMetric {
                simplex: p.face,
                dim: 2,
            })?;
        let face = self.input_face(i);
        Ok((i, SurfacePoint { face, bary }))
    }

    fn check_len(values: &[f64], expected: usize, what: &'static str) -> Result<(), DecError> {
        if values.len() != expected {
            return Err(DecError::LengthMismatch {
                what,
                expected,
                got: values.len(),
            });
        }
        Ok(())
    }

    /// A 0-form moved between the two triangulations: both have the same vertices, so the
    /// values are the same (P1 interpolation at shared vertices is exact); returned as a copy.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `values` is not one per vertex.
    pub fn transfer_vertex_values(&self, values: &[f64]) -> Result<Vec<f64>, DecError> {
        Self::check_len(values, self.n_vertices, "vertex values")?;
        Ok(values.to_vec())
    }

    /// The P1 interpolant of vertex values at every subdivision vertex, on the input
    /// (`intrinsic = false`: linear along each input edge) or on the intrinsic triangulation
    /// (`true`: linear along each intrinsic edge). The two agree at vertices; elsewhere they
    /// are the two piecewise-linear functions.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `values` is not one per vertex.
    pub fn interpolate_vertex_values(
        &self,
        values: &[f64],
        intrinsic: bool,
    ) -> Result<Vec<f64>, DecError> {
        Self::check_len(values, self.n_vertices, "vertex values")?;
        let mut out = values.to_vec();
        for (c, ends) in self.crossings.iter().zip(&self.crossing_ends) {
            let SubdivisionVertex::Crossing {
                input_t,
                intrinsic_t,
                ..
            } = *c
            else {
                continue;
            };
            let ([a, b], t) = if intrinsic {
                (ends[1], intrinsic_t)
            } else {
                (ends[0], input_t)
            };
            out.push((1.0 - t) * values[a as usize] + t * values[b as usize]);
        }
        Ok(out)
    }

    /// Face data (one value per input face, constant on each) moved to the intrinsic faces by
    /// L² projection: `g_T = Σ_{P ⊂ T} |P| g_{f(P)} / Σ_{P ⊂ T} |P|` over the subdivision's
    /// polygons P of intrinsic face T. Exact on constants; `Σ_T |T| g_T = Σ_f |f| g_f`.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `values` is not one per input face.
    pub fn input_face_data_to_intrinsic(&self, values: &[f64]) -> Result<Vec<f64>, DecError> {
        Self::check_len(values, self.num_input_faces(), "input face values")?;
        Ok(self.project(
            values,
            &self.input_face,
            &self.intrinsic_face,
            self.num_intrinsic_faces(),
        ))
    }

    /// Face data of the intrinsic faces moved to the input faces by L² projection (as
    /// [`input_face_data_to_intrinsic`](Self::input_face_data_to_intrinsic), the other way).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if `values` is not one per intrinsic face.
    pub fn intrinsic_face_data_to_input(&self, values: &[f64]) -> Result<Vec<f64>, DecError> {
        Self::check_len(values, self.num_intrinsic_faces(), "intrinsic face values")?;
        Ok(self.project(
            values,
            &self.intrinsic_face,
            &self.input_face,
            self.num_input_faces(),
        ))
    }

    fn project(&self, values: &[f64], from: &[u32], to: &[u32], n: usize) -> Vec<f64> {
        let mut sum = vec![0.0; n];
        let mut weight = vec![0.0; n];
        for i in 0..self.num_faces() {
            let a = self.area[i];
            sum[to[i] as usize] += a * values[from[i] as usize];
            weight[to[i] as usize] += a;
        }
        sum.iter().zip(&weight).map(|(s, w)| s / w).collect()
    }
}

/// The corners of a triangle in its own frame: corner 0 at the origin, corner 1 on the
/// positive x axis, corner 2 above it; `l[c]` the length of side `c → c + 1`.
fn face_frame(l: [f64; 3]) -> Option<[[f64; 2]; 3]> {
    let (p0, p1) = ([0.0, 0.0], [l[0], 0.0]);
    Some([p0, p1, third_corner(p0, p1, l[0], l[1], l[2])?])
}

fn in_frame(frame: &[[f64; 2]; 3], b: [f64; 3]) -> [f64; 2] {
    [0, 1].map(|k| (0..3).map(|c| b[c] * frame[c][k]).sum())
}

impl IntrinsicTriangulation {
    /// The frame of intrinsic face `t` (see [`tangent_to_input`](Self::tangent_to_input)).
    fn intrinsic_frame(&self, t: usize) -> Result<[[f64; 2]; 3], DecError> {
        let l = [0, 1, 2].map(|c| self.lengths[self.he_edge[3 * t + c] as usize]);
        face_frame(l).ok_or(DecError::InvalidMetric { simplex: t, dim: 2 })
    }

    fn input_frame(&self, f: usize) -> Result<[[f64; 2]; 3], DecError> {
        let r = self.reference()?;
        let l = [0, 1, 2].map(|c| r.len(3 * f + c));
        face_frame(l).ok_or(DecError::InvalidMetric { simplex: f, dim: 2 })
    }

    /// The angle by which polygon `i` of `sub` turns from its input face's frame to its
    /// intrinsic face's frame (the correspondence is a rotation plus a translation on it).
    fn polygon_rotation(&self, sub: &CommonSubdivision, i: usize) -> Result<f64, DecError> {
        let fin = self.input_frame(sub.input_face(i))?;
        let fit = self.intrinsic_frame(sub.intrinsic_face(i))?;
        let (bi, bt) = (sub.input_barycentric(i), sub.intrinsic_barycentric(i));
        // the chord from corner 0 to the farthest corner, in both frames
        let a = in_frame(&fin, bi[0]);
        let (mut best, mut k) = (-1.0, 1);
        for (j, b) in bi.iter().enumerate().skip(1) {
            let p = in_frame(&fin, *b);
            let d = (p[0] - a[0]).powi(2) + (p[1] - a[1]).powi(2);
            if d > best {
                (best, k) = (d, j);
            }
        }
        let (p, q) = (in_frame(&fin, bi[k]), in_frame(&fit, bt[k]));
        let a2 = in_frame(&fit, bt[0]);
        let from = (p[1] - a[1]).atan2(p[0] - a[0]);
        let to = (q[1] - a2[1]).atan2(q[0] - a2[0]);
        Ok(to - from)
    }

    /// A tangent vector at a point of the input surface, moved to the intrinsic triangulation:
    /// the point is located ([`CommonSubdivision::locate_on_intrinsic`]) and the vector
    /// rotated by the angle between the two faces' frames over the polygon containing it.
    /// Vectors are given in the *frame of their face*: origin at corner 0, x axis along the
    /// side from corner 0 to corner 1, y axis turned +90° towards corner 2 (the faces'
    /// orientation). An n-direction field's representative angle θ moves to θ + the same
    /// rotation. The correspondence is an isometry (metric-preserving flips), so lengths are
    /// kept.
    ///
    /// # Errors
    /// Those of [`CommonSubdivision::locate_on_intrinsic`] and of the frames (a degenerate
    /// triangle).
    pub fn tangent_to_intrinsic(
        &self,
        sub: &CommonSubdivision,
        p: SurfacePoint,
        v: [f64; 2],
    ) -> Result<(SurfacePoint, [f64; 2]), DecError> {
        let (i, q) = sub.polygon_on_intrinsic(p)?;
        let a = self.polygon_rotation(sub, i)?;
        Ok((q, rotate(v, a)))
    }

    /// A tangent vector at a point of the intrinsic triangulation moved to the input surface
    /// (the inverse of [`tangent_to_intrinsic`](Self::tangent_to_intrinsic)).
    ///
    /// # Errors
    /// As [`tangent_to_intrinsic`](Self::tangent_to_intrinsic).
    pub fn tangent_to_input(
        &self,
        sub: &CommonSubdivision,
        p: SurfacePoint,
        v: [f64; 2],
    ) -> Result<(SurfacePoint, [f64; 2]), DecError> {
        let (i, q) = sub.polygon_on_input(p)?;
        let a = self.polygon_rotation(sub, i)?;
        Ok((q, rotate(v, -a)))
    }
}

fn rotate(v: [f64; 2], a: f64) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}
