//! Polygon surfaces (triangle, quad and general) with half-edge connectivity.

use crate::{CellComplex, ComplexError, FaceList, Incidence};
use petgraph::unionfind::UnionFind;
use std::sync::OnceLock;

/// Marks a missing half-edge (no twin across a boundary edge, no outgoing half-edge at an
/// unreferenced vertex).
pub const NONE: u32 = u32::MAX;

/// A 2-manifold polygon surface, possibly with boundary, several components, non-orientable
/// components (Möbius strip, Klein bottle, projective plane) and unreferenced vertices.
///
/// Refused, with an error naming the element: an edge in more than two faces, a vertex whose
/// faces form more than one fan, two faces of an orientable component traversing their common
/// edge in the same direction, a face repeated.
///
/// **Half-edges.** Face `f` owns the half-edges `face_start[f]..face_start[f+1]`, one per
/// corner, in the face's vertex order: half-edge `h` runs from [`origin`](Self::origin)`(h)` to
/// the origin of [`next`](Self::next)`(h)`. [`twin`](Self::twin) is the half-edge of the other
/// face across the same edge ([`NONE`] on the boundary); on a non-orientable component a twin
/// may run in the same direction.
///
/// **Numbering and orientation** (as [`SimplicialComplex`](crate::SimplicialComplex) on the
/// same triangles): vertices and faces in input order, faces oriented by their vertex order;
/// edges oriented from the lower to the higher vertex index and numbered in lexicographic order
/// of (lower, higher) — the endpoints of multi-edges, which only
/// [`DigitalSurface`](crate::DigitalSurface) can create, are ordered by half-edge.
///
/// **Boundary.** ∂₁\[a,b\] = b − a; ∂₂ f = Σ over its half-edges of ±edge, + where the half-edge
/// runs from the lower to the higher vertex.
///
/// ```
/// use stokes_complex::{CellComplex, FaceList, SurfaceMesh};
/// // a square made of two triangles
/// let m = SurfaceMesh::new(4, &FaceList::from_triangles(&[[0, 1, 2], [0, 2, 3]])).unwrap();
/// assert_eq!(m.cell_counts(), vec![4, 5, 2]);
/// assert_eq!(m.boundary_loops().len(), 1);
/// assert_eq!(m.one_ring(0), vec![1, 2, 3]);
/// ```
#[derive(Debug)]
pub struct SurfaceMesh {
    n_vertices: usize,
    face_start: Vec<u32>,
    he_vertex: Vec<u32>,
    he_face: Vec<u32>,
    he_twin: Vec<u32>,
    he_edge: Vec<u32>,
    edge_vertices: Vec<[u32; 2]>,
    edge_halfedge: Vec<u32>,
    vertex_halfedge: Vec<u32>,
    orientable: bool,
    boundary: [OnceLock<Incidence>; 2],
}

impl Clone for SurfaceMesh {
    fn clone(&self) -> Self {
        SurfaceMesh {
            n_vertices: self.n_vertices,
            face_start: self.face_start.clone(),
            he_vertex: self.he_vertex.clone(),
            he_face: self.he_face.clone(),
            he_twin: self.he_twin.clone(),
            he_edge: self.he_edge.clone(),
            edge_vertices: self.edge_vertices.clone(),
            edge_halfedge: self.edge_halfedge.clone(),
            vertex_halfedge: self.vertex_halfedge.clone(),
            orientable: self.orientable,
            boundary: [self.boundary[0].clone(), self.boundary[1].clone()],
        }
    }
}

/// Checks sizes and indices of a face list; returns the face starts.
pub(crate) fn validate_faces(
    n_vertices: usize,
    faces: &FaceList,
) -> Result<Vec<u32>, ComplexError> {
    if faces.is_empty() || n_vertices == 0 {
        return Err(ComplexError::Empty);
    }
    let nh = faces.indices().len();
    if nh >= NONE as usize || n_vertices >= NONE as usize {
        return Err(ComplexError::TooLarge(nh.max(n_vertices)));
    }
    let mut face_start = Vec::with_capacity(faces.len() + 1);
    for (f, face) in faces.iter().enumerate() {
        face_start.push(faces.offsets()[f] as u32);
        if face.len() < 3 {
            return Err(ComplexError::BadCellSize {
                cell: f,
                len: face.len(),
                expected: "a face needs at least 3 vertices",
            });
        }
        for (i, &v) in face.iter().enumerate() {
            if v as usize >= n_vertices {
                return Err(ComplexError::IndexOutOfRange {
                    cell: f,
                    vertex: v as u64,
                    n_vertices,
                });
            }
            if face[..i].contains(&v) {
                return Err(ComplexError::RepeatedVertex { cell: f, vertex: v });
            }
        }
    }
    face_start.push(nh as u32);
    Ok(face_start)
}

fn same_vertex_set(a: &[u32], b: &[u32]) -> bool {
    a.len() == b.len() && a.iter().all(|v| b.contains(v))
}

impl SurfaceMesh {
    /// Builds the surface from faces over `n_vertices` vertices (vertices no face uses are
    /// kept and reported by [`unreferenced_vertices`](Self::unreferenced_vertices)).
    ///
    /// Runs in O(number of corners): half-edges are matched by bucketing on their lower vertex.
    ///
    /// # Errors
    /// [`ComplexError::Empty`], [`ComplexError::BadCellSize`] (fewer than 3 vertices),
    /// [`ComplexError::IndexOutOfRange`], [`ComplexError::RepeatedVertex`],
    /// [`ComplexError::RepeatedCell`], [`ComplexError::NonManifoldEdge`],
    /// [`ComplexError::NonManifoldVertex`], [`ComplexError::InconsistentOrientation`].
    pub fn new(n_vertices: usize, faces: &FaceList) -> Result<Self, ComplexError> {
        let face_start = validate_faces(n_vertices, faces)?;
        let he_vertex = faces.indices().to_vec();
        let nh = he_vertex.len();
        let nf = faces.len();
        let mut he_face = vec![0u32; nh];
        for f in 0..nf {
            he_face[face_start[f] as usize..face_start[f + 1] as usize].fill(f as u32);
        }
        let next = |h: usize| -> usize {
            let f = he_face[h] as usize;
            if h + 1 < face_start[f + 1] as usize {
                h + 1
            } else {
                face_start[f] as usize
            }
        };
        // bucket half-edges by their lower endpoint
        let mut start = vec![0u32; n_vertices + 1];
        let mut lohi = Vec::with_capacity(nh);
        for h in 0..nh {
            let a = he_vertex[h];
            let b = he_vertex[next(h)];
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            lohi.push((lo, hi));
            start[lo as usize + 1] += 1;
        }
        for v in 0..n_vertices {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut bucket = vec![0u32; nh];
        for (h, &(lo, _)) in lohi.iter().enumerate() {
            bucket[fill[lo as usize] as usize] = h as u32;
            fill[lo as usize] += 1;
        }
        drop(fill);
        let mut he_twin = vec![NONE; nh];
        let mut he_edge = vec![0u32; nh];
        let mut edge_vertices = Vec::with_capacity(nh / 2 + nh / 8);
        let mut edge_halfedge = Vec::with_capacity(nh / 2 + nh / 8);
        for lo in 0..n_vertices {
            let b = &mut bucket[start[lo] as usize..start[lo + 1] as usize];
            b.sort_unstable_by_key(|&h| (lohi[h as usize].1, h));
            let mut i = 0;
            while i < b.len() {
                let hi = lohi[b[i] as usize].1;
                let mut j = i + 1;
                while j < b.len() && lohi[b[j] as usize].1 == hi {
                    j += 1;
                }
                let e = edge_vertices.len() as u32;
                edge_vertices.push([lo as u32, hi]);
                edge_halfedge.push(b[i]);
                match j - i {
                    1 => he_edge[b[i] as usize] = e,
                    2 => {
                        let (h0, h1) = (b[i] as usize, b[i + 1] as usize);
                        he_twin[h0] = h1 as u32;
                        he_twin[h1] = h0 as u32;
                        he_edge[h0] = e;
                        he_edge[h1] = e;
                    }
                    count => {
                        let fs: Vec<usize> = b[i..j]
                            .iter()
                            .map(|&h| he_face[h as usize] as usize)
                            .collect();
                        for x in 0..fs.len() {
                            for y in x + 1..fs.len() {
                                if same_vertex_set(faces.face(fs[x]), faces.face(fs[y])) {
                                    return Err(ComplexError::RepeatedCell {
                                        first: fs[x],
                                        second: fs[y],
                                    });
                                }
                            }
                        }
                        return Err(ComplexError::NonManifoldEdge {
                            a: lo as u32,
                            b: hi,
                            count,
                            f0: fs[0],
                            f1: fs[1],
                            f2: fs[2],
                        });
                    }
                }
                i = j;
            }
        }
        drop(lohi);
        drop(bucket);
        Self::finish(
            n_vertices,
            faces,
            face_start,
            he_vertex,
            he_face,
            he_twin,
            he_edge,
            edge_vertices,
            edge_halfedge,
        )
    }

    /// Builds a surface from faces and an explicit half-edge pairing, for gluings that vertex
    /// pairs cannot express (two edges with the same endpoints). `twin[h]` is the half-edge
    /// glued to half-edge `h` (numbered as the corners of `faces`), or [`NONE`].
    ///
    /// # Errors
    /// As [`new`](Self::new), plus [`ComplexError::InvalidGrid`] for a pairing that is not an
    /// involution or glues half-edges with different endpoints.
    pub fn from_pairing(
        n_vertices: usize,
        faces: &FaceList,
        twin: Vec<u32>,
    ) -> Result<Self, ComplexError> {
        let face_start = validate_faces(n_vertices, faces)?;
        let he_vertex = faces.indices().to_vec();
        let nh = he_vertex.len();
        if twin.len() != nh {
            return Err(ComplexError::LengthMismatch {
                what: "half-edge pairing",
                expected: nh,
                got: twin.len(),
            });
        }
        let mut he_face = vec![0u32; nh];
        for f in 0..faces.len() {
            he_face[face_start[f] as usize..face_start[f + 1] as usize].fill(f as u32);
        }
        let ends = |h: usize| {
            let f = he_face[h] as usize;
            let n = if h + 1 < face_start[f + 1] as usize {
                h + 1
            } else {
                face_start[f] as usize
            };
            let (a, b) = (he_vertex[h], he_vertex[n]);
            if a < b { (a, b) } else { (b, a) }
        };
        let mut reps = Vec::with_capacity(nh / 2 + 1);
        for h in 0..nh {
            let t = twin[h];
            if t != NONE {
                let t = t as usize;
                if t >= nh || twin[t] as usize != h || t == h || ends(t) != ends(h) {
                    return Err(ComplexError::InvalidGrid(format!(
                        "half-edge pairing is invalid at half-edge {h}"
                    )));
                }
                if t < h {
                    continue;
                }
            }
            let (lo, hi) = ends(h);
            reps.push((lo, hi, h as u32));
        }
        reps.sort_unstable();
        let mut he_edge = vec![0u32; nh];
        let mut edge_vertices = Vec::with_capacity(reps.len());
        let mut edge_halfedge = Vec::with_capacity(reps.len());
        for (e, &(lo, hi, h)) in reps.iter().enumerate() {
            edge_vertices.push([lo, hi]);
            edge_halfedge.push(h);
            he_edge[h as usize] = e as u32;
            if twin[h as usize] != NONE {
                he_edge[twin[h as usize] as usize] = e as u32;
            }
        }
        Self::finish(
            n_vertices,
            faces,
            face_start,
            he_vertex,
            he_face,
            twin,
            he_edge,
            edge_vertices,
            edge_halfedge,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn finish(
        n_vertices: usize,
        faces: &FaceList,
        face_start: Vec<u32>,
        he_vertex: Vec<u32>,
        he_face: Vec<u32>,
        he_twin: Vec<u32>,
        he_edge: Vec<u32>,
        edge_vertices: Vec<[u32; 2]>,
        edge_halfedge: Vec<u32>,
    ) -> Result<Self, ComplexError> {
        let nh = he_vertex.len();
        let nf = face_start.len() - 1;
        let mut m = SurfaceMesh {
            n_vertices,
            face_start,
            he_vertex,
            he_face,
            he_twin,
            he_edge,
            edge_vertices,
            edge_halfedge,
            vertex_halfedge: vec![NONE; n_vertices],
            orientable: true,
            boundary: [OnceLock::new(), OnceLock::new()],
        };
        // a face all of whose edges are glued to one other face of the same size: repeated
        for f in 0..nf {
            let hs = m.face_halfedges(f);
            let t0 = m.he_twin[hs.start];
            if t0 == NONE {
                continue;
            }
            let g = m.he_face[t0 as usize] as usize;
            if g != f
                && m.face_len(g) == hs.len()
                && hs.clone().all(|h| {
                    let t = m.he_twin[h];
                    t != NONE && m.he_face[t as usize] as usize == g
                })
                && same_vertex_set(faces.face(f), faces.face(g))
            {
                return Err(ComplexError::RepeatedCell {
                    first: f.min(g),
                    second: f.max(g),
                });
            }
        }
        // vertex manifoldness: corners (= outgoing half-edges) glued across edges must form one
        // fan per vertex
        let mut uf = UnionFind::<u32>::new(nh);
        for h in 0..nh {
            let t = m.he_twin[h];
            if t == NONE || (t as usize) < h {
                continue;
            }
            let t = t as usize;
            let (nh_, nt) = (m.next(h), m.next(t));
            if m.he_vertex[t] == m.he_vertex[h] {
                uf.union(h as u32, t as u32);
                uf.union(nh_ as u32, nt as u32);
            } else {
                uf.union(h as u32, nt as u32);
                uf.union(nh_ as u32, t as u32);
            }
        }
        let mut root_of_vertex = vec![NONE; n_vertices];
        let mut fans = vec![0u32; n_vertices];
        for h in 0..nh {
            let r = uf.find_mut(h as u32);
            if r as usize == h {
                let v = m.he_vertex[h] as usize;
                fans[v] += 1;
                root_of_vertex[v] = r;
            }
        }
        if let Some(v) = (0..n_vertices).find(|&v| fans[v] > 1) {
            return Err(ComplexError::NonManifoldVertex {
                vertex: v as u32,
                fans: fans[v] as usize,
            });
        }
        // outgoing half-edge per vertex, a boundary one where there is one
        for h in 0..nh {
            let v = m.he_vertex[h] as usize;
            if m.vertex_halfedge[v] == NONE || m.he_twin[h] == NONE {
                m.vertex_halfedge[v] = h as u32;
            }
        }
        // orientation by breadth-first search over faces
        let mut flip = vec![0i8; nf];
        let mut queue = std::collections::VecDeque::new();
        for s in 0..nf {
            if flip[s] != 0 {
                continue;
            }
            flip[s] = 1;
            queue.push_back(s);
            let mut comp_orientable = true;
            let mut inconsistent: Option<(usize, usize)> = None;
            while let Some(f) = queue.pop_front() {
                for h in m.face_halfedges(f) {
                    let t = m.he_twin[h];
                    if t == NONE {
                        continue;
                    }
                    let t = t as usize;
                    let g = m.he_face[t] as usize;
                    let same_dir = m.he_vertex[t] == m.he_vertex[h];
                    if same_dir && inconsistent.is_none() {
                        inconsistent = Some((h, t));
                    }
                    let want = if same_dir { -flip[f] } else { flip[f] };
                    if flip[g] == 0 {
                        flip[g] = want;
                        queue.push_back(g);
                    } else if flip[g] != want {
                        comp_orientable = false;
                    }
                }
            }
            if comp_orientable {
                if let Some((h, t)) = inconsistent {
                    let [a, b] = m.edge_vertices[m.he_edge[h] as usize];
                    let (f0, f1) = (m.he_face[h] as usize, m.he_face[t] as usize);
                    return Err(ComplexError::InconsistentOrientation {
                        a,
                        b,
                        f0: f0.min(f1),
                        f1: f0.max(f1),
                    });
                }
            } else {
                m.orientable = false;
            }
        }
        Ok(m)
    }

    /// Triangles.
    pub fn from_triangles(n_vertices: usize, tris: &[[u32; 3]]) -> Result<Self, ComplexError> {
        Self::new(n_vertices, &FaceList::from_triangles(tris))
    }

    /// The heap memory held by the connectivity arrays, in bytes (the boundary matrices,
    /// built on first request, included once built).
    pub fn heap_size_bytes(&self) -> usize {
        fn v<T>(x: &Vec<T>) -> usize {
            x.capacity() * std::mem::size_of::<T>()
        }
        let inc = |i: &OnceLock<Incidence>| {
            i.get().map_or(0, |m| {
                m.col_ptr().len() * 8 + m.row_indices().len() * 4 + m.signs().len()
            })
        };
        v(&self.face_start)
            + v(&self.he_vertex)
            + v(&self.he_face)
            + v(&self.he_twin)
            + v(&self.he_edge)
            + v(&self.edge_vertices)
            + v(&self.edge_halfedge)
            + v(&self.vertex_halfedge)
            + inc(&self.boundary[0])
            + inc(&self.boundary[1])
    }

    /// The number of vertices.
    pub fn num_vertices(&self) -> usize {
        self.n_vertices
    }

    /// The number of edges.
    pub fn num_edges(&self) -> usize {
        self.edge_vertices.len()
    }

    /// The number of faces.
    pub fn num_faces(&self) -> usize {
        self.face_start.len() - 1
    }

    /// The number of half-edges (= corners).
    pub fn num_halfedges(&self) -> usize {
        self.he_vertex.len()
    }

    /// True when every component is orientable (the stored orientation is then coherent).
    pub fn is_orientable(&self) -> bool {
        self.orientable
    }

    /// True when every face is a triangle.
    pub fn is_triangle_mesh(&self) -> bool {
        self.face_start.windows(2).all(|w| w[1] - w[0] == 3)
    }

    /// The half-edges of face `f`.
    pub fn face_halfedges(&self, f: usize) -> std::ops::Range<usize> {
        self.face_start[f] as usize..self.face_start[f + 1] as usize
    }

    /// The number of corners of face `f`.
    pub fn face_len(&self, f: usize) -> usize {
        (self.face_start[f + 1] - self.face_start[f]) as usize
    }

    /// The faces as triangles (the index list the fast kernels take), or `None` if some face
    /// is not a triangle.
    pub fn triangles(&self) -> Option<Vec<[u32; 3]>> {
        if !self.is_triangle_mesh() {
            return None;
        }
        Some(
            self.he_vertex
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect(),
        )
    }

    /// The vertex loop of face `f` in its orientation.
    pub fn face_vertices(&self, f: usize) -> &[u32] {
        &self.he_vertex[self.face_halfedges(f)]
    }

    /// The vertex a half-edge starts at.
    pub fn origin(&self, h: usize) -> u32 {
        self.he_vertex[h]
    }

    /// The next half-edge around the same face.
    pub fn next(&self, h: usize) -> usize {
        let f = self.he_face[h] as usize;
        if h + 1 < self.face_start[f + 1] as usize {
            h + 1
        } else {
            self.face_start[f] as usize
        }
    }

    /// The previous half-edge around the same face.
    pub fn prev(&self, h: usize) -> usize {
        let f = self.he_face[h] as usize;
        if h > self.face_start[f] as usize {
            h - 1
        } else {
            self.face_start[f + 1] as usize - 1
        }
    }

    /// The half-edge of the neighbouring face across the same edge, or [`NONE`].
    pub fn twin(&self, h: usize) -> u32 {
        self.he_twin[h]
    }

    /// The face a half-edge belongs to.
    pub fn face(&self, h: usize) -> usize {
        self.he_face[h] as usize
    }

    /// The edge a half-edge lies on.
    pub fn edge(&self, h: usize) -> usize {
        self.he_edge[h] as usize
    }

    /// The endpoints (lower, higher) of edge `e`: its orientation.
    pub fn edge_vertices(&self, e: usize) -> [u32; 2] {
        self.edge_vertices[e]
    }

    /// A half-edge on edge `e` (the one of lowest index).
    pub fn edge_halfedge(&self, e: usize) -> usize {
        self.edge_halfedge[e] as usize
    }

    /// An outgoing half-edge of vertex `v` (a boundary one on the boundary), or [`NONE`] for
    /// an unreferenced vertex.
    pub fn vertex_halfedge(&self, v: usize) -> u32 {
        self.vertex_halfedge[v]
    }

    /// True when the edge lies on the boundary (one face).
    pub fn is_boundary_edge(&self, e: usize) -> bool {
        self.he_twin[self.edge_halfedge[e] as usize] == NONE
    }

    /// True when the vertex lies on the boundary (an unreferenced vertex is not).
    pub fn is_boundary_vertex(&self, v: usize) -> bool {
        let h = self.vertex_halfedge[v];
        if h == NONE {
            return false;
        }
        if self.he_twin[h as usize] == NONE {
            return true;
        }
        // on a non-orientable component the boundary half-edge at v may end at v
        self.walk_vertex(v, |_, _| {})
            .is_some_and(|(_, closed)| !closed)
    }

    /// The vertices no face uses.
    pub fn unreferenced_vertices(&self) -> Vec<u32> {
        (0..self.n_vertices as u32)
            .filter(|&v| self.vertex_halfedge[v as usize] == NONE)
            .collect()
    }

    /// Walks the faces around vertex `v` entering the first through the edge of half-edge
    /// `entry0`, calling `visit(face, neighbour)` with each face and the neighbour across the
    /// edge it is left by. Returns the last exit half-edge if the walk stopped at the boundary,
    /// `None` if it closed up.
    fn walk_from(
        &self,
        v: usize,
        entry0: usize,
        mut visit: impl FnMut(usize, u32),
    ) -> Option<usize> {
        let mut entry = entry0;
        for _ in 0..=self.num_halfedges() {
            let f = self.he_face[entry] as usize;
            // the two half-edges of f at v: `out` (starting at v) and `inc` (ending at v)
            let out = if self.he_vertex[entry] as usize == v {
                entry
            } else {
                self.next(entry)
            };
            let inc = self.prev(out);
            let (exit, nb) = if entry == out {
                (inc, self.he_vertex[inc])
            } else {
                (out, self.he_vertex[self.next(out)])
            };
            visit(f, nb);
            let t = self.he_twin[exit];
            if t == NONE {
                return Some(exit);
            }
            if t as usize == entry0 {
                return None;
            }
            entry = t as usize;
        }
        None
    }

    /// Walks the faces around `v` in order; see [`one_ring`](Self::one_ring). Returns the
    /// first neighbour and whether the walk closed up.
    fn walk_vertex(&self, v: usize, visit: impl FnMut(usize, u32)) -> Option<(u32, bool)> {
        let h0 = self.vertex_halfedge[v];
        if h0 == NONE {
            return None;
        }
        let mut start = h0 as usize;
        if self.he_twin[start] != NONE {
            // on a non-orientable component a boundary vertex may have no outgoing boundary
            // half-edge: find the boundary first so that the walk covers the whole fan
            if let Some(b) = self.walk_from(v, start, |_, _| {}) {
                start = b;
            }
        }
        let first = if self.he_vertex[start] as usize == v {
            self.he_vertex[self.next(start)]
        } else {
            self.he_vertex[start]
        };
        let closed = self.walk_from(v, start, visit).is_none();
        Some((first, closed))
    }

    /// The neighbours of vertex `v` in order around it: counter-clockwise (with respect to the
    /// face orientation) on oriented surfaces, and from one boundary neighbour to the other on
    /// the boundary (starting where the outgoing boundary half-edge points).
    pub fn one_ring(&self, v: usize) -> Vec<u32> {
        let mut ring = Vec::new();
        let Some((first, closed)) = self.walk_vertex(v, |_, nb| ring.push(nb)) else {
            return ring;
        };
        if closed {
            ring.pop();
        }
        ring.insert(0, first);
        ring
    }

    /// The faces around vertex `v` in the order of [`one_ring`](Self::one_ring).
    pub fn vertex_faces(&self, v: usize) -> Vec<usize> {
        let mut fs = Vec::new();
        self.walk_vertex(v, |f, _| fs.push(f));
        fs
    }
}

impl CellComplex for SurfaceMesh {
    fn cell_shape(&self) -> crate::CellShape {
        if self.is_triangle_mesh() {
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
            1 => self.num_edges(),
            2 => self.num_faces(),
            _ => 0,
        }
    }

    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        match k {
            1 => Ok(self.boundary[0].get_or_init(|| {
                let rows = self.edge_vertices.iter().flatten().copied().collect();
                let signs = [-1i8, 1].repeat(self.num_edges());
                Incidence::from_fixed_columns(self.n_vertices, 2, rows, signs)
            })),
            2 => Ok(self.boundary[1].get_or_init(|| {
                let rows = self.he_edge.clone();
                let signs = (0..self.num_halfedges())
                    .map(|h| {
                        if self.he_vertex[h] == self.edge_vertices[self.he_edge[h] as usize][0] {
                            1
                        } else {
                            -1
                        }
                    })
                    .collect();
                let col_ptr = self.face_start.iter().map(|&s| s as usize).collect();
                Incidence::from_parts_unchecked(self.num_edges(), col_ptr, rows, signs)
            })),
            _ => Err(ComplexError::DegreeOutOfRange { k, dim: 2 }),
        }
    }

    /// Vertices: `[v]`; edges: `[lower, higher]`; faces: the vertex loop.
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        match k {
            0 => vec![i as u32],
            1 => self.edge_vertices[i].to_vec(),
            _ => self.face_vertices(i).to_vec(),
        }
    }
}
