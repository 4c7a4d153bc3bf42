//! The [`CellComplex`] trait every algorithm of the workspace is generic over, and the
//! topological summaries computed from incidence alone.

use crate::{ComplexError, Incidence};
use petgraph::unionfind::UnionFind;

/// A finite oriented cell complex, given by its signed incidence.
///
/// The single source of truth is the boundary operator ∂ₖ : Cₖ → Cₖ₋₁ for 1 ≤ k ≤ n (with
/// n = [`dim`](CellComplex::dim)), a sparse matrix with entries in {−1, +1}; the coboundary
/// (the exterior derivative on primal cochains) is its transpose and ∂ₖ₋₁∘∂ₖ = 0 holds exactly
/// for every implementation (tested on each type).
///
/// Cells of each degree are numbered 0.. in an order documented by the implementation;
/// vertices are always numbered in input order.
///
/// Everything else in this trait (Euler characteristic, components, orientation, boundary
/// loops) is derived from incidence, so a new complex type gets it for free.
///
/// ```
/// use stokes_complex::{CellComplex, generators};
/// let torus = generators::torus(1.0, 0.4, 12, 8).unwrap();
/// assert_eq!(torus.euler_characteristic(), 0);
/// assert_eq!(torus.connected_components().count, 1);
/// assert!(torus.orientation().is_orientable());
/// assert!(torus.boundary_loops().is_empty());
/// ```
pub trait CellComplex {
    /// The top dimension n: the largest k with at least one k-cell.
    fn dim(&self) -> usize;

    /// The number of k-cells (0 for k > dim).
    fn num_cells(&self, k: usize) -> usize;

    /// The boundary operator ∂ₖ (rows: (k−1)-cells, columns: k-cells) for 1 ≤ k ≤ dim.
    ///
    /// # Errors
    /// [`ComplexError::DegreeOutOfRange`] for k = 0 or k > dim.
    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError>;

    /// The vertices of the k-cell `i`, in an order that determines its orientation
    /// (documented by each implementation; for simplices the oriented vertex tuple).
    ///
    /// # Panics
    /// If the cell does not exist.
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32>;

    /// The shape of the cells: simplices, cubes or general polygons. Geometry (Hodge stars,
    /// dual cells) depends on it; topology does not.
    fn cell_shape(&self) -> CellShape {
        CellShape::Simplex
    }

    /// The cell counts (n₀, n₁, …, nₙ).
    fn cell_counts(&self) -> Vec<usize> {
        (0..=self.dim()).map(|k| self.num_cells(k)).collect()
    }

    /// The coboundary dₖ = ∂ₖ₊₁ᵀ : Cᵏ → Cᵏ⁺¹ for 0 ≤ k < dim, as a matrix with one column per
    /// k-cell.
    ///
    /// # Errors
    /// [`ComplexError::DegreeOutOfRange`] for k ≥ dim.
    fn coboundary(&self, k: usize) -> Result<Incidence, ComplexError> {
        Ok(self.boundary(k + 1)?.transpose())
    }

    /// The Euler characteristic χ = Σₖ (−1)ᵏ nₖ.
    fn euler_characteristic(&self) -> i64 {
        (0..=self.dim())
            .map(|k| {
                let n = self.num_cells(k) as i64;
                if k % 2 == 0 { n } else { -n }
            })
            .sum()
    }

    /// Connected components, from the edges (∂₁); an isolated vertex is its own component.
    fn connected_components(&self) -> Components {
        let nv = self.num_cells(0);
        let mut uf = UnionFind::<usize>::new(nv);
        if let Ok(d1) = self.boundary(1) {
            for e in 0..d1.ncols() {
                let mut it = d1.column(e);
                if let Some((a, _)) = it.next() {
                    for (b, _) in it {
                        uf.union(a, b);
                    }
                }
            }
        }
        let mut label = vec![u32::MAX; nv];
        let mut count = 0u32;
        let mut root_label = vec![u32::MAX; nv];
        for v in 0..nv {
            let r = uf.find_mut(v);
            if root_label[r] == u32::MAX {
                root_label[r] = count;
                count += 1;
            }
            label[v] = root_label[r];
        }
        Components {
            count: count as usize,
            vertex_component: label,
        }
    }

    /// The number of cofaces of every k-cell (the row counts of ∂ₖ₊₁; all zero for k = dim).
    fn coface_counts(&self, k: usize) -> Vec<u32> {
        match self.boundary(k + 1) {
            Ok(b) => b.row_counts(),
            Err(_) => vec![0; self.num_cells(k)],
        }
    }

    /// The (n−1)-cells of the relative boundary: those with exactly one coface.
    fn boundary_facets(&self) -> Vec<usize> {
        let n = self.dim();
        if n == 0 {
            return Vec::new();
        }
        self.coface_counts(n - 1)
            .iter()
            .enumerate()
            .filter(|&(_, &c)| c == 1)
            .map(|(i, _)| i)
            .collect()
    }

    /// Orientability of the top cells, from incidence alone.
    ///
    /// Two n-cells sharing an (n−1)-cell f (with exactly these two cofaces) are coherently
    /// oriented when their signs on f are opposite. A breadth-first search over this adjacency
    /// tries to flip top cells into a coherent orientation; it fails exactly on
    /// non-orientable components. See [`Orientation`] for what is reported.
    fn orientation(&self) -> Orientation {
        let n = self.dim();
        let nt = self.num_cells(n);
        let mut o = Orientation {
            flips: vec![1; nt],
            component: vec![u32::MAX; nt],
            non_orientable_components: Vec::new(),
            num_components: 0,
            inconsistent_facet: None,
            branching_facet: None,
        };
        if n == 0 {
            o.component = (0..nt as u32).collect();
            o.num_components = nt;
            return o;
        }
        let Ok(bd) = self.boundary(n) else {
            return o;
        };
        let cob = bd.transpose(); // column f: the cofaces of facet f with signs
        for f in 0..cob.ncols() {
            if cob.column(f).len() > 2 && o.branching_facet.is_none() {
                o.branching_facet = Some(f);
            }
        }
        let mut queue = std::collections::VecDeque::new();
        let mut comp = 0u32;
        for start in 0..nt {
            if o.component[start] != u32::MAX {
                continue;
            }
            let mut orientable = true;
            let mut inconsistent = None;
            o.component[start] = comp;
            queue.push_back(start);
            while let Some(c) = queue.pop_front() {
                for (f, s) in bd.column(c) {
                    let cof = cob.column(f);
                    if cof.len() != 2 {
                        continue;
                    }
                    for (d, t) in cof {
                        if d == c {
                            continue;
                        }
                        // want flips[c]*s + flips[d]*t == 0
                        let want = -o.flips[c] * s * t;
                        if o.component[d] == u32::MAX {
                            o.component[d] = comp;
                            o.flips[d] = want;
                            queue.push_back(d);
                        } else if o.flips[d] != want {
                            orientable = false;
                        }
                        if s * t > 0 && inconsistent.is_none() {
                            inconsistent = Some(f);
                        }
                    }
                }
            }
            if orientable {
                if o.inconsistent_facet.is_none() {
                    o.inconsistent_facet = inconsistent;
                }
            } else {
                o.non_orientable_components.push(comp);
            }
            comp += 1;
        }
        o.num_components = comp as usize;
        o
    }

    /// The boundary of a 2-complex as closed loops of edges, each in order.
    ///
    /// On an oriented component the loops run with the surface on their left (the orientation
    /// induced by ∂ from the coherent orientation found by [`orientation`](Self::orientation));
    /// on a non-orientable one they follow vertex adjacency from their lowest edge. Where the
    /// boundary is not a 1-manifold (a vertex with more than two boundary edges) the loops are
    /// one edge-disjoint decomposition of it, not a unique one. Empty for other dimensions.
    fn boundary_loops(&self) -> Vec<BoundaryLoop> {
        if self.dim() != 2 {
            return Vec::new();
        }
        let (Ok(d1), Ok(d2)) = (self.boundary(1), self.boundary(2)) else {
            return Vec::new();
        };
        let orient = self.orientation();
        let cob = d2.transpose();
        let nv = self.num_cells(0);
        // oriented boundary edges: (tail, head)
        let mut tail_head: Vec<(usize, u32, u32)> = Vec::new();
        for e in 0..cob.ncols() {
            let mut cof = cob.column(e);
            if cof.len() != 1 {
                continue;
            }
            let Some((c, s)) = cof.next() else { continue };
            let mut ends = d1.column(e);
            let (Some((a, sa)), Some((b, _))) = (ends.next(), ends.next()) else {
                continue;
            };
            // stored edge goes from the −1 end to the +1 end
            let (t, h) = if sa < 0 { (a, b) } else { (b, a) };
            let induced = s * orient.flips[c];
            if induced > 0 {
                tail_head.push((e, t as u32, h as u32));
            } else {
                tail_head.push((e, h as u32, t as u32));
            }
        }
        // incidence lists of boundary edges per vertex
        let mut start = vec![0usize; nv + 1];
        for &(_, t, h) in &tail_head {
            start[t as usize + 1] += 1;
            start[h as usize + 1] += 1;
        }
        for i in 0..nv {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut adj = vec![0usize; start[nv]];
        for (idx, &(_, t, h)) in tail_head.iter().enumerate() {
            adj[fill[t as usize]] = idx;
            fill[t as usize] += 1;
            adj[fill[h as usize]] = idx;
            fill[h as usize] += 1;
        }
        let mut used = vec![false; tail_head.len()];
        let mut loops = Vec::new();
        for first in 0..tail_head.len() {
            if used[first] {
                continue;
            }
            let (e0, t0, h0) = tail_head[first];
            let oriented = !orient
                .non_orientable_components
                .contains(&self_component(&orient, &cob, e0));
            used[first] = true;
            let mut lp = BoundaryLoop {
                vertices: vec![t0],
                edges: vec![e0],
            };
            let mut v = h0;
            while v != t0 {
                let cand = adj[start[v as usize]..start[v as usize + 1]]
                    .iter()
                    .copied()
                    .filter(|&i| !used[i])
                    .find(|&i| !oriented || tail_head[i].1 == v)
                    .or_else(|| {
                        adj[start[v as usize]..start[v as usize + 1]]
                            .iter()
                            .copied()
                            .find(|&i| !used[i])
                    });
                let Some(i) = cand else { break };
                used[i] = true;
                let (e, t, h) = tail_head[i];
                lp.vertices.push(v);
                lp.edges.push(e);
                v = if t == v { h } else { t };
            }
            loops.push(lp);
        }
        loops
    }
}

/// The component of the unique coface of boundary edge `e`.
fn self_component(o: &Orientation, cob: &Incidence, e: usize) -> u32 {
    cob.column(e)
        .next()
        .map(|(c, _)| o.component[c])
        .unwrap_or(u32::MAX)
}

/// The shape of the cells of a complex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellShape {
    /// Every k-cell is a k-simplex given by k+1 vertices.
    Simplex,
    /// Every k-cell is a k-cube (pixels, voxels, surfels).
    Cube,
    /// 2-cells are general polygons (at least one is not a triangle).
    Polygon,
}

/// Connected components of a complex.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Components {
    /// The number of components.
    pub count: usize,
    /// The component of every vertex, numbered 0.. in order of first vertex.
    pub vertex_component: Vec<u32>,
}

/// What [`CellComplex::orientation`] found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Orientation {
    /// Per top cell, ±1: multiplying each top cell's stored orientation by this gives a
    /// coherent orientation on every orientable component.
    pub flips: Vec<i8>,
    /// Per top cell, its component in the adjacency through facets with two cofaces.
    pub component: Vec<u32>,
    /// The number of such components.
    pub num_components: usize,
    /// The components that are not orientable.
    pub non_orientable_components: Vec<u32>,
    /// A facet on an orientable component whose two cofaces induce the same orientation on it
    /// (the stored orientations are inconsistent there), if any.
    pub inconsistent_facet: Option<usize>,
    /// A facet with more than two cofaces (the complex is not a pseudomanifold), if any.
    pub branching_facet: Option<usize>,
}

impl Orientation {
    /// True when every component can be coherently oriented.
    pub fn is_orientable(&self) -> bool {
        self.non_orientable_components.is_empty()
    }

    /// True when the stored orientations already are coherent on every orientable component.
    pub fn is_consistent(&self) -> bool {
        self.inconsistent_facet.is_none()
    }
}

/// A closed loop of boundary edges.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BoundaryLoop {
    /// The vertices in order; `vertices[i]` is the tail of `edges[i]` as traversed.
    pub vertices: Vec<u32>,
    /// The boundary edges in order.
    pub edges: Vec<usize>,
}

/// Checks ∂ₖ₋₁∘∂ₖ = 0 for every k, exactly. Returns the first degree where it fails.
pub fn check_boundary_of_boundary<C: CellComplex + ?Sized>(c: &C) -> Result<(), usize> {
    for k in 2..=c.dim() {
        let (Ok(a), Ok(b)) = (c.boundary(k - 1), c.boundary(k)) else {
            return Err(k);
        };
        if !a.product(b).is_empty() {
            return Err(k);
        }
    }
    Ok(())
}

impl<T: CellComplex + ?Sized> CellComplex for &T {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn num_cells(&self, k: usize) -> usize {
        (**self).num_cells(k)
    }
    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        (**self).boundary(k)
    }
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        (**self).cell_vertices(k, i)
    }
    fn cell_shape(&self) -> CellShape {
        (**self).cell_shape()
    }
}
