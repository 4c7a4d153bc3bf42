//! The Levi-Civita connection: corner angles against the embedding, holonomy around vertices
//! (the angle defect), around disks (the enclosed defect), around generators of a flat torus
//! (zero), transport antisymmetry and the typed errors.

use std::f64::consts::{PI, TAU};
use stokes_complex::{Embedded, FaceList, SurfaceMesh, generators};
use stokes_fields::FieldsError;
use stokes_fields::connection::{Connection, wrap_angle};

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The unit disk lifted onto a bump, so that interior vertices carry curvature.
fn bumpy_disk(rings: usize, sectors: usize) -> Embedded<SurfaceMesh> {
    let d = generators::disk(rings, sectors).unwrap();
    let (mesh, mut pos) = d.into_parts();
    for p in &mut pos {
        let r2 = p[0] * p[0] + p[1] * p[1];
        p[2] = 0.6 * (-3.0 * r2).exp() + 0.1 * p[0] * p[1];
    }
    Embedded::new(mesh, pos).unwrap()
}

#[test]
fn corner_angles_match_the_embedding() {
    let m = bumpy_disk(4, 11);
    let conn = Connection::from_embedding(&m).unwrap();
    let pos = m.positions();
    for f in 0..m.num_faces() {
        let mut sum = 0.0;
        for h in m.face_halfedges(f) {
            let o = pos[m.origin(h) as usize];
            let a = pos[m.origin(m.next(h)) as usize];
            let b = pos[m.origin(m.prev(h)) as usize];
            let (u, w) = (sub(a, o), sub(b, o));
            let reference = (dot(u, w) / (dot(u, u) * dot(w, w)).sqrt()).acos();
            assert!((conn.corner_angle(h) - reference).abs() < 1e-12);
            sum += conn.corner_angle(h);
        }
        assert!((sum - PI).abs() < 1e-12);
    }
}

#[test]
fn holonomy_around_vertices_is_the_angle_defect() {
    for m in [
        generators::icosphere(2).unwrap(),
        generators::torus(2.0, 0.7, 14, 9).unwrap(),
        bumpy_disk(5, 13),
    ] {
        let conn = Connection::from_embedding(&m).unwrap();
        let mut interior = 0;
        for v in 0..m.num_vertices() {
            if m.is_boundary_vertex(v) {
                assert!(conn.vertex_holonomy(v).is_err());
                continue;
            }
            interior += 1;
            let k = conn.angle_defect(v);
            let hol = conn.vertex_holonomy(v).unwrap();
            assert!(
                wrap_angle(hol - k).abs() < 1e-11,
                "vertex {v}: holonomy {hol}, defect {k}"
            );
            // the same through the public path API, with the explicit face loop
            let faces: Vec<usize> = conn
                .vertex_loop(v)
                .unwrap()
                .iter()
                .map(|&(f, _)| f)
                .collect();
            assert!(wrap_angle(conn.loop_holonomy(&faces).unwrap() - k).abs() < 1e-11);
            // clockwise is the inverse
            let rev: Vec<usize> = faces.iter().rev().copied().collect();
            assert!(wrap_angle(conn.loop_holonomy(&rev).unwrap() + k).abs() < 1e-11);
        }
        assert!(interior > 0);
    }
    // a vertex of a curved sphere really has a nonzero defect: the test is not vacuous
    let s = generators::icosphere(1).unwrap();
    let c = Connection::from_embedding(&s).unwrap();
    assert!(c.angle_defect(0) > 0.05);
}

#[test]
fn holonomy_around_a_disk_is_the_enclosed_curvature() {
    let (rings, sectors) = (6, 10);
    let m = bumpy_disk(rings, sectors);
    let conn = Connection::from_embedding(&m).unwrap();
    // the band of faces between ring r and r + 1 (faces in disk() order) is a
    // counter-clockwise dual loop around the centre and rings 1..=r
    for r in 1..rings {
        let base = sectors + 2 * (r - 1) * sectors;
        let band: Vec<usize> = (0..2 * sectors).map(|i| base + i).collect();
        let hol = conn.loop_holonomy(&band).unwrap();
        let mut enclosed = conn.angle_defect(0);
        for q in 1..=r {
            for k in 0..sectors {
                enclosed += conn.angle_defect(1 + (q - 1) * sectors + k);
            }
        }
        assert!(enclosed.abs() > 1e-3, "the bump must carry curvature");
        assert!(
            wrap_angle(hol - enclosed).abs() < 1e-10,
            "ring {r}: holonomy {hol}, enclosed curvature {enclosed}"
        );
    }
}

/// The UV torus's combinatorics with the metric of a flat rectangle (a flat torus).
fn flat_torus(m: usize, n: usize, a: f64, b: f64) -> (SurfaceMesh, Vec<f64>) {
    let t = generators::torus(2.0, 0.5, m, n).unwrap();
    let (mesh, _) = t.into_parts();
    let vid = |i: usize, j: usize| ((j % n) + n * (i % m)) as u32;
    let lengths = (0..mesh.num_edges())
        .map(|e| {
            let [p, q] = mesh.edge_vertices(e);
            let (pi, pj) = (p as usize / n, p as usize % n);
            let (qi, qj) = (q as usize / n, q as usize % n);
            let di = (qi + m - pi) % m;
            let dj = (qj + n - pj) % n;
            let (di, dj) = (di.min(m - di), dj.min(n - dj));
            let _ = vid;
            ((di as f64 * a).powi(2) + (dj as f64 * b).powi(2)).sqrt()
        })
        .collect();
    (mesh, lengths)
}

/// The dual loop around the minor circle at square row i and along the major circle at
/// square column j of the UV torus (faces 2(j + n i) and 2(j + n i) + 1).
fn torus_loops(m: usize, n: usize, i: usize, j: usize) -> (Vec<usize>, Vec<usize>) {
    let minor = (0..n)
        .flat_map(|j| [2 * (j + n * i), 2 * (j + n * i) + 1])
        .collect();
    let major = (0..m)
        .flat_map(|i| [2 * (j + n * i) + 1, 2 * (j + n * i)])
        .collect();
    (minor, major)
}

#[test]
fn holonomy_around_generators_of_a_flat_torus_is_zero() {
    let (m, n) = (9, 7);
    let (mesh, l) = flat_torus(m, n, 0.3, 0.2);
    let conn = Connection::from_lengths(&mesh, &l).unwrap();
    for v in 0..mesh.num_vertices() {
        assert!(conn.angle_defect(v).abs() < 1e-12);
    }
    for (i, j) in [(0, 0), (3, 5), (8, 6)] {
        let (minor, major) = torus_loops(m, n, i, j);
        assert!(conn.loop_holonomy(&minor).unwrap().abs() < 1e-11);
        assert!(conn.loop_holonomy(&major).unwrap().abs() < 1e-11);
    }
    // the embedded (curved) torus: the minor loops enclose no curvature either way, but the
    // major loop on the outer equator does: not zero, the test discriminates
    let t = generators::torus(2.0, 0.5, m, n).unwrap();
    let curved = Connection::from_embedding(&t).unwrap();
    let (_, major) = torus_loops(m, n, 0, 0);
    assert!(curved.loop_holonomy(&major).unwrap().abs() > 1e-2);
}

#[test]
fn transport_is_antisymmetric_and_primal_transport_is_flat_on_a_plane() {
    let s = generators::icosphere(1).unwrap();
    let conn = Connection::from_embedding(&s).unwrap();
    for h in 0..s.num_halfedges() {
        let t = s.twin(h) as usize;
        let a = conn.transport_across(h).unwrap();
        let b = conn.transport_across(t).unwrap();
        assert!(wrap_angle(a + b).abs() < 1e-12);
        assert!(wrap_angle(conn.transport_along(h) + conn.transport_along(t)).abs() < 1e-12);
    }
    // a flat grid: around any interior triangle the vertex-to-vertex transport closes up
    let g = generators::grid(5, 4, 1.0, 0.8).unwrap();
    let cg = Connection::from_embedding(&g).unwrap();
    for f in 0..g.num_faces() {
        let vs: Vec<usize> = g.face_vertices(f).iter().map(|&v| v as usize).collect();
        if vs.iter().any(|&v| g.is_boundary_vertex(v)) {
            continue;
        }
        let hol = cg
            .transport_vertices(&[vs[0], vs[1], vs[2], vs[0]])
            .unwrap();
        assert!(wrap_angle(hol).abs() < 1e-12, "face {f}: {hol}");
    }
    // on the plane the face frames are the plane's: transport = difference of edge angles
    let pos = g.positions();
    for h in 0..g.num_halfedges() {
        if let Some(r) = cg.transport_across(h) {
            let ang = |h: usize| {
                let f = g.face(h);
                let h0 = g.face_halfedges(f).start;
                let d = sub(
                    pos[g.origin(g.next(h0)) as usize],
                    pos[g.origin(h0) as usize],
                );
                d[1].atan2(d[0])
            };
            // a fixed plane direction has angle φ − ang(f) in face f
            let expect = ang(h) - ang(g.twin(h) as usize);
            assert!(wrap_angle(r - expect).abs() < 1e-12);
        }
    }
    let _ = TAU;
}

#[test]
fn typed_errors() {
    // a quad
    let q = SurfaceMesh::new(4, &FaceList::from_polygons(&[vec![0, 1, 2, 3]])).unwrap();
    let err = Connection::from_lengths(&q, &[1.0; 4]).unwrap_err();
    assert!(matches!(
        err,
        FieldsError::FieldNotTriangle { face: 0, len: 4 }
    ));
    // lengths violating the triangle inequality
    let t = SurfaceMesh::from_triangles(3, &[[0, 1, 2]]).unwrap();
    let err = Connection::from_lengths(&t, &[1.0, 1.0, 3.0]).unwrap_err();
    assert!(matches!(
        err,
        FieldsError::FieldDegenerateFace { face: 0, .. }
    ));
    let err = Connection::from_lengths(&t, &[1.0, f64::NAN, 1.0]).unwrap_err();
    assert!(matches!(err, FieldsError::FieldInvalidParameter { .. }));
    let err = Connection::from_lengths(&t, &[1.0, 1.0]).unwrap_err();
    assert!(matches!(err, FieldsError::FieldLengthMismatch { .. }));
    // non-orientable
    let mob = generators::mobius_strip(8, 2).unwrap();
    assert!(matches!(
        Connection::from_embedding(&mob).unwrap_err(),
        FieldsError::FieldNotOrientable
    ));
    // broken paths
    let s = generators::icosphere(1).unwrap();
    let conn = Connection::from_embedding(&s).unwrap();
    let far = (0..s.num_faces())
        .find(|&g| !s.face_halfedges(0).any(|h| s.face(s.twin(h) as usize) == g) && g != 0)
        .unwrap();
    assert!(matches!(
        conn.transport_faces(&[0, far]).unwrap_err(),
        FieldsError::BrokenPath { step: 0, .. }
    ));
    assert!(conn.transport_faces(&[0, 10_000]).is_err());
    assert!(conn.transport_vertices(&[0, 10_000]).is_err());
}

#[test]
fn face_vectors_are_unit_tangent_and_follow_the_frame() {
    let s = generators::icosphere(1).unwrap();
    let conn = Connection::from_embedding(&s).unwrap();
    let pos = s.positions();
    for f in 0..s.num_faces() {
        let vs = s.face_vertices(f);
        let e0 = sub(pos[vs[1] as usize], pos[vs[0] as usize]);
        let e2 = sub(pos[vs[2] as usize], pos[vs[0] as usize]);
        let l0 = dot(e0, e0).sqrt();
        // angle 0 is the first edge; the second edge of the face is at θ(h₀+1)
        let v0 = conn.face_vector(pos, f, 0.0).unwrap();
        assert!((dot(v0, e0) / l0 - 1.0).abs() < 1e-12);
        // the direction of the edge v0 → v2 is the reverse of the third half-edge: θ(h₂) + π
        let h2 = s.face_halfedges(f).start + 2;
        let v2 = conn
            .face_vector(pos, f, conn.halfedge_angle(h2) + PI)
            .unwrap();
        assert!((dot(v2, e2) / dot(e2, e2).sqrt() - 1.0).abs() < 1e-12);
        let n = [
            e0[1] * e2[2] - e0[2] * e2[1],
            e0[2] * e2[0] - e0[0] * e2[2],
            e0[0] * e2[1] - e0[1] * e2[0],
        ];
        assert!(dot(v2, n).abs() < 1e-12 && (dot(v2, v2) - 1.0).abs() < 1e-12);
    }
    assert!(matches!(
        conn.face_vector(&pos[..3], 0, 0.0).unwrap_err(),
        FieldsError::FieldLengthMismatch { .. }
    ));
    assert!(conn.face_vector(pos, 10_000, 0.0).is_err());
}
