//! Filling small holes: boundary loops of at most N edges, triangulated as a fan from one of
//! their own vertices (no vertex is added).

use super::halfedges::HalfEdges;
use crate::FaceList;
use std::collections::HashSet;

/// The triangles that fill the holes, and what was filled.
pub(super) struct Fills {
    /// The new triangles.
    pub(super) triangles: Vec<[u32; 3]>,
    /// For every new triangle, the face across the first edge of its loop (whose attributes
    /// it takes).
    pub(super) adjacent: Vec<u32>,
    /// Loops filled.
    pub(super) filled: usize,
    /// Loops of at most `max_edges` edges left open: every fan would repeat an existing edge,
    /// or the loop is the boundary of a lone triangle (filling it would repeat that face).
    pub(super) not_filled: usize,
}

/// Fills the boundary loops of at most `max_edges` edges of a manifold face list (every edge
/// in at most two faces, every vertex with one fan, so every boundary vertex is on exactly two
/// boundary edges and the loops are simple cycles).
///
/// A loop p₀ … pₙ₋₁, walked against the orientation of the face on its first edge, becomes the
/// fan (p_k, p_{k+i}, p_{k+i+1}), i = 1 … n − 2, for the first apex k whose diagonals
/// (p_k, p_{k+i}), i = 2 … n − 2, are edges neither of the mesh nor of an earlier fill, so that
/// the result stays a manifold. O(n log n) over the mesh, O(n) per loop when the first apex
/// works and O(n²) at worst.
pub(super) fn fill_holes(faces: &FaceList, max_edges: usize) -> Fills {
    let mut out = Fills {
        triangles: Vec::new(),
        adjacent: Vec::new(),
        filled: 0,
        not_filled: 0,
    };
    if max_edges < 3 {
        return out;
    }
    let he = HalfEdges::new(faces);
    let edges = he.edges();
    // the boundary half-edges leaving and entering every vertex
    let n_vertices = faces.max_vertex_bound();
    let mut at: Vec<[u32; 2]> = vec![[u32::MAX; 2]; n_vertices];
    let mut boundary = Vec::new();
    let mut broken = false;
    for g in edges.iter() {
        if let [h] = *g {
            let h = h as usize;
            boundary.push(h);
            for v in [he.origin(h), he.origin(he.next(h))] {
                let slot = &mut at[v as usize];
                if slot[0] == u32::MAX {
                    slot[0] = h as u32;
                } else if slot[1] == u32::MAX {
                    slot[1] = h as u32;
                } else {
                    broken = true; // not a manifold: leave every hole open
                }
            }
        }
    }
    if broken {
        return out;
    }
    let existing = &edges.keys;
    let mut added: HashSet<u64> = HashSet::new();
    let key = |a: u32, b: u32| {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        (u64::from(lo) << 32) | u64::from(hi)
    };
    let mut seen = vec![false; he.len()];
    for &h0 in &boundary {
        if seen[h0] {
            continue;
        }
        seen[h0] = true;
        // walk the loop: a → b along h0, then on through the other boundary edge at b
        let a = he.origin(h0);
        let mut cycle = vec![a];
        let mut loop_edges = vec![h0];
        let (mut h, mut v) = (h0, he.origin(he.next(h0)));
        let mut closed = false;
        while loop_edges.len() <= boundary.len() {
            if v == a {
                closed = true;
                break;
            }
            cycle.push(v);
            let [x, y] = at[v as usize];
            let next = if x as usize == h { y } else { x };
            if next == u32::MAX {
                break;
            }
            h = next as usize;
            seen[h] = true;
            loop_edges.push(h);
            let (p, q) = (he.origin(h), he.origin(he.next(h)));
            v = if p == v { q } else { p };
        }
        let n = cycle.len();
        if !closed || n > max_edges {
            continue;
        }
        // against the orientation of h0's face: a, then the loop backwards
        let p: Vec<u32> = std::iter::once(a)
            .chain(cycle[1..].iter().rev().copied())
            .collect();
        let adjacent = he.face[h0];
        if n == 3
            && loop_edges.iter().all(|&e| he.face[e] == adjacent)
            && faces.face(adjacent as usize).len() == 3
        {
            out.not_filled += 1;
            continue;
        }
        let free = |a: u32, b: u32| {
            let k = key(a, b);
            existing.binary_search(&k).is_err() && !added.contains(&k)
        };
        let apex = (0..n).find(|&k| (2..n - 1).all(|i| free(p[k], p[(k + i) % n])));
        let Some(k) = apex else {
            out.not_filled += 1;
            continue;
        };
        for i in 2..n - 1 {
            added.insert(key(p[k], p[(k + i) % n]));
        }
        for i in 1..n - 1 {
            out.triangles
                .push([p[k], p[(k + i) % n], p[(k + i + 1) % n]]);
            out.adjacent.push(adjacent);
        }
        out.filled += 1;
    }
    out
}
