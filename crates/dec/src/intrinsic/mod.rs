//! Intrinsic Delaunay triangulations and intrinsic mollification: robust cotangent Laplacians
//! on bad meshes from edge lengths alone.
//!
//! * **Intrinsic Delaunay triangulation** (Bobenko & Springborn, "A discrete Laplace–Beltrami
//!   operator for simplicial surfaces", DCG 2007; Fisher, Springborn, Schröder, Bobenko, "An
//!   algorithm for the construction of intrinsic Delaunay triangulations with applications to
//!   digital geometry processing", 2007). The surface, as a metric, is kept; its triangulation
//!   is changed by flipping every edge that is not locally Delaunay (the two angles opposite
//!   it sum to more than π, i.e. `cot α + cot β < 0`) until none is left. Every quantity is
//!   computed from edge lengths: a flipped edge's length comes from laying the two triangles
//!   out flat in the plane. The data structure (half-edges with twins over the fixed vertex
//!   set, multi-edges allowed) follows Sharp, Soliman & Crane, "Navigating intrinsic
//!   triangulations", ACM TOG 2019. The cotangent weights of an intrinsic Delaunay
//!   triangulation are non-negative, so its Laplacian satisfies the maximum principle.
//! * **Intrinsic mollification** (Sharp & Crane, "A Laplacian for nonmanifold triangle
//!   meshes", SGP 2020): adding one small constant δ to every edge length so that every
//!   triangle inequality holds with a margin. It *changes the metric* (by δ per edge) and is
//!   opt-in.
//!
//! * **Correspondence with the input** by *signposts* (Sharp, Soliman & Crane 2019): every
//!   half-edge stores its direction at its tail as an angle in `[0, Θᵥ)` (Θᵥ the cone angle,
//!   the sum of the input's corner angles at v, measured counter-clockwise from one input
//!   half-edge). The input mesh keeps its own signposts, so an intrinsic edge is *traced* over
//!   the input surface as a straight line unfolded face by face from its tail's signpost
//!   ([`IntrinsicTriangulation::trace_edge`]). Tracing every flipped edge gives the **common
//!   subdivision** ([`IntrinsicTriangulation::common_subdivision`]): the polygons where one
//!   input face meets one intrinsic face, with which data is transferred both ways (P1 0-forms,
//!   L²-projected face data, exact on constants) and points are located on either
//!   triangulation ([`CommonSubdivision`]). Flips here preserve the metric, so the
//!   correspondence is an isometry on each polygon.
//!
//! [`IntrinsicTriangulation`] is itself a complex with a metric (it implements
//! [`CellComplex`] and [`Geometry`]), so [`Calculus::new`](crate::Calculus::new) on it gives
//! every operator of the calculus; [`intrinsic_delaunay_laplacian`] is the one-call Laplacian
//! and mass matrix in the input's vertex indexing.

mod flip;
mod signpost;
mod subdivision;
mod trace;
mod transfer;

#[cfg(test)]
mod tests;

pub use flip::{DELAUNAY_TOLERANCE, FLIPS_PER_EDGE};
pub use subdivision::{CommonSubdivision, SubdivisionVertex};
pub use trace::{Crossing, EdgeTrace};
pub use transfer::SurfacePoint;

use crate::DecError;
use crate::cotan::{self, CotanMatrices};
use crate::geometry::Geometry;
use crate::triangle;
use faer::sparse::SparseColMat;
use std::sync::OnceLock;
use stokes_complex::{
    CellComplex, CellShape, ComplexError, Embedded, Embedding, Incidence, SurfaceMesh,
};

/// A triangulation of a surface by intrinsic (geodesic) triangles over the vertex set of an
/// input [`SurfaceMesh`], with one length per edge.
///
/// **Numbering and orientation.** Vertices are the input's, in its order. Edges keep the
/// input's ids: a flip replaces edge `e` by the other diagonal of its quad, under the same id
/// (so edge `e` is an input edge unless [`is_original`](Self::is_original) says otherwise);
/// each edge is oriented from its lower to its higher vertex index, as everywhere in the
/// workspace. Triangles keep their ids too: a flip rewrites the two triangles of the quad,
/// keeping their orientation (the input must be orientable). ∂₁\[a, b\] = b − a and ∂₂ of a
/// triangle is the sum of its edges, + where its vertex loop runs from the lower to the
/// higher vertex of the edge, exactly as for [`SurfaceMesh`].
///
/// After flips two edges may join the same two vertices (a multi-edge): the triangulation is
/// then a Δ-complex rather than a simplicial complex, which the calculus handles (incidence is
/// all it reads). Every triangle has three distinct vertices.
///
/// ```
/// use stokes_complex::{EdgeLengths, Embedded, SurfaceMesh};
/// use stokes_dec::{Calculus, Dim2, IntrinsicTriangulation};
/// // a rhombus split along its long diagonal: the two angles opposite it are 2 × 120°
/// let s = 3f64.sqrt();
/// let pts = vec![[-s, 0.0, 0.0], [s, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]];
/// let mesh = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [1, 0, 3]]).unwrap();
/// let mesh = Embedded::new(mesh, pts).unwrap();
/// let mut idt = IntrinsicTriangulation::from_embedded(&mesh).unwrap();
/// assert_eq!(idt.flip_to_delaunay().unwrap(), 1);
/// let e = idt.edge_vertices().iter().position(|&v| v == [2, 3]).unwrap();
/// assert!((idt.lengths()[e] - 2.0).abs() < 1e-12); // the short diagonal
/// assert!(idt.non_delaunay_edges().unwrap().is_empty());
/// let calc = Calculus::<_, Dim2>::new(&idt).unwrap(); // every operator on it
/// let l = calc.laplacian().unwrap();
/// assert_eq!(l.matrix().nrows(), 4);
/// ```
#[derive(Clone, Debug)]
pub struct IntrinsicTriangulation {
    n_vertices: usize,
    /// Vertex loop of every triangle; half-edge `3f + c` runs from `faces[f][c]` to
    /// `faces[f][(c + 1) % 3]`.
    faces: Vec<[u32; 3]>,
    twin: Vec<u32>,
    he_edge: Vec<u32>,
    edge_vertices: Vec<[u32; 2]>,
    edge_he: Vec<u32>,
    lengths: Vec<f64>,
    original: Vec<bool>,
    flips: usize,
    delta: f64,
    /// ∂₁ and ∂₂, built on first use after flips.
    boundary: OnceLock<[Incidence; 2]>,
    /// The direction of every half-edge at its tail, in the tail's angle coordinate (see
    /// [`signpost`]); empty while [`correspondence`](Self::correspondence) is not tracked.
    signpost: Vec<f64>,
    correspondence: signpost::Correspondence,
}

/// The next half-edge around the same triangle (`3f + c ↦ 3f + (c + 1) mod 3`).
#[inline(always)]
pub(crate) fn next(h: usize) -> usize {
    if h % 3 == 2 { h - 2 } else { h + 1 }
}

/// The previous half-edge around the same triangle.
#[inline(always)]
pub(crate) fn prev(h: usize) -> usize {
    if h % 3 == 0 { h + 2 } else { h - 1 }
}

impl IntrinsicTriangulation {
    /// The (not yet flipped) intrinsic triangulation of `mesh` with edge lengths `lengths`
    /// (one per edge of `mesh`, in its edge order).
    ///
    /// The triangle inequalities are not checked here (so that [`mollify`](Self::mollify) can
    /// repair them first); [`flip_to_delaunay`](Self::flip_to_delaunay) checks them.
    ///
    /// # Errors
    /// * [`DecError::Unsupported`] if a face is not a triangle or the mesh is not orientable.
    /// * [`DecError::Complex`] with [`ComplexError::LengthMismatch`] for a wrong number of
    ///   lengths, or [`ComplexError::InvalidLength`] naming the first edge whose length is not
    ///   positive and finite.
    pub fn new(mesh: &SurfaceMesh, lengths: &[f64]) -> Result<Self, DecError> {
        let unsupported = |reason: String| DecError::Unsupported {
            operator: "intrinsic triangulation".into(),
            dual: "intrinsic-delaunay".into(),
            reason,
        };
        let Some(faces) = mesh.triangles() else {
            let f = (0..mesh.num_faces())
                .find(|&f| mesh.face_len(f) != 3)
                .unwrap_or(0);
            return Err(unsupported(format!("face {f} is not a triangle")));
        };
        if !mesh.is_orientable() {
            return Err(unsupported(
                "the surface is not orientable; flips need a coherent orientation".into(),
            ));
        }
        let ne = mesh.num_edges();
        if lengths.len() != ne {
            return Err(ComplexError::LengthMismatch {
                what: "edge lengths",
                expected: ne,
                got: lengths.len(),
            }
            .into());
        }
        if let Some(e) = lengths.iter().position(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(ComplexError::InvalidLength {
                edge: e,
                length: lengths[e],
            }
            .into());
        }
        let nh = mesh.num_halfedges();
        let mut t = IntrinsicTriangulation {
            n_vertices: mesh.num_vertices(),
            faces,
            twin: (0..nh).map(|h| mesh.twin(h)).collect(),
            he_edge: (0..nh).map(|h| mesh.edge(h) as u32).collect(),
            edge_vertices: (0..ne).map(|e| mesh.edge_vertices(e)).collect(),
            edge_he: (0..ne).map(|e| mesh.edge_halfedge(e) as u32).collect(),
            lengths: lengths.to_vec(),
            original: vec![true; ne],
            flips: 0,
            delta: 0.0,
            boundary: OnceLock::new(),
            signpost: Vec::new(),
            correspondence: signpost::Correspondence::NotBuilt,
        };
        // validated once here; rebuilt from the same (consistent) data after flips
        let built = t.build_incidence()?;
        t.boundary = OnceLock::from(built);
        Ok(t)
    }

    /// The intrinsic triangulation of an embedded surface, with the lengths of its edges.
    ///
    /// # Errors
    /// As [`new`](Self::new); an edge of zero length is [`ComplexError::InvalidLength`].
    pub fn from_embedded(mesh: &Embedded<SurfaceMesh>) -> Result<Self, DecError> {
        let lengths: Vec<f64> = (0..mesh.num_edges())
            .map(|e| {
                let [a, b] = mesh.edge_vertices(e);
                let (p, q) = (
                    mesh.vertex_position(a as usize),
                    mesh.vertex_position(b as usize),
                );
                ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
            })
            .collect();
        Self::new(mesh.complex(), &lengths)
    }

    /// The Delaunay triangulation in one call: [`new`](Self::new), then
    /// [`mollify`](Self::mollify) if `mollify_eps` is given, then
    /// [`flip_to_delaunay`](Self::flip_to_delaunay).
    ///
    /// # Errors
    /// Those of the three steps.
    pub fn delaunay(
        mesh: &SurfaceMesh,
        lengths: &[f64],
        mollify_eps: Option<f64>,
    ) -> Result<Self, DecError> {
        let mut t = Self::new(mesh, lengths)?;
        if let Some(eps) = mollify_eps {
            t.mollify(eps)?;
        }
        t.flip_to_delaunay()?;
        Ok(t)
    }

    /// The lengths of triangle `f` opposite its corners 0, 1, 2.
    fn face_lengths(&self, f: usize) -> [f64; 3] {
        let h = 3 * f;
        [
            self.lengths[self.he_edge[h + 1] as usize],
            self.lengths[self.he_edge[h + 2] as usize],
            self.lengths[self.he_edge[h] as usize],
        ]
    }

    /// The area of triangle `f`.
    ///
    /// # Errors
    /// [`DecError::InvalidMetric`] naming the triangle if its lengths violate (or meet with
    /// equality) a triangle inequality.
    pub fn area(&self, f: usize) -> Result<f64, DecError> {
        let [a, b, c] = self.face_lengths(f);
        triangle::area([a, b, c]).ok_or(DecError::InvalidMetric { simplex: f, dim: 2 })
    }

    /// The total area Σ |t|, unchanged by flips (up to rounding).
    ///
    /// # Errors
    /// As [`area`](Self::area).
    pub fn total_area(&self) -> Result<f64, DecError> {
        (0..self.faces.len()).map(|f| self.area(f)).sum()
    }

    /// ∂₁ and ∂₂ of the current triangulation.
    fn incidence(&self) -> &[Incidence; 2] {
        self.boundary.get_or_init(|| {
            // the half-edge data is consistent by construction (validated in `new`)
            self.build_incidence().unwrap_or_else(|_| {
                [
                    Incidence::zero(self.n_vertices, self.edge_vertices.len()),
                    Incidence::zero(self.edge_vertices.len(), self.faces.len()),
                ]
            })
        })
    }

    fn build_incidence(&self) -> Result<[Incidence; 2], DecError> {
        let ne = self.edge_vertices.len();
        let d1 = Incidence::from_columns(
            self.n_vertices,
            (0..=ne).map(|e| 2 * e).collect(),
            self.edge_vertices.iter().flatten().copied().collect(),
            [-1i8, 1].repeat(ne),
        )?;
        let nh = self.he_edge.len();
        let signs = (0..nh)
            .map(|h| {
                let from = self.faces[h / 3][h % 3];
                if from == self.edge_vertices[self.he_edge[h] as usize][0] {
                    1
                } else {
                    -1
                }
            })
            .collect();
        let d2 = Incidence::from_columns(
            ne,
            (0..=self.faces.len()).map(|f| 3 * f).collect(),
            self.he_edge.clone(),
            signs,
        )?;
        Ok([d1, d2])
    }

    /// The number of vertices (the input's).
    pub fn num_vertices(&self) -> usize {
        self.n_vertices
    }

    /// The triangles' vertex loops (ids as the input's faces).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// The endpoints (lower, higher) of every edge.
    pub fn edge_vertices(&self) -> &[[u32; 2]] {
        &self.edge_vertices
    }

    /// The edge lengths, by edge.
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// True when edge `e` is still the input's edge `e` (never flipped).
    pub fn is_original(&self, e: usize) -> bool {
        self.original[e]
    }

    /// The flips done so far (by every call of the flip functions).
    pub fn num_flips(&self) -> usize {
        self.flips
    }

    /// The total length δ added by [`mollify`](Self::mollify) (0 if it never changed anything).
    pub fn mollify_delta(&self) -> f64 {
        self.delta
    }

    /// The lengths of every triangle opposite its corners 0, 1, 2 (the input of
    /// [`cotan::assemble_intrinsic`]).
    pub fn corner_opposite_lengths(&self) -> Vec<[f64; 3]> {
        (0..self.faces.len())
            .map(|f| self.face_lengths(f))
            .collect()
    }

    /// The cotangent weight `½ Σ cot θ` of every edge, summed over the angles opposite it in
    /// its one or two triangles: the circumcentric `|⋆e| / |e|` of this triangulation,
    /// `≥ 0` on interior edges once it is Delaunay (up to [`DELAUNAY_TOLERANCE`]).
    ///
    /// # Errors
    /// [`DecError::InvalidMetric`] naming a triangle whose lengths cannot be realised.
    pub fn edge_cotan_weights(&self) -> Result<Vec<f64>, DecError> {
        let mut w = vec![0.0; self.lengths.len()];
        for f in 0..self.faces.len() {
            let cot = triangle::cotangents(self.face_lengths(f))
                .ok_or(DecError::InvalidMetric { simplex: f, dim: 2 })?;
            for (c, cot) in cot.iter().enumerate() {
                // half-edge 3f + c + 1 runs between the two corners other than c
                w[self.he_edge[3 * f + (c + 1) % 3] as usize] += 0.5 * cot;
            }
        }
        Ok(w)
    }

    /// The cotangent matrices of this triangulation ([`cotan::assemble_intrinsic`] on its
    /// triangles and lengths): rows and columns are the input's vertices.
    ///
    /// # Errors
    /// Those of [`cotan::assemble_intrinsic`] (a degenerate triangle).
    pub fn cotan_matrices(&self) -> Result<CotanMatrices, DecError> {
        cotan::assemble_intrinsic(
            self.n_vertices,
            &self.faces,
            &self.corner_opposite_lengths(),
        )
    }
}

impl CellComplex for IntrinsicTriangulation {
    fn dim(&self) -> usize {
        2
    }
    fn num_cells(&self, k: usize) -> usize {
        match k {
            0 => self.n_vertices,
            1 => self.edge_vertices.len(),
            2 => self.faces.len(),
            _ => 0,
        }
    }
    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        match k {
            1 | 2 => Ok(&self.incidence()[k - 1]),
            _ => Err(ComplexError::DegreeOutOfRange { k, dim: 2 }),
        }
    }
    /// Vertices: `[v]`; edges: `[lower, higher]`; triangles: the vertex loop.
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        match k {
            0 => vec![i as u32],
            1 => self.edge_vertices[i].to_vec(),
            _ => self.faces[i].to_vec(),
        }
    }
    fn cell_shape(&self) -> CellShape {
        CellShape::Simplex
    }
}

impl Geometry for IntrinsicTriangulation {
    fn edge_length(&self, e: usize) -> f64 {
        self.lengths[e]
    }
}

/// The intrinsic Delaunay Laplacian of a surface, with its mass matrix and what it took.
#[derive(Clone, Debug)]
pub struct IntrinsicLaplacian {
    /// `L = d₀ᵀ ⋆₁ d₀` on the intrinsic Delaunay triangulation, positive semidefinite, rows
    /// and columns the input's vertices: `L_ij = −Σ_{edges ij} ½(cot α + cot β)` (summed over
    /// the intrinsic edges joining i and j, one cotangent on a boundary edge),
    /// `L_ii = −Σ_j L_ij`. Off-diagonal entries of interior edges are ≤ 0 up to rounding
    /// (Delaunay edges have `cot α + cot β ≥ 0`; nothing is clamped); a boundary edge is never
    /// flipped and keeps its single cotangent, negative when the angle opposite it is obtuse. libigl's `intrinsic_delaunay_cotmatrix`
    /// returns `−L` (its `cotmatrix` convention, `½(cot α + cot β)` off the diagonal, negative
    /// semidefinite), with the same factor ½.
    pub laplacian: SparseColMat<usize, f64>,
    /// The circumcentric vertex areas ⋆₀ of the intrinsic Delaunay triangulation (its Voronoi
    /// areas, signed as in [`CotanMatrices::mass_circumcentric`]); they sum to the total area.
    pub mass: Vec<f64>,
    /// The number of flips done.
    pub flips: usize,
    /// The δ mollification added to every length (0 without mollification).
    pub mollify_delta: f64,
    /// The triangulation itself.
    pub triangulation: IntrinsicTriangulation,
}

/// The cotangent Laplacian `L = d₀ᵀ⋆₁d₀` and the mass ⋆₀ computed on the intrinsic Delaunay
/// triangulation of `mesh` with edge lengths `lengths`, after an optional intrinsic
/// mollification with margin `mollify_eps` (in units of the mean edge length). Rows and
/// columns are the input's vertices; see [`IntrinsicLaplacian`] for the signs and libigl's
/// convention.
///
/// ```
/// use stokes_complex::{generators, EdgeLengths};
/// use stokes_dec::intrinsic_delaunay_laplacian;
/// let sphere = generators::icosphere(2).unwrap();
/// let lengths = EdgeLengths::from_embedding(&sphere).unwrap();
/// let idl = intrinsic_delaunay_laplacian(sphere.complex(), lengths.as_slice(), None).unwrap();
/// assert_eq!(idl.flips, 0); // the icosphere is Delaunay already
/// assert_eq!(idl.laplacian.nrows(), 162);
/// ```
///
/// # Errors
/// Those of [`IntrinsicTriangulation::delaunay`] and
/// [`IntrinsicTriangulation::cotan_matrices`].
pub fn intrinsic_delaunay_laplacian(
    mesh: &SurfaceMesh,
    lengths: &[f64],
    mollify_eps: Option<f64>,
) -> Result<IntrinsicLaplacian, DecError> {
    let t = IntrinsicTriangulation::delaunay(mesh, lengths, mollify_eps)?;
    let m = t.cotan_matrices()?;
    Ok(IntrinsicLaplacian {
        laplacian: m.laplacian,
        mass: m.mass_circumcentric,
        flips: t.num_flips(),
        mollify_delta: t.mollify_delta(),
        triangulation: t,
    })
}
