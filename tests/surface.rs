//! Surface connectivity: agreement with the general simplicial complex, errors that name
//! the offending element, one-rings and boundary loops in order.

use stokes_complex::{
    CellComplex, ComplexError, Embedding, FaceList, PolygonComplex, SimplicialComplex, SurfaceMesh,
    generators,
};

fn tris_of(m: &SurfaceMesh) -> Vec<[u32; 3]> {
    m.triangles().expect("triangle mesh")
}

#[test]
fn surface_mesh_agrees_with_simplicial_complex() {
    let meshes = [
        generators::torus(1.0, 0.3, 9, 7).unwrap(),
        generators::icosphere(2).unwrap(),
        generators::klein_bottle(8, 6).unwrap(),
        generators::mobius_strip(12, 3).unwrap(),
        generators::disk(3, 8).unwrap(),
    ];
    for m in &meshes {
        let tris = tris_of(m);
        let s = SimplicialComplex::new(m.num_vertices(), &tris).unwrap();
        let p = PolygonComplex::new(m.num_vertices(), &FaceList::from_triangles(&tris)).unwrap();
        for k in 1..=2 {
            assert_eq!(m.boundary(k).unwrap(), s.boundary(k).unwrap(), "∂{k}");
            assert_eq!(m.boundary(k).unwrap(), p.boundary(k).unwrap(), "∂{k}");
        }
        assert_eq!(m.orientation().is_orientable(), m.is_orientable());
        assert_eq!(m.boundary_loops().len(), s.boundary_loops().len());
    }
}

#[test]
fn errors_name_the_offending_element() {
    // three faces on edge (0, 1)
    let e = SurfaceMesh::from_triangles(5, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]).unwrap_err();
    assert!(
        matches!(
            e,
            ComplexError::NonManifoldEdge {
                a: 0,
                b: 1,
                count: 3,
                ..
            }
        ),
        "{e}"
    );
    // two fans at vertex 0 (a bow tie)
    let e = SurfaceMesh::from_triangles(5, &[[0, 1, 2], [0, 3, 4]]).unwrap_err();
    assert!(
        matches!(e, ComplexError::NonManifoldVertex { vertex: 0, fans: 2 }),
        "{e}"
    );
    // a square whose second triangle is wound the wrong way
    let e = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [0, 3, 2]]).unwrap_err();
    assert!(
        matches!(
            e,
            ComplexError::InconsistentOrientation {
                a: 0,
                b: 2,
                f0: 0,
                f1: 1
            }
        ),
        "{e}"
    );
    // the same triangle twice, alone (it would glue into a "pillow") and inside a mesh
    let e = SurfaceMesh::from_triangles(3, &[[0, 1, 2], [0, 2, 1]]).unwrap_err();
    assert!(
        matches!(
            e,
            ComplexError::RepeatedCell {
                first: 0,
                second: 1
            }
        ),
        "{e}"
    );
    let e = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [0, 2, 3], [2, 1, 0]]).unwrap_err();
    assert!(
        matches!(
            e,
            ComplexError::RepeatedCell {
                first: 0,
                second: 2
            }
        ),
        "{e}"
    );
    let e = SurfaceMesh::from_triangles(3, &[[0, 1, 3]]).unwrap_err();
    assert!(
        matches!(
            e,
            ComplexError::IndexOutOfRange {
                cell: 0,
                vertex: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = SurfaceMesh::new(3, &FaceList::new()).unwrap_err();
    assert_eq!(e, ComplexError::Empty);
    let e = SurfaceMesh::new(3, &FaceList::from_polygons(&[vec![0u32, 1]])).unwrap_err();
    assert!(
        matches!(
            e,
            ComplexError::BadCellSize {
                cell: 0,
                len: 2,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn unreferenced_vertices_are_kept_and_reported() {
    let m = SurfaceMesh::from_triangles(5, &[[0, 1, 2], [0, 2, 3]]).unwrap();
    assert_eq!(m.unreferenced_vertices(), vec![4]);
    assert_eq!(m.num_vertices(), 5);
    assert_eq!(m.connected_components().count, 2);
}

#[test]
fn one_rings_are_counter_clockwise() {
    let g = generators::grid(4, 4, 1.0, 1.0).unwrap();
    for v in 0..g.num_vertices() {
        let ring = g.one_ring(v);
        let faces = g.vertex_faces(v);
        let p = g.vertex_position(v);
        let angles: Vec<f64> = ring
            .iter()
            .map(|&w| {
                let q = g.vertex_position(w as usize);
                (q[1] - p[1]).atan2(q[0] - p[0])
            })
            .collect();
        // consecutive neighbours turn left by less than π
        let closed = !g.is_boundary_vertex(v);
        let n = ring.len();
        let pairs = if closed { n } else { n - 1 };
        assert_eq!(faces.len(), pairs, "vertex {v}");
        for i in 0..pairs {
            let mut d = angles[(i + 1) % n] - angles[i];
            while d <= -std::f64::consts::PI {
                d += 2.0 * std::f64::consts::PI;
            }
            while d > std::f64::consts::PI {
                d -= 2.0 * std::f64::consts::PI;
            }
            assert!(d > 0.0, "vertex {v}: ring {ring:?} not counter-clockwise");
        }
    }
}

#[test]
fn boundary_loops_keep_the_surface_on_their_left() {
    let a = generators::annulus(0.5, 1.0, 3, 16).unwrap();
    let loops = a.boundary_loops();
    assert_eq!(loops.len(), 2);
    let mut signed: Vec<f64> = loops
        .iter()
        .map(|l| {
            let p: Vec<[f64; 3]> = l
                .vertices
                .iter()
                .map(|&v| a.vertex_position(v as usize))
                .collect();
            (0..p.len())
                .map(|i| {
                    let (s, t) = (p[i], p[(i + 1) % p.len()]);
                    0.5 * (s[0] * t[1] - t[0] * s[1])
                })
                .sum()
        })
        .collect();
    signed.sort_by(f64::total_cmp);
    // inner loop clockwise (−π r²), outer counter-clockwise (+π R²), approximately
    assert!(signed[0] < -0.7 && signed[0] > -0.8, "{signed:?}");
    assert!(signed[1] > 3.0 && signed[1] < 3.15, "{signed:?}");
    // consecutive loop edges share their vertices
    for l in &loops {
        for (i, &e) in l.edges.iter().enumerate() {
            let ev = a.cell_vertices(1, e);
            let (t, h) = (l.vertices[i], l.vertices[(i + 1) % l.vertices.len()]);
            assert!(ev.contains(&t) && ev.contains(&h));
        }
    }
}

#[test]
fn non_orientable_surfaces_are_surfaces() {
    let k = generators::klein_bottle(8, 6).unwrap();
    assert!(!k.is_orientable());
    assert_eq!(k.euler_characteristic(), 0);
    let m = generators::mobius_strip(12, 3).unwrap();
    assert!(!m.is_orientable());
    let loops = m.boundary_loops();
    assert_eq!(loops.len(), 1);
    let nb = (0..m.num_edges())
        .filter(|&e| m.is_boundary_edge(e))
        .count();
    assert_eq!(loops[0].edges.len(), nb);
    // one-rings of boundary vertices of the Möbius strip cover every face at the vertex
    for v in 0..m.num_vertices() {
        let mut fs = m.vertex_faces(v);
        fs.sort();
        let mut want: Vec<usize> = (0..m.num_faces())
            .filter(|&f| m.face_vertices(f).contains(&(v as u32)))
            .collect();
        want.sort();
        assert_eq!(fs, want, "vertex {v}");
    }
}
