//! Whether a polygon complex is a surface (a 2-manifold with boundary), orientation aside.
//!
//! The link of an edge is the set of faces containing it, that of a vertex the graph of its
//! edges joined by its face corners. A polygon complex is a surface exactly when every edge is
//! in one or two faces and, at every vertex, the corners glued across those edges form one
//! fan: a path (a half-disk, at the boundary) or a cycle (a disk). How each face's vertex loop
//! runs plays no part; a surface whose faces are inconsistently oriented is still a surface.

use crate::{CellComplex, PolygonComplex};
use petgraph::unionfind::UnionFind;
use std::fmt;

/// A place where a [`PolygonComplex`] is not a 2-manifold with boundary.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SurfaceDefect {
    /// An edge in more than two faces.
    Edge {
        /// The lower endpoint.
        a: u32,
        /// The higher endpoint.
        b: u32,
        /// The number of faces containing it.
        faces: usize,
    },
    /// A vertex on no such edge whose faces form several fans, which meet only at it (a
    /// bow-tie).
    Vertex {
        /// The vertex.
        vertex: u32,
        /// The number of fans.
        fans: usize,
    },
}

impl fmt::Display for SurfaceDefect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SurfaceDefect::Edge { a, b, faces } => {
                write!(f, "non-manifold edge ({a}, {b}): it is in {faces} faces")
            }
            SurfaceDefect::Vertex { vertex, fans } => write!(
                f,
                "non-manifold vertex {vertex}: its faces form {fans} fans that meet only there"
            ),
        }
    }
}

impl PolygonComplex {
    /// Where the complex fails to be a 2-manifold with boundary, whatever the orientation of
    /// its faces: empty exactly when it is one.
    ///
    /// Listed in this order: the edges in more than two faces (by edge index, as
    /// [`edges`](Self::edges)), then the vertices on none of them whose faces form more than one
    /// fan (by vertex index; the endpoints of a branching edge are non-manifold points too,
    /// and are not listed again). Unreferenced vertices are ignored. Runs in time linear in the
    /// number of face corners.
    ///
    /// ```
    /// use stokes_complex::{FaceList, PolygonComplex, SurfaceDefect};
    /// // a bow-tie: two triangles sharing only vertex 0
    /// let c = PolygonComplex::new(5, &FaceList::from_triangles(&[[0, 1, 2], [0, 3, 4]])).unwrap();
    /// assert_eq!(c.manifold_defects(), vec![SurfaceDefect::Vertex { vertex: 0, fans: 2 }]);
    /// // two triangles traversing their common edge the same way: still a surface
    /// let c = PolygonComplex::new(4, &FaceList::from_triangles(&[[0, 1, 2], [0, 3, 2]])).unwrap();
    /// assert!(c.manifold_defects().is_empty());
    /// ```
    pub fn manifold_defects(&self) -> Vec<SurfaceDefect> {
        let faces = self.faces();
        let corners = faces.indices(); // corner h is at vertex corners[h]
        let offsets = faces.offsets();
        let nv = self.num_cells(0);
        let ne = self.num_cells(1);
        // half-edge h runs from corner h to the next corner of its face; ∂₂ stores, column by
        // column, the edge of every half-edge in this same order
        let d2 = self.boundary(2).expect("a polygon complex has ∂₂");
        let edge_of = d2.row_indices();
        let mut next = vec![0usize; corners.len()];
        for f in 0..faces.len() {
            for h in offsets[f]..offsets[f + 1] {
                next[h] = if h + 1 < offsets[f + 1] {
                    h + 1
                } else {
                    offsets[f]
                };
            }
        }
        let mut count = vec![0usize; ne];
        let mut first = vec![usize::MAX; ne];
        let mut uf = UnionFind::<usize>::new(corners.len());
        for h in 0..corners.len() {
            let e = edge_of[h] as usize;
            count[e] += 1;
            if count[e] == 1 {
                first[e] = h;
            } else if count[e] == 2 {
                // glue the corners of the two faces at each endpoint of the edge
                let g = first[e];
                if corners[g] == corners[h] {
                    uf.union(g, h);
                    uf.union(next[g], next[h]);
                } else {
                    uf.union(g, next[h]);
                    uf.union(next[g], h);
                }
            }
        }
        let mut out = Vec::new();
        let mut on_branching_edge = vec![false; nv];
        for (e, &[a, b]) in self.edges().iter().enumerate() {
            if count[e] > 2 {
                out.push(SurfaceDefect::Edge {
                    a,
                    b,
                    faces: count[e],
                });
                on_branching_edge[a as usize] = true;
                on_branching_edge[b as usize] = true;
            }
        }
        let mut fans = vec![0usize; nv];
        for h in 0..corners.len() {
            if uf.find_mut(h) == h {
                fans[corners[h] as usize] += 1;
            }
        }
        for v in 0..nv {
            if fans[v] > 1 && !on_branching_edge[v] {
                out.push(SurfaceDefect::Vertex {
                    vertex: v as u32,
                    fans: fans[v],
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ComplexError, FaceList, SurfaceMesh, generators};
    use proptest::prelude::*;

    fn defects(n: usize, tris: &[[u32; 3]]) -> Vec<SurfaceDefect> {
        PolygonComplex::new(n, &FaceList::from_triangles(tris))
            .unwrap()
            .manifold_defects()
    }

    #[test]
    fn surfaces_whatever_their_orientation() {
        for s in [
            generators::mobius_strip(8, 2).unwrap(),
            generators::klein_bottle(6, 4).unwrap(),
            generators::torus(1.0, 0.4, 6, 5).unwrap(),
        ] {
            let m = crate::io::MeshData::from_surface(&s);
            let c = PolygonComplex::new(m.positions.len(), &m.faces).unwrap();
            assert_eq!(c.manifold_defects(), vec![]);
        }
        // a square of two triangles with one flipped, and a quad strip with one flipped quad
        assert_eq!(defects(4, &[[0, 1, 2], [0, 3, 2]]), vec![]);
        let quads = FaceList::from_polygons(&[[0u32, 1, 4, 3], [2, 5, 4, 1]]);
        assert_eq!(
            PolygonComplex::new(6, &quads).unwrap().manifold_defects(),
            vec![]
        );
    }

    #[test]
    fn bow_ties_and_branching_edges() {
        assert_eq!(
            defects(5, &[[0, 1, 2], [0, 3, 4]]),
            vec![SurfaceDefect::Vertex { vertex: 0, fans: 2 }]
        );
        assert_eq!(
            defects(5, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]),
            vec![SurfaceDefect::Edge {
                a: 0,
                b: 1,
                faces: 3
            }]
        );
        // two closed fans at one vertex: two cones over triangles, pinched at their apex
        let d = defects(
            7,
            &[
                [0, 1, 2],
                [0, 2, 3],
                [0, 3, 1],
                [0, 4, 5],
                [0, 5, 6],
                [0, 6, 4],
            ],
        );
        assert_eq!(d, vec![SurfaceDefect::Vertex { vertex: 0, fans: 2 }]);
        assert!(d[0].to_string().contains("non-manifold vertex 0"));
    }

    /// Up to 8 distinct triangles on 6 vertices, with a flip flag each.
    fn triangle_sets() -> impl Strategy<Value = Vec<([u32; 3], bool)>> {
        proptest::collection::btree_set(
            proptest::sample::subsequence((0..6u32).collect::<Vec<_>>(), 3),
            1..9,
        )
        .prop_flat_map(|set| {
            let tris: Vec<[u32; 3]> = set.into_iter().map(|t| [t[0], t[1], t[2]]).collect();
            let n = tris.len();
            (Just(tris), proptest::collection::vec(any::<bool>(), n))
        })
        .prop_map(|(tris, flips)| tris.into_iter().zip(flips).collect())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]

        /// The half-edge surface constructor, an independent implementation, refuses exactly
        /// the complexes found here to be non-manifold, naming one of the same defects; and
        /// reversing faces changes nothing.
        #[test]
        fn agrees_with_the_surface_constructor_and_ignores_orientation(
            tris in triangle_sets(),
        ) {
            let plain: Vec<[u32; 3]> = tris.iter().map(|&(t, _)| t).collect();
            let flipped: Vec<[u32; 3]> = tris
                .iter()
                .map(|&(t, f)| if f { [t[0], t[2], t[1]] } else { t })
                .collect();
            let d = defects(6, &plain);
            prop_assert_eq!(&d, &defects(6, &flipped));
            for faces in [&plain, &flipped] {
                match SurfaceMesh::new(6, &FaceList::from_triangles(faces)) {
                    Ok(_) | Err(ComplexError::InconsistentOrientation { .. }) => {
                        prop_assert!(d.is_empty(), "{:?}", d)
                    }
                    Err(ComplexError::NonManifoldEdge { a, b, count, .. }) => {
                        prop_assert!(d.contains(&SurfaceDefect::Edge { a, b, faces: count }), "{:?}", d)
                    }
                    Err(ComplexError::NonManifoldVertex { vertex, fans }) => {
                        prop_assert!(d.iter().all(|x| !matches!(x, SurfaceDefect::Edge { .. })), "{:?}", d);
                        prop_assert!(d.contains(&SurfaceDefect::Vertex { vertex, fans }), "{:?}", d)
                    }
                    Err(e) => prop_assert!(false, "{e}"),
                }
            }
        }
    }
}
