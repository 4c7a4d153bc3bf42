use super::*;
use crate::{Calculus, Circumcentric, D0, D1, Dim2, intrinsic_delaunay_laplacian};
use stokes_complex::{EdgeLengths, Embedded, generators};

/// A planar annulus whose rings are each turned by half a cell and whose quads are split along
/// their long diagonal: both angles opposite every long diagonal are obtuse, so the
/// circumcentric ⋆₁ is negative on `n·m` edges.
pub(crate) fn sheared_annulus(n: usize, m: usize) -> Embedded<SurfaceMesh> {
    let mut pts = Vec::new();
    for j in 0..=m {
        let r = 1.0 + j as f64 / m as f64;
        for i in 0..n {
            let t = std::f64::consts::TAU * (i as f64 + 0.5 * j as f64) / n as f64;
            pts.push([r * t.cos(), r * t.sin(), 0.0]);
        }
    }
    let v = |i: usize, j: usize| (j * n + i % n) as u32;
    let mut tris = Vec::new();
    for j in 0..m {
        for i in 0..n {
            // long diagonal (i, j)–(i + 1, j + 1)
            tris.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            tris.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    let mesh = SurfaceMesh::from_triangles(pts.len(), &tris).unwrap();
    Embedded::new(mesh, pts).unwrap()
}

fn diagonal(m: &crate::Matrix) -> Vec<f64> {
    match m {
        crate::Matrix::Diagonal(d) => d.clone(),
        other => panic!("not diagonal: {other:?}"),
    }
}

fn star<G: Geometry, const K: usize>(c: &Calculus<G, Dim2>) -> Vec<f64> {
    match K {
        0 => diagonal(c.star::<D0>().unwrap().matrix()),
        _ => diagonal(c.star::<D1>().unwrap().matrix()),
    }
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn on_a_delaunay_mesh_with_positive_weights_it_is_the_circumcentric_dual() {
    let sphere = generators::icosphere(2).unwrap();
    let s = IntrinsicDelaunay::default().build(&sphere).unwrap();
    assert_eq!((s.flips, s.floored), (0, 0));
    let circ = Calculus::<_, Dim2>::with_dual(&sphere, Circumcentric).unwrap();
    let idt = Calculus::<_, Dim2>::with_dual(&sphere, IntrinsicDelaunay::default()).unwrap();
    assert_eq!(idt.dual_name(), "intrinsic-delaunay");
    assert!(rel(&star::<_, 1>(&idt), &star::<_, 1>(&circ)) < 1e-13);
    assert!(rel(&star::<_, 0>(&idt), &star::<_, 0>(&circ)) < 1e-13);
}

#[test]
fn on_a_mesh_with_hundreds_of_negative_weights_every_input_edge_is_positive() {
    let mesh = sheared_annulus(40, 10);
    let circ = Calculus::<_, Dim2>::with_dual(&mesh, Circumcentric).unwrap();
    let negatives = star::<_, 1>(&circ).iter().filter(|&&w| w < 0.0).count();
    assert!(
        negatives >= 400,
        "{negatives} negative circumcentric weights"
    );

    let rule = IntrinsicDelaunay::default();
    let s = rule.build(&mesh).unwrap();
    assert!(s.flips >= 400 && s.floored >= s.flips, "{} flips", s.flips);
    assert!(s.star1.iter().all(|&w| w > 0.0));
    // ⋆₀ is the mass of the intrinsic Delaunay Laplacian (same vertices)
    let lengths = EdgeLengths::from_embedding(&mesh).unwrap();
    let idl = intrinsic_delaunay_laplacian(mesh.complex(), lengths.as_slice(), None).unwrap();
    assert!(rel(&s.star0, &idl.mass) < 1e-13);
    // the rule: surviving positive intrinsic weights kept, the rest at δ·mean
    let w = idl.triangulation.edge_cotan_weights().unwrap();
    let positive: Vec<f64> = w.iter().copied().filter(|&x| x > 0.0).collect();
    let floor = DEFAULT_FLOOR * positive.iter().sum::<f64>() / positive.len() as f64;
    for e in 0..mesh.num_edges() {
        let mean = floor / DEFAULT_FLOOR;
        let expected = if idl.triangulation.is_original(e) && w[e] > POSITIVE_FRACTION * mean {
            w[e]
        } else {
            floor
        };
        assert!(
            (s.star1[e] - expected).abs() <= 1e-14 * expected,
            "edge {e}"
        );
    }
    // the calculus' Laplacian d₀ᵀ⋆₁d₀ is then an M-matrix: positive definite off constants
    let calc = Calculus::<_, Dim2>::with_dual(&mesh, rule).unwrap();
    let l = calc.laplacian().unwrap();
    let x: Vec<f64> = (0..mesh.num_vertices())
        .map(|v| ((v * 7919) % 101) as f64)
        .collect();
    let lx = l.matrix().apply(&x);
    let energy: f64 = x.iter().zip(&lx).map(|(a, b)| a * b).sum();
    assert!(energy > 0.0);
}

#[test]
fn the_floor_must_be_positive_and_the_surface_a_triangle_surface() {
    assert!(IntrinsicDelaunay::with_floor(0.0).is_err());
    assert!(IntrinsicDelaunay::with_floor(f64::NAN).is_err());
    assert_eq!(IntrinsicDelaunay::with_floor(0.2).unwrap().floor, 0.2);
    let grid = stokes_complex::CubicalComplex::grid(&[3, 3], 1.0).unwrap();
    let err = IntrinsicDelaunay::default().build(&grid).unwrap_err();
    assert!(matches!(err, DecError::Unsupported { .. }), "{err}");
}
