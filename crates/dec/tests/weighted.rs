//! Weighted (power) duals against independent computations: the circumcentric dual at zero
//! weights, the flag-sum oracle, a planar power diagram solved in the test, and invariants.

use stokes_complex::{CellComplex, Embedded, FaceList, PolygonComplex, generators};
use stokes_dec::*;

mod common;
use common::{Lcg, primal_dual_product, sheared_grid};

fn random_weights(n: usize, scale: f64, seed: u64) -> Vec<f64> {
    let mut rng = Lcg(seed);
    (0..n).map(|_| scale * rng.next()).collect()
}

fn assert_volumes_close(a: &Volumes, b: &Volumes, tol: f64, what: &str) {
    assert_eq!(a.primal.len(), b.primal.len());
    for k in 0..a.primal.len() {
        for (i, (x, y)) in a.primal[k].iter().zip(&b.primal[k]).enumerate() {
            assert!(
                (x - y).abs() <= tol * x.abs().max(1.0),
                "{what}: primal {k}-cell {i}: {x} vs {y}"
            );
        }
        let (da, db) = (a.dual[k].as_ref().unwrap(), b.dual[k].as_ref().unwrap());
        let scale = da.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (i, (x, y)) in da.iter().zip(db).enumerate() {
            assert!(
                (x - y).abs() <= tol * scale,
                "{what}: dual of {k}-cell {i}: {x} vs {y}"
            );
        }
    }
}

#[test]
fn zero_weights_are_the_circumcentric_dual_in_every_degree() {
    let sphere = generators::icosphere(2).unwrap();
    let grid = sheared_grid(8, 0.0, 0.3, 1);
    let cube = generators::cube_tetrahedra(2, 1.0).unwrap();
    for (name, g) in [
        ("icosphere", &sphere as &dyn Geometry),
        ("jittered grid", &grid as &dyn Geometry),
        ("tetrahedra", &cube as &dyn Geometry),
    ] {
        let w = Weighted::new(vec![0.0; g.num_cells(0)]).unwrap();
        let a = w.volumes(g).unwrap();
        let b = Circumcentric.volumes(g).unwrap();
        assert_volumes_close(&a, &b, 1e-14, name);
        // and the flag-sum oracle agrees with the circumcentric one
        let r = weighted_reference(g, w.weights()).unwrap();
        assert_volumes_close(&r, &circumcentric_reference(g).unwrap(), 1e-14, name);
    }
}

#[test]
fn triangle_fast_path_equals_the_flag_sum_for_random_weights() {
    let sphere = generators::icosphere(2).unwrap();
    let grid = sheared_grid(8, 0.0, 0.3, 2);
    for (name, g) in [
        ("icosphere", &sphere as &dyn Geometry),
        ("jittered grid", &grid as &dyn Geometry),
    ] {
        let h2 = g.edge_length(0).powi(2);
        let w = random_weights(g.num_cells(0), 0.2 * h2, 3);
        let fast = Weighted::new(w.clone()).unwrap().volumes(g).unwrap();
        let slow = weighted_reference(g, &w).unwrap();
        assert_volumes_close(&fast, &slow, 1e-12, name);
        // non-zero weights really change the dual
        let circ = Circumcentric.volumes(g).unwrap();
        let (a, b) = (
            fast.dual[1].as_ref().unwrap(),
            circ.dual[1].as_ref().unwrap(),
        );
        assert!(a.iter().zip(b).any(|(x, y)| (x - y).abs() > 1e-6 * y.abs()));
    }
}

/// The weighted circumcentre of a planar triangle as the intersection of two power
/// bisectors: (p_j − p_i)·x = (|p_j|² − w_j − |p_i|² + w_i)/2 for the edges ij and ik.
fn power_center(p: [[f64; 3]; 3], w: [f64; 3]) -> [f64; 2] {
    let sq = |q: [f64; 3]| q[0] * q[0] + q[1] * q[1];
    let (a11, a12) = (p[1][0] - p[0][0], p[1][1] - p[0][1]);
    let (a21, a22) = (p[2][0] - p[0][0], p[2][1] - p[0][1]);
    let b1 = 0.5 * (sq(p[1]) - w[1] - sq(p[0]) + w[0]);
    let b2 = 0.5 * (sq(p[2]) - w[2] - sq(p[0]) + w[0]);
    let det = a11 * a22 - a12 * a21;
    [(b1 * a22 - a12 * b2) / det, (a11 * b2 - b1 * a21) / det]
}

#[test]
fn planar_power_diagram_computed_independently() {
    let n = 10;
    let mesh = sheared_grid(n, 0.0, 0.3, 4);
    let h = 1.0 / n as f64;
    let w = random_weights(mesh.num_cells(0), 0.15 * h * h, 5);
    let dual = Weighted::new(w.clone()).unwrap();
    let centers = dual.dual_vertices(&mesh).unwrap();
    let pos = mesh.positions();
    let tris = mesh.complex().triangles().unwrap();
    for (t, tri) in tris.iter().enumerate() {
        let p = tri.map(|v| pos[v as usize]);
        let want = power_center(p, tri.map(|v| w[v as usize]));
        let c = centers[t];
        assert!(
            (c[0] - want[0]).abs() < 1e-12 && (c[1] - want[1]).abs() < 1e-12 && c[2] == 0.0,
            "triangle {t}: {c:?} vs {want:?}"
        );
    }
    let vol = dual.volumes(&mesh).unwrap();
    let dual1 = vol.dual[1].as_ref().unwrap();
    let dual0 = vol.dual[0].as_ref().unwrap();
    // |⋆e| = Σ over the triangles at e of the signed distance from their power centre to the
    // line of e, positive on the side of the triangle's third vertex
    let mut want1 = vec![0.0; mesh.num_cells(1)];
    let m = mesh.complex();
    for t in 0..m.num_faces() {
        for hh in m.face_halfedges(t) {
            let e = m.edge(hh);
            let [a, b] = m.edge_vertices(e).map(|v| pos[v as usize]);
            let third = tris[t]
                .iter()
                .find(|&&v| !m.edge_vertices(e).contains(&v))
                .map(|&v| pos[v as usize])
                .unwrap();
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = (dx * dx + dy * dy).sqrt();
            let side = |q: [f64; 3]| (dx * (q[1] - a[1]) - dy * (q[0] - a[0])) / len;
            let c = centers[t];
            want1[e] += side(c) * side(third).signum();
        }
    }
    for e in 0..want1.len() {
        assert!(
            (dual1[e] - want1[e]).abs() < 1e-12,
            "edge {e}: {} vs {}",
            dual1[e],
            want1[e]
        );
    }
    // |⋆v| of an interior vertex: the shoelace area of the polygon of the power centres of
    // the triangles around it, in order
    let mut checked = 0;
    for v in 0..m.num_vertices() {
        if m.is_boundary_vertex(v) {
            continue;
        }
        let ring = m.vertex_faces(v);
        let mut a = 0.0;
        for (i, &f) in ring.iter().enumerate() {
            let (c0, c1) = (centers[f], centers[ring[(i + 1) % ring.len()]]);
            a += 0.5 * (c0[0] * c1[1] - c1[0] * c0[1]);
        }
        assert!(
            (dual0[v] - a).abs() < 1e-12,
            "vertex {v}: {} vs shoelace {a}",
            dual0[v]
        );
        checked += 1;
    }
    assert_eq!(checked, (n - 1) * (n - 1));
}

#[test]
fn laplacian_keeps_the_constant_kernel_and_the_cells_tile_the_domain() {
    let mesh = sheared_grid(8, 0.0, 0.3, 6);
    let n = mesh.num_cells(0);
    let w = random_weights(n, 0.15 / 64.0, 7);
    let calc = Calculus::<_, Dim2>::with_dual(&mesh, Weighted::new(w).unwrap()).unwrap();
    let l = calc.laplacian().unwrap();
    let one = calc.form::<D0, Primal>(vec![1.0; n]).unwrap();
    assert!((&l * &one).max_abs() < 1e-12);
    let dense = l.matrix().to_dense();
    for i in 0..n {
        for j in 0..n {
            assert!((dense[i][j] - dense[j][i]).abs() < 1e-14);
        }
    }
    // the power cells tile the square (signed): Σ ⋆₀ = 1, and Σ_e |e|·|⋆e| = 2·area
    let v = calc.volumes().unwrap();
    let total: f64 = v.dual[0].as_ref().unwrap().iter().sum();
    assert!((total - 1.0).abs() < 1e-12, "{total}");
    let s1: f64 = v.primal[1]
        .iter()
        .zip(v.dual[1].as_ref().unwrap())
        .map(|(a, b)| a * b)
        .sum();
    assert!((s1 - 2.0).abs() < 1e-12, "{s1}");
}

#[test]
fn adding_a_constant_to_every_weight_changes_nothing() {
    let sphere = generators::icosphere(2).unwrap();
    let cube = generators::cube_tetrahedra(2, 1.0).unwrap();
    for g in [&sphere as &dyn Geometry, &cube as &dyn Geometry] {
        let w = random_weights(g.num_cells(0), 0.01, 8);
        let shifted: Vec<f64> = w.iter().map(|x| x + 0.37).collect();
        let a = Weighted::new(w).unwrap().volumes(g).unwrap();
        let b = Weighted::new(shifted).unwrap().volumes(g).unwrap();
        assert_volumes_close(&a, &b, 1e-10, "shifted");
    }
}

#[test]
fn tetrahedral_power_cells_tile_the_volume() {
    let cube = generators::cube_tetrahedra(2, 1.0).unwrap();
    let w = random_weights(cube.num_cells(0), 0.02, 9);
    let v = Weighted::new(w).unwrap().volumes(&cube).unwrap();
    // Σ_σ |σ|·|⋆σ| = C(3, k)·volume in every degree, for any weights
    let vol: f64 = v.primal[3].iter().sum();
    assert!((vol - 1.0).abs() < 1e-12);
    for (k, binom) in [(0, 1.0), (1, 3.0), (2, 3.0), (3, 1.0)] {
        let s = primal_dual_product(&v, k);
        assert!((s - binom).abs() < 1e-12, "degree {k}: {s}");
    }
    let calc =
        Calculus::<_, Dim3>::with_dual(&cube, Weighted::new(vec![0.0; 27]).unwrap()).unwrap();
    assert!(calc.star::<D2>().is_ok());
}

#[test]
fn bad_weights_are_typed_errors() {
    assert_eq!(
        Weighted::new(vec![0.0, f64::NAN, 1.0]).unwrap_err(),
        DecError::NonFinite {
            what: "vertex weights",
            index: 1
        }
    );
    assert!(matches!(
        Weighted::new(vec![f64::INFINITY]),
        Err(DecError::NonFinite { index: 0, .. })
    ));
    let sphere = generators::icosphere(1).unwrap();
    let w = Weighted::new(vec![0.0; 41]).unwrap();
    assert_eq!(
        w.volumes(&sphere).unwrap_err(),
        DecError::LengthMismatch {
            what: "vertex weights",
            expected: 42,
            got: 41
        }
    );
    assert!(w.dual_vertices(&sphere).is_err());
    let calc = Calculus::<_, Dim2>::with_dual(&sphere, w).unwrap();
    assert!(matches!(
        calc.star::<D1>(),
        Err(DecError::LengthMismatch { .. })
    ));
    // polygons have no weighted dual
    let quad = PolygonComplex::new(4, &FaceList::from_polygons(&[vec![0, 1, 2, 3]])).unwrap();
    let quad = Embedded::new(
        quad,
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
    )
    .unwrap();
    assert!(matches!(
        Weighted::new(vec![0.0; 4]).unwrap().volumes(&quad),
        Err(DecError::Unsupported { .. })
    ));
}

#[test]
fn dual_vertices_have_equal_power_to_their_simplex() {
    let cube = generators::cube_tetrahedra(2, 1.0).unwrap();
    let sphere = generators::icosphere(1).unwrap();
    let wc = random_weights(cube.num_cells(0), 0.02, 10);
    let ws = random_weights(sphere.num_cells(0), 0.02, 11);
    let check = |c: [f64; 3], pts: Vec<[f64; 3]>, w: Vec<f64>| {
        let power: Vec<f64> = pts
            .iter()
            .zip(&w)
            .map(|(p, wi)| {
                (c[0] - p[0]).powi(2) + (c[1] - p[1]).powi(2) + (c[2] - p[2]).powi(2) - wi
            })
            .collect();
        for p in &power {
            assert!((p - power[0]).abs() < 1e-12, "{power:?}");
        }
    };
    let centers = Weighted::new(wc.clone())
        .unwrap()
        .dual_vertices(&cube)
        .unwrap();
    for (t, c) in centers.iter().enumerate() {
        let vs = cube.cell_vertices(3, t);
        check(
            *c,
            vs.iter().map(|&v| cube.positions()[v as usize]).collect(),
            vs.iter().map(|&v| wc[v as usize]).collect(),
        );
    }
    let centers = Weighted::new(ws.clone())
        .unwrap()
        .dual_vertices(&sphere)
        .unwrap();
    for (t, c) in centers.iter().enumerate() {
        let vs = sphere.cell_vertices(2, t);
        let p: Vec<[f64; 3]> = vs.iter().map(|&v| sphere.positions()[v as usize]).collect();
        // in the plane of the triangle
        let (u, v) = (
            [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]],
            [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]],
        );
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let off = n[0] * (c[0] - p[0][0]) + n[1] * (c[1] - p[0][1]) + n[2] * (c[2] - p[0][2]);
        assert!(off.abs() < 1e-12);
        check(*c, p, vs.iter().map(|&v| ws[v as usize]).collect());
    }
}
