//! Moving points and data between the input and the intrinsic triangulation through their
//! [`CommonSubdivision`]: point location both ways, P1 0-forms (shared vertices carry the
//! same values; the subdivision's other vertices get the P1 interpolant of either side) and
//! face data by L² projection, exact on constants.

use super::subdivision::{CommonSubdivision, SubdivisionVertex};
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
        Self::check_point(p, self.num_input_faces())?;
        let (i, bary) = self
            .map_point(self.faces_in_input_face(p.face), p.bary, |i| {
                (self.input_barycentric(i), self.intrinsic_barycentric(i))
            })
            .ok_or(DecError::InvalidMetric {
                simplex: p.face,
                dim: 2,
            })?;
        Ok(SurfacePoint {
            face: self.intrinsic_face(i),
            bary,
        })
    }

    /// The input face and barycentric coordinates of a point of the intrinsic triangulation
    /// (intrinsic face `p.face`, barycentric `p.bary`).
    ///
    /// # Errors
    /// As [`locate_on_intrinsic`](Self::locate_on_intrinsic).
    pub fn locate_on_input(&self, p: SurfacePoint) -> Result<SurfacePoint, DecError> {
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
        Ok(SurfacePoint {
            face: self.input_face(i),
            bary,
        })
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
