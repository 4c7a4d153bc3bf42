//! Whether a tetrahedral mesh is a 3-manifold with boundary, from the links of its simplices.
//!
//! The link of a simplex σ is the set of simplices τ disjoint from σ with σ ∪ τ a simplex. In
//! a 3-manifold with boundary the link of a triangle is one or two points, that of an edge a
//! circle or an arc, that of a vertex a 2-sphere or a 2-disk. When every triangle is in one or
//! two tetrahedra, every edge link is connected and no simplex lies outside the tetrahedra, the
//! link of each vertex is a surface, and it is a sphere exactly when it is connected, closed
//! and of Euler characteristic 2, a disk when connected, with boundary, of characteristic 1.

use crate::{CellComplex, ComplexError, SimplicialComplex};
use petgraph::unionfind::UnionFind;
use std::fmt;

/// A place where a 3-dimensional [`SimplicialComplex`] is not a 3-manifold with boundary.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum LinkDefect {
    /// A triangle in no tetrahedron, or an edge in no triangle: the complex is not purely
    /// 3-dimensional there.
    Dangling {
        /// The simplex's vertices, ascending (three for a triangle, two for an edge).
        vertices: Vec<u32>,
    },
    /// A triangle in more than two tetrahedra: its link is more than two points.
    Triangle {
        /// Its vertices, ascending.
        vertices: [u32; 3],
        /// The number of tetrahedra containing it.
        tetrahedra: usize,
    },
    /// An edge whose link (the edges opposite it in its tetrahedra, joined at the vertices
    /// opposite it in its triangles) has several components, so is not one circle or arc.
    Edge {
        /// The lower endpoint.
        a: u32,
        /// The higher endpoint.
        b: u32,
        /// The number of components of its link.
        components: usize,
    },
    /// A vertex on none of the defects above whose link (the triangles opposite it in its
    /// tetrahedra) is not a 2-sphere or a 2-disk.
    Vertex {
        /// The vertex.
        vertex: u32,
        /// The number of components of its link.
        components: usize,
        /// The Euler characteristic of its link (edges − triangles + tetrahedra at the vertex).
        euler_characteristic: i64,
        /// Whether its link has boundary (a triangle at the vertex is in one tetrahedron).
        boundary: bool,
    },
}

impl fmt::Display for LinkDefect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinkDefect::Dangling { vertices } if vertices.len() == 3 => write!(
                f,
                "triangle ({}, {}, {}) is in no tetrahedron",
                vertices[0], vertices[1], vertices[2]
            ),
            LinkDefect::Dangling { vertices } => {
                write!(f, "simplex {vertices:?} is in no tetrahedron")
            }
            LinkDefect::Triangle {
                vertices: [a, b, c],
                tetrahedra,
            } => write!(
                f,
                "non-manifold triangle ({a}, {b}, {c}): it is in {tetrahedra} tetrahedra"
            ),
            LinkDefect::Edge { a, b, components } => write!(
                f,
                "non-manifold edge ({a}, {b}): its link has {components} components \
                 (not one circle or arc)"
            ),
            LinkDefect::Vertex {
                vertex,
                components,
                euler_characteristic,
                boundary,
            } => {
                if *components > 1 {
                    write!(
                        f,
                        "non-manifold vertex {vertex}: link of vertex {vertex} has {components} \
                         components"
                    )
                } else {
                    write!(
                        f,
                        "non-manifold vertex {vertex}: its link is a surface {} boundary with \
                         χ = {euler_characteristic}, not a sphere or a disk",
                        if *boundary { "with" } else { "without" }
                    )
                }
            }
        }
    }
}

impl SimplicialComplex {
    /// Where this 3-dimensional complex fails to be a 3-manifold with boundary: empty exactly
    /// when it is one (orientation aside).
    ///
    /// Listed in this order: dangling triangles and triangles in more than two tetrahedra (by
    /// triangle index), dangling edges and edges with disconnected links (by edge index), then
    /// the vertices on none of those whose links are not spheres or disks (by vertex index;
    /// the vertices of a defective triangle or edge are non-manifold points too, and are not
    /// listed again). Vertices in no edge (unreferenced ones) are ignored. Runs in time linear
    /// in the number of simplices.
    ///
    /// ```
    /// use stokes_complex::{LinkDefect, SimplicialComplex};
    /// // two tetrahedra sharing only vertex 0
    /// let s = SimplicialComplex::new(7, [[0u32, 1, 2, 3], [0, 4, 5, 6]]).unwrap();
    /// let d = s.link_defects().unwrap();
    /// assert!(matches!(d[..], [LinkDefect::Vertex { vertex: 0, components: 2, .. }]));
    /// ```
    ///
    /// # Errors
    /// [`ComplexError::DegreeOutOfRange`] (k = 3) for a complex of dimension below 3.
    pub fn link_defects(&self) -> Result<Vec<LinkDefect>, ComplexError> {
        let d1 = self.boundary(1)?;
        let d2 = self.boundary(2)?;
        let d3 = self
            .boundary(3)
            .map_err(|_| ComplexError::DegreeOutOfRange {
                k: 3,
                dim: self.dim(),
            })?;
        let nv = self.num_cells(0);
        let ne = self.num_cells(1);
        let nt = self.num_cells(2);
        let tets_at_triangle = d3.row_counts();
        let triangles_at_edge = d2.row_counts();
        let edges_at_vertex = d1.row_counts();
        let mut out = Vec::new();
        let mut explained = vec![false; nv];
        let mut explain = |vs: &[u32]| vs.iter().for_each(|&v| explained[v as usize] = true);

        for t in 0..nt {
            let vs = self.cell_vertices(2, t);
            match tets_at_triangle[t] {
                0 => out.push(LinkDefect::Dangling {
                    vertices: vs.clone(),
                }),
                1 | 2 => continue,
                n => out.push(LinkDefect::Triangle {
                    vertices: [vs[0], vs[1], vs[2]],
                    tetrahedra: n as usize,
                }),
            }
            explain(&vs);
        }

        // Edge links. A node is an entry (triangle t, its edge e) of ∂₂: a vertex of the link
        // of e. Each tetrahedron at e joins the two of its triangles that contain e.
        let edge_node = |t: usize, e: usize| {
            let base = d2.col_ptr()[t];
            base + d2
                .column(t)
                .position(|(r, _)| r == e)
                .expect("the edge is a face of the triangle")
        };
        let mut uf = UnionFind::<usize>::new(d2.nnz());
        for k in 0..d3.ncols() {
            let tris: Vec<usize> = d3.column(k).map(|(t, _)| t).collect();
            for i in 0..tris.len() {
                for j in i + 1..tris.len() {
                    let common = d2
                        .column(tris[i])
                        .find(|&(e, _)| d2.column(tris[j]).any(|(f, _)| f == e));
                    if let Some((e, _)) = common {
                        uf.union(edge_node(tris[i], e), edge_node(tris[j], e));
                    }
                }
            }
        }
        let mut edge_components = vec![0usize; ne];
        for n in 0..d2.nnz() {
            if uf.find_mut(n) == n {
                edge_components[d2.row_indices()[n] as usize] += 1;
            }
        }
        for e in 0..ne {
            let vs = self.cell_vertices(1, e);
            if triangles_at_edge[e] == 0 {
                out.push(LinkDefect::Dangling {
                    vertices: vs.clone(),
                });
            } else if edge_components[e] > 1 {
                out.push(LinkDefect::Edge {
                    a: vs[0],
                    b: vs[1],
                    components: edge_components[e],
                });
            } else {
                continue;
            }
            explain(&vs);
        }

        // Vertex links. A node is an entry (edge e, its endpoint v) of ∂₁: a vertex of the link
        // of v. Each triangle at v joins its two edges at v.
        let vertex_node = |e: usize, v: usize| {
            d1.col_ptr()[e]
                + d1.column(e)
                    .position(|(r, _)| r == v)
                    .expect("the vertex is an endpoint of the edge")
        };
        let mut uf = UnionFind::<usize>::new(d1.nnz());
        let mut triangles_at_vertex = vec![0i64; nv];
        let mut boundary = vec![false; nv];
        for t in 0..nt {
            let edges: Vec<usize> = d2.column(t).map(|(e, _)| e).collect();
            for i in 0..edges.len() {
                for j in i + 1..edges.len() {
                    let common = d1
                        .column(edges[i])
                        .find(|&(v, _)| d1.column(edges[j]).any(|(w, _)| w == v));
                    if let Some((v, _)) = common {
                        uf.union(vertex_node(edges[i], v), vertex_node(edges[j], v));
                    }
                }
            }
            for &v in &self.simplices(2)[3 * t..3 * t + 3] {
                triangles_at_vertex[v as usize] += 1;
                boundary[v as usize] |= tets_at_triangle[t] == 1;
            }
        }
        let mut tets_at_vertex = vec![0i64; nv];
        for &v in self.simplices(3) {
            tets_at_vertex[v as usize] += 1;
        }
        let mut vertex_components = vec![0usize; nv];
        for n in 0..d1.nnz() {
            if uf.find_mut(n) == n {
                vertex_components[d1.row_indices()[n] as usize] += 1;
            }
        }
        for v in 0..nv {
            if explained[v] || edges_at_vertex[v] == 0 {
                continue;
            }
            let chi = edges_at_vertex[v] as i64 - triangles_at_vertex[v] + tets_at_vertex[v];
            let components = vertex_components[v];
            let want = if boundary[v] { 1 } else { 2 };
            if components != 1 || chi != want {
                out.push(LinkDefect::Vertex {
                    vertex: v as u32,
                    components,
                    euler_characteristic: chi,
                    boundary: boundary[v],
                });
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BinaryVolume, VoxelDefect, generators};
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    fn tets(n: usize, t: &[[u32; 4]]) -> Vec<LinkDefect> {
        SimplicialComplex::new(n, t)
            .unwrap()
            .link_defects()
            .unwrap()
    }

    /// The cone from vertex `apex` over a triangulated surface.
    fn cone(tris: &[[u32; 3]], apex: u32) -> Vec<[u32; 4]> {
        tris.iter().map(|t| [apex, t[0], t[1], t[2]]).collect()
    }

    fn triangles_of(s: &crate::SurfaceMesh) -> Vec<[u32; 3]> {
        s.triangles().unwrap()
    }

    #[test]
    fn solids_are_manifolds() {
        assert_eq!(tets(4, &[[0, 1, 2, 3]]), vec![]);
        // three tetrahedra around edge (0, 1): its link is a circle
        assert_eq!(tets(5, &[[0, 1, 2, 3], [0, 1, 3, 4], [0, 1, 4, 2]]), vec![]);
        let cube = generators::cube_tetrahedra(3, 1.0).unwrap();
        assert_eq!(cube.link_defects().unwrap(), vec![]);
        // the boundary of the 4-simplex: a closed 3-manifold, every vertex link a sphere
        let s3: Vec<[u32; 4]> = (0..5u32)
            .map(|skip| {
                let v: Vec<u32> = (0..5).filter(|&i| i != skip).collect();
                [v[0], v[1], v[2], v[3]]
            })
            .collect();
        assert_eq!(tets(5, &s3), vec![]);
    }

    #[test]
    fn contacts_at_a_vertex_or_an_edge() {
        assert_eq!(
            tets(7, &[[0, 1, 2, 3], [0, 4, 5, 6]]),
            vec![LinkDefect::Vertex {
                vertex: 0,
                components: 2,
                euler_characteristic: 2,
                boundary: true
            }]
        );
        assert_eq!(
            tets(6, &[[0, 1, 2, 3], [0, 1, 4, 5]]),
            vec![LinkDefect::Edge {
                a: 0,
                b: 1,
                components: 2
            }]
        );
        assert_eq!(
            tets(6, &[[0, 1, 2, 3], [0, 1, 2, 4], [0, 1, 2, 5]]),
            vec![LinkDefect::Triangle {
                vertices: [0, 1, 2],
                tetrahedra: 3
            }]
        );
        let d = tets(7, &[[0, 1, 2, 3], [0, 4, 5, 6]])[0].to_string();
        assert!(d.contains("link of vertex 0 has 2 components"), "{d}");
    }

    #[test]
    fn connected_vertex_links_of_the_wrong_surface() {
        // the cone over an annulus: the apex's link is connected, with boundary, χ = 0
        let annulus = [
            [0, 1, 4],
            [0, 4, 3],
            [1, 2, 5],
            [1, 5, 4],
            [2, 0, 3],
            [2, 3, 5],
        ];
        assert_eq!(
            tets(7, &cone(&annulus, 6)),
            vec![LinkDefect::Vertex {
                vertex: 6,
                components: 1,
                euler_characteristic: 0,
                boundary: true
            }]
        );
        // cones over a torus (χ 0) and a projective plane (χ 1), both closed
        for (surface, chi) in [
            (generators::torus(1.0, 0.4, 6, 5).unwrap(), 0),
            (generators::projective_plane(1).unwrap(), 1),
        ] {
            let n = surface.num_cells(0) as u32;
            let d = tets(n as usize + 1, &cone(&triangles_of(&surface), n));
            assert_eq!(
                d,
                vec![LinkDefect::Vertex {
                    vertex: n,
                    components: 1,
                    euler_characteristic: chi,
                    boundary: false
                }]
            );
        }
        // the cone over a sphere is a ball: fine
        let sphere = generators::icosphere(1).unwrap();
        let n = sphere.num_cells(0) as u32;
        assert_eq!(
            tets(n as usize + 1, &cone(&triangles_of(&sphere), n)),
            vec![]
        );
    }

    #[test]
    fn lower_simplices_outside_the_tetrahedra() {
        let s = SimplicialComplex::new(6, vec![vec![0u32, 1, 2, 3], vec![3, 4], vec![0, 1, 5]])
            .unwrap();
        let d = s.link_defects().unwrap();
        assert!(d.contains(&LinkDefect::Dangling {
            vertices: vec![0, 1, 5]
        }));
        assert!(d.contains(&LinkDefect::Dangling {
            vertices: vec![3, 4]
        }));
        let flat = SimplicialComplex::new(3, [[0u32, 1, 2]]).unwrap();
        assert!(matches!(
            flat.link_defects(),
            Err(ComplexError::DegreeOutOfRange { k: 3, dim: 2 })
        ));
    }

    /// The Freudenthal triangulation of the set voxels (six tetrahedra per voxel, along the
    /// monotone lattice paths from its lowest to its highest corner), on the lattice vertices
    /// numbered x fastest.
    fn freudenthal(vol: &BinaryVolume) -> (SimplicialComplex, [usize; 3]) {
        let s = vol.size();
        let m = [s[0] + 1, s[1] + 1, s[2] + 1];
        let id = |p: [usize; 3]| (p[0] + m[0] * (p[1] + m[1] * p[2])) as u32;
        let mut t = Vec::new();
        for z in 0..s[2] {
            for y in 0..s[1] {
                for x in 0..s[0] {
                    if !vol.get(x as i64, y as i64, z as i64) {
                        continue;
                    }
                    for perm in [
                        [0, 1, 2],
                        [0, 2, 1],
                        [1, 0, 2],
                        [1, 2, 0],
                        [2, 0, 1],
                        [2, 1, 0],
                    ] {
                        let mut p = [x, y, z];
                        let mut tet = [id(p); 4];
                        for (i, &a) in perm.iter().enumerate() {
                            p[a] += 1;
                            tet[i + 1] = id(p);
                        }
                        t.push(tet);
                    }
                }
            }
        }
        (SimplicialComplex::new(m[0] * m[1] * m[2], &t).unwrap(), m)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// The same space two ways: the link test on a triangulation of the closed voxels and
        /// the voxel test must find the same non-manifold edges and vertices.
        #[test]
        fn triangulated_voxel_sets_agree_with_the_voxel_test(
            size in (1..4usize, 1..4usize, 1..4usize),
            bits in any::<u64>(),
        ) {
            let size = [size.0, size.1, size.2];
            let mut i = 0;
            let vol = BinaryVolume::from_fn(size, |_, _, _| {
                i += 1;
                bits >> (i % 64) & 1 == 1
            })
            .unwrap();
            prop_assume!(vol.count() > 0);
            let (s, m) = freudenthal(&vol);
            let pos = |v: u32| {
                let v = v as usize;
                [v % m[0], v / m[0] % m[1], v / (m[0] * m[1])]
            };
            let mut simplicial_edges = BTreeSet::new();
            let mut simplicial_vertices = BTreeSet::new();
            for d in s.link_defects().unwrap() {
                match d {
                    LinkDefect::Edge { a, b, .. } => {
                        simplicial_edges.insert((pos(a), pos(b)));
                        simplicial_vertices.extend([pos(a), pos(b)]);
                    }
                    LinkDefect::Vertex { vertex, .. } => {
                        simplicial_vertices.insert(pos(vertex));
                    }
                    other => prop_assert!(false, "{other:?} in a triangulated voxel set"),
                }
            }
            let mut voxel_edges = BTreeSet::new();
            let mut voxel_vertices = BTreeSet::new();
            for d in vol.manifold_defects() {
                match d {
                    VoxelDefect::Edge { start, axis } => {
                        let mut end = start;
                        end[axis as usize] += 1;
                        voxel_edges.insert((start, end));
                        voxel_vertices.extend([start, end]);
                    }
                    VoxelDefect::Vertex { vertex, .. } => {
                        voxel_vertices.insert(vertex);
                    }
                }
            }
            prop_assert_eq!(simplicial_edges, voxel_edges);
            prop_assert_eq!(simplicial_vertices, voxel_vertices);
        }
    }
}
