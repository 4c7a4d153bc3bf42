//! Mesh repair: from a polygon soup as scanned (duplicate vertices, repeated and degenerate
//! faces, non-manifold edges and vertices, inconsistent orientation, small holes) to a mesh
//! that [`SurfaceMesh::new`](crate::SurfaceMesh::new) accepts.
//!
//! [`repair`] runs these steps, in this order, on a [`MeshData`]:
//!
//! 1. **weld** (only with [`RepairOptions::weld`]): vertices within `weld × d` of each other,
//!    d the diagonal of the bounding box of all vertices, become one; clusters are grown
//!    greedily in index order, so every welded vertex is within the tolerance of its
//!    representative, the lowest index of its cluster, whose position the cluster keeps.
//! 2. **degenerate faces**: a face that lists a vertex twice (after welding) is dropped.
//!    Faces of zero area with distinct vertices are kept (dropping them would open holes)
//!    and counted in [`RepairReport::zero_area_faces`].
//! 3. **duplicate faces**: of the faces with the same vertex set (whatever their order or
//!    orientation), the first is kept.
//! 4. **non-manifold edges and vertices**: every edge in more than two faces is cut, and every
//!    vertex is duplicated once per fan of faces around it (Guéziec, Taubin, Lazarus, Horn,
//!    "Cutting and stitching: converting sets of polygons to manifold surfaces", IEEE TVCG
//!    7(2), 2001). A fin glued on a closed surface comes off; the surface stays closed.
//! 5. **small components** (only with [`RepairOptions::min_component_faces`]): components
//!    (faces joined across edges, after step 4) with fewer faces are removed.
//! 6. **holes** (only with [`RepairOptions::fill_holes`]): boundary loops of at most that
//!    many edges are closed by a fan of triangles on the loop's own vertices.
//! 7. **orientation**: each orientable component is oriented consistently by breadth-first
//!    search over faces, reversing the faces of the minority orientation (faces of the input
//!    counted, filled ones not); a non-orientable component (a Möbius band) is left as it is
//!    and counted.
//!
//! Finally vertices that no face uses are removed (unreferenced input vertices included).
//!
//! **Guarantees.** Positions never move: every output vertex is a copy of one input vertex
//! ([`Repaired::vertex_source`]). With the default options the output is accepted by
//! [`SurfaceMesh::new`](crate::SurfaceMesh::new) (or has no face at all): every edge in at
//! most two faces, one fan per vertex, no repeated face, every orientable component
//! consistently oriented. Step 4 only splits; it never merges faces that were apart.
//!
//! **Attributes.** Vertex colours and attributes are copied from the source vertex; face
//! colours and attributes follow the face (a filled triangle takes those of the face across
//! its loop's first edge). Tetrahedra are refused.
//!
//! **Cost.** O(n log n) in the number of corners (sorting the edges three times), plus O(n)
//! expected for welding.
//!
//! ```
//! use stokes_complex::io::MeshData;
//! use stokes_complex::repair::{repair, RepairOptions};
//! use stokes_complex::{FaceList, SurfaceMesh};
//!
//! // three triangles on the edge (0, 1): a "book", not a manifold
//! let book = MeshData::new(
//!     vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1.0, 0.0], [0.5, -1.0, 0.0], [0.5, 0.0, 1.0]],
//!     FaceList::from_triangles(&[[0, 1, 2], [1, 0, 3], [0, 1, 4]]),
//! );
//! assert!(SurfaceMesh::new(5, &book.faces).is_err());
//! let r = repair(&book, &RepairOptions::default()).unwrap();
//! assert_eq!(r.report.non_manifold_edges, 1);
//! assert!(SurfaceMesh::new(r.mesh.positions.len(), &r.mesh.faces).is_ok());
//! ```

mod halfedges;
mod holes;
mod orient;
mod split;
#[cfg(test)]
mod tests;
mod weld;

use crate::io::{IoError, MeshData};
use crate::{ComplexError, FaceList};

const NONE: u32 = u32::MAX;

/// What [`repair`] does beyond the steps it always runs.
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct RepairOptions {
    /// Weld vertices within this fraction of the bounding-box diagonal (`Some(0.0)`: exactly
    /// equal positions only). `None` (the default): no welding.
    pub weld: Option<f64>,
    /// Remove components with fewer faces than this (after non-manifold splitting). 0 (the
    /// default): keep all.
    pub min_component_faces: usize,
    /// Fill boundary loops of at most this many edges. Values below 3 (the default 0): fill
    /// none.
    pub fill_holes: usize,
}

/// What [`repair`] did: a count per action, in the order of the steps.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct RepairReport {
    /// Input vertices welded into another one (step 1).
    pub vertices_welded: usize,
    /// Faces dropped for listing a vertex twice (step 2).
    pub degenerate_faces: usize,
    /// Faces dropped for repeating the vertex set of an earlier face (step 3).
    pub duplicate_faces: usize,
    /// Edges shared by more than two faces, cut (step 4).
    pub non_manifold_edges: usize,
    /// Vertices on no such edge whose faces formed several fans, split (step 4).
    pub non_manifold_vertices: usize,
    /// Vertex copies made by step 4 (Σ over vertices of fans − 1).
    pub vertices_duplicated: usize,
    /// Components removed for having too few faces (step 5).
    pub components_removed: usize,
    /// The faces of those components.
    pub faces_removed: usize,
    /// Boundary loops filled (step 6).
    pub holes_filled: usize,
    /// Triangles added to fill them.
    pub faces_added: usize,
    /// Loops short enough to fill that were left open (every fan would repeat an existing
    /// edge, or the loop bounds a lone triangle).
    pub holes_not_filled: usize,
    /// Faces of the input reversed to orient their component (step 7).
    pub faces_flipped: usize,
    /// Components that are not orientable, left as they are.
    pub non_orientable_components: usize,
    /// Input vertices with no output copy (unreferenced, or all their faces dropped).
    pub vertices_dropped: usize,
    /// Output faces whose vector area (½ Σ pᵢ × pᵢ₊₁) is exactly zero: kept, reported.
    pub zero_area_faces: usize,
    /// Components of the output.
    pub components: usize,
}

/// The repaired mesh, the report and the correspondence with the input.
#[derive(Clone, Debug)]
pub struct Repaired {
    /// The repaired mesh.
    pub mesh: MeshData,
    /// What was done.
    pub report: RepairReport,
    /// For every input vertex, its output copies in increasing order: none when dropped,
    /// several when split; a welded vertex maps to copies of its representative.
    pub vertex_map: Vec<Vec<u32>>,
    /// For every output vertex, the input vertex whose position (and attributes) it has.
    pub vertex_source: Vec<u32>,
    /// For every output face, the input face it comes from (`None` for a filled triangle).
    /// Its vertices are those of the input face mapped through the weld, as a cycle, reversed
    /// when the face was flipped.
    pub face_map: Vec<Option<u32>>,
}

/// The faces being repaired with, per corner and per face, where they came from.
struct Work {
    faces: FaceList,
    /// The input vertex of every corner (`NONE` for the corners of filled triangles).
    corner_source: Vec<u32>,
    /// The input face of every face (`NONE` for filled triangles).
    face_source: Vec<u32>,
    /// The input face whose attributes every face takes.
    attribute_source: Vec<u32>,
}

impl Work {
    /// Keeps the faces with `keep[f]`, in order.
    fn retain(&mut self, keep: &[bool]) {
        let n = keep.iter().filter(|&&k| k).count();
        let mut faces = FaceList::with_capacity(n, self.faces.indices().len());
        let mut corner_source = Vec::with_capacity(self.corner_source.len());
        let mut face_source = Vec::with_capacity(n);
        let mut attribute_source = Vec::with_capacity(n);
        for (f, w) in self.faces.offsets().windows(2).enumerate() {
            if keep[f] {
                faces.push(&self.faces.indices()[w[0]..w[1]]);
                corner_source.extend_from_slice(&self.corner_source[w[0]..w[1]]);
                face_source.push(self.face_source[f]);
                attribute_source.push(self.attribute_source[f]);
            }
        }
        *self = Work {
            faces,
            corner_source,
            face_source,
            attribute_source,
        };
    }

    /// Reverses the faces with `reverse[f]`, keeping their first corner: [v₀, v₁, …, vₖ] ↦
    /// [v₀, vₖ, …, v₁].
    fn reverse(&mut self, reverse: &[bool]) {
        let mut idx = self.faces.indices().to_vec();
        for (f, w) in self.faces.offsets().windows(2).enumerate() {
            if reverse[f] {
                idx[w[0] + 1..w[1]].reverse();
                self.corner_source[w[0] + 1..w[1]].reverse();
            }
        }
        let mut faces = FaceList::with_capacity(self.faces.len(), idx.len());
        for w in self.faces.offsets().windows(2) {
            faces.push(&idx[w[0]..w[1]]);
        }
        self.faces = faces;
    }
}

/// Repairs a polygon mesh; see the [module documentation](self) for the steps, their order
/// and the guarantees.
///
/// # Errors
/// What [`MeshData::validate`] refuses (no vertex, a face of fewer than 3 vertices, an index
/// out of range, a non-finite coordinate, attribute arrays of the wrong length);
/// [`ComplexError::InvalidParameter`] for a weld tolerance that is negative or not finite;
/// [`IoError::Unsupported`] for a mesh with tetrahedra.
pub fn repair(mesh: &MeshData, opts: &RepairOptions) -> Result<Repaired, IoError> {
    mesh.validate()?;
    if !mesh.tets.is_empty() {
        return Err(IoError::Unsupported {
            format: "repair",
            message: format!(
                "the mesh has {} tetrahedra; repair works on surface faces only",
                mesh.tets.len()
            ),
        });
    }
    let nv = mesh.positions.len();
    let mut report = RepairReport::default();

    // 1. weld
    let rep: Vec<u32> = match opts.weld {
        None => (0..nv as u32).collect(),
        Some(t) if !(t.is_finite() && t >= 0.0) => {
            return Err(ComplexError::InvalidParameter {
                name: "weld",
                value: t.to_string(),
                reason: "the weld tolerance must be a finite fraction ≥ 0 of the bounding-box diagonal",
            }
            .into());
        }
        Some(0.0) => weld::weld(&mesh.positions, 0.0),
        Some(t) => {
            let (_, diag) = weld::bounds(&mesh.positions);
            weld::weld(&mesh.positions, t * diag)
        }
    };
    report.vertices_welded = rep
        .iter()
        .enumerate()
        .filter(|&(v, &r)| r as usize != v)
        .count();
    let mut welded = FaceList::with_capacity(mesh.faces.len(), mesh.faces.indices().len());
    let mut buf = Vec::new();
    for face in mesh.faces.iter() {
        buf.clear();
        buf.extend(face.iter().map(|&v| rep[v as usize]));
        welded.push(&buf);
    }
    let nf = mesh.faces.len();
    let mut work = Work {
        faces: welded,
        corner_source: mesh.faces.indices().to_vec(),
        face_source: (0..nf as u32).collect(),
        attribute_source: (0..nf as u32).collect(),
    };

    // 2. degenerate faces
    let keep: Vec<bool> = work.faces.iter().map(|f| !repeats_a_vertex(f)).collect();
    report.degenerate_faces = keep.iter().filter(|&&k| !k).count();
    work.retain(&keep);

    // 3. duplicate faces
    let keep = first_of_each_vertex_set(&work.faces);
    report.duplicate_faces = keep.iter().filter(|&&k| !k).count();
    work.retain(&keep);

    // 4. non-manifold edges and vertices
    let s = split::split(&work.faces, nv);
    report.non_manifold_edges = s.non_manifold_edges;
    report.non_manifold_vertices = s.non_manifold_vertices;
    report.vertices_duplicated = s.duplicated;
    work.faces = s.faces;
    let mut source = s.source;

    // 5. small components
    if opts.min_component_faces > 0 {
        let o = orient::orient(&work.faces, |_| 1);
        let mut size = vec![0usize; o.n_components];
        for &c in &o.component {
            size[c as usize] += 1;
        }
        let keep: Vec<bool> = o
            .component
            .iter()
            .map(|&c| size[c as usize] >= opts.min_component_faces)
            .collect();
        report.components_removed = size
            .iter()
            .filter(|&&n| n < opts.min_component_faces)
            .count();
        report.faces_removed = keep.iter().filter(|&&k| !k).count();
        work.retain(&keep);
    }

    // 6. holes
    if opts.fill_holes >= 3 {
        let fills = holes::fill_holes(&work.faces, opts.fill_holes);
        report.holes_filled = fills.filled;
        report.holes_not_filled = fills.not_filled;
        report.faces_added = fills.triangles.len();
        for (t, &adj) in fills.triangles.iter().zip(&fills.adjacent) {
            work.faces.push(t);
            work.corner_source.extend_from_slice(&[NONE; 3]);
            work.face_source.push(NONE);
            work.attribute_source
                .push(work.attribute_source[adj as usize]);
        }
    }

    // 7. orientation
    let o = orient::orient(&work.faces, |f| usize::from(work.face_source[f] != NONE));
    report.faces_flipped = (0..work.faces.len())
        .filter(|&f| o.reverse[f] && work.face_source[f] != NONE)
        .count();
    report.non_orientable_components = o.orientable.iter().filter(|&&ok| !ok).count();
    report.components = o.n_components;
    work.reverse(&o.reverse);

    // unreferenced vertices out
    let mut new_id = vec![NONE; source.len()];
    for &v in work.faces.indices() {
        new_id[v as usize] = 0;
    }
    let mut kept = 0u32;
    for id in new_id.iter_mut() {
        if *id == 0 {
            *id = kept;
            kept += 1;
        }
    }
    source = source
        .iter()
        .zip(&new_id)
        .filter(|&(_, &id)| id != NONE)
        .map(|(&s, _)| s)
        .collect();
    let mut faces = FaceList::with_capacity(work.faces.len(), work.faces.indices().len());
    for face in work.faces.iter() {
        buf.clear();
        buf.extend(face.iter().map(|&v| new_id[v as usize]));
        faces.push(&buf);
    }
    work.faces = faces;

    // old → new vertices
    let mut pairs: Vec<(u32, u32)> = work
        .corner_source
        .iter()
        .zip(work.faces.indices())
        .filter(|&(&o, _)| o != NONE)
        .map(|(&o, &n)| (o, n))
        .collect();
    pairs.sort_unstable();
    pairs.dedup();
    let mut vertex_map = vec![Vec::new(); nv];
    for (o, n) in pairs {
        vertex_map[o as usize].push(n);
    }
    report.vertices_dropped = vertex_map.iter().filter(|m| m.is_empty()).count();

    let positions: Vec<[f64; 3]> = source.iter().map(|&s| mesh.positions[s as usize]).collect();
    report.zero_area_faces = work
        .faces
        .iter()
        .filter(|f| vector_area(f, &positions) == [0.0; 3])
        .count();
    let out = attributes(mesh, positions, work.faces, &source, &work.attribute_source);
    Ok(Repaired {
        mesh: out,
        report,
        vertex_map,
        vertex_source: source,
        face_map: work
            .face_source
            .iter()
            .map(|&f| (f != NONE).then_some(f))
            .collect(),
    })
}

/// True when the face lists some vertex twice.
fn repeats_a_vertex(face: &[u32]) -> bool {
    match *face {
        [a, b, c] => a == b || b == c || a == c,
        _ => (1..face.len()).any(|i| face[..i].contains(&face[i])),
    }
}

/// `keep[f]`: no earlier face has the same vertex set. O(n log n).
fn first_of_each_vertex_set(faces: &FaceList) -> Vec<bool> {
    let mut sorted = faces.indices().to_vec();
    let offsets = faces.offsets();
    for w in offsets.windows(2) {
        sorted[w[0]..w[1]].sort_unstable();
    }
    let set = |f: usize| &sorted[offsets[f]..offsets[f + 1]];
    let mut order: Vec<u32> = (0..faces.len() as u32).collect();
    order.sort_unstable_by(|&f, &g| set(f as usize).cmp(set(g as usize)).then(f.cmp(&g)));
    let mut keep = vec![true; faces.len()];
    for w in order.windows(2) {
        if set(w[0] as usize) == set(w[1] as usize) {
            keep[w[1] as usize] = false;
        }
    }
    keep
}

/// ½ Σ pᵢ × pᵢ₊₁ over the face's corners.
fn vector_area(face: &[u32], positions: &[[f64; 3]]) -> [f64; 3] {
    let mut a = [0.0; 3];
    for (i, &v) in face.iter().enumerate() {
        let p = positions[v as usize];
        let q = positions[face[(i + 1) % face.len()] as usize];
        a[0] += p[1] * q[2] - p[2] * q[1];
        a[1] += p[2] * q[0] - p[0] * q[2];
        a[2] += p[0] * q[1] - p[1] * q[0];
    }
    a.map(|x| 0.5 * x)
}

/// The output mesh with the input's colours and attributes carried over.
fn attributes(
    mesh: &MeshData,
    positions: Vec<[f64; 3]>,
    faces: FaceList,
    vertex_source: &[u32],
    face_source: &[u32],
) -> MeshData {
    let by_vertex = |values: &[f64]| vertex_source.iter().map(|&s| values[s as usize]).collect();
    let by_face = |values: &[f64]| face_source.iter().map(|&s| values[s as usize]).collect();
    MeshData {
        positions,
        faces,
        vertex_colors: mesh
            .vertex_colors
            .as_ref()
            .map(|c| vertex_source.iter().map(|&s| c[s as usize]).collect()),
        face_colors: mesh
            .face_colors
            .as_ref()
            .map(|c| face_source.iter().map(|&s| c[s as usize]).collect()),
        vertex_attributes: mesh
            .vertex_attributes
            .iter()
            .map(|a| crate::io::Attribute::new(a.name.clone(), by_vertex(&a.values)))
            .collect(),
        face_attributes: mesh
            .face_attributes
            .iter()
            .map(|a| crate::io::Attribute::new(a.name.clone(), by_face(&a.values)))
            .collect(),
        ..MeshData::default()
    }
}
