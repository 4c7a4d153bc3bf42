//! Unit tests of the correspondence on the smallest case: one flipped rhombus.

use super::*;

/// A rhombus with vertices (±√3, 0), (0, ±1) split along its long diagonal 0–1.
fn rhombus() -> (Embedded<SurfaceMesh>, IntrinsicTriangulation) {
    let s = 3f64.sqrt();
    let pts = vec![
        [-s, 0.0, 0.0],
        [s, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
    ];
    let mesh = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [1, 0, 3]]).unwrap();
    let mesh = Embedded::new(mesh, pts).unwrap();
    let mut t = IntrinsicTriangulation::from_embedded(&mesh).unwrap();
    assert_eq!(t.flip_to_delaunay().unwrap(), 1);
    (mesh, t)
}

#[test]
fn the_flipped_diagonal_crosses_the_old_one_at_the_centre() {
    let (mesh, t) = rhombus();
    let e = t.edge_vertices().iter().position(|&v| v == [2, 3]).unwrap();
    let tr = t.trace_edge(e).unwrap();
    assert!(!tr.shared);
    assert_eq!(tr.crossings.len(), 1);
    let c = tr.crossings[0];
    assert!(
        (c.t - 0.5).abs() < 1e-14 && (c.s - 1.0).abs() < 1e-14,
        "{c:?}"
    );
    // the crossed input edge is the old diagonal 0–1
    let m = mesh.complex();
    let x = c.input_halfedge as usize;
    assert_eq!(m.edge_vertices(m.edge(x)), [0, 1]);
    let sub = t.common_subdivision().unwrap();
    assert_eq!(sub.num_faces(), 4);
    assert_eq!(sub.num_vertices(), 5);
    for i in 0..4 {
        // four right triangles of legs √3 and 1
        assert!((sub.area(i) - 0.5 * 3f64.sqrt()).abs() < 1e-14);
        assert_eq!(sub.face_vertices(i).len(), 3);
    }
}

#[test]
fn mollifying_after_flips_is_refused() {
    let (_, mut t) = rhombus();
    assert!(matches!(t.mollify(1.0), Err(DecError::Unsupported { .. })));
    // a margin that holds already changes nothing and is fine
    assert_eq!(t.mollify(0.0).unwrap(), 0.0);
}

#[test]
fn signposts_of_the_flipped_diagonal_point_up_and_down() {
    let (_, t) = rhombus();
    let sp = t.signposts().unwrap();
    let cones = t.cone_angles().unwrap();
    // the boundary vertices 2 (top) and 3 (bottom) have cone angle 120°
    let third = 2.0 * std::f64::consts::PI / 3.0;
    assert!((cones[2] - third).abs() < 1e-14 && (cones[3] - third).abs() < 1e-14);
    // the new diagonal leaves each of them through the middle of its corner
    for h in 0..6 {
        let f = h / 3;
        let (a, b) = (t.triangles()[f][h % 3], t.triangles()[f][(h % 3 + 1) % 3]);
        if [a.min(b), a.max(b)] == [2, 3] {
            assert!(
                (sp[h] - third / 2.0).abs() < 1e-14,
                "half-edge {h}: {}",
                sp[h]
            );
        }
    }
}

#[test]
fn a_flip_with_a_given_length_rewires_like_a_delaunay_flip_and_ends_the_correspondence() {
    let (_, flipped) = rhombus();
    let s = 3f64.sqrt();
    let pts = vec![
        [-s, 0.0, 0.0],
        [s, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
    ];
    let mesh = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [1, 0, 3]]).unwrap();
    let mesh = Embedded::new(mesh, pts).unwrap();
    let mut t = IntrinsicTriangulation::from_embedded(&mesh).unwrap();
    let e = t.edge_vertices().iter().position(|&v| v == [0, 1]).unwrap();
    // Ptolemy's length of the other diagonal, (ℓ₀₂ℓ₁₃ + ℓ₀₃ℓ₁₂)/ℓ₀₁ = (4 + 4)/(2√3): the
    // rhombus is not cyclic, so it differs from the Euclidean 2
    let ptolemy = 8.0 / (2.0 * s);
    let outer = t.flip_with_length(e, ptolemy).unwrap();
    assert_eq!(outer.len(), 4);
    assert_eq!(t.triangles(), flipped.triangles());
    assert_eq!(t.edge_vertices(), flipped.edge_vertices());
    assert_eq!(t.lengths()[e], ptolemy);
    assert_eq!(t.num_flips(), 1);
    assert!(matches!(t.trace_edge(e), Err(DecError::Unsupported { .. })));
    // ∂∂ = 0 on the rebuilt incidence, and a boundary edge is not flipped
    let d1 = t.boundary(1).unwrap().to_dense();
    let d2 = t.boundary(2).unwrap().to_dense();
    for v in 0..4 {
        for f in 0..2 {
            let s: i64 = (0..5).map(|k| d1[v][k] as i64 * d2[k][f] as i64).sum();
            assert_eq!(s, 0);
        }
    }
    let b = (0..5).find(|&k| k != e).unwrap();
    assert_eq!(t.flip_with_length(b, 1.0), None);
}
