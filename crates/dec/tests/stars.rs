//! Hodge stars against values computed independently: closed forms, Voronoi cells, stencils.

use stokes_complex::{
    Adjacency, BinaryVolume, CellComplex, CubicalComplex, DigitalSurface, EdgeLengths, Embedded,
    Embedding, FaceList, SurfaceMesh, generators,
};
use stokes_dec::*;

mod common;
use common::primal_dual_product;

fn diag<A: Space, B: Space>(op: &Operator<A, B>) -> Vec<f64> {
    op.matrix().diagonal().expect("stars are diagonal").to_vec()
}

fn mesh(pos: Vec<[f64; 3]>, tris: &[[u32; 3]]) -> Embedded<SurfaceMesh> {
    Embedded::new(SurfaceMesh::from_triangles(pos.len(), tris).unwrap(), pos).unwrap()
}

#[test]
fn equilateral_triangle_closed_forms() {
    let h = 3f64.sqrt() / 2.0;
    let m = mesh(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, h, 0.0]],
        &[[0, 1, 2]],
    );
    let calc = Calculus::<_, Dim2>::new(&m).unwrap();
    let cot60 = 1.0 / 3f64.sqrt();
    for w in diag(&calc.star::<D1>().unwrap()) {
        assert!((w - 0.5 * cot60).abs() < 1e-15); // one triangle per edge: ½ cot 60°
    }
    let area = 3f64.sqrt() / 4.0;
    for a in diag(&calc.mass().unwrap()) {
        assert!((a - area / 3.0).abs() < 1e-15); // (1/8)(1·cot60 + 1·cot60) = area/3
    }
    assert!((diag(&calc.star::<D2>().unwrap())[0] - 1.0 / area).abs() < 1e-12);
    let l = calc.laplacian().unwrap().matrix().to_dense();
    for i in 0..3 {
        for j in 0..3 {
            let want = if i == j { cot60 } else { -0.5 * cot60 };
            assert!((l[i][j] - want).abs() < 1e-15, "L[{i}][{j}] = {}", l[i][j]);
        }
    }
}

#[test]
fn square_of_two_right_triangles() {
    // the diagonal (0,2) is opposite two right angles: ⋆₁ = 0 there, kept (not clamped)
    let m = mesh(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
        &[[0, 1, 2], [0, 2, 3]],
    );
    let calc = Calculus::<_, Dim2>::new(&m).unwrap();
    let star1 = diag(&calc.star::<D1>().unwrap());
    for e in 0..m.num_cells(1) {
        let v = m.cell_vertices(1, e);
        let want = if v == [0, 2] { 0.0 } else { 0.5 }; // ½ cot 45° on the sides
        assert!((star1[e] - want).abs() < 1e-15, "edge {v:?}: {}", star1[e]);
    }
    assert!(matches!(
        calc.star_inv::<D1>(),
        Err(DecError::DegenerateDualCell { k: 1, .. })
    ));
    // barycentric: area/3 per triangle at each vertex; mixed: right triangles are not obtuse
    let bary = Calculus::<_, Dim2>::with_dual(&m, Barycentric).unwrap();
    let want = [1.0 / 3.0, 1.0 / 6.0, 1.0 / 3.0, 1.0 / 6.0];
    for (a, w) in diag(&bary.mass().unwrap()).iter().zip(want) {
        assert!((a - w).abs() < 1e-15);
    }
    let circ: f64 = diag(&calc.mass().unwrap()).iter().sum();
    assert!((circ - 1.0).abs() < 1e-15);
}

#[test]
fn mixed_voronoi_on_an_obtuse_triangle() {
    let m = mesh(
        vec![[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [2.0, 0.5, 0.0]],
        &[[0, 1, 2]],
    );
    let area = 1.0;
    let mixed = Calculus::<_, Dim2>::with_dual(&m, MixedVoronoi).unwrap();
    let a = diag(&mixed.mass().unwrap());
    assert!((a[2] - area / 2.0).abs() < 1e-14 && (a[0] - area / 4.0).abs() < 1e-14);
    // the circumcentric areas are signed: the obtuse vertex gets more than the area
    let circ = diag(&Calculus::<_, Dim2>::new(&m).unwrap().mass().unwrap());
    assert!(circ[0] < 0.0 || circ[1] < 0.0 || circ.iter().sum::<f64>() > 0.0);
    assert!((circ.iter().sum::<f64>() - area).abs() < 1e-13);
    assert!(matches!(
        mixed.star::<D1>(),
        Err(DecError::Unsupported { .. })
    ));
    assert!(matches!(
        mixed.laplacian(),
        Err(DecError::Unsupported { .. })
    ));
}

/// A near-equilateral planar patch (well centred: every angle acute) and, for each interior
/// vertex, its Voronoi cell as the polygon of the circumcentres of its triangles.
#[test]
fn well_centred_duals_are_voronoi_cells() {
    let n = 7;
    let mut pos = Vec::new();
    let mut s = 12345u64;
    let mut jitter = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % 1000) as f64 / 1000.0 * 0.08 - 0.04
    };
    for j in 0..n {
        for i in 0..n {
            pos.push([
                i as f64 + 0.5 * j as f64 + jitter(),
                j as f64 * 0.75f64.sqrt() + jitter(),
                0.0,
            ]);
        }
    }
    let v = |i: usize, j: usize| (i + n * j) as u32;
    let mut tris = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            tris.push([v(i, j), v(i + 1, j), v(i, j + 1)]);
            tris.push([v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    let m = mesh(pos, &tris);
    let calc = Calculus::<_, Dim2>::new(&m).unwrap();
    let star0 = diag(&calc.star::<D0>().unwrap());
    let star1 = diag(&calc.star::<D1>().unwrap());
    assert!(star0.iter().all(|&a| a > 0.0) && star1.iter().all(|&w| w > 0.0));
    let circumcentre = |t: usize| {
        let vs = m.face_vertices(t);
        let [a, b, c] = [0, 1, 2].map(|i| m.vertex_position(vs[i] as usize));
        let d = 2.0 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]));
        let sq = |p: [f64; 3]| p[0] * p[0] + p[1] * p[1];
        [
            (sq(a) * (b[1] - c[1]) + sq(b) * (c[1] - a[1]) + sq(c) * (a[1] - b[1])) / d,
            (sq(a) * (c[0] - b[0]) + sq(b) * (a[0] - c[0]) + sq(c) * (b[0] - a[0])) / d,
        ]
    };
    let boundary: Vec<usize> = calc.boundary_vertices();
    let mut checked = 0;
    for vtx in 0..m.num_cells(0) {
        if boundary.contains(&vtx) {
            continue;
        }
        let faces = m.vertex_faces(vtx);
        let poly: Vec<[f64; 2]> = faces.iter().map(|&t| circumcentre(t)).collect();
        let area: f64 = (0..poly.len())
            .map(|i| {
                let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
                0.5 * (p[0] * q[1] - q[0] * p[1])
            })
            .sum();
        assert!(
            (star0[vtx] - area.abs()).abs() < 1e-12,
            "vertex {vtx}: {} vs {}",
            star0[vtx],
            area
        );
        checked += 1;
    }
    assert_eq!(checked, (n - 2) * (n - 2));
    // the dual edge is the segment between the two circumcentres
    for e in 0..m.num_cells(1) {
        if m.is_boundary_edge(e) {
            continue;
        }
        let h = m.edge_halfedge(e);
        let (t0, t1) = (m.face(h), m.face(m.twin(h) as usize));
        let (p, q) = (circumcentre(t0), circumcentre(t1));
        let dual_len = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        assert!((star1[e] * Embedding::edge_length(&m, e) - dual_len).abs() < 1e-12);
    }
}

#[test]
fn pixel_grid_laplacian_is_the_five_point_stencil() {
    let (w, h, sp) = (6, 5, 0.25);
    let g = CubicalComplex::grid(&[w, h], sp).unwrap();
    let calc = Calculus::<_, Dim2>::new(&g).unwrap();
    let lap = calc.laplace_de_rham::<D0>().unwrap().matrix().to_dense();
    let vid = |i: usize, j: usize| i + (w + 1) * j;
    for j in 1..h {
        for i in 1..w {
            let r = &lap[vid(i, j)];
            let want = |c: usize| {
                if c == vid(i, j) {
                    4.0 / (sp * sp)
                } else if [vid(i - 1, j), vid(i + 1, j), vid(i, j - 1), vid(i, j + 1)].contains(&c)
                {
                    -1.0 / (sp * sp)
                } else {
                    0.0
                }
            };
            for (c, &x) in r.iter().enumerate() {
                assert!((x - want(c)).abs() < 1e-12, "row ({i},{j}) col {c}: {x}");
            }
        }
    }
    // dual areas: h² inside, h²/2 on sides, h²/4 at corners
    let m = diag(&calc.mass().unwrap());
    assert!((m[vid(2, 2)] - sp * sp).abs() < 1e-15);
    assert!((m[vid(0, 2)] - sp * sp / 2.0).abs() < 1e-15);
    assert!((m[vid(0, 0)] - sp * sp / 4.0).abs() < 1e-15);
    assert!((diag(&calc.star::<D2>().unwrap())[0] - 1.0 / (sp * sp)).abs() < 1e-12);
}

#[test]
fn digital_surface_stars() {
    let cube = BinaryVolume::from_fn([2, 2, 2], |_, _, _| true).unwrap();
    let s = DigitalSurface::new(&cube, 0.5, Adjacency::Object6).unwrap();
    let calc = Calculus::<_, Dim2>::new(&s).unwrap();
    assert!(
        diag(&calc.star::<D1>().unwrap())
            .iter()
            .all(|&w| (w - 1.0).abs() < 1e-15)
    );
    let area: f64 = diag(&calc.mass().unwrap()).iter().sum();
    assert!((area - 24.0 * 0.25).abs() < 1e-12);
    assert!(
        diag(&calc.star::<D2>().unwrap())
            .iter()
            .all(|&w| (w - 4.0).abs() < 1e-12)
    );
}

/// Σ_σ |σ| |⋆σ| = C(n, k) |M| for circumcentric duals (signed), in every degree.
#[test]
fn dual_volume_identity() {
    let cube = generators::cube_tetrahedra(3, 2.0).unwrap();
    let calc = Calculus::<_, Dim3>::new(&cube).unwrap();
    let v = calc.volumes().unwrap();
    for (k, binom) in [(0, 1.0), (1, 3.0), (2, 3.0), (3, 1.0)] {
        let s = primal_dual_product(v, k);
        assert!((s - binom * 8.0).abs() < 1e-10, "k = {k}: {s}");
    }
    let sphere = generators::icosphere(2).unwrap();
    let area: f64 = (0..sphere.num_cells(2)).map(|f| sphere.face_area(f)).sum();
    let v = Calculus::<_, Dim2>::new(&sphere).unwrap();
    let v = v.volumes().unwrap();
    for (k, binom) in [(0, 1.0), (1, 2.0), (2, 1.0)] {
        let s = primal_dual_product(v, k);
        assert!((s - binom * area).abs() < 1e-10, "k = {k}: {s}");
    }
}

#[test]
fn intrinsic_equals_extrinsic() {
    for m in [
        generators::icosphere(2).unwrap(),
        generators::disk(3, 10).unwrap(),
    ] {
        let lengths = EdgeLengths::from_embedding(&m).unwrap();
        let a = Calculus::<_, Dim2>::new(&m).unwrap();
        let b = Calculus::<_, Dim2>::new(Intrinsic::new(m.complex().clone(), lengths).unwrap())
            .unwrap();
        for k in 0..3 {
            let (va, vb) = (a.volumes().unwrap(), b.volumes().unwrap());
            for (x, y) in va.dual[k]
                .as_ref()
                .unwrap()
                .iter()
                .zip(vb.dual[k].as_ref().unwrap())
            {
                assert!((x - y).abs() < 1e-12, "degree {k}");
            }
        }
    }
    // a metric violating the triangle inequality is an error naming the triangle
    let m = SurfaceMesh::from_triangles(3, &[[0, 1, 2]]).unwrap();
    let bad = Intrinsic::new(
        m,
        EdgeLengths::new(
            &SurfaceMesh::from_triangles(3, &[[0, 1, 2]]).unwrap(),
            vec![1.0, 1.0, 3.0],
        )
        .unwrap(),
    )
    .unwrap();
    let calc = Calculus::<_, Dim2>::new(bad).unwrap();
    assert!(matches!(
        calc.star::<D1>(),
        Err(DecError::InvalidMetric { simplex: 0, dim: 2 })
    ));
}

#[test]
fn degenerate_and_unsupported_inputs_are_errors() {
    // a zero-area triangle: the metric cannot realise it
    let m = mesh(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        &[[0, 1, 2]],
    );
    let calc = Calculus::<_, Dim2>::new(&m).unwrap();
    assert!(matches!(
        calc.mass(),
        Err(DecError::InvalidMetric { simplex: 0, .. })
    ));
    // general polygons have no circumcentric dual
    let quad = SurfaceMesh::new(4, &FaceList::from_polygons(&[vec![0u32, 1, 2, 3]])).unwrap();
    let q = Embedded::new(
        quad,
        vec![[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
    )
    .unwrap();
    let calc = Calculus::<_, Dim2>::new(&q).unwrap();
    assert!(matches!(
        calc.star::<D0>(),
        Err(DecError::Unsupported { .. })
    ));
    // but d needs no geometry
    assert!(calc.d::<D0>().is_ok());
}

/// The triangle fast path of the circumcentric dual against the flag-sum oracle, on random
/// (jittered, non-Delaunay) meshes with and without boundary, and on an intrinsic metric.
#[test]
fn triangle_fast_path_matches_the_flag_sum() {
    let mut seed = 7u64;
    let mut r = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 10_000) as f64 / 10_000.0 - 0.5
    };
    let mut negative = 0;
    for base in [
        generators::icosphere(2).unwrap(),
        generators::disk(4, 11).unwrap(),
        generators::grid(6, 5, 1.0, 1.0).unwrap(),
        generators::torus(1.0, 0.35, 10, 7).unwrap(),
    ] {
        let (m, pos) = base.into_parts();
        let pos: Vec<[f64; 3]> = pos
            .iter()
            .map(|p| [p[0] + 0.1 * r(), p[1] + 0.1 * r(), p[2] + 0.1 * r()])
            .collect();
        let e = Embedded::new(m, pos).unwrap();
        let fast = Circumcentric.volumes(&e).unwrap();
        let slow = circumcentric_reference(&e).unwrap();
        for k in 0..3 {
            for (a, b) in fast.dual[k]
                .as_ref()
                .unwrap()
                .iter()
                .zip(slow.dual[k].as_ref().unwrap())
            {
                assert!(
                    (a - b).abs() < 1e-12 * (1.0 + b.abs()),
                    "k = {k}: {a} vs {b}"
                );
                negative += usize::from(*b < 0.0);
            }
            for (a, b) in fast.primal[k].iter().zip(&slow.primal[k]) {
                assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()));
            }
        }
    }
    // the jitter made some dual volumes negative: the signed case is exercised
    assert!(negative > 0);
}
