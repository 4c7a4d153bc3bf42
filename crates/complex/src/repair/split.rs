//! Cutting non-manifold edges and vertices: one vertex copy per fan of faces.
//!
//! Every edge shared by more than two faces is cut (treated as a boundary edge of each of its
//! faces); then the corners at each vertex are grouped into fans — corners glued across edges
//! of exactly two faces, as [`SurfaceMesh::new`](crate::SurfaceMesh::new) glues them — and each
//! fan gets its own copy of the vertex (Guéziec, Taubin, Lazarus, Horn, "Cutting and
//! stitching: converting sets of polygons to manifold surfaces", IEEE TVCG 7(2), 2001).
//!
//! Why the result is a manifold: a corner at a vertex has two edges there, so a fan is a path
//! or a cycle of corners; the faces on a cut edge `ab` have one glued edge left at `a`, so at
//! most two of them (the ends of one path) share a copy of `a` and the edge between copies of
//! `a` and `b` is in at most two faces. An edge of exactly two faces joins corners of the same
//! fan at both ends and stays glued. Each copy has exactly one fan by construction.

use super::halfedges::HalfEdges;
use crate::FaceList;
use petgraph::unionfind::UnionFind;

/// What [`split`] did.
pub(super) struct Split {
    /// The new faces (same faces and corners, new vertex ids).
    pub(super) faces: FaceList,
    /// The vertex (of the input numbering) every new vertex copies.
    pub(super) source: Vec<u32>,
    /// Edges in more than two faces.
    pub(super) non_manifold_edges: usize,
    /// Vertices on no such edge whose faces formed more than one fan.
    pub(super) non_manifold_vertices: usize,
    /// Copies made beyond the first per vertex.
    pub(super) duplicated: usize,
}

/// Splits the faces over `n_vertices` vertices (no face may repeat a vertex). New vertices are
/// numbered by source vertex, then by the first corner of their fan; vertices no face uses get
/// no copy. O(n log n).
pub(super) fn split(faces: &FaceList, n_vertices: usize) -> Split {
    let he = HalfEdges::new(faces);
    let nh = he.len();
    let mut uf = UnionFind::<u32>::new(nh);
    let mut on_cut = vec![false; n_vertices];
    let mut non_manifold_edges = 0;
    for g in he.edges().iter() {
        match *g {
            [_] => {}
            [h, t] => {
                let (h, t) = (h as usize, t as usize);
                let (nh_, nt) = (he.next(h), he.next(t));
                if he.origin(h) == he.origin(t) {
                    uf.union(h as u32, t as u32);
                    uf.union(nh_ as u32, nt as u32);
                } else {
                    uf.union(h as u32, nt as u32);
                    uf.union(nh_ as u32, t as u32);
                }
            }
            _ => {
                non_manifold_edges += 1;
                let h = g[0] as usize;
                on_cut[he.origin(h) as usize] = true;
                on_cut[he.origin(he.next(h)) as usize] = true;
            }
        }
    }
    // corners bucketed by vertex (counting sort keeps them in increasing order)
    let mut start = vec![0u32; n_vertices + 1];
    for &v in faces.indices() {
        start[v as usize + 1] += 1;
    }
    for v in 0..n_vertices {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut by_vertex = vec![0u32; nh];
    for (h, &v) in faces.indices().iter().enumerate() {
        by_vertex[fill[v as usize] as usize] = h as u32;
        fill[v as usize] += 1;
    }
    drop(fill);
    let mut copy_of_root = vec![u32::MAX; nh];
    let mut new_index = vec![0u32; nh];
    let mut source = Vec::with_capacity(n_vertices);
    let (mut non_manifold_vertices, mut duplicated) = (0, 0);
    for v in 0..n_vertices {
        let first = source.len();
        for &h in &by_vertex[start[v] as usize..start[v + 1] as usize] {
            let r = uf.find_mut(h) as usize;
            if copy_of_root[r] == u32::MAX {
                copy_of_root[r] = source.len() as u32;
                source.push(v as u32);
            }
            new_index[h as usize] = copy_of_root[r];
        }
        let fans = source.len() - first;
        if fans > 1 {
            duplicated += fans - 1;
            if !on_cut[v] {
                non_manifold_vertices += 1;
            }
        }
    }
    let mut out = FaceList::with_capacity(faces.len(), nh);
    for w in faces.offsets().windows(2) {
        out.push(&new_index[w[0]..w[1]]);
    }
    Split {
        faces: out,
        source,
        non_manifold_edges,
        non_manifold_vertices,
        duplicated,
    }
}
