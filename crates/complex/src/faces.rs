//! A compact list of polygons (faces given by vertex loops).

/// Faces as vertex loops, stored flat: face `f` is `indices[offsets[f]..offsets[f+1]]`.
///
/// This is the input of the surface constructors and what the mesh readers produce.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FaceList {
    offsets: Vec<usize>,
    indices: Vec<u32>,
}

impl Default for FaceList {
    fn default() -> Self {
        Self::new()
    }
}

impl FaceList {
    /// An empty list.
    pub fn new() -> Self {
        FaceList {
            offsets: vec![0],
            indices: Vec::new(),
        }
    }

    /// An empty list with room for `faces` faces of `corners` corners in total.
    pub fn with_capacity(faces: usize, corners: usize) -> Self {
        let mut offsets = Vec::with_capacity(faces + 1);
        offsets.push(0);
        FaceList {
            offsets,
            indices: Vec::with_capacity(corners),
        }
    }

    /// Triangles.
    pub fn from_triangles(tris: &[[u32; 3]]) -> Self {
        FaceList {
            offsets: (0..=tris.len()).map(|i| 3 * i).collect(),
            indices: tris.iter().flatten().copied().collect(),
        }
    }

    /// Polygons of any size.
    pub fn from_polygons<P: AsRef<[u32]>>(polys: &[P]) -> Self {
        let mut f = FaceList::new();
        for p in polys {
            f.push(p.as_ref());
        }
        f
    }

    /// Appends a face.
    pub fn push(&mut self, face: &[u32]) {
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        self.indices.extend_from_slice(face);
        self.offsets.push(self.indices.len());
    }

    /// The number of faces.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when there are no faces.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Face `f`.
    ///
    /// # Panics
    /// If `f >= len()`.
    pub fn face(&self, f: usize) -> &[u32] {
        &self.indices[self.offsets[f]..self.offsets[f + 1]]
    }

    /// All faces in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[u32]> + '_ {
        (0..self.len()).map(move |f| self.face(f))
    }

    /// The flat corner list.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// The offsets (length `len() + 1`).
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }

    /// True when every face is a triangle.
    pub fn all_triangles(&self) -> bool {
        self.offsets.windows(2).all(|w| w[1] - w[0] == 3)
    }

    /// The largest vertex index plus one (0 when empty).
    pub fn max_vertex_bound(&self) -> usize {
        self.indices
            .iter()
            .max()
            .map(|&m| m as usize + 1)
            .unwrap_or(0)
    }
}
