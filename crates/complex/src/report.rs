//! What a complex is, topologically, as data: the facts `stokes info` prints and the Python
//! `stokes.info` returns (one implementation for both).

use crate::io::{IoError, MeshData};
use crate::{CellComplex, FaceList, PolygonComplex};
use std::collections::HashMap;

/// At most this many offending elements are listed per kind of problem.
pub const LISTED: usize = 10;

/// The summary every complex gets from the [`CellComplex`] trait alone.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Summary {
    /// The dimension n.
    pub dimension: usize,
    /// The cell counts per degree, 0 to n.
    pub cells: Vec<usize>,
    /// χ = Σ (−1)ᵏ nₖ.
    pub euler_characteristic: i64,
    /// Whether the facets can be oriented consistently; `None` where a (n−1)-cell has more
    /// than two facets (the question has no answer there).
    pub orientable: Option<bool>,
    /// Whether the facets are oriented consistently as given (and no (n−1)-cell branches).
    pub consistently_oriented: bool,
    /// The number of connected components (isolated vertices count).
    pub components: usize,
    /// For 2-complexes, the number of edges of each boundary loop; `None` otherwise.
    pub boundary_loop_lengths: Option<Vec<usize>>,
    /// The number of boundary facets ((n−1)-cells with one facet).
    pub boundary_facets: usize,
}

/// The [`Summary`] of a complex.
pub fn summarize<C: CellComplex + ?Sized>(c: &C) -> Summary {
    let o = c.orientation();
    Summary {
        dimension: c.dim(),
        cells: c.cell_counts(),
        euler_characteristic: c.euler_characteristic(),
        orientable: o.branching_facet.is_none().then(|| o.is_orientable()),
        consistently_oriented: o.is_consistent() && o.branching_facet.is_none(),
        components: c.connected_components().count,
        boundary_loop_lengths: (c.dim() == 2)
            .then(|| c.boundary_loops().iter().map(|l| l.edges.len()).collect()),
        boundary_facets: c.boundary_facets().len(),
    }
}

/// What a mesh file holds: its [`Summary`], its kind, whether it is a manifold, and the
/// problems found, one line each, naming the offending elements.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshReport {
    /// "tetrahedral", "triangle surface" or "polygon surface".
    pub kind: &'static str,
    /// The summary of the complex (for surfaces, of the faces kept, see `faces_set_aside`).
    pub summary: Summary,
    /// Whether the mesh is a manifold (with boundary): no link defect, no face set aside.
    pub manifold: bool,
    /// The number of vertices no cell uses (they count as components and in χ).
    pub unreferenced_vertices: usize,
    /// For surfaces, the faces left out of the report: those listing a vertex twice or
    /// repeating the vertex set of an earlier face; `None` for tetrahedral meshes.
    pub faces_set_aside: Option<usize>,
    /// One line per problem (the first [`LISTED`] defects of each kind and a count).
    pub problems: Vec<String>,
}

/// Appends the first [`LISTED`] defects, one line each, and a count of the rest (`what`
/// names them: "non-manifold edges and vertices").
pub fn list<D: std::fmt::Display>(problems: &mut Vec<String>, defects: &[D], what: &str) {
    problems.extend(defects.iter().take(LISTED).map(|d| d.to_string()));
    if defects.len() > LISTED {
        problems.push(format!(
            "{} {what} in all; the first {LISTED} are listed",
            defects.len()
        ));
    }
}

/// The faces a polygon complex can be built from: those that list no vertex twice and do
/// not repeat the vertex set of an earlier face. Each kind set aside gets one problem line
/// naming its first instance; returns the faces kept and how many were set aside.
fn usable_faces(faces: &FaceList, problems: &mut Vec<String>) -> (FaceList, usize) {
    let mut kept = FaceList::new();
    let mut seen: HashMap<Vec<u32>, usize> = HashMap::new();
    let (mut repeated_vertex, mut repeated_face) = (Vec::new(), Vec::new());
    for (f, face) in faces.iter().enumerate() {
        let mut key = face.to_vec();
        key.sort_unstable();
        if key.windows(2).any(|w| w[0] == w[1]) {
            repeated_vertex.push(f);
        } else if let Some(&first) = seen.get(&key) {
            repeated_face.push((f, first));
        } else {
            seen.insert(key, f);
            kept.push(face);
        }
    }
    if let Some(&f) = repeated_vertex.first() {
        problems.push(format!(
            "{} faces list a vertex twice (first: face {f} {:?}); they are left out of this \
             report; `stokes repair` drops them",
            repeated_vertex.len(),
            faces.face(f)
        ));
    }
    if let Some(&(f, first)) = repeated_face.first() {
        problems.push(format!(
            "{} faces repeat an earlier face (first: face {f} repeats face {first}); they are \
             left out of this report; `stokes repair` drops them",
            repeated_face.len()
        ));
    }
    (kept, repeated_vertex.len() + repeated_face.len())
}

/// The [`MeshReport`] of a mesh: tetrahedral meshes as simplicial complexes (with their link
/// defects), surfaces as polygon complexes of their usable faces (with their non-manifold
/// edges and vertices and an inconsistent orientation).
///
/// # Errors
/// What [`MeshData::to_simplicial`] and [`PolygonComplex::new`] refuse (indices out of
/// range, no cells).
pub fn mesh_report(mesh: &MeshData) -> Result<MeshReport, IoError> {
    let mut problems: Vec<String> = Vec::new();
    let unref = mesh.unreferenced_vertices();
    let (kind, summary, manifold, faces_set_aside) = if !mesh.tets.is_empty() {
        let c = mesh.to_simplicial()?;
        let o = c.orientation();
        let defects = c.link_defects()?;
        list(
            &mut problems,
            &defects,
            "simplices whose links are not spheres, disks, circles or arcs",
        );
        if let Some(f) = o.inconsistent_facet {
            problems.push(format!(
                "inconsistent orientation at triangle {:?}",
                c.cell_vertices(2, f)
            ));
        }
        ("tetrahedral", summarize(&c), defects.is_empty(), None)
    } else {
        // a raw scan may repeat faces or list a vertex twice in one: describe the rest and
        // say what was set aside, instead of refusing the file
        let (faces, set_aside) = usable_faces(&mesh.faces, &mut problems);
        let c = PolygonComplex::new(mesh.positions.len(), &faces)?;
        let kind = if mesh.faces.all_triangles() {
            "triangle surface"
        } else {
            "polygon surface"
        };
        // a surface whatever the orientation of its faces: that is `consistently_oriented`
        let defects = c.manifold_defects();
        list(&mut problems, &defects, "non-manifold edges and vertices");
        let o = c.orientation();
        if let (Some(e), None) = (o.inconsistent_facet, o.branching_facet) {
            let [a, b] = c.edges()[e];
            problems.push(format!(
                "inconsistent orientation: the two faces at edge ({a}, {b}) traverse it in the \
                 same direction"
            ));
        }
        let manifold = defects.is_empty() && set_aside == 0;
        (kind, summarize(&c), manifold, Some(set_aside))
    };
    if !unref.is_empty() {
        problems.push(format!(
            "{} unreferenced vertices (first: {:?}); they count as components and in χ; \
             `stokes convert --drop-unreferenced` removes them",
            unref.len(),
            &unref[..unref.len().min(LISTED)]
        ));
    }
    Ok(MeshReport {
        kind,
        summary,
        manifold,
        unreferenced_vertices: unref.len(),
        faces_set_aside,
        problems,
    })
}
