//! Cut graphs and cut meshes: the edges along which a surface is cut open into a topological
//! disk (Gu 2024, the cut-graph construction from the tree-cotree decomposition), and the
//! surface cut open along them, with vertices duplicated along the cut.

use crate::TopologyError;
use crate::cycles::{TreeCotree, VertexEdges, tree_cotree};
use petgraph::unionfind::UnionFind;
use std::collections::VecDeque;
use stokes_complex::{FaceList, NONE, SurfaceMesh};

/// A set of edges of a surface to cut along.
///
/// Made by [`cut_graph`] / [`cut_graph_through`] (a cut that opens every component into a
/// disk) or [`CutGraph::from_edges`] (any edges).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CutGraph {
    /// The edges of the cut, increasing.
    pub edges: Vec<usize>,
    /// The vertices the cut was required to pass through (cones), as given.
    pub required: Vec<usize>,
}

impl CutGraph {
    /// A cut along the given edges (sorted and deduplicated).
    ///
    /// # Errors
    /// [`TopologyError::EdgeOutOfRange`] naming the first edge that does not exist.
    pub fn from_edges(mesh: &SurfaceMesh, edges: &[usize]) -> Result<Self, TopologyError> {
        if let Some(&e) = edges.iter().find(|&&e| e >= mesh.num_edges()) {
            return Err(TopologyError::EdgeOutOfRange {
                edge: e,
                num_edges: mesh.num_edges(),
            });
        }
        let mut edges = edges.to_vec();
        edges.sort_unstable();
        edges.dedup();
        Ok(CutGraph {
            edges,
            required: Vec::new(),
        })
    }

    /// True when edge `e` is on the cut.
    pub fn contains(&self, e: usize) -> bool {
        self.edges.binary_search(&e).is_ok()
    }
}

/// The cut graph of a surface: edges that cut every component into a topological disk.
///
/// **Construction** (tree-cotree, Eppstein 2003; Gu 2024): take the breadth-first
/// [`tree_cotree`] and a spanning tree C′ of the faces over *interior* edges that contains
/// every interior edge of the cotree C (on a closed component C′ = C; with boundary, C minus
/// its edges to the boundary node is completed by non-tree and then tree edges). Cutting
/// along all interior edges not in C′ leaves the faces glued along a tree: a disk. These
/// edges are the generator loops plus the tree paths joining them (and, with boundary, to the
/// boundary); dangling trees are pruned by repeatedly removing an edge at an interior vertex
/// of cut degree 1 — which keeps the disk a disk. On a closed orientable genus-g component
/// the result is a graph with E − V = 2g − 1 (χ = 1 − 2g). A sphere keeps one edge (cut open
/// along it, a disk with a two-edge boundary); a disk gets an empty cut. O(n α(n)).
///
/// # Errors
/// None on a valid [`SurfaceMesh`].
///
/// ```
/// use stokes_complex::{generators, CellComplex};
/// let g2 = generators::genus_surface(2, 1).unwrap();
/// let cut = stokes_topology::cut_graph(&g2).unwrap();
/// let disk = stokes_topology::cut_mesh(&g2, &cut).unwrap();
/// assert_eq!(disk.mesh.euler_characteristic(), 1);
/// assert_eq!(disk.mesh.boundary_loops().len(), 1);
/// ```
pub fn cut_graph(mesh: &SurfaceMesh) -> Result<CutGraph, TopologyError> {
    cut_graph_through(mesh, &[])
}

/// [`cut_graph`] forced through the `required` vertices (e.g. the cone points of a
/// Ricci-flow layout, which must lie on the boundary of the cut-open disk): the pruning never
/// removes an edge at a required vertex, so every required interior vertex keeps a cut edge
/// (required boundary vertices are on the disk boundary anyway).
///
/// # Errors
/// [`TopologyError::VertexOutOfRange`] or [`TopologyError::UnreferencedVertex`] naming the
/// first bad required vertex.
pub fn cut_graph_through(
    mesh: &SurfaceMesh,
    required: &[usize],
) -> Result<CutGraph, TopologyError> {
    let nv = mesh.num_vertices();
    for &v in required {
        if v >= nv {
            return Err(TopologyError::VertexOutOfRange {
                vertex: v,
                num_vertices: nv,
            });
        }
        if mesh.vertex_halfedge(v) == NONE {
            return Err(TopologyError::UnreferencedVertex { vertex: v });
        }
    }
    let tc = tree_cotree(mesh)?;
    let ne = mesh.num_edges();
    let mut in_cut = disk_cut(mesh, &tc);
    // per component: closed or not, and the number of cut edges left
    let root = |v: usize| tc.root_of(v);
    let mut has_boundary = vec![false; nv];
    for e in 0..ne {
        if mesh.is_boundary_edge(e) {
            has_boundary[root(mesh.edge_vertices(e)[0] as usize)] = true;
        }
    }
    let mut count = vec![0usize; nv];
    let adj = VertexEdges::new(mesh);
    let mut deg = vec![0u32; nv];
    for e in 0..ne {
        if in_cut[e] {
            let [a, b] = mesh.edge_vertices(e);
            deg[a as usize] += 1;
            deg[b as usize] += 1;
            count[root(a as usize)] += 1;
        }
    }
    let mut keep = vec![false; nv];
    for &v in required {
        keep[v] = true;
    }
    for e in 0..ne {
        if mesh.is_boundary_edge(e) {
            for v in mesh.edge_vertices(e) {
                keep[v as usize] = true;
            }
        }
    }
    let mut queue: VecDeque<usize> = (0..nv).filter(|&v| deg[v] == 1 && !keep[v]).collect();
    while let Some(v) = queue.pop_front() {
        if deg[v] != 1 {
            continue;
        }
        let Some(&e) = adj.of(v).iter().find(|&&e| in_cut[e as usize]) else {
            continue;
        };
        let e = e as usize;
        let r = root(v);
        if !has_boundary[r] && count[r] == 1 {
            continue; // a sphere keeps one edge
        }
        in_cut[e] = false;
        count[r] -= 1;
        let w = {
            let [a, b] = mesh.edge_vertices(e);
            if a as usize == v {
                b as usize
            } else {
                a as usize
            }
        };
        deg[v] -= 1;
        deg[w] -= 1;
        if deg[w] == 1 && !keep[w] {
            queue.push_back(w);
        }
    }
    Ok(CutGraph {
        edges: (0..ne).filter(|&e| in_cut[e]).collect(),
        required: required.to_vec(),
    })
}

/// The interior edges not in C′ (see [`cut_graph`]), before pruning.
fn disk_cut(mesh: &SurfaceMesh, tc: &TreeCotree) -> Vec<bool> {
    let ne = mesh.num_edges();
    let nf = mesh.num_faces();
    let mut uf = UnionFind::<u32>::new(nf);
    let mut in_c = vec![false; ne];
    let interior = |e: usize| !mesh.is_boundary_edge(e);
    let faces = |e: usize| {
        let h = mesh.edge_halfedge(e);
        (mesh.face(h) as u32, mesh.face(mesh.twin(h) as usize) as u32)
    };
    let mut add = |e: usize, uf: &mut UnionFind<u32>| {
        let (f, g) = faces(e);
        if uf.union(f, g) {
            in_c[e] = true;
        }
    };
    for pass in 0..3 {
        for e in 0..ne {
            if !interior(e) {
                continue;
            }
            let take = match pass {
                0 => tc.in_cotree(e),
                1 => !tc.in_cotree(e) && !tc.in_tree(e),
                _ => tc.in_tree(e),
            };
            if take {
                add(e, &mut uf);
            }
        }
    }
    (0..ne).map(|e| interior(e) && !in_c[e]).collect()
}

/// A surface cut open along a [`CutGraph`]: the same faces in the same order, each corner's
/// vertex replaced by the copy of it on that corner's side of the cut.
///
/// The vertices of the cut mesh are the wedges of the original vertices: the classes of the
/// corners at a vertex connected across non-cut interior edges (an uncut interior vertex
/// keeps one copy, a vertex where d cut edges meet gets d copies, …). Unreferenced original
/// vertices are appended at the end.
#[derive(Clone, Debug)]
pub struct CutMesh {
    /// The cut-open surface, a complex of its own (its edges and boundary are recomputed).
    pub mesh: SurfaceMesh,
    /// The original vertex of every cut-mesh vertex.
    pub vertex_origin: Vec<usize>,
    /// The cut-mesh vertex at every corner (half-edge) of the original mesh, indexed by the
    /// original half-edge.
    pub corner_vertex: Vec<usize>,
    /// The original edge of every cut-mesh edge (two cut-mesh edges share the original edge
    /// of each cut edge).
    pub edge_origin: Vec<usize>,
    /// For each face, whether its vertex order was reversed: only where the original is
    /// non-orientable, so that the cut-open disk is coherently oriented. A reversed face
    /// \[v₀, v₁, …, vₖ₋₁\] becomes \[v₀, vₖ₋₁, …, v₁\].
    pub flipped: Vec<bool>,
}

impl CutMesh {
    /// Positions for the cut-mesh vertices, copied from the original ones.
    ///
    /// # Errors
    /// [`TopologyError::LengthMismatch`] unless there is one position per original vertex.
    pub fn positions(&self, original: &[[f64; 3]]) -> Result<Vec<[f64; 3]>, TopologyError> {
        let n = self.vertex_origin.iter().map(|&v| v + 1).max().unwrap_or(0);
        if original.len() < n {
            return Err(TopologyError::LengthMismatch {
                what: "vertex positions",
                expected: n,
                got: original.len(),
            });
        }
        Ok(self.vertex_origin.iter().map(|&v| original[v]).collect())
    }
}

/// Cuts `mesh` open along `cut` (see [`CutMesh`]). For the cut of [`cut_graph`] on a
/// connected surface the result is a topological disk: connected, χ = 1, one boundary loop.
/// O(n α(n)).
///
/// # Errors
/// [`TopologyError::EdgeOutOfRange`] naming a cut edge that does not exist, and
/// [`TopologyError::Complex`] if the cut-open faces do not form a valid surface (not met for
/// cuts along edges of a valid surface).
pub fn cut_mesh(mesh: &SurfaceMesh, cut: &CutGraph) -> Result<CutMesh, TopologyError> {
    let ne = mesh.num_edges();
    let nh = mesh.num_halfedges();
    let nf = mesh.num_faces();
    let mut in_cut = vec![false; ne];
    for &e in &cut.edges {
        if e >= ne {
            return Err(TopologyError::EdgeOutOfRange {
                edge: e,
                num_edges: ne,
            });
        }
        in_cut[e] = true;
    }
    let glued = |h: usize| -> Option<usize> {
        let t = mesh.twin(h);
        (t != NONE && !in_cut[mesh.edge(h)]).then_some(t as usize)
    };
    // corners glued across uncut edges: the corner at origin(h) in face(h) is `h`
    let mut uf = UnionFind::<u32>::new(nh);
    for h in 0..nh {
        let Some(t) = glued(h) else { continue };
        if t < h {
            continue;
        }
        if mesh.origin(t) == mesh.origin(h) {
            uf.union(h as u32, t as u32);
            uf.union(mesh.next(h) as u32, mesh.next(t) as u32);
        } else {
            uf.union(h as u32, mesh.next(t) as u32);
            uf.union(mesh.next(h) as u32, t as u32);
        }
    }
    let mut class = vec![NONE; nh];
    let mut vertex_origin = Vec::new();
    let mut corner_vertex = vec![0usize; nh];
    for h in 0..nh {
        let r = uf.find_mut(h as u32) as usize;
        if class[r] == NONE {
            class[r] = vertex_origin.len() as u32;
            vertex_origin.push(mesh.origin(h) as usize);
        }
        corner_vertex[h] = class[r] as usize;
    }
    for v in mesh.unreferenced_vertices() {
        vertex_origin.push(v as usize);
    }
    // orientation: breadth-first over faces across uncut edges; a component where the
    // flips contradict each other stays as it is (it is non-orientable even when cut)
    let mut flip = vec![0i8; nf];
    let mut comp = vec![0u32; nf];
    let mut bad_comp = Vec::new();
    let mut queue = VecDeque::new();
    for s in 0..nf {
        if flip[s] != 0 {
            continue;
        }
        let c = bad_comp.len() as u32;
        bad_comp.push(false);
        flip[s] = 1;
        comp[s] = c;
        queue.push_back(s);
        while let Some(f) = queue.pop_front() {
            for h in mesh.face_halfedges(f) {
                let Some(t) = glued(h) else { continue };
                let g = mesh.face(t);
                let same = mesh.origin(t) == mesh.origin(h);
                let want = if same { -flip[f] } else { flip[f] };
                if flip[g] == 0 {
                    flip[g] = want;
                    comp[g] = c;
                    queue.push_back(g);
                } else if flip[g] != want {
                    bad_comp[c as usize] = true;
                }
            }
        }
    }
    let flipped: Vec<bool> = (0..nf)
        .map(|f| flip[f] == -1 && !bad_comp[comp[f] as usize])
        .collect();
    // new half-edge order: a flipped face [h0, …, hk-1] lists the reversed corners, and the
    // new half-edge j of a flipped face runs along the old half-edge k − 1 − j reversed
    let mut faces = FaceList::with_capacity(nf, nh);
    let mut new_of_old = vec![0u32; nh]; // old half-edge → new half-edge on the same edge
    let mut old_of_new = vec![0u32; nh];
    let mut buf = Vec::new();
    for f in 0..nf {
        let hs = mesh.face_halfedges(f);
        let (s, k) = (hs.start, hs.len());
        buf.clear();
        if flipped[f] {
            for j in 0..k {
                buf.push(corner_vertex[s + (k - j) % k] as u32);
                let old = s + (k - 1 - j);
                new_of_old[old] = (s + j) as u32;
                old_of_new[s + j] = old as u32;
            }
        } else {
            for j in 0..k {
                buf.push(corner_vertex[s + j] as u32);
                new_of_old[s + j] = (s + j) as u32;
                old_of_new[s + j] = (s + j) as u32;
            }
        }
        faces.push(&buf);
    }
    let mut twin = vec![NONE; nh];
    for h in 0..nh {
        if let Some(t) = glued(h) {
            twin[new_of_old[h] as usize] = new_of_old[t];
        }
    }
    let cm = SurfaceMesh::from_pairing(vertex_origin.len(), &faces, twin)?;
    let mut edge_origin = vec![0usize; cm.num_edges()];
    for hn in 0..nh {
        edge_origin[cm.edge(hn)] = mesh.edge(old_of_new[hn] as usize);
    }
    Ok(CutMesh {
        mesh: cm,
        vertex_origin,
        corner_vertex,
        edge_origin,
        flipped,
    })
}
