//! Homology and homotopy generators of surfaces: tree-cotree decompositions (Eppstein 2003),
//! the greedy shortest system of loops and the optimal homology basis (Erickson & Whittlesey
//! 2005), based loops generating π₁(M, x), algebraic intersection numbers and Poincaré-dual
//! cocycles, homologous cycles and homology coordinates. Cut graphs are in [`crate::cut`].
//!
//! **Tree-cotree.** A primal spanning tree T (one per component), a dual spanning tree C of
//! the faces over the edges not in T, and the leftover edges L = E ∖ (T ∪ C). On a surface with
//! boundary the dual graph has one extra node, *the boundary node*, joined to every face by
//! each of its boundary edges (the boundary loops are capped and the caps identified); on a
//! closed component it has none. Counting, |L| = E − (V − 1) − (F − 1) = 2 − χ on a closed
//! component and E − (V − 1) − F = 1 − χ on a component with boundary, i.e. 2g on a closed
//! orientable genus-g surface, 2g + b − 1 with b boundary loops, and b₁(Z/2) = 2 − χ on a
//! closed non-orientable one (Gu 2024, "Simplicial Homology and Cohomology Group"). Each
//! leftover edge e = \[a, b\] closes one loop: e followed by the tree path back from b to a.
//! These loops form a basis of H₁(M; Z) on orientable surfaces and on surfaces with boundary,
//! and a basis of H₁(M; Z/2) on every surface (on a non-orientable closed surface they also
//! generate H₁(M; Z) = Z^{1−χ} ⊕ Z/2).
//!
//! **Several components.** Everything is done per connected component: one primal root per
//! component (its lowest vertex, or the requested base), one dual root per closed component,
//! one shared boundary node for all components with boundary (sharing it changes nothing: it
//! is a cut vertex of the dual graph, so a spanning tree restricts to a spanning tree of each
//! component plus the node). The loop counts add up over the components; unreferenced
//! vertices are components without loops.
//!
//! **Orientation of a loop.** Every loop crosses its leftover edge e in e's own orientation
//! (from its lower to its higher vertex, the orientation of ∂₁\[a, b\] = b − a).

use crate::TopologyError;
use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};
use stokes_complex::{NONE, SurfaceMesh};

/// An oriented edge path v₀ → v₁ → … → vₖ on a surface (closed when v₀ = vₖ).
///
/// `vertices` holds the k + 1 vertices and `edges` the k edges: `(e, s)` with `e` the edge
/// index in the complex's numbering (that of `CellComplex::boundary(1)`) and `s = +1` when
/// the path runs along the edge's own orientation (from its lower to its higher vertex,
/// `edge_vertices(e)[0] → edge_vertices(e)[1]`), `−1` otherwise. Its integer 1-chain is
/// Σ s·e, so ∂₁ of the chain is vₖ − v₀.
///
/// ```
/// use stokes_complex::generators;
/// use stokes_topology::homology_generators;
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let loops = homology_generators(&torus).unwrap();
/// assert_eq!(loops.len(), 2);
/// assert!(loops.iter().all(|l| l.is_closed()));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EdgePath {
    /// The k + 1 vertices v₀, …, vₖ.
    pub vertices: Vec<usize>,
    /// The k edges: (edge index, +1 along the edge's orientation (low → high), −1 against).
    pub edges: Vec<(usize, i8)>,
}

impl EdgePath {
    /// True when the path has at least one vertex and ends where it starts (v₀ = vₖ).
    pub fn is_closed(&self) -> bool {
        match (self.vertices.first(), self.vertices.last()) {
            (Some(a), Some(b)) => a == b,
            _ => false,
        }
    }

    /// The number k of edges.
    pub fn len(&self) -> usize {
        self.edges.len()
    }

    /// True when the path has no edge.
    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }

    /// The integer 1-chain Σᵢ sᵢ·eᵢ over `num_edges` edges (an edge traversed twice in
    /// opposite directions cancels).
    ///
    /// # Panics
    /// If an edge index is ≥ `num_edges` (never for a path made by this crate on the same
    /// mesh); [`checked_chain`](Self::checked_chain) reports it instead.
    pub fn to_chain(&self, num_edges: usize) -> Vec<i64> {
        let mut c = vec![0i64; num_edges];
        for &(e, s) in &self.edges {
            c[e] += s as i64;
        }
        c
    }

    /// [`to_chain`](Self::to_chain), with an edge index out of range reported as
    /// [`TopologyError::InvalidPath`].
    ///
    /// # Errors
    /// [`TopologyError::InvalidPath`] naming the first step whose edge is ≥ `num_edges`.
    pub fn checked_chain(&self, num_edges: usize) -> Result<Vec<i64>, TopologyError> {
        if let Some(step) = self.edges.iter().position(|&(e, _)| e >= num_edges) {
            return Err(TopologyError::InvalidPath {
                path: 0,
                step,
                reason: "edge index out of range",
            });
        }
        Ok(self.to_chain(num_edges))
    }

    /// The length Σᵢ ℓ(eᵢ) under per-edge lengths (indexed by edge).
    ///
    /// # Panics
    /// If an edge index is ≥ `edge_lengths.len()`.
    pub fn length(&self, edge_lengths: &[f64]) -> f64 {
        self.edges.iter().map(|&(e, _)| edge_lengths[e]).sum()
    }

    /// Checks that the path is a walk on `mesh`: k + 1 vertices for k edges, every edge
    /// index in range, step i joining vᵢ to vᵢ₊₁ with the sign of its orientation.
    ///
    /// # Errors
    /// [`TopologyError::InvalidPath`] naming the first bad step (with `path: 0`).
    pub fn validate(&self, mesh: &SurfaceMesh) -> Result<(), TopologyError> {
        let bad = |step, reason| TopologyError::InvalidPath {
            path: 0,
            step,
            reason,
        };
        if self.vertices.len() != self.edges.len() + 1 {
            return Err(bad(0, "a path of k edges needs k + 1 vertices"));
        }
        for (i, &(e, s)) in self.edges.iter().enumerate() {
            if e >= mesh.num_edges() {
                return Err(bad(i, "edge index out of range"));
            }
            let [a, b] = mesh.edge_vertices(e);
            let (from, to) = match s {
                1 => (a as usize, b as usize),
                -1 => (b as usize, a as usize),
                _ => return Err(bad(i, "the sign of a step must be +1 or -1")),
            };
            if self.vertices[i] != from || self.vertices[i + 1] != to {
                return Err(bad(
                    i,
                    "the edge does not join the step's vertices in the given direction",
                ));
            }
        }
        Ok(())
    }

    /// The path run backwards (vₖ → … → v₀, every sign flipped).
    pub fn reversed(&self) -> EdgePath {
        EdgePath {
            vertices: self.vertices.iter().rev().copied().collect(),
            edges: self.edges.iter().rev().map(|&(e, s)| (e, -s)).collect(),
        }
    }

    /// A closed path freely reduced: every immediate backtrack (an edge followed by the same
    /// edge backwards), including across the start, removed repeatedly. The result is freely
    /// homotopic to the input (hence homologous); it may be empty.
    pub fn cyclically_reduced(&self) -> EdgePath {
        // stack reduction of the edge word
        let mut st: Vec<(usize, i8, usize)> = Vec::with_capacity(self.edges.len());
        for (i, &(e, s)) in self.edges.iter().enumerate() {
            if st.last().is_some_and(|&(e2, s2, _)| e2 == e && s2 == -s) {
                st.pop();
                continue;
            }
            st.push((e, s, self.vertices[i]));
        }
        // cyclic cancellation between both ends
        let (mut lo, mut hi) = (0usize, st.len());
        while hi >= lo + 2 && st[lo].0 == st[hi - 1].0 && st[lo].1 == -st[hi - 1].1 {
            lo += 1;
            hi -= 1;
        }
        let st = &st[lo..hi];
        if st.is_empty() {
            let v = self.vertices.first().copied().into_iter().collect();
            return EdgePath {
                vertices: v,
                edges: Vec::new(),
            };
        }
        let mut vertices: Vec<usize> = st.iter().map(|x| x.2).collect();
        vertices.push(st[0].2);
        EdgePath {
            vertices,
            edges: st.iter().map(|x| (x.0, x.1)).collect(),
        }
    }
}

/// Vertex → incident edges, in compressed rows, built from the edge list in O(E).
pub(crate) struct VertexEdges {
    start: Vec<u32>,
    edges: Vec<u32>,
}

impl VertexEdges {
    pub(crate) fn new(mesh: &SurfaceMesh) -> Self {
        let nv = mesh.num_vertices();
        let ne = mesh.num_edges();
        let mut start = vec![0u32; nv + 1];
        for e in 0..ne {
            let [a, b] = mesh.edge_vertices(e);
            start[a as usize + 1] += 1;
            start[b as usize + 1] += 1;
        }
        for v in 0..nv {
            start[v + 1] += start[v];
        }
        let mut fill = start[..nv].to_vec();
        let mut edges = vec![0u32; 2 * ne];
        for e in 0..ne {
            for w in mesh.edge_vertices(e) {
                edges[fill[w as usize] as usize] = e as u32;
                fill[w as usize] += 1;
            }
        }
        VertexEdges { start, edges }
    }

    pub(crate) fn of(&self, v: usize) -> &[u32] {
        &self.edges[self.start[v] as usize..self.start[v + 1] as usize]
    }
}

/// The other endpoint of edge `e` from `v`.
fn other(mesh: &SurfaceMesh, e: usize, v: usize) -> usize {
    let [a, b] = mesh.edge_vertices(e);
    if a as usize == v {
        b as usize
    } else {
        a as usize
    }
}

/// The sign of traversing edge `e` starting at `from`.
fn sign_from(mesh: &SurfaceMesh, e: usize, from: usize) -> i8 {
    if mesh.edge_vertices(e)[0] as usize == from {
        1
    } else {
        -1
    }
}

/// A tree-cotree decomposition of a surface (Eppstein 2003): a primal spanning forest T
/// (one tree per component, given by the parent edge of every vertex), a dual spanning forest
/// C of the faces over the edges not in T (the parent edge of every face; a boundary edge as
/// parent edge joins the face to the boundary node, see the [module](crate::cycles) notes),
/// and the leftover edges L = E ∖ (T ∪ C), each closing one generator loop.
///
/// Built by [`tree_cotree`] (breadth-first trees), [`tree_cotree_at`] (breadth-first from a
/// chosen base vertex) or [`shortest_tree_cotree`] (shortest-path tree and maximum-weight
/// cotree).
#[derive(Clone, Debug)]
pub struct TreeCotree {
    vertex_parent: Vec<u32>,
    depth: Vec<u32>,
    root: Vec<u32>,
    face_parent: Vec<u32>,
    in_tree: Vec<bool>,
    in_cotree: Vec<bool>,
    leftover: Vec<usize>,
}

impl TreeCotree {
    /// The edge from `v` to its parent in the primal tree; `None` at a root (one per
    /// component, unreferenced vertices included).
    pub fn vertex_parent_edge(&self, v: usize) -> Option<usize> {
        let e = *self.vertex_parent.get(v)?;
        (e != NONE).then_some(e as usize)
    }

    /// The root of the primal tree containing `v` (`v` itself at a root).
    ///
    /// # Panics
    /// If `v` is not a vertex of the mesh the decomposition was built on.
    pub fn root_of(&self, v: usize) -> usize {
        self.root[v] as usize
    }

    /// The number of tree edges between `v` and its root.
    ///
    /// # Panics
    /// If `v` is not a vertex of the mesh.
    pub fn depth(&self, v: usize) -> usize {
        self.depth[v] as usize
    }

    /// The edge from face `f` to its parent in the dual tree (another face across an interior
    /// edge, or the boundary node across a boundary edge); `None` at the dual root of a closed
    /// component.
    pub fn face_parent_edge(&self, f: usize) -> Option<usize> {
        let e = *self.face_parent.get(f)?;
        (e != NONE).then_some(e as usize)
    }

    /// True when edge `e` is in the primal tree T.
    pub fn in_tree(&self, e: usize) -> bool {
        self.in_tree.get(e).copied().unwrap_or(false)
    }

    /// True when edge `e` is in the dual tree C.
    pub fn in_cotree(&self, e: usize) -> bool {
        self.in_cotree.get(e).copied().unwrap_or(false)
    }

    /// The leftover edges L = E ∖ (T ∪ C), increasing (breadth-first decompositions) or by
    /// increasing loop length ([`shortest_tree_cotree`]).
    pub fn leftover_edges(&self) -> &[usize] {
        &self.leftover
    }

    /// The tree path from `v` up to its ancestor `stop`, as (vertices, oriented edges).
    fn climb(
        &self,
        mesh: &SurfaceMesh,
        mut v: usize,
        stop: usize,
    ) -> (Vec<usize>, Vec<(usize, i8)>) {
        let mut vs = vec![v];
        let mut es = Vec::new();
        while v != stop {
            let e = self.vertex_parent[v] as usize;
            let w = other(mesh, e, v);
            es.push((e, sign_from(mesh, e, v)));
            vs.push(w);
            v = w;
        }
        (vs, es)
    }

    /// The lowest common ancestor of two vertices of one tree.
    fn lca(&self, mesh: &SurfaceMesh, mut a: usize, mut b: usize) -> usize {
        let up = |v: usize| other(mesh, self.vertex_parent[v] as usize, v);
        while self.depth[a] > self.depth[b] {
            a = up(a);
        }
        while self.depth[b] > self.depth[a] {
            b = up(b);
        }
        while a != b {
            a = up(a);
            b = up(b);
        }
        a
    }

    fn check_mesh(&self, mesh: &SurfaceMesh) -> Result<(), TopologyError> {
        if mesh.num_vertices() != self.vertex_parent.len() || mesh.num_edges() != self.in_tree.len()
        {
            return Err(TopologyError::LengthMismatch {
                what: "mesh vertices (not the mesh the tree-cotree was built on)",
                expected: self.vertex_parent.len(),
                got: mesh.num_vertices(),
            });
        }
        Ok(())
    }

    fn check_edge(&self, mesh: &SurfaceMesh, e: usize) -> Result<(), TopologyError> {
        self.check_mesh(mesh)?;
        if e >= mesh.num_edges() || e >= self.in_tree.len() {
            return Err(TopologyError::EdgeOutOfRange {
                edge: e,
                num_edges: mesh.num_edges(),
            });
        }
        if self.in_tree[e] {
            return Err(TopologyError::TreeEdge { edge: e });
        }
        Ok(())
    }

    /// The simple loop closed by the non-tree edge e = \[a, b\]: from the lowest common
    /// ancestor c of a and b down the tree to a, across e (sign +1), and up from b to c. Its
    /// vertices are pairwise distinct except v₀ = vₖ = c.
    ///
    /// # Errors
    /// [`TopologyError::EdgeOutOfRange`] or [`TopologyError::TreeEdge`] naming `e`.
    pub fn loop_of(&self, mesh: &SurfaceMesh, e: usize) -> Result<EdgePath, TopologyError> {
        self.check_edge(mesh, e)?;
        let [a, b] = mesh.edge_vertices(e);
        let (a, b) = (a as usize, b as usize);
        let c = self.lca(mesh, a, b);
        Ok(self.join(mesh, e, a, b, c))
    }

    /// The loop based at the root x of the tree closed by the non-tree edge e = \[a, b\]: the
    /// tree path x → a, e (sign +1), the tree path b → x (not trimmed at the common ancestor,
    /// so that it is a loop at x: an element of π₁(M, x)).
    ///
    /// # Errors
    /// [`TopologyError::EdgeOutOfRange`] or [`TopologyError::TreeEdge`] naming `e`.
    pub fn based_loop_of(&self, mesh: &SurfaceMesh, e: usize) -> Result<EdgePath, TopologyError> {
        self.check_edge(mesh, e)?;
        let [a, b] = mesh.edge_vertices(e);
        let (a, b) = (a as usize, b as usize);
        let x = self.root[a] as usize;
        Ok(self.join(mesh, e, a, b, x))
    }

    /// c → a (down), e, b → c (up), with c an ancestor of both.
    fn join(&self, mesh: &SurfaceMesh, e: usize, a: usize, b: usize, c: usize) -> EdgePath {
        let (va, ea) = self.climb(mesh, a, c);
        let (vb, eb) = self.climb(mesh, b, c);
        let mut vertices: Vec<usize> = va.iter().rev().copied().collect();
        let mut edges: Vec<(usize, i8)> = ea.iter().rev().map(|&(e, s)| (e, -s)).collect();
        edges.push((e, sign_from(mesh, e, a)));
        edges.extend_from_slice(&eb);
        vertices.extend_from_slice(&vb);
        EdgePath { vertices, edges }
    }

    /// The simple generator loops, one per leftover edge, in the order of
    /// [`leftover_edges`](Self::leftover_edges) (see [`loop_of`](Self::loop_of)).
    ///
    /// # Errors
    /// [`TopologyError::LengthMismatch`] if `mesh` is not the mesh the decomposition was
    /// built on.
    pub fn loops(&self, mesh: &SurfaceMesh) -> Result<Vec<EdgePath>, TopologyError> {
        self.check_mesh(mesh)?;
        Ok(self
            .leftover
            .iter()
            .map(|&e| {
                let [a, b] = mesh.edge_vertices(e);
                let (a, b) = (a as usize, b as usize);
                let c = self.lca(mesh, a, b);
                self.join(mesh, e, a, b, c)
            })
            .collect())
    }

    /// The loops based at the roots, one per leftover edge (see
    /// [`based_loop_of`](Self::based_loop_of)).
    ///
    /// # Errors
    /// [`TopologyError::LengthMismatch`] if `mesh` is not the mesh the decomposition was
    /// built on.
    pub fn based_loops(&self, mesh: &SurfaceMesh) -> Result<Vec<EdgePath>, TopologyError> {
        self.check_mesh(mesh)?;
        Ok(self
            .leftover
            .iter()
            .map(|&e| {
                let [a, b] = mesh.edge_vertices(e);
                let (a, b) = (a as usize, b as usize);
                let x = self.root[a] as usize;
                self.join(mesh, e, a, b, x)
            })
            .collect())
    }

    /// The loops based at `root` of the leftover edges in `root`'s tree (untrimmed: each runs
    /// root → a, the edge a → b, b → root).
    fn loops_rooted_at(&self, mesh: &SurfaceMesh, root: usize) -> Vec<EdgePath> {
        self.leftover
            .iter()
            .filter(|&&e| self.root[mesh.edge_vertices(e)[0] as usize] as usize == root)
            .map(|&e| {
                let [a, b] = mesh.edge_vertices(e);
                self.join(mesh, e, a as usize, b as usize, root)
            })
            .collect()
    }
}

/// Breadth-first primal forest: roots taken in the given order first, then every other
/// vertex in increasing order.
fn bfs_tree(
    mesh: &SurfaceMesh,
    adj: &VertexEdges,
    first: Option<usize>,
) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    let nv = mesh.num_vertices();
    let mut parent = vec![NONE; nv];
    let mut depth = vec![0u32; nv];
    let mut root = vec![NONE; nv];
    let mut queue = VecDeque::new();
    for r in first.into_iter().chain(0..nv) {
        if root[r] != NONE {
            continue;
        }
        root[r] = r as u32;
        queue.push_back(r);
        while let Some(v) = queue.pop_front() {
            for &e in adj.of(v) {
                let w = other(mesh, e as usize, v);
                if root[w] == NONE {
                    root[w] = r as u32;
                    parent[w] = e;
                    depth[w] = depth[v] + 1;
                    queue.push_back(w);
                }
            }
        }
    }
    (parent, depth, root)
}

/// A total order on finite lengths for the heap.
#[derive(Clone, Copy, PartialEq)]
struct Dist(f64);
impl Eq for Dist {}
impl PartialOrd for Dist {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Dist {
    fn cmp(&self, o: &Self) -> Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// Shortest-path forest (Dijkstra, binary heap): root `first` first, then the lowest vertex
/// of each remaining component. Returns (parent edge, depth, root, distance).
fn shortest_path_tree(
    mesh: &SurfaceMesh,
    adj: &VertexEdges,
    len: &[f64],
    first: Option<usize>,
) -> (Vec<u32>, Vec<u32>, Vec<u32>, Vec<f64>) {
    let nv = mesh.num_vertices();
    let mut parent = vec![NONE; nv];
    let mut depth = vec![0u32; nv];
    let mut root = vec![NONE; nv];
    let mut dist = vec![f64::INFINITY; nv];
    let mut done = vec![false; nv];
    let mut heap = BinaryHeap::new();
    for r in first.into_iter().chain(0..nv) {
        if root[r] != NONE {
            continue;
        }
        root[r] = r as u32;
        dist[r] = 0.0;
        heap.push((std::cmp::Reverse(Dist(0.0)), r as u32));
        while let Some((std::cmp::Reverse(Dist(d)), v)) = heap.pop() {
            let v = v as usize;
            if done[v] {
                continue;
            }
            done[v] = true;
            for &e in adj.of(v) {
                let w = other(mesh, e as usize, v);
                let nd = d + len[e as usize];
                if !done[w] && nd < dist[w] {
                    dist[w] = nd;
                    parent[w] = e;
                    depth[w] = depth[v] + 1;
                    root[w] = r as u32;
                    heap.push((std::cmp::Reverse(Dist(nd)), w as u32));
                }
            }
        }
    }
    (parent, depth, root, dist)
}

/// Breadth-first dual forest over the edges `allowed` admits: first from the boundary node
/// (every allowed boundary edge, in edge order), then from the lowest unvisited face of each
/// remaining (closed) component. Returns the parent edge of every face.
fn bfs_cotree(mesh: &SurfaceMesh, allowed: impl Fn(usize) -> bool) -> Vec<u32> {
    let nf = mesh.num_faces();
    let mut parent = vec![NONE; nf];
    let mut seen = vec![false; nf];
    let mut queue = VecDeque::new();
    let grow = |queue: &mut VecDeque<usize>, seen: &mut Vec<bool>, parent: &mut Vec<u32>| {
        while let Some(f) = queue.pop_front() {
            for h in mesh.face_halfedges(f) {
                let e = mesh.edge(h);
                if !allowed(e) {
                    continue;
                }
                let t = mesh.twin(h);
                if t == NONE {
                    continue;
                }
                let g = mesh.face(t as usize);
                if !seen[g] {
                    seen[g] = true;
                    parent[g] = e as u32;
                    queue.push_back(g);
                }
            }
        }
    };
    for e in 0..mesh.num_edges() {
        if mesh.is_boundary_edge(e) && allowed(e) {
            let f = mesh.face(mesh.edge_halfedge(e));
            if !seen[f] {
                seen[f] = true;
                parent[f] = e as u32;
                queue.push_back(f);
            }
        }
    }
    grow(&mut queue, &mut seen, &mut parent);
    for f in 0..nf {
        if !seen[f] {
            seen[f] = true;
            queue.push_back(f);
            grow(&mut queue, &mut seen, &mut parent);
        }
    }
    parent
}

fn assemble(
    mesh: &SurfaceMesh,
    vertex_parent: Vec<u32>,
    depth: Vec<u32>,
    root: Vec<u32>,
    face_parent: Vec<u32>,
    in_tree: Vec<bool>,
) -> TreeCotree {
    let ne = mesh.num_edges();
    let mut in_cotree = vec![false; ne];
    for &e in &face_parent {
        if e != NONE {
            in_cotree[e as usize] = true;
        }
    }
    let leftover = (0..ne).filter(|&e| !in_tree[e] && !in_cotree[e]).collect();
    TreeCotree {
        vertex_parent,
        depth,
        root,
        face_parent,
        in_tree,
        in_cotree,
        leftover,
    }
}

fn tree_mask(mesh: &SurfaceMesh, parent: &[u32]) -> Vec<bool> {
    let mut in_tree = vec![false; mesh.num_edges()];
    for &e in parent {
        if e != NONE {
            in_tree[e as usize] = true;
        }
    }
    in_tree
}

fn check_vertex(mesh: &SurfaceMesh, v: usize) -> Result<(), TopologyError> {
    if v >= mesh.num_vertices() {
        return Err(TopologyError::VertexOutOfRange {
            vertex: v,
            num_vertices: mesh.num_vertices(),
        });
    }
    Ok(())
}

/// The breadth-first tree-cotree decomposition: a breadth-first primal tree from the lowest
/// vertex of each component, then a breadth-first dual tree over the non-tree edges (from
/// the boundary node, then from the lowest face of each closed component). O(V + E + F).
///
/// The trees are searched over plain compressed adjacency arrays built from the half-edges
/// rather than a `petgraph` graph: no copy of the mesh into another graph type is needed and
/// the searches are a single pass over contiguous memory.
///
/// # Errors
/// None on a valid [`SurfaceMesh`] (the `Result` is kept for uniformity with the other
/// constructors).
///
/// ```
/// use stokes_complex::generators;
/// let g2 = generators::genus_surface(2, 1).unwrap();
/// let tc = stokes_topology::tree_cotree(&g2).unwrap();
/// assert_eq!(tc.leftover_edges().len(), 4); // 2g
/// ```
pub fn tree_cotree(mesh: &SurfaceMesh) -> Result<TreeCotree, TopologyError> {
    build_bfs(mesh, None)
}

/// [`tree_cotree`] with the primal tree of `base`'s component rooted at `base`.
///
/// # Errors
/// [`TopologyError::VertexOutOfRange`] naming `base`.
pub fn tree_cotree_at(mesh: &SurfaceMesh, base: usize) -> Result<TreeCotree, TopologyError> {
    check_vertex(mesh, base)?;
    build_bfs(mesh, Some(base))
}

fn build_bfs(mesh: &SurfaceMesh, first: Option<usize>) -> Result<TreeCotree, TopologyError> {
    let adj = VertexEdges::new(mesh);
    let (parent, depth, root) = bfs_tree(mesh, &adj, first);
    let in_tree = tree_mask(mesh, &parent);
    let face_parent = bfs_cotree(mesh, |e| !in_tree[e]);
    Ok(assemble(mesh, parent, depth, root, face_parent, in_tree))
}

/// The simple generator loops of H₁ from the breadth-first [`tree_cotree`]: one per leftover
/// edge, in increasing edge order, each crossing its leftover edge along the edge's
/// orientation and closed through the tree paths trimmed at their common ancestor (so every
/// loop is a simple edge cycle).
///
/// Counts: 2g on a closed orientable genus-g component, 2g + b − 1 on a component with
/// b ≥ 1 boundary loops, 2 − χ on a closed non-orientable component (= b₁ over Z/2), summed
/// over the components. The loops are a basis of H₁(M; Z) on orientable surfaces and of
/// H₁(M; Z/2) on all surfaces.
///
/// # Errors
/// None on a valid [`SurfaceMesh`].
///
/// ```
/// use stokes_complex::{generators, CellComplex};
/// let g2 = generators::genus_surface(2, 1).unwrap();
/// let loops = stokes_topology::homology_generators(&g2).unwrap();
/// assert_eq!(loops.len(), 4);
/// let d1 = g2.boundary(1).unwrap();
/// for l in &loops {
///     assert!(l.is_closed());
///     // ∂₁ of the chain vanishes
///     let c = l.to_chain(g2.num_cells(1));
///     let mut dc = vec![0i64; g2.num_cells(0)];
///     for (e, &x) in c.iter().enumerate() {
///         for (v, s) in d1.column(e) { dc[v] += x * s as i64; }
///     }
///     assert!(dc.iter().all(|&x| x == 0));
/// }
/// ```
pub fn homology_generators(mesh: &SurfaceMesh) -> Result<Vec<EdgePath>, TopologyError> {
    tree_cotree(mesh)?.loops(mesh)
}

/// Loops based at `base` generating the fundamental group π₁(M, base) of `base`'s component:
/// for each leftover edge e = \[a, b\] of the breadth-first tree-cotree rooted at `base`, the
/// tree path base → a, e, and the tree path b → base (not trimmed). On a closed orientable
/// genus-g component there are 2g of them, generating π₁ subject to one relation (the one
/// read off the boundary of the cut-open disk; not necessarily the symplectic a₁b₁a₁⁻¹b₁⁻¹…);
/// with boundary they generate the free group of rank 2g + b − 1 freely; on a closed
/// non-orientable component there are 2 − χ of them (one relation). Loops of other
/// components are not returned.
///
/// # Errors
/// [`TopologyError::VertexOutOfRange`] naming `base`, [`TopologyError::UnreferencedVertex`]
/// if no face uses `base`.
///
/// ```
/// use stokes_complex::generators;
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let pi1 = stokes_topology::fundamental_group_generators(&torus, 7).unwrap();
/// assert_eq!(pi1.len(), 2);
/// assert!(pi1.iter().all(|l| l.vertices[0] == 7 && *l.vertices.last().unwrap() == 7));
/// ```
pub fn fundamental_group_generators(
    mesh: &SurfaceMesh,
    base: usize,
) -> Result<Vec<EdgePath>, TopologyError> {
    check_vertex(mesh, base)?;
    if mesh.vertex_halfedge(base) == NONE {
        return Err(TopologyError::UnreferencedVertex { vertex: base });
    }
    let tc = build_bfs(mesh, Some(base))?;
    Ok(tc.loops_rooted_at(mesh, base))
}

fn check_lengths(mesh: &SurfaceMesh, edge_lengths: &[f64]) -> Result<(), TopologyError> {
    if edge_lengths.len() != mesh.num_edges() {
        return Err(TopologyError::LengthMismatch {
            what: "edge lengths",
            expected: mesh.num_edges(),
            got: edge_lengths.len(),
        });
    }
    if let Some(e) = edge_lengths
        .iter()
        .position(|l| !(l.is_finite() && *l >= 0.0))
    {
        return Err(TopologyError::InvalidLength {
            edge: e,
            length: edge_lengths[e],
        });
    }
    Ok(())
}

/// The greedy tree-cotree of Erickson & Whittlesey (2005): T the shortest-path tree from
/// `root` (Dijkstra; the lowest vertex of every other component roots its own tree), and C a
/// maximum-weight spanning tree of the dual graph over the non-tree edges (Kruskal), the
/// weight of e = \[a, b\] being the length d(a) + ℓ(e) + d(b) of the loop it closes through
/// the root. The leftover edges are sorted by increasing loop length (ties by edge index).
/// O(n log n).
///
/// **What is optimal** (Erickson & Whittlesey, Thm. 3.4–3.6): the based loops
/// ([`TreeCotree::based_loops`]) of `root`'s component are the *shortest system of loops based
/// at the root* — among all sets of loops through the root that cut the surface into a disk
/// (a homotopy basis of π₁(M, root)), their sorted length vector is lexicographically
/// minimal, in particular their total length is minimal; the i-th one is a shortest loop
/// through the root independent of the first i − 1 (the first is a shortest non-separating
/// loop through the root). It is *not* in general the globally shortest homology basis, which
/// is the best of such greedy choices over all base points.
///
/// # Errors
/// [`TopologyError::VertexOutOfRange`] naming `root`, [`TopologyError::LengthMismatch`],
/// [`TopologyError::InvalidLength`] naming the first negative or non-finite length.
pub fn shortest_tree_cotree(
    mesh: &SurfaceMesh,
    edge_lengths: &[f64],
    root: usize,
) -> Result<TreeCotree, TopologyError> {
    check_vertex(mesh, root)?;
    check_lengths(mesh, edge_lengths)?;
    let adj = VertexEdges::new(mesh);
    let (parent, depth, roots, dist) = shortest_path_tree(mesh, &adj, edge_lengths, Some(root));
    let in_tree = tree_mask(mesh, &parent);
    let ne = mesh.num_edges();
    let nf = mesh.num_faces();
    let weight = |e: usize| {
        let [a, b] = mesh.edge_vertices(e);
        dist[a as usize] + edge_lengths[e] + dist[b as usize]
    };
    let mut cand: Vec<(f64, u32)> = (0..ne)
        .filter(|&e| !in_tree[e])
        .map(|e| (weight(e), e as u32))
        .collect();
    // heaviest first; ties by edge index
    cand.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut uf = petgraph::unionfind::UnionFind::<u32>::new(nf + 1);
    let mut in_cotree = vec![false; ne];
    for &(_, e) in &cand {
        let e = e as usize;
        let h = mesh.edge_halfedge(e);
        let f = mesh.face(h);
        let t = mesh.twin(h);
        let g = if t == NONE { nf } else { mesh.face(t as usize) };
        if uf.union(f as u32, g as u32) {
            in_cotree[e] = true;
        }
    }
    let face_parent = bfs_cotree(mesh, |e| in_cotree[e]);
    let mut tc = assemble(mesh, parent, depth, roots, face_parent, in_tree);
    tc.leftover
        .sort_unstable_by(|&x, &y| weight(x).total_cmp(&weight(y)).then(x.cmp(&y)));
    Ok(tc)
}

/// A short homology basis from the Erickson–Whittlesey greedy tree-cotree
/// ([`shortest_tree_cotree`]) rooted at the lowest vertex of each component: one loop per
/// leftover edge, sorted by the length of its based loop, each trimmed at the common ancestor
/// of its endpoints (so it is a simple cycle no longer than the based loop, in the same
/// homology class). Same counts and basis property as [`homology_generators`].
///
/// What is optimal: the untrimmed loops are the shortest system of loops through the root
/// (see [`shortest_tree_cotree`]); the returned cycles are each at most as long. Lengths may
/// be any non-negative finite numbers (e.g. [`stokes_complex::EdgeLengths`]).
///
/// # Errors
/// [`TopologyError::LengthMismatch`], [`TopologyError::InvalidLength`] naming the first
/// negative or non-finite length.
///
/// ```
/// use stokes_complex::{generators, EdgeLengths};
/// let torus = generators::torus(3.0, 0.5, 24, 8).unwrap();
/// let len = EdgeLengths::from_embedding(&torus).unwrap();
/// let basis = stokes_topology::shortest_homology_basis(&torus, len.as_slice()).unwrap();
/// assert_eq!(basis.len(), 2);
/// // the shorter loop goes once around the tube: ≈ 2π·0.5
/// let l0 = basis[0].length(len.as_slice());
/// assert!((l0 - std::f64::consts::TAU * 0.5).abs() < 0.1, "{l0}");
/// ```
pub fn shortest_homology_basis(
    mesh: &SurfaceMesh,
    edge_lengths: &[f64],
) -> Result<Vec<EdgePath>, TopologyError> {
    check_lengths(mesh, edge_lengths)?;
    if mesh.num_vertices() == 0 {
        return Ok(Vec::new());
    }
    let tc = shortest_tree_cotree(mesh, edge_lengths, 0)?;
    tc.loops(mesh)
}

/// The shortest system of loops based at `root` (Erickson & Whittlesey 2005, see
/// [`shortest_tree_cotree`]): loops through `root` generating π₁(M, root), sorted by
/// increasing length. Loops of other components are not returned.
///
/// # Errors
/// As [`shortest_tree_cotree`].
pub fn shortest_loops_at(
    mesh: &SurfaceMesh,
    edge_lengths: &[f64],
    root: usize,
) -> Result<Vec<EdgePath>, TopologyError> {
    let tc = shortest_tree_cotree(mesh, edge_lengths, root)?;
    Ok(tc.loops_rooted_at(mesh, root))
}

/// The dual node above face `f` in a dual forest given by parent edges: the face across the
/// parent edge, `nf` (the boundary node) across a boundary edge, `nf + 1` at a root.
fn dual_parent_node(mesh: &SurfaceMesh, face_parent: &[u32], f: usize) -> usize {
    let nf = mesh.num_faces();
    let pe = face_parent[f];
    if pe == NONE {
        return nf + 1;
    }
    let h = mesh.edge_halfedge(pe as usize);
    let t = mesh.twin(h);
    if t == NONE {
        return nf;
    }
    let (f0, f1) = (mesh.face(h), mesh.face(t as usize));
    if f0 == f { f1 } else { f0 }
}

/// The globally shortest homology basis over Z/2 (Erickson & Whittlesey 2005, §4): among
/// all bases of H₁(M; Z/2) made of cycles, one of minimum total length (equivalently, whose
/// sorted length vector is lexicographically minimal). It is built greedily: the candidate
/// loops σ(x, e) = (shortest path x → a) + e + (shortest path b → x) for every vertex x and
/// every edge e = \[a, b\] not in the shortest-path tree of x (E–W Lemma 4.1: an optimal
/// basis consists of such loops) are sorted by length and each is kept when its class is
/// independent of those kept so far. Classes are compared by their Z/2 coordinates in the
/// breadth-first tree-cotree basis: the pairings with the dual cocycles ζₑ (e plus the
/// cotree path between its two faces), for which ⟨γₑ′, ζₑ⟩ = δₑₑ′.
///
/// The loops are returned trimmed at the common ancestor (simple cycles, each as long as its
/// candidate), in increasing length. Optimality and independence are over Z/2: on an
/// orientable surface the loops are independent over Z too, but their intersection matrix
/// need only have an odd determinant, not ±1 — [`shortest_homology_basis`] always gives a
/// basis of H₁(M; Z) there.
///
/// Cost: one Dijkstra per vertex, O(n² log n) time and O(n·E) memory for the candidates —
/// for small and medium meshes; [`shortest_homology_basis`] is the O(n log n) alternative.
///
/// # Errors
/// [`TopologyError::LengthMismatch`], [`TopologyError::InvalidLength`] naming the first
/// negative or non-finite length.
///
/// ```
/// use stokes_complex::{generators, EdgeLengths};
/// let torus = generators::torus(3.0, 0.5, 24, 8).unwrap();
/// let len = EdgeLengths::from_embedding(&torus).unwrap();
/// let best = stokes_topology::optimal_homology_basis(&torus, len.as_slice()).unwrap();
/// let quick = stokes_topology::shortest_homology_basis(&torus, len.as_slice()).unwrap();
/// let total = |b: &[stokes_topology::EdgePath]| b.iter().map(|l| l.length(len.as_slice())).sum::<f64>();
/// assert!(total(&best) <= total(&quick) + 1e-12);
/// ```
pub fn optimal_homology_basis(
    mesh: &SurfaceMesh,
    edge_lengths: &[f64],
) -> Result<Vec<EdgePath>, TopologyError> {
    check_lengths(mesh, edge_lengths)?;
    let reference = tree_cotree(mesh)?;
    let r = reference.leftover.len();
    if r == 0 {
        return Ok(Vec::new());
    }
    let words = r.div_ceil(64);
    let ne = mesh.num_edges();
    let nv = mesh.num_vertices();
    let nf = mesh.num_faces();
    // zeta[e·words ..]: the set of dual cocycles ζₖ containing edge e
    let mut zeta = vec![0u64; ne * words];
    let par: Vec<usize> = (0..nf)
        .map(|f| dual_parent_node(mesh, &reference.face_parent, f))
        .collect();
    let mut depth = vec![0u32; nf + 1];
    for f in dual_order(mesh, &reference.face_parent) {
        depth[f] = if par[f] < nf { depth[par[f]] + 1 } else { 1 };
    }
    let up = |f: usize| -> usize { if f < nf { par[f] } else { nf + 1 } };
    for (k, &e) in reference.leftover.iter().enumerate() {
        let bit = |zeta: &mut Vec<u64>, edge: usize| zeta[edge * words + k / 64] ^= 1 << (k % 64);
        bit(&mut zeta, e);
        let h = mesh.edge_halfedge(e);
        let t = mesh.twin(h);
        let mut a = mesh.face(h);
        let mut b = if t == NONE { nf } else { mesh.face(t as usize) };
        // climb to the common dual ancestor, marking the cotree edges passed
        while a != b {
            if b == nf || (a < nf && depth[a] >= depth[b]) {
                bit(&mut zeta, reference.face_parent[a] as usize);
                a = up(a);
            } else {
                bit(&mut zeta, reference.face_parent[b] as usize);
                b = up(b);
            }
            if a > nf || b > nf {
                break; // not met within the tree: impossible for an edge of one component
            }
        }
    }
    // candidates (length, x, e) with a non-zero class, over every base vertex x
    let adj = VertexEdges::new(mesh);
    let mut cand: Vec<(f64, u32, u32)> = Vec::new();
    let mut coords: Vec<u64> = Vec::new();
    let mut spt = Dijkstra::new(nv);
    let mut pcoord = vec![0u64; nv * words];
    for x in 0..nv {
        if mesh.vertex_halfedge(x) == NONE {
            continue;
        }
        spt.run(mesh, &adj, edge_lengths, x);
        for &v in &spt.order {
            if v == x {
                pcoord[v * words..(v + 1) * words].fill(0);
                continue;
            }
            let pe = spt.parent[v] as usize;
            let w = other(mesh, pe, v);
            for i in 0..words {
                pcoord[v * words + i] = pcoord[w * words + i] ^ zeta[pe * words + i];
            }
        }
        for &v in &spt.order {
            for &e in adj.of(v) {
                let e = e as usize;
                let [a, b] = mesh.edge_vertices(e);
                let (a, b) = (a as usize, b as usize);
                if a != v || spt.parent[b] as usize == e || spt.parent[a] as usize == e {
                    continue;
                }
                let start = coords.len();
                let mut nonzero = false;
                for i in 0..words {
                    let c = pcoord[a * words + i] ^ pcoord[b * words + i] ^ zeta[e * words + i];
                    nonzero |= c != 0;
                    coords.push(c);
                }
                if nonzero {
                    let l = spt.dist[a] + edge_lengths[e] + spt.dist[b];
                    cand.push((l, x as u32, e as u32));
                } else {
                    coords.truncate(start);
                }
            }
        }
    }
    let mut idx: Vec<usize> = (0..cand.len()).collect();
    idx.sort_unstable_by(|&i, &j| {
        let (a, b) = (cand[i], cand[j]);
        a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2)))
    });
    // greedy: keep a candidate when independent over Z/2 (XOR basis by leading bit)
    let mut basis: Vec<Vec<u64>> = Vec::new();
    let mut lead_of: Vec<Option<usize>> = vec![None; r];
    let mut chosen = Vec::with_capacity(r);
    for &i in &idx {
        if chosen.len() == r {
            break;
        }
        let mut v = coords[i * words..(i + 1) * words].to_vec();
        let lead = |v: &[u64]| {
            (0..words)
                .rev()
                .find(|&w| v[w] != 0)
                .map(|w| 64 * w + 63 - v[w].leading_zeros() as usize)
        };
        while let Some(l) = lead(&v) {
            match lead_of[l] {
                Some(p) => {
                    for (a, b) in v.iter_mut().zip(&basis[p]) {
                        *a ^= b;
                    }
                }
                None => {
                    lead_of[l] = Some(basis.len());
                    basis.push(v);
                    chosen.push(i);
                    break;
                }
            }
        }
    }
    // the chosen loops, trimmed, from their shortest-path trees
    let mut out = Vec::with_capacity(chosen.len());
    for &i in &chosen {
        let (_, x, e) = cand[i];
        let (x, e) = (x as usize, e as usize);
        spt.run(mesh, &adj, edge_lengths, x);
        let mut dep = vec![0u32; nv];
        for &v in &spt.order {
            if v != x {
                let w = other(mesh, spt.parent[v] as usize, v);
                dep[v] = dep[w] + 1;
            }
        }
        let forest = TreeCotree {
            vertex_parent: spt.parent.clone(),
            depth: dep,
            root: vec![x as u32; nv],
            face_parent: Vec::new(),
            in_tree: Vec::new(),
            in_cotree: Vec::new(),
            leftover: Vec::new(),
        };
        let [a, b] = mesh.edge_vertices(e);
        let (a, b) = (a as usize, b as usize);
        let c = forest.lca(mesh, a, b);
        out.push(forest.join(mesh, e, a, b, c));
    }
    Ok(out)
}

/// Single-source Dijkstra with reusable arrays (reset only where touched).
struct Dijkstra {
    dist: Vec<f64>,
    parent: Vec<u32>,
    done: Vec<bool>,
    order: Vec<usize>,
}

impl Dijkstra {
    fn new(nv: usize) -> Self {
        Dijkstra {
            dist: vec![f64::INFINITY; nv],
            parent: vec![NONE; nv],
            done: vec![false; nv],
            order: Vec::new(),
        }
    }

    fn run(&mut self, mesh: &SurfaceMesh, adj: &VertexEdges, len: &[f64], x: usize) {
        for &v in &self.order {
            self.dist[v] = f64::INFINITY;
            self.parent[v] = NONE;
            self.done[v] = false;
        }
        self.order.clear();
        self.dist[x] = 0.0;
        let mut heap = BinaryHeap::new();
        heap.push((std::cmp::Reverse(Dist(0.0)), x as u32));
        let mut touched = vec![x];
        while let Some((std::cmp::Reverse(Dist(d)), v)) = heap.pop() {
            let v = v as usize;
            if self.done[v] {
                continue;
            }
            self.done[v] = true;
            self.order.push(v);
            for &e in adj.of(v) {
                let w = other(mesh, e as usize, v);
                let nd = d + len[e as usize];
                if !self.done[w] && nd < self.dist[w] {
                    if self.dist[w] == f64::INFINITY {
                        touched.push(w);
                    }
                    self.dist[w] = nd;
                    self.parent[w] = e;
                    heap.push((std::cmp::Reverse(Dist(nd)), w as u32));
                }
            }
        }
        // every touched vertex is settled (finite distance): `order` covers the reset
        debug_assert_eq!(touched.len(), self.order.len());
    }
}

/// An outgoing half-edge of `v` on edge `e` (the one starting at `v`), or `None` when the
/// only half-edge of the boundary edge `e` ends at `v`.
fn outgoing_on(mesh: &SurfaceMesh, e: usize, v: usize) -> Option<usize> {
    let h = mesh.edge_halfedge(e);
    if mesh.origin(h) as usize == v {
        return Some(h);
    }
    let t = mesh.twin(h);
    (t != NONE && mesh.origin(t as usize) as usize == v).then_some(t as usize)
}

/// The edges strictly between `from` and `to` turning counter-clockwise (w.r.t. the face
/// orientation) around `v`, or `None` if the turn meets the boundary first.
fn fan_between(mesh: &SurfaceMesh, v: usize, from: usize, to: usize, out: &mut Vec<usize>) -> bool {
    out.clear();
    let Some(mut o) = outgoing_on(mesh, from, v) else {
        return false;
    };
    for _ in 0..mesh.num_halfedges() {
        let p = mesh.prev(o);
        let e = mesh.edge(p);
        if e == to {
            return true;
        }
        out.push(e);
        let t = mesh.twin(p);
        if t == NONE {
            return false;
        }
        o = t as usize;
    }
    false
}

/// The Poincaré-dual cochain ω of a closed path γ on an oriented surface, so that
/// α·γ = Σₑ α(e)·ω(e) for every 1-cycle α. Built from γ pushed off to its left (or, if the
/// left side meets the boundary, to its right).
fn dual_cochain(
    mesh: &SurfaceMesh,
    path: &EdgePath,
    index: usize,
) -> Result<Vec<(usize, i64)>, TopologyError> {
    let red = path.cyclically_reduced();
    let k = red.edges.len();
    let mut fan = Vec::new();
    'side: for side in [1i64, -1] {
        let mut w = Vec::new();
        for i in 0..k {
            let v = red.vertices[i];
            let e_in = red.edges[(i + k - 1) % k].0;
            let e_out = red.edges[i].0;
            // left: counter-clockwise from out to in; right: counter-clockwise from in to out
            let ok = if side == 1 {
                fan_between(mesh, v, e_out, e_in, &mut fan)
            } else {
                fan_between(mesh, v, e_in, e_out, &mut fan)
            };
            if !ok {
                continue 'side;
            }
            for &e in &fan {
                // an edge traversed away from v by α, crossed by the left push-off: −1
                let s = sign_from(mesh, e, v) as i64;
                w.push((e, -side * s));
            }
        }
        return Ok(w);
    }
    Err(TopologyError::LoopOnBoundary { path: index })
}

/// The algebraic intersection numbers Iᵢⱼ = γᵢ·γⱼ of closed edge paths on an oriented
/// surface: γⱼ is pushed off to its left into the adjacent corners (to its right if its left
/// side touches the boundary) and its signed crossings with γᵢ counted. The matrix is
/// antisymmetric, depends only on the homology classes, and is unimodular (det = ±1) for a
/// homology basis of a closed orientable surface (e.g. [`homology_generators`]).
///
/// **Sign convention.** γᵢ·γⱼ = +1 at a crossing where (tangent of γᵢ, tangent of γⱼ) is a
/// positive frame, i.e. γⱼ crosses γᵢ from its right to its left, "left" being
/// counter-clockwise with respect to the face orientation. On the torus of
/// [`stokes_complex::generators::torus`] (outward normals), a loop along u (around the z
/// axis) times a loop along v (around the tube) is +1.
///
/// # Errors
/// [`TopologyError::NonOrientable`] on a non-orientable surface,
/// [`TopologyError::InvalidPath`] naming a loop that is not a closed walk on the mesh,
/// [`TopologyError::LoopOnBoundary`] naming a loop that touches the boundary on both sides.
///
/// ```
/// use stokes_complex::generators;
/// use stokes_topology::{homology_generators, intersection_matrix};
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let loops = homology_generators(&torus).unwrap();
/// let m = intersection_matrix(&torus, &loops).unwrap();
/// assert_eq!(m[0][0], 0);
/// assert_eq!(m[0][1], -m[1][0]);
/// assert_eq!(m[0][1].abs(), 1);
/// ```
pub fn intersection_matrix(
    mesh: &SurfaceMesh,
    loops: &[EdgePath],
) -> Result<Vec<Vec<i64>>, TopologyError> {
    check_oriented(mesh)?;
    let ne = mesh.num_edges();
    let mut chains = Vec::with_capacity(loops.len());
    let mut duals = Vec::with_capacity(loops.len());
    for (i, l) in loops.iter().enumerate() {
        check_loop(mesh, l, i)?;
        chains.push(l.to_chain(ne));
        duals.push(dual_cochain(mesh, l, i)?);
    }
    let n = loops.len();
    let mut m = vec![vec![0i64; n]; n];
    for i in 0..n {
        for j in 0..n {
            m[i][j] = duals[j].iter().map(|&(e, w)| chains[i][e] * w).sum();
        }
    }
    Ok(m)
}

/// The Poincaré-dual 1-cocycle of a closed path γ on an oriented surface: the integer
/// cochain ω (one value per edge) with ⟨α, ω⟩ = Σₑ α(e)·ω(e) = α·γ (the algebraic
/// intersection number of [`intersection_matrix`], same sign convention) for every 1-cycle α.
/// It counts the signed crossings of γ pushed off to its left (to its right if its left side
/// touches the boundary): ω(e) = −1 for an edge e leaving γ to the left from its lower
/// vertex, +1 from its higher vertex (the opposite on the right). ω is closed, d₁ω = 0
/// (∂₂ᵀω = 0: the push-off enters and leaves every face), and its cohomology class depends
/// only on the homology class of γ — the integral cocycle to build harmonic and cohomology
/// bases from.
///
/// # Errors
/// [`TopologyError::NonOrientable`], [`TopologyError::InvalidPath`] (not a closed walk on the
/// mesh), [`TopologyError::LoopOnBoundary`].
///
/// ```
/// use stokes_complex::generators;
/// use stokes_topology::{dual_cocycle, homology_generators, intersection_matrix};
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let loops = homology_generators(&torus).unwrap();
/// let w1 = dual_cocycle(&torus, &loops[1]).unwrap();
/// let a0 = loops[0].to_chain(torus.num_edges());
/// let pairing: i64 = a0.iter().zip(&w1).map(|(a, w)| a * w).sum();
/// assert_eq!(pairing, intersection_matrix(&torus, &loops).unwrap()[0][1]);
/// ```
pub fn dual_cocycle(mesh: &SurfaceMesh, path: &EdgePath) -> Result<Vec<i64>, TopologyError> {
    check_oriented(mesh)?;
    check_loop(mesh, path, 0)?;
    let mut w = vec![0i64; mesh.num_edges()];
    for (e, x) in dual_cochain(mesh, path, 0)? {
        w[e] += x;
    }
    Ok(w)
}

fn check_oriented(mesh: &SurfaceMesh) -> Result<(), TopologyError> {
    if !mesh.is_orientable() {
        return Err(TopologyError::NonOrientable);
    }
    Ok(())
}

fn check_loop(mesh: &SurfaceMesh, l: &EdgePath, i: usize) -> Result<(), TopologyError> {
    l.validate(mesh).map_err(|e| match e {
        TopologyError::InvalidPath { step, reason, .. } => TopologyError::InvalidPath {
            path: i,
            step,
            reason,
        },
        other => other,
    })?;
    if !l.is_closed() {
        return Err(TopologyError::InvalidPath {
            path: i,
            step: l.edges.len(),
            reason: "the path is not closed",
        });
    }
    Ok(())
}

/// ∂₁ of an edge chain, checked for length.
fn check_cycle(mesh: &SurfaceMesh, c: &[i64], what: &'static str) -> Result<(), TopologyError> {
    if c.len() != mesh.num_edges() {
        return Err(TopologyError::LengthMismatch {
            what,
            expected: mesh.num_edges(),
            got: c.len(),
        });
    }
    let mut d = vec![0i64; mesh.num_vertices()];
    for (e, &x) in c.iter().enumerate() {
        if x != 0 {
            let [a, b] = mesh.edge_vertices(e);
            d[a as usize] -= x;
            d[b as usize] += x;
        }
    }
    if let Some(v) = d.iter().position(|&x| x != 0) {
        return Err(TopologyError::NotACycle { what, vertex: v });
    }
    Ok(())
}

/// Whether two integer 1-cycles are homologous over Z, and if so a 2-chain σ (one integer
/// per face) with a − b = ∂₂σ.
///
/// σ is found in O(n) along the breadth-first dual forest: σ = 0 on the boundary node, σ of
/// a dual root is an unknown t, and every face gets σ = c + εt (ε = ±1) from its parent's
/// value and the coefficient of a − b on the dual-tree edge between them; the remaining edges
/// then fix t (on a non-orientable closed component through 2t = …) or must hold
/// identically, else the cycles are not homologous. On a closed orientable component σ is
/// unique up to adding a multiple of the fundamental class (the returned one is 0 on the
/// dual root); with boundary it is unique.
///
/// # Errors
/// [`TopologyError::LengthMismatch`] if a chain does not have one entry per edge,
/// [`TopologyError::NotACycle`] naming a vertex where ∂₁a or ∂₁b is not zero.
///
/// ```
/// use stokes_complex::generators;
/// use stokes_topology::{homologous, homology_generators};
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let loops = homology_generators(&torus).unwrap();
/// let a = loops[0].to_chain(torus.num_edges());
/// let zero = vec![0; torus.num_edges()];
/// assert!(homologous(&torus, &a, &zero).unwrap().is_none()); // a generator is no boundary
/// assert!(homologous(&torus, &a, &a).unwrap().is_some());
/// ```
pub fn homologous(
    mesh: &SurfaceMesh,
    a: &[i64],
    b: &[i64],
) -> Result<Option<Vec<i64>>, TopologyError> {
    check_cycle(mesh, a, "first cycle")?;
    check_cycle(mesh, b, "second cycle")?;
    let z: Vec<i64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let nf = mesh.num_faces();
    // the coefficient of edge(h) in ∂f for the face f of h
    let sign = |h: usize| -> i64 {
        if mesh.origin(h) == mesh.edge_vertices(mesh.edge(h))[0] {
            1
        } else {
            -1
        }
    };
    let parent = bfs_cotree(mesh, |_| true);
    // σ_f = c_f + eps_f · t_{root(f)}; faces hanging from the boundary node have eps = 0
    let mut c = vec![0i64; nf];
    let mut eps = vec![0i64; nf];
    let mut root = vec![NONE; nf];
    // process faces in breadth-first order: recompute it from the parent pointers
    let order = dual_order(mesh, &parent);
    for &f in &order {
        let pe = parent[f];
        if pe == NONE {
            eps[f] = 1;
            root[f] = f as u32;
            continue;
        }
        let pe = pe as usize;
        // the parent edge is an edge of f (checked by the final verification of ∂σ)
        let Some(hf) = mesh.face_halfedges(f).find(|&h| mesh.edge(h) == pe) else {
            continue;
        };
        let t = mesh.twin(hf);
        if t == NONE {
            // z_e = s_f σ_f
            c[f] = z[pe] * sign(hf);
            eps[f] = 0;
            root[f] = NONE;
        } else {
            let g = mesh.face(t as usize);
            let (sf, sg) = (sign(hf), sign(t as usize));
            // z_e = sg σ_g + sf σ_f  →  σ_f = sf (z_e − sg σ_g)
            c[f] = sf * (z[pe] - sg * c[g]);
            eps[f] = -sf * sg * eps[g];
            root[f] = root[g];
        }
    }
    // the unknown t of each closed component
    let mut tval: Vec<Option<i64>> = vec![None; nf];
    let mut residuals: Vec<(usize, i64, i64)> = Vec::new(); // (root, coef of t, rhs)
    for e in 0..mesh.num_edges() {
        let h = mesh.edge_halfedge(e);
        let t = mesh.twin(h);
        let (mut k, mut rhs) = (0i64, z[e]);
        let mut r = NONE;
        for hh in std::iter::once(h).chain((t != NONE).then_some(t as usize)) {
            let f = mesh.face(hh);
            let s = sign(hh);
            rhs -= s * c[f];
            k += s * eps[f];
            if eps[f] != 0 {
                r = root[f];
            }
        }
        residuals.push((r as usize, k, rhs));
    }
    for &(r, k, rhs) in &residuals {
        if k != 0 {
            if rhs % k != 0 {
                return Ok(None);
            }
            let v = rhs / k;
            match tval[r] {
                Some(w) if w != v => return Ok(None),
                _ => tval[r] = Some(v),
            }
        }
    }
    let sigma: Vec<i64> = (0..nf)
        .map(|f| {
            let t = if eps[f] == 0 {
                0
            } else {
                tval[root[f] as usize].unwrap_or(0)
            };
            c[f] + eps[f] * t
        })
        .collect();
    // verify ∂σ = z exactly
    let mut d = vec![0i64; mesh.num_edges()];
    for f in 0..nf {
        for h in mesh.face_halfedges(f) {
            d[mesh.edge(h)] += sign(h) * sigma[f];
        }
    }
    Ok((d == z).then_some(sigma))
}

/// The faces in an order where every face comes after its dual parent.
fn dual_order(mesh: &SurfaceMesh, parent: &[u32]) -> Vec<usize> {
    let nf = mesh.num_faces();
    let mut children_start = vec![0u32; nf + 2];
    let node = |f: usize| -> usize {
        let pe = parent[f];
        if pe == NONE {
            return nf + 1; // none: a dual root
        }
        let pe = pe as usize;
        let h = mesh.edge_halfedge(pe);
        let t = mesh.twin(h);
        if t == NONE {
            return nf; // the boundary node
        }
        let (f0, f1) = (mesh.face(h), mesh.face(t as usize));
        if f0 == f { f1 } else { f0 }
    };
    let par: Vec<usize> = (0..nf).map(node).collect();
    for &p in &par {
        if p < nf {
            children_start[p + 1] += 1;
        }
    }
    for i in 0..nf {
        children_start[i + 1] += children_start[i];
    }
    let mut fill = children_start.clone();
    let mut children = vec![0u32; nf];
    let mut tops = Vec::new();
    for (f, &p) in par.iter().enumerate() {
        if p < nf {
            children[fill[p] as usize] = f as u32;
            fill[p] += 1;
        } else {
            tops.push(f);
        }
    }
    let mut order = Vec::with_capacity(nf);
    let mut queue: VecDeque<usize> = tops.into_iter().collect();
    while let Some(f) = queue.pop_front() {
        order.push(f);
        for &g in &children[children_start[f] as usize..children_start[f + 1] as usize] {
            queue.push_back(g as usize);
        }
    }
    order
}

/// The coordinates x of the homology class of a 1-cycle in a basis (γ₁, …, γₙ) of H₁ of a
/// closed orientable surface: \[cycle\] = Σᵢ xᵢ\[γᵢ\], solved exactly from the intersection
/// numbers, cycle·γⱼ = Σᵢ xᵢ γᵢ·γⱼ, i.e. x = I⁻ᵀ (cycle·γ) with I the
/// [`intersection_matrix`] of the basis (unimodular, so x is integral).
///
/// # Errors
/// [`TopologyError::NonOrientable`], [`TopologyError::LengthMismatch`],
/// [`TopologyError::NotACycle`], the errors of [`intersection_matrix`], and
/// [`TopologyError::NotABasis`] when the intersection matrix of `basis` is not unimodular
/// (the loops are not a basis of H₁ of a closed surface).
///
/// ```
/// use stokes_complex::generators;
/// use stokes_topology::{cycle_coordinates, homology_generators};
/// let torus = generators::torus(2.0, 0.5, 12, 6).unwrap();
/// let loops = homology_generators(&torus).unwrap();
/// let ne = torus.num_edges();
/// let c: Vec<i64> = (0..ne).map(|e| 2 * loops[0].to_chain(ne)[e] - loops[1].to_chain(ne)[e]).collect();
/// assert_eq!(cycle_coordinates(&torus, &c, &loops).unwrap(), vec![2, -1]);
/// ```
pub fn cycle_coordinates(
    mesh: &SurfaceMesh,
    cycle: &[i64],
    basis: &[EdgePath],
) -> Result<Vec<i64>, TopologyError> {
    check_cycle(mesh, cycle, "cycle")?;
    let m = intersection_matrix(mesh, basis)?;
    let n = basis.len();
    let mut rhs = Vec::with_capacity(n);
    for (j, l) in basis.iter().enumerate() {
        let w = dual_cochain(mesh, l, j)?;
        rhs.push(w.iter().map(|&(e, x)| cycle[e] * x).sum::<i64>());
    }
    // solve Iᵀ x = rhs exactly over the rationals (i128), then demand integrality
    let mut a: Vec<Vec<i128>> = (0..n)
        .map(|i| (0..n).map(|j| m[j][i] as i128).collect())
        .collect();
    let mut b: Vec<i128> = rhs.iter().map(|&x| x as i128).collect();
    let x = solve_integer(&mut a, &mut b).ok_or(TopologyError::NotABasis)?;
    Ok(x)
}

/// Solves A x = b for a unimodular integer matrix by fraction-free (Bareiss) elimination;
/// `None` if A is singular, not unimodular, or an entry overflows.
fn solve_integer(a: &mut [Vec<i128>], b: &mut [i128]) -> Option<Vec<i64>> {
    let n = b.len();
    let mut prev = 1i128;
    for k in 0..n {
        let p = (k..n).find(|&r| a[r][k] != 0)?;
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            for j in k + 1..n {
                a[i][j] = (a[i][j].checked_mul(a[k][k])? - a[i][k].checked_mul(a[k][j])?) / prev;
            }
            b[i] = (b[i].checked_mul(a[k][k])? - a[i][k].checked_mul(b[k])?) / prev;
            a[i][k] = 0;
        }
        prev = a[k][k];
    }
    // the last pivot is ± det A
    if n > 0 && prev.abs() != 1 {
        return None;
    }
    // back substitution: x_i = (b_i − Σ a_ij x_j) / a_ii, exact as x is integral
    let mut x = vec![0i128; n];
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s = s.checked_sub(a[i][j].checked_mul(x[j])?)?;
        }
        if s % a[i][i] != 0 {
            return None;
        }
        x[i] = s / a[i][i];
    }
    x.into_iter().map(|v| i64::try_from(v).ok()).collect()
}
