//! General 2-dimensional polygon complexes, manifold or not.

use crate::{CellComplex, ComplexError, FaceList, Incidence};

/// A 2-complex of polygons glued along edges, with no manifold requirement: an edge may have
/// any number of faces, vertices may be pinched, faces may be inconsistently oriented.
///
/// This is the type to inspect dirty meshes with (and to compute the homology of non-manifold
/// polygon complexes); [`SurfaceMesh`](crate::SurfaceMesh) is the one for algorithms that need
/// a surface. Numbering and orientation are those of `SurfaceMesh`: vertices and faces in
/// input order, faces oriented by their vertex loop, edges `[lower, higher]` in lexicographic
/// order; ∂₁\[a,b\] = b − a and ∂₂ f = Σ ±edge along the loop.
///
/// ```
/// use stokes_complex::{CellComplex, FaceList, PolygonComplex};
/// // three triangles on one edge: not a surface, but a fine complex
/// let c = PolygonComplex::new(5, &FaceList::from_triangles(&[[0, 1, 2], [1, 0, 3], [0, 1, 4]])).unwrap();
/// assert_eq!(c.cell_counts(), vec![5, 7, 3]);
/// assert_eq!(c.orientation().branching_facet, Some(0));
/// ```
#[derive(Clone, Debug)]
pub struct PolygonComplex {
    n_vertices: usize,
    faces: FaceList,
    edges: Vec<[u32; 2]>,
    boundary: [Incidence; 2],
}

impl PolygonComplex {
    /// Builds the complex.
    ///
    /// # Errors
    /// [`ComplexError::Empty`], [`ComplexError::BadCellSize`] (fewer than 3 vertices),
    /// [`ComplexError::IndexOutOfRange`], [`ComplexError::RepeatedVertex`],
    /// [`ComplexError::RepeatedCell`] (two faces with the same vertex set).
    pub fn new(n_vertices: usize, faces: &FaceList) -> Result<Self, ComplexError> {
        // sizes, indices and repeated vertices, as for surfaces
        crate::surface::validate_faces(n_vertices, faces)?;
        let mut keys: Vec<(Vec<u32>, usize)> = Vec::with_capacity(faces.len());
        let mut half: Vec<([u32; 2], usize)> = Vec::with_capacity(faces.indices().len());
        for (f, face) in faces.iter().enumerate() {
            for (i, &v) in face.iter().enumerate() {
                let w = face[(i + 1) % face.len()];
                half.push(([v.min(w), v.max(w)], f));
            }
            let mut k = face.to_vec();
            k.sort_unstable();
            keys.push((k, f));
        }
        keys.sort_unstable();
        for w in keys.windows(2) {
            if w[0].0 == w[1].0 {
                return Err(ComplexError::RepeatedCell {
                    first: w[0].1,
                    second: w[1].1,
                });
            }
        }
        let mut edges: Vec<[u32; 2]> = half.iter().map(|h| h.0).collect();
        edges.sort_unstable();
        edges.dedup();
        if edges.len() >= u32::MAX as usize {
            return Err(ComplexError::TooLarge(edges.len()));
        }
        let d1 = Incidence::from_fixed_columns(
            n_vertices,
            2,
            edges.iter().flatten().copied().collect(),
            [-1i8, 1].repeat(edges.len()),
        );
        let mut rows = Vec::with_capacity(faces.indices().len());
        let mut signs = Vec::with_capacity(faces.indices().len());
        for face in faces.iter() {
            for (i, &v) in face.iter().enumerate() {
                let w = face[(i + 1) % face.len()];
                let key = [v.min(w), v.max(w)];
                let e = edges.binary_search(&key).expect("edge was collected");
                rows.push(e as u32);
                signs.push(if v < w { 1 } else { -1 });
            }
        }
        let col_ptr = faces.offsets().to_vec();
        let d2 = Incidence::from_parts_unchecked(edges.len(), col_ptr, rows, signs);
        Ok(PolygonComplex {
            n_vertices,
            faces: faces.clone(),
            edges,
            boundary: [d1, d2],
        })
    }

    /// The faces.
    pub fn faces(&self) -> &FaceList {
        &self.faces
    }

    /// The edges as `[lower, higher]`.
    pub fn edges(&self) -> &[[u32; 2]] {
        &self.edges
    }
}

impl CellComplex for PolygonComplex {
    fn cell_shape(&self) -> crate::CellShape {
        if self.faces.all_triangles() {
            crate::CellShape::Simplex
        } else {
            crate::CellShape::Polygon
        }
    }

    fn dim(&self) -> usize {
        2
    }
    fn num_cells(&self, k: usize) -> usize {
        match k {
            0 => self.n_vertices,
            1 => self.edges.len(),
            2 => self.faces.len(),
            _ => 0,
        }
    }
    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        match k {
            1 | 2 => Ok(&self.boundary[k - 1]),
            _ => Err(ComplexError::DegreeOutOfRange { k, dim: 2 }),
        }
    }
    /// Vertices `[v]`, edges `[lower, higher]`, faces their vertex loop.
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        match k {
            0 => vec![i as u32],
            1 => self.edges[i].to_vec(),
            _ => self.faces.face(i).to_vec(),
        }
    }
}
