//! The intrinsic Delaunay dual of a triangle surface as a [`DualStructure`] on the input's
//! own cells, so that every operator of a [`Calculus`](crate::Calculus) — including the ones
//! on the input's edges and faces — can use it.
//!
//! The intrinsic Delaunay triangulation (Bobenko & Springborn, "A discrete Laplace–Beltrami
//! operator for simplicial surfaces", 2007; see [`crate::intrinsic`]) has the input's
//! vertices but, after flips, other edges and triangles. Its stars on the input's cells:
//!
//! * **⋆₀**: the circumcentric vertex areas of the intrinsic Delaunay triangulation (the
//!   vertices are the input's) — exactly the mass of [`intrinsic_delaunay_laplacian`](crate::intrinsic_delaunay_laplacian).
//! * **⋆₁, the positive rule on input edges**: `⋆₁(e) = w_e` (the ratio `|⋆e| / |e|`) with
//!   `w_e` the intrinsic Delaunay cotangent weight `½(cot α + cot β)` of `e` where `e` is still
//!   an edge of the intrinsic Delaunay triangulation and that weight is positive (above
//!   [`POSITIVE_FRACTION`]` · w̄`, so that rounding on a co-circular pair does not count as
//!   positive); elsewhere —
//!   an input edge that was flipped away, a co-circular pair (weight exactly 0, such as the
//!   diagonals of a regular grid), a boundary edge with an obtuse opposite angle —
//!   `w_e = δ · w̄` with `w̄` the mean of the positive intrinsic Delaunay weights and `δ` =
//!   [`IntrinsicDelaunay::floor`] (default [`DEFAULT_FLOOR`] = 0.1). So ⋆₁ > 0 on every
//!   input edge, and it is the circumcentric ⋆₁ wherever the input is already Delaunay with
//!   positive weights (no flip, nothing floored). Face-based data (δ₂ = ⋆₁⁻¹d₁ᵀ⋆₂, mesh AT's
//!   normals, harmonic 1-forms) needs this positivity.
//! * **⋆₂**: `1/|t|` with `|t|` the input triangle's area (as for every dual).
//!
//! Vertex-based operators that do not go through ⋆₁ of the input (the Laplacian and mass of a
//! spectrum, harmonic 0-forms) should use the intrinsic triangulation directly
//! ([`intrinsic_delaunay_laplacian`](crate::intrinsic_delaunay_laplacian)): its Laplacian is
//! exact for the intrinsic metric, while `d₀ᵀ⋆₁d₀` with the rule above is its restriction to
//! the input's edges.

use crate::DecError;
use crate::dual::{DualStructure, Volumes};
use crate::geometry::Geometry;
use crate::intrinsic::IntrinsicTriangulation;
use crate::triangle;
use std::collections::HashMap;
use stokes_complex::{CellShape, SurfaceMesh};

/// The default floor `δ` of the positive ⋆₁ rule, as a fraction of the mean positive weight.
pub const DEFAULT_FLOOR: f64 = 0.1;

/// An intrinsic weight counts as positive above this fraction of the mean positive weight `w̄`
/// (co-circular pairs, exactly 0 in exact arithmetic, come out at ±1e-16·w̄).
pub const POSITIVE_FRACTION: f64 = 1e-6;

/// The intrinsic Delaunay dual of a triangle surface (see the [module documentation](self)
/// for its three stars). Its [name](DualStructure::name) is `"intrinsic-delaunay"`.
#[derive(Clone, Copy, Debug)]
#[non_exhaustive]
pub struct IntrinsicDelaunay {
    /// The floor `δ` of ⋆₁ on input edges without a positive intrinsic weight, as a
    /// fraction of the mean positive weight (`> 0`).
    pub floor: f64,
    /// Intrinsic mollification margin (in units of the mean edge length) applied before the
    /// flips, as in [`IntrinsicTriangulation::delaunay`]; `None` for none.
    pub mollify: Option<f64>,
}

impl Default for IntrinsicDelaunay {
    fn default() -> Self {
        IntrinsicDelaunay {
            floor: DEFAULT_FLOOR,
            mollify: None,
        }
    }
}

impl IntrinsicDelaunay {
    /// The dual with floor `δ` (see [`floor`](Self::floor)).
    ///
    /// # Errors
    /// [`DecError::NonFinite`] unless `floor` is positive and finite.
    pub fn with_floor(floor: f64) -> Result<Self, DecError> {
        if !(floor.is_finite() && floor > 0.0) {
            return Err(DecError::NonFinite {
                what: "intrinsic Delaunay ⋆₁ floor",
                index: 0,
            });
        }
        Ok(IntrinsicDelaunay {
            floor,
            ..Self::default()
        })
    }

    /// This dual with intrinsic mollification of margin `eps` before the flips.
    pub fn mollified(self, eps: f64) -> Self {
        IntrinsicDelaunay {
            mollify: Some(eps),
            ..self
        }
    }

    /// The stars and what building them took, on `g` (an oriented triangle surface).
    ///
    /// # Errors
    /// [`DecError::Unsupported`] unless `g` is a 2-dimensional oriented triangle surface;
    /// those of [`IntrinsicTriangulation::delaunay`] (lengths that cannot be realised, the
    /// flip cap).
    pub fn build(&self, g: &dyn Geometry) -> Result<IntrinsicDelaunayStars, DecError> {
        let (t, input_edge) = self.triangulation(g)?;
        let mass = t.cotan_matrices()?.mass_circumcentric;
        let w = t.edge_cotan_weights()?;
        let positive: Vec<f64> = w.iter().copied().filter(|&x| x > 0.0).collect();
        let mean = positive.iter().sum::<f64>() / positive.len().max(1) as f64;
        let floor_value = self.floor * mean;
        if !(floor_value.is_finite() && floor_value > 0.0) {
            // no edge has a positive weight: nothing to take a floor from
            return Err(DecError::InvalidMetric { simplex: 0, dim: 2 });
        }
        let mut star1 = vec![0.0; g.num_cells(1)];
        let mut floored = 0;
        for (me, &ge) in input_edge.iter().enumerate() {
            star1[ge] = if t.is_original(me) && w[me] > POSITIVE_FRACTION * mean {
                w[me]
            } else {
                floored += 1;
                floor_value
            };
        }
        let mut area = vec![0.0; g.num_cells(2)];
        for (f, a) in area.iter_mut().enumerate() {
            let es = crate::dual::triangle_edges(g.boundary(2)?, f, "intrinsic-delaunay")?;
            let l = es.map(|e| g.edge_length(e));
            *a = triangle::area(l).ok_or(DecError::InvalidMetric { simplex: f, dim: 2 })?;
        }
        Ok(IntrinsicDelaunayStars {
            star0: mass,
            star1,
            area,
            flips: t.num_flips(),
            floored,
            mollify_delta: t.mollify_delta(),
        })
    }

    /// The intrinsic Delaunay triangulation of `g` (an oriented triangle surface, lengths
    /// from `g`), and for each of its edge ids the input edge that id started as.
    ///
    /// # Errors
    /// As [`build`](Self::build).
    pub fn triangulation(
        &self,
        g: &dyn Geometry,
    ) -> Result<(IntrinsicTriangulation, Vec<usize>), DecError> {
        let unsupported = |reason: String| DecError::Unsupported {
            operator: "Hodge star".into(),
            dual: "intrinsic-delaunay".into(),
            reason,
        };
        if g.dim() != 2 || g.cell_shape() != CellShape::Simplex {
            return Err(unsupported(
                "the intrinsic Delaunay dual is defined on triangle surfaces".into(),
            ));
        }
        let (nv, ne, nf) = (g.num_cells(0), g.num_cells(1), g.num_cells(2));
        let mut tris = Vec::with_capacity(nf);
        for f in 0..nf {
            let v = g.cell_vertices(2, f);
            let &[a, b, c] = v.as_slice() else {
                return Err(unsupported(format!("face {f} is not a triangle")));
            };
            tris.push([a, b, c]);
        }
        let mesh = SurfaceMesh::from_triangles(nv, &tris)
            .map_err(|e| unsupported(format!("not a triangle surface: {e}")))?;
        if !mesh.is_orientable() || mesh.num_edges() != ne {
            return Err(unsupported(
                "the faces are not a consistently oriented manifold triangle surface".into(),
            ));
        }
        // the input's edge of every edge of `mesh`, by its two vertices
        let by_ends: HashMap<[u32; 2], usize> = (0..ne)
            .filter_map(|e| match g.cell_vertices(1, e).as_slice() {
                &[a, b] => Some(([a.min(b), a.max(b)], e)),
                _ => None,
            })
            .collect();
        let mut input_edge = Vec::with_capacity(ne);
        for e in 0..ne {
            let [a, b] = mesh.edge_vertices(e);
            let key = [a.min(b), a.max(b)];
            input_edge.push(*by_ends.get(&key).ok_or_else(|| {
                unsupported(format!(
                    "edge ({a}, {b}) of a face is not an edge of the complex"
                ))
            })?);
        }
        let lengths: Vec<f64> = input_edge.iter().map(|&e| g.edge_length(e)).collect();
        let t = IntrinsicTriangulation::delaunay(&mesh, &lengths, self.mollify)?;
        Ok((t, input_edge))
    }
}

/// The stars of [`IntrinsicDelaunay`] on a surface's own cells, with what they took.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct IntrinsicDelaunayStars {
    /// ⋆₀ per vertex: the intrinsic Delaunay circumcentric vertex areas.
    pub star0: Vec<f64>,
    /// ⋆₁ per input edge, `|⋆e| / |e| > 0` by the positive rule.
    pub star1: Vec<f64>,
    /// The area of every input face (⋆₂ = 1/area).
    pub area: Vec<f64>,
    /// The number of edge flips to the intrinsic Delaunay triangulation.
    pub flips: usize,
    /// The number of input edges whose ⋆₁ is the floor `δ·w̄`.
    pub floored: usize,
    /// The mollification δ added to every length (0 without).
    pub mollify_delta: f64,
}

impl DualStructure for IntrinsicDelaunay {
    fn name(&self) -> &str {
        "intrinsic-delaunay"
    }
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
        let s = self.build(g)?;
        let len: Vec<f64> = (0..g.num_cells(1)).map(|e| g.edge_length(e)).collect();
        let dual1 = s.star1.iter().zip(&len).map(|(w, l)| w * l).collect();
        Ok(Volumes {
            primal: vec![vec![1.0; g.num_cells(0)], len, s.area],
            dual: vec![Some(s.star0), Some(dual1), Some(vec![1.0; g.num_cells(2)])],
        })
    }
}

#[cfg(test)]
mod tests;
