//! Intrinsic Delaunay triangulations and mollification, checked against the plane (where the
//! intrinsic triangulation is an ordinary one and every length is a Euclidean distance), the
//! empty-circle property computed in the test, and the invariants of the Laplacian.

use stokes_complex::{CellComplex, EdgeLengths, Embedded, FaceList, SurfaceMesh, generators};
use stokes_dec::intrinsic::{FLIPS_PER_EDGE, IntrinsicTriangulation};
use stokes_dec::*;

mod common;
use common::{Lcg, bumpy_sphere, needle_fans, sheared_grid};

fn lengths(m: &Embedded<SurfaceMesh>) -> Vec<f64> {
    EdgeLengths::from_embedding(m).unwrap().as_slice().to_vec()
}

fn dense(l: &faer::sparse::SparseColMat<usize, f64>) -> Vec<Vec<f64>> {
    let n = l.nrows();
    let mut d = vec![vec![0.0; n]; n];
    let (cp, ri, v) = (l.symbolic().col_ptr(), l.symbolic().row_idx(), l.val());
    for j in 0..l.ncols() {
        for p in cp[j]..cp[j + 1] {
            d[ri[p]][j] += v[p];
        }
    }
    d
}

fn dist(p: [f64; 3], q: [f64; 3]) -> f64 {
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

/// Independent Delaunay check in the plane: no vertex strictly inside any circumcircle.
fn empty_circles(pos: &[[f64; 3]], tris: &[[u32; 3]]) {
    for t in tris {
        let [a, b, c] = t.map(|v| pos[v as usize]);
        let d = 2.0 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]));
        let s = |p: [f64; 3]| p[0] * p[0] + p[1] * p[1];
        let ux = (s(a) * (b[1] - c[1]) + s(b) * (c[1] - a[1]) + s(c) * (a[1] - b[1])) / d;
        let uy = (s(a) * (c[0] - b[0]) + s(b) * (a[0] - c[0]) + s(c) * (b[0] - a[0])) / d;
        let r = dist(a, [ux, uy, 0.0]);
        for (v, p) in pos.iter().enumerate() {
            if t.contains(&(v as u32)) {
                continue;
            }
            assert!(
                dist(*p, [ux, uy, 0.0]) > r * (1.0 - 1e-9),
                "vertex {v} inside the circumcircle of {t:?}"
            );
        }
    }
}

#[test]
fn obtuse_planar_mesh_becomes_delaunay() {
    let n = 12;
    let mesh = sheared_grid(n, 0.8, 0.35, 1);
    let len = lengths(&mesh);
    let plain = Calculus::<_, Dim2>::new(&mesh).unwrap();
    let lp = plain.laplacian().unwrap().matrix().to_dense();
    let nv = mesh.num_cells(0);
    // the input really is bad: positive off-diagonal entries (negative cotangent weights)
    assert!((0..nv).any(|i| (0..nv).any(|j| i != j && lp[i][j] > 1e-3)));
    let idl = intrinsic_delaunay_laplacian(mesh.complex(), &len, None).unwrap();
    assert!(idl.flips > 0);
    let l = dense(&idl.laplacian);
    let scale = (0..nv).map(|i| l[i][i].abs()).fold(0.0, f64::max);
    // boundary edges are never flipped and keep their one cotangent, which may be negative
    let m = mesh.complex();
    let on_boundary: std::collections::HashSet<[u32; 2]> = (0..m.num_edges())
        .filter(|&e| m.is_boundary_edge(e))
        .map(|e| m.edge_vertices(e))
        .collect();
    for i in 0..nv {
        let mut row = 0.0;
        for j in 0..nv {
            row += l[i][j];
            assert_eq!(l[i][j], l[j][i], "symmetric");
            if i != j && !on_boundary.contains(&[i.min(j) as u32, i.max(j) as u32]) {
                assert!(l[i][j] <= 1e-12 * scale, "L[{i}][{j}] = {}", l[i][j]);
            }
        }
        assert!(row.abs() < 1e-12 * scale, "row {i} sums to {row}");
    }
    // flat: every intrinsic edge is a straight segment, its length the Euclidean distance
    let t = &idl.triangulation;
    let pos = mesh.positions();
    for (e, [a, b]) in t.edge_vertices().iter().enumerate() {
        let d = dist(pos[*a as usize], pos[*b as usize]);
        assert!((t.lengths()[e] - d).abs() < 1e-12, "edge {e}");
    }
    // so the triangulation is the planar Delaunay one: empty circumcircles
    empty_circles(pos, t.triangles());
    assert!(t.non_delaunay_edges().unwrap().is_empty());
    // linear precision: L x = 0 at interior vertices for a flat triangulation
    for coord in 0..2 {
        for i in 0..nv {
            if mesh.complex().is_boundary_vertex(i) {
                continue;
            }
            let lx: f64 = (0..nv).map(|j| l[i][j] * pos[j][coord]).sum();
            assert!(lx.abs() < 1e-11, "(L x)[{i}] = {lx}");
        }
    }
    // area and the mass are unchanged / consistent
    let area: f64 = plain.volumes().unwrap().primal[2].iter().sum();
    assert!((t.total_area().unwrap() - area).abs() < 1e-12);
    assert!((idl.mass.iter().sum::<f64>() - area).abs() < 1e-12);
    assert_eq!(t.num_vertices(), nv);
    assert_eq!(t.num_cells(1), mesh.num_cells(1));
    assert_eq!(t.num_cells(2), mesh.num_cells(2));
    // unflipped edges keep their input length and endpoints
    for e in 0..len.len() {
        if t.is_original(e) {
            assert_eq!(t.lengths()[e], len[e]);
            assert_eq!(t.edge_vertices()[e], mesh.complex().edge_vertices(e));
        }
    }
}

#[test]
fn delaunay_meshes_are_left_alone() {
    let sphere = generators::icosphere(3).unwrap();
    let grid = generators::grid(9, 7, 1.0, 0.8).unwrap();
    for m in [&sphere, &grid] {
        let len = lengths(m);
        let idl = intrinsic_delaunay_laplacian(m.complex(), &len, None).unwrap();
        assert_eq!(idl.flips, 0);
        let plain = Calculus::<_, Dim2>::new(m).unwrap();
        let lp = plain.laplacian().unwrap().matrix().to_dense();
        let l = dense(&idl.laplacian);
        let scale = lp
            .iter()
            .map(|r| r.iter().fold(0.0f64, |a, x| a.max(x.abs())))
            .fold(0.0, f64::max);
        for i in 0..l.len() {
            for j in 0..l.len() {
                assert!((l[i][j] - lp[i][j]).abs() <= 1e-12 * scale, "L[{i}][{j}]");
            }
        }
        let mass = plain.mass().unwrap();
        let mp = mass.matrix().diagonal().unwrap();
        for (a, b) in idl.mass.iter().zip(mp) {
            assert!((a - b).abs() <= 1e-12 * b.abs());
        }
    }
}

/// A rectangle 0..n × 0..h whose triangulation is two fans of needles: from the bottom-left
/// corner to every top vertex and from the top-right corner to every bottom vertex.
fn min_angle(l: [f64; 3]) -> f64 {
    (0..3)
        .map(|i| {
            let (a, b, c) = (l[i], l[(i + 1) % 3], l[(i + 2) % 3]);
            ((b * b + c * c - a * a) / (2.0 * b * c))
                .clamp(-1.0, 1.0)
                .acos()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn flipping_needles_terminates_delaunay() {
    let mesh = needle_fans(60, 0.01);
    let len = lengths(&mesh);
    let mut t = IntrinsicTriangulation::new(mesh.complex(), &len).unwrap();
    let before = t
        .corner_opposite_lengths()
        .into_iter()
        .map(min_angle)
        .fold(f64::INFINITY, f64::min);
    assert!(before < 1e-3, "needles: smallest angle {before}");
    let before_area = t.total_area().unwrap();
    let flips = t.flip_to_delaunay().unwrap();
    assert!(flips > 0 && flips < FLIPS_PER_EDGE * len.len());
    for (f, l) in t.corner_opposite_lengths().iter().enumerate() {
        for c in 0..3 {
            assert!(l[(c + 1) % 3] + l[(c + 2) % 3] > l[c], "triangle {f}");
        }
    }
    assert!(t.non_delaunay_edges().unwrap().is_empty());
    let pos = mesh.positions();
    for (e, [a, b]) in t.edge_vertices().iter().enumerate() {
        assert!((t.lengths()[e] - dist(pos[*a as usize], pos[*b as usize])).abs() < 1e-9);
    }
    let area: f64 = 60.0 * 0.01;
    // the needles' Heron areas are ill-conditioned (relative error ~ ulp·ℓ²/area ≈ 1e-9)
    let got = t.total_area().unwrap();
    assert!((got - area).abs() < 1e-8 * area, "area {got} vs {area}");
    assert!((got - before_area).abs() < 1e-8 * area);
    // the cap is an error with the count, never a hang
    let mut capped = IntrinsicTriangulation::new(mesh.complex(), &len).unwrap();
    assert_eq!(
        capped.flip_to_delaunay_with_limit(3).unwrap_err(),
        DecError::FlipLimit { flips: 3, limit: 3 }
    );
    assert_eq!(capped.num_flips(), 3);
    // and the incidence stays consistent after a stopped loop
    assert_boundary_of_boundary(&capped);
}

#[test]
fn nearly_cocircular_quads_do_not_cycle() {
    // a regular grid (every quad cocircular) with jitter at the rounding level
    let n = 20;
    let g = generators::grid(n, n, 1.0, 1.0).unwrap();
    let mut rng = Lcg(21);
    let pos: Vec<[f64; 3]> = g
        .positions()
        .iter()
        .map(|p| [p[0] + 1e-15 * rng.next(), p[1] + 1e-15 * rng.next(), 0.0])
        .collect();
    let (m, _) = g.into_parts();
    let m = Embedded::new(m, pos).unwrap();
    let mut t = IntrinsicTriangulation::from_embedded(&m).unwrap();
    let flips = t.flip_to_delaunay().unwrap();
    assert!(flips <= m.num_cells(1), "{flips} flips");
    assert!(t.non_delaunay_edges().unwrap().is_empty());
    // flipping again finds nothing to do
    assert_eq!(t.flip_to_delaunay().unwrap(), 0);
}

fn assert_boundary_of_boundary(t: &IntrinsicTriangulation) {
    assert!(stokes_complex::check_boundary_of_boundary(t).is_ok());
}

#[test]
fn triangle_inequality_violations_are_errors_and_mollify_fixes_them() {
    // a unit square split along a diagonal, the diagonal claimed to be 2.5 long
    let m = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [0, 2, 3]]).unwrap();
    let mut len = vec![1.0; m.num_edges()];
    let diag = (0..m.num_edges())
        .find(|&e| m.edge_vertices(e) == [0, 2])
        .unwrap();
    len[diag] = 2.5;
    let mut t = IntrinsicTriangulation::new(&m, &len).unwrap();
    assert!(matches!(
        t.flip_to_delaunay(),
        Err(DecError::InvalidMetric { dim: 2, .. })
    ));
    assert!(matches!(
        intrinsic_delaunay_laplacian(&m, &len, None),
        Err(DecError::InvalidMetric { dim: 2, .. })
    ));
    let mean = len.iter().sum::<f64>() / len.len() as f64;
    let eps = 1e-3;
    let delta = t.mollify(eps).unwrap();
    // δ = ε·mean − (1 + 1 − 2.5)
    assert!((delta - (eps * mean + 0.5)).abs() < 1e-12);
    for l in t.corner_opposite_lengths() {
        for c in 0..3 {
            assert!(l[(c + 1) % 3] + l[(c + 2) % 3] - l[c] >= eps * mean - 1e-12);
        }
    }
    t.flip_to_delaunay().unwrap();
    let idl = intrinsic_delaunay_laplacian(&m, &len, Some(eps)).unwrap();
    assert!((idl.mollify_delta - delta).abs() < 1e-15);
    let l = dense(&idl.laplacian);
    for r in &l {
        assert!(r.iter().sum::<f64>().abs() < 1e-12);
    }
    // mollification is a no-op when the margin already holds
    let sphere = generators::icosphere(1).unwrap();
    let mut s = IntrinsicTriangulation::from_embedded(&sphere).unwrap();
    assert_eq!(s.mollify(1e-6).unwrap(), 0.0);
    assert_eq!(s.mollify_delta(), 0.0);
    assert!(matches!(
        s.mollify(f64::NAN),
        Err(DecError::InvalidParameter { .. })
    ));
    assert!(matches!(
        s.mollify(-1.0),
        Err(DecError::InvalidParameter { .. })
    ));
}

#[test]
fn bad_input_is_refused_with_typed_errors() {
    let m = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [0, 2, 3]]).unwrap();
    let mut len = vec![1.0; 5];
    len[3] = f64::NAN;
    assert!(matches!(
        IntrinsicTriangulation::new(&m, &len),
        Err(DecError::Complex(
            stokes_complex::ComplexError::InvalidLength { edge: 3, .. }
        ))
    ));
    assert!(matches!(
        IntrinsicTriangulation::new(&m, &[1.0; 4]),
        Err(DecError::Complex(
            stokes_complex::ComplexError::LengthMismatch { .. }
        ))
    ));
    let mobius = generators::mobius_strip(8, 2).unwrap();
    assert!(matches!(
        IntrinsicTriangulation::from_embedded(&mobius),
        Err(DecError::Unsupported { .. })
    ));
    let quad = SurfaceMesh::new(4, &FaceList::from_polygons(&[vec![0, 1, 2, 3]])).unwrap();
    assert!(matches!(
        IntrinsicTriangulation::new(&quad, &[1.0; 4]),
        Err(DecError::Unsupported { .. })
    ));
}

#[test]
fn the_whole_calculus_runs_on_the_intrinsic_triangulation() {
    let mesh = bumpy_sphere();
    let len = lengths(&mesh);
    let t = IntrinsicTriangulation::delaunay(mesh.complex(), &len, None).unwrap();
    assert!(t.num_flips() > 0);
    assert!(t.non_delaunay_edges().unwrap().is_empty());
    assert!(stokes_complex::check_boundary_of_boundary(&t).is_ok());
    assert_eq!(t.euler_characteristic(), 2);
    let calc = Calculus::<_, Dim2>::new(&t).unwrap();
    let nv = calc.num_cells(0);
    let mut rng = Lcg(12);
    let f = calc
        .form::<D0, Primal>((0..nv).map(|_| rng.next()).collect())
        .unwrap();
    let d0 = calc.d::<D0>().unwrap();
    let d1 = calc.d::<D1>().unwrap();
    assert_eq!((&d1 * &(&d0 * &f)).max_abs(), 0.0);
    // ⋆₁ ≥ 0 on a Delaunay triangulation; L = d₀ᵀ⋆₁d₀ is then PSD
    let star1 = calc.star::<D1>().unwrap();
    let w = star1.matrix().diagonal().unwrap();
    let wmax = w.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(w.iter().all(|&x| x >= -1e-12 * wmax));
    let l = calc.laplacian().unwrap();
    let lf = &l * &f;
    let energy: f64 = lf.values().iter().zip(f.values()).map(|(a, b)| a * b).sum();
    assert!(energy > 0.0);
    // the same matrix as the one-call Laplacian (fast cotan assembly)
    let idl = intrinsic_delaunay_laplacian(mesh.complex(), &len, None).unwrap();
    let (a, b) = (l.matrix().to_dense(), dense(&idl.laplacian));
    for i in 0..nv {
        for j in 0..nv {
            assert!((a[i][j] - b[i][j]).abs() < 1e-12, "L[{i}][{j}]");
        }
    }
    let mass = calc.mass().unwrap();
    for (x, y) in mass.matrix().diagonal().unwrap().iter().zip(&idl.mass) {
        assert!((x - y).abs() < 1e-12);
        assert!(*x > 0.0);
    }
    // the higher operators exist and keep their identities
    let lap1 = calc.laplace_de_rham::<D1>().unwrap();
    assert_eq!(lap1.matrix().nrows(), calc.num_cells(1));
    let delta2 = calc.codifferential::<D2>().unwrap();
    let delta1 = calc.codifferential::<D1>().unwrap();
    let g = calc
        .form::<D2, Primal>((0..calc.num_cells(2)).map(|_| rng.next()).collect())
        .unwrap();
    let dd = &delta1 * &(&delta2 * &g);
    assert!(dd.max_abs() < 1e-9, "δδ = {}", dd.max_abs());
    // and the original mesh's area is the triangulation's
    let area: f64 = Calculus::<_, Dim2>::new(&mesh)
        .unwrap()
        .volumes()
        .unwrap()
        .primal[2]
        .iter()
        .sum();
    assert!((t.total_area().unwrap() - area).abs() < 1e-12 * area);
}
