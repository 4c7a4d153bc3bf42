//! Whitney forms: the basis, sharp of exact forms, the de Rham map of the interpolant, the
//! flat/sharp round trip, and the mass matrices (SPD, d₀ᵀ M1 d₀ = cotangent Laplacian,
//! M0 row sums = barycentric areas), embedded and intrinsic.

use stokes_complex::{EdgeLengths, Embedded, Embedding, SurfaceMesh, generators};
use stokes_dec::*;

mod common;
use common::{jitter, rand_vec};

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn meshes() -> Vec<(&'static str, Embedded<SurfaceMesh>)> {
    vec![
        ("icosphere", generators::icosphere(2).unwrap()),
        (
            "jittered torus",
            jitter(generators::torus(1.0, 0.4, 10, 7).unwrap(), 0.02, 3),
        ),
        (
            "jittered disk",
            jitter(generators::disk(3, 10).unwrap(), 0.01, 4),
        ),
    ]
}

#[test]
fn basis_line_integrals() {
    // Wᵢ integrates to δᵢⱼ along the edges (2-point Gauss is exact for the linear field),
    // Σλ = 1, and W₂ = 1/A
    let mesh = generators::icosphere(1).unwrap();
    let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
    let g = 0.5 / 3f64.sqrt();
    for f in 0..calc.num_cells(2) {
        let wf = calc.whitney_face(f).unwrap();
        let area = mesh.face_area(f);
        assert!((wf.area - area).abs() < 1e-14 && (wf.basis2() * area - 1.0).abs() < 1e-12);
        for j in 0..3 {
            let (a, b) = (j, (j + 1) % 3);
            let d = sub(wf.coords[b], wf.coords[a]);
            let mut integral = [0.0; 3];
            for t in [0.5 - g, 0.5 + g] {
                let mut bary = [0.0; 3];
                bary[a] = 1.0 - t;
                bary[b] = t;
                let l = wf.basis0(bary);
                assert!((l.iter().sum::<f64>() - 1.0).abs() < 1e-15);
                let w = wf.basis1(bary);
                for i in 0..3 {
                    integral[i] += 0.5 * dot(w[i], d);
                }
            }
            for (i, v) in integral.iter().enumerate() {
                // along the loop vⱼ → vⱼ₊₁ the stored edge j has sign sⱼ
                let expect = if i == j { wf.signs[j] } else { 0.0 };
                assert!(
                    (v - expect).abs() < 1e-12,
                    "face {f} edge {j}: basis {i} gives {v}"
                );
            }
        }
    }
}

#[test]
fn sharp_of_d_of_a_linear_function_is_its_gradient() {
    let c = [0.7, -1.3, 0.4];
    for (name, mesh) in meshes() {
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let f: Vec<f64> = mesh.positions().iter().map(|p| dot(c, *p)).collect();
        let df = &calc.d::<D0>().unwrap() * &calc.form::<D0, Primal>(f).unwrap();
        let sharp = calc.whitney_sharp(&df).unwrap();
        let bary_points = [[0.2, 0.3, 0.5], [1.0, 0.0, 0.0], [0.0, 0.6, 0.4]];
        for (fi, v) in sharp.iter().enumerate() {
            // the tangential part of c: c − (c·n) n
            let n = mesh.face_vector_area(fi);
            let nn = dot(n, n).sqrt();
            let n = n.map(|x| x / nn);
            let cn = dot(c, n);
            let expect: [f64; 3] = std::array::from_fn(|k| c[k] - cn * n[k]);
            for k in 0..3 {
                assert!(
                    (v[k] - expect[k]).abs() < 1e-10,
                    "{name} face {fi}: {v:?} vs {expect:?}"
                );
            }
            for b in bary_points {
                let w = calc.whitney_sharp_at(&df, fi, b).unwrap();
                for k in 0..3 {
                    assert!(
                        (w[k] - expect[k]).abs() < 1e-10,
                        "{name} face {fi} at {b:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn de_rham_of_the_interpolant_is_the_form() {
    let g = 0.5 / 3f64.sqrt();
    for (name, mesh) in meshes() {
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let tri = calc.triangles().unwrap();
        let w = calc
            .form::<D1, Primal>(rand_vec(calc.num_cells(1), 5))
            .unwrap();
        for f in 0..tri.len() {
            let (c, e, s) = (tri.corners(f), tri.edges(f), tri.signs(f));
            for j in 0..3 {
                let (a, b) = (j, (j + 1) % 3);
                let d = sub(
                    mesh.vertex_position(c[b] as usize),
                    mesh.vertex_position(c[a] as usize),
                );
                let mut integral = 0.0;
                for t in [0.5 - g, 0.5 + g] {
                    let mut bary = [0.0; 3];
                    bary[a] = 1.0 - t;
                    bary[b] = t;
                    integral += 0.5 * dot(calc.whitney_sharp_at(&w, f, bary).unwrap(), d);
                }
                let expect = s[j] * w.values()[e[j] as usize];
                assert!(
                    (integral - expect).abs() < 1e-12,
                    "{name} face {f} edge {j}"
                );
            }
        }
    }
}

#[test]
fn flat_sharp_round_trip() {
    for (name, mesh) in meshes() {
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let d0 = calc.d::<D0>().unwrap();
        // identity on closed forms
        let df = &d0
            * &calc
                .form::<D0, Primal>(rand_vec(calc.num_cells(0), 6))
                .unwrap();
        let back = calc.flat_faces(&calc.whitney_sharp(&df).unwrap()).unwrap();
        assert!((&back - &df).unwrap().max_abs() < 1e-12, "{name}: ♭♯ d f");
        // in general ♭♯ω(e) = ω(e) − mean_f sᵢ dω(f)/3
        let w = calc
            .form::<D1, Primal>(rand_vec(calc.num_cells(1), 7))
            .unwrap();
        let dw = &calc.d::<D1>().unwrap() * &w;
        let tri = calc.triangles().unwrap();
        let mut corr = vec![0.0; calc.num_cells(1)];
        let mut count = vec![0.0; calc.num_cells(1)];
        for f in 0..tri.len() {
            for i in 0..3 {
                let e = tri.edges(f)[i] as usize;
                corr[e] += tri.signs(f)[i] * dw.values()[f] / 3.0;
                count[e] += 1.0;
            }
        }
        let back = calc.flat_faces(&calc.whitney_sharp(&w).unwrap()).unwrap();
        for e in 0..corr.len() {
            let expect = w.values()[e] - corr[e] / count[e];
            assert!(
                (back.values()[e] - expect).abs() < 1e-12,
                "{name}: edge {e}"
            );
        }
        // and a non-closed form is not returned unchanged
        assert!((&back - &w).unwrap().max_abs() > 1e-3);
    }
}

#[test]
fn flat_of_vertex_fields_is_exact_for_linear_fields() {
    // X = ∇(½ xᵀ S x + b·x) = S x + b with S symmetric: ♭X = d f exactly
    let s = [[1.0, 0.3, -0.2], [0.3, -0.5, 0.1], [-0.2, 0.1, 0.8]];
    let b = [0.2, -0.4, 1.1];
    for (name, mesh) in meshes() {
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let f: Vec<f64> = mesh
            .positions()
            .iter()
            .map(|p| {
                let sx: [f64; 3] = std::array::from_fn(|i| dot(s[i], *p));
                0.5 * dot(*p, sx) + dot(b, *p)
            })
            .collect();
        let x: Vec<[f64; 3]> = mesh
            .positions()
            .iter()
            .map(|p| std::array::from_fn(|i| dot(s[i], *p) + b[i]))
            .collect();
        let df = &calc.d::<D0>().unwrap() * &calc.form::<D0, Primal>(f).unwrap();
        let flat = calc.flat_vertices(&x).unwrap();
        assert!((&flat - &df).unwrap().max_abs() < 1e-12, "{name}");
    }
}

fn check_masses<G: TangentFrame>(calc: &Calculus<G, Dim2>, name: &str, tol: f64) {
    let m1 = calc.whitney_mass1().unwrap();
    let d0 = calc.d::<D0>().unwrap();
    // d₀ᵀ M1 d₀ = d₀ᵀ ⋆₁ d₀ (the P1 stiffness matrix is the cotangent Laplacian)
    let d0t = calc.transpose(&d0).unwrap();
    let k = &(&d0t * &m1) * &d0;
    let l = calc.laplacian().unwrap();
    let (dk, dl) = (k.matrix().to_dense(), l.matrix().to_dense());
    let scale = dl.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, (rk, rl)) in dk.iter().zip(&dl).enumerate() {
        for (j, (x, y)) in rk.iter().zip(rl).enumerate() {
            assert!(
                (x - y).abs() <= tol * scale,
                "{name}: ({i}, {j}) {x} vs {y}"
            );
        }
    }
    // symmetric and positive definite: Cholesky succeeds, xᵀ M x > 0 for random x
    let dm = m1.matrix().to_dense();
    for (i, r) in dm.iter().enumerate() {
        for (j, v) in r.iter().enumerate() {
            assert!((v - dm[j][i]).abs() < 1e-14, "{name}: M1 symmetric");
        }
    }
    let spd = solve::SpdSolver::new(&m1.to_faer().unwrap());
    assert!(spd.is_ok(), "{name}: M1 is SPD ({:?})", spd.err());
    let x = calc
        .form::<D1, Primal>(rand_vec(calc.num_cells(1), 8))
        .unwrap();
    let mx = &m1 * &x;
    assert!(
        x.values()
            .iter()
            .zip(mx.values())
            .map(|(a, b)| a * b)
            .sum::<f64>()
            > 0.0
    );
    // the same matrix by name
    let named = calc.operator_by_name("whitney-mass1").unwrap();
    assert_eq!(
        (named.rows.degree, named.rows.dual, named.cols.degree),
        (1, true, 1)
    );
    assert_eq!(named.matrix.to_dense(), m1.matrix().to_dense());
    // M0 row sums are the barycentric dual areas, and 1ᵀ M0 1 is the total area
    let m0 = calc.whitney_mass0().unwrap();
    let ones = calc
        .form::<D0, Primal>(vec![1.0; calc.num_cells(0)])
        .unwrap();
    let rows = &m0 * &ones;
    let tri = calc.triangles().unwrap();
    let m2 = calc.whitney_mass2().unwrap();
    let inv_area = m2.matrix().diagonal().unwrap().to_vec();
    let mut bary = vec![0.0; calc.num_cells(0)];
    for f in 0..tri.len() {
        for v in tri.corners(f) {
            bary[v as usize] += 1.0 / (3.0 * inv_area[f]);
        }
    }
    for (v, (a, b)) in rows.values().iter().zip(&bary).enumerate() {
        assert!((a - b).abs() < 1e-14, "{name}: vertex {v} {a} vs {b}");
    }
    // M2 = ⋆₂ of the circumcentric dual
    let star2 = calc.star::<D2>().unwrap();
    for (a, b) in inv_area.iter().zip(star2.matrix().diagonal().unwrap()) {
        assert!((a - b).abs() < 1e-10 * a.abs());
    }
}

#[test]
fn mass_matrices() {
    for (name, mesh) in meshes() {
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        check_masses(&calc, name, 1e-12);
    }
    // the same on an intrinsic metric (local frames from the lengths)
    let torus = jitter(generators::torus(1.0, 0.4, 10, 7).unwrap(), 0.02, 3);
    let lengths = EdgeLengths::from_embedding(&torus).unwrap();
    let embedded_m1 = Calculus::<_, Dim2>::new(&torus)
        .unwrap()
        .whitney_mass1()
        .unwrap()
        .matrix()
        .to_dense();
    let (mesh, _) = torus.into_parts();
    let calc = Calculus::<_, Dim2>::new(Intrinsic::new(mesh, lengths).unwrap()).unwrap();
    check_masses(&calc, "intrinsic torus", 1e-12);
    let m1 = calc.whitney_mass1().unwrap().matrix().to_dense();
    for (ra, rb) in m1.iter().zip(&embedded_m1) {
        for (a, b) in ra.iter().zip(rb) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}

#[test]
fn intrinsic_sharp_is_the_gradient_in_local_frames() {
    let disk = jitter(generators::disk(3, 10).unwrap(), 0.01, 4);
    let f: Vec<f64> = disk.positions().iter().map(|p| 2.0 * p[0] - p[1]).collect();
    let lengths = EdgeLengths::from_embedding(&disk).unwrap();
    let calc_e = Calculus::<_, Dim2>::new(&disk).unwrap();
    let emb = calc_e
        .whitney_sharp(
            &(&calc_e.d::<D0>().unwrap() * &calc_e.form::<D0, Primal>(f.clone()).unwrap()),
        )
        .unwrap();
    let (mesh, _) = disk.clone().into_parts();
    let calc = Calculus::<_, Dim2>::new(Intrinsic::new(mesh, lengths).unwrap()).unwrap();
    let df = &calc.d::<D0>().unwrap() * &calc.form::<D0, Primal>(f).unwrap();
    let loc = calc.whitney_sharp(&df).unwrap();
    // the local frame is a rigid motion of the embedded triangle: same norms, same line
    // integrals along the edges
    for (fi, (a, b)) in emb.iter().zip(&loc).enumerate() {
        assert!((dot(*a, *a) - dot(*b, *b)).abs() < 1e-10, "face {fi}");
        assert!(b[2].abs() < 1e-15);
        let wf = calc.whitney_face(fi).unwrap();
        let d = sub(wf.coords[1], wf.coords[0]);
        let c = wf.corners;
        let de = sub(
            disk.vertex_position(c[1] as usize),
            disk.vertex_position(c[0] as usize),
        );
        assert!((dot(*b, d) - dot(*a, de)).abs() < 1e-10);
    }
}

#[test]
fn errors() {
    let mesh = generators::icosphere(1).unwrap();
    let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
    assert!(matches!(
        calc.flat_faces(&[[0.0; 3]; 3]),
        Err(DecError::LengthMismatch { .. })
    ));
    let mut x = vec![[0.0; 3]; calc.num_cells(2)];
    x[5][1] = f64::NAN;
    assert!(matches!(
        calc.flat_faces(&x),
        Err(DecError::NonFinite { index: 5, .. })
    ));
    assert!(matches!(
        calc.flat_vertices(&[[0.0; 3]; 2]),
        Err(DecError::LengthMismatch { .. })
    ));
    let w = calc.zero_form::<D1, Primal>();
    assert!(matches!(
        calc.whitney_sharp_at(&w, 10_000, [1.0, 0.0, 0.0]),
        Err(DecError::LengthMismatch { .. })
    ));
    assert!(matches!(
        calc.whitney_sharp_at(&w, 0, [f64::NAN, 0.0, 0.0]),
        Err(DecError::NonFinite { .. })
    ));
    // the table kernel: checked lengths, and equal to the typed wedge
    let tri = calc.triangles().unwrap();
    let mut out = vec![0.0; tri.len()];
    assert!(matches!(
        tri.wedge11_values(&[0.0; 2], &[0.0; 2], &mut out),
        Err(DecError::LengthMismatch { .. })
    ));
    let (a, b) = (
        rand_vec(calc.num_cells(1), 41),
        rand_vec(calc.num_cells(1), 42),
    );
    tri.wedge11_values(&a, &b, &mut out).unwrap();
    let w = calc
        .wedge11(
            &calc.form::<D1, Primal>(a).unwrap(),
            &calc.form::<D1, Primal>(b).unwrap(),
        )
        .unwrap();
    assert_eq!(w.values(), &out[..]);
    let wf = calc.whitney_face(3).unwrap();
    assert!(matches!(
        wf.sharp_at(&[1.0], [1.0, 0.0, 0.0]),
        Err(DecError::LengthMismatch { .. })
    ));
    assert!(matches!(
        wf.p1_gradient(&[]),
        Err(DecError::LengthMismatch { .. })
    ));
    let w = calc.zero_form::<D1, Primal>();
    let other = Calculus::<_, Dim2>::new(&mesh).unwrap();
    assert!(matches!(
        other.whitney_sharp(&w),
        Err(DecError::WrongComplex { .. })
    ));
    // a degenerate triangle (collinear corners) is named
    let flat = SurfaceMesh::from_triangles(4, &[[0, 1, 2], [0, 2, 3]]).unwrap();
    let g = Embedded::new(
        flat,
        vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    )
    .unwrap();
    let calc = Calculus::<_, Dim2>::new(&g).unwrap();
    assert!(matches!(
        calc.whitney_mass1(),
        Err(DecError::DegenerateCell { k: 2, cell: 0, .. })
    ));
    // quads are not triangles
    let px = Calculus::<_, Dim2>::new(stokes_complex::CubicalComplex::grid(&[2, 2], 1.0).unwrap())
        .unwrap();
    assert!(matches!(
        px.whitney_mass0(),
        Err(DecError::NotATriangle {
            face: 0,
            edges: 4,
            ..
        })
    ));
}

#[test]
fn mass1_is_the_l2_product_of_the_interpolants() {
    // αᵀ M1 β = ∫ α♯ · β♯, the integrand quadratic: the edge-midpoint rule is exact
    for (name, mesh) in meshes() {
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let a = calc
            .form::<D1, Primal>(rand_vec(calc.num_cells(1), 51))
            .unwrap();
        let b = calc
            .form::<D1, Primal>(rand_vec(calc.num_cells(1), 52))
            .unwrap();
        let m1 = calc.whitney_mass1().unwrap();
        let mb = &m1 * &b;
        let galerkin: f64 = a.values().iter().zip(mb.values()).map(|(x, y)| x * y).sum();
        let mut quad = 0.0;
        for f in 0..calc.num_cells(2) {
            let wf = calc.whitney_face(f).unwrap();
            for m in [[0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5]] {
                let (u, v) = (
                    wf.sharp_at(a.values(), m).unwrap(),
                    wf.sharp_at(b.values(), m).unwrap(),
                );
                quad += wf.area / 3.0 * dot(u, v);
            }
        }
        assert!(
            (galerkin - quad).abs() < 1e-11 * quad.abs().max(1.0),
            "{name}: {galerkin} vs {quad}"
        );
    }
}

#[test]
fn tetrahedron_basis() {
    use stokes_dec::whitney::{TET_EDGES, TET_FACES, WhitneyTet};
    let p = [
        [0.1, -0.2, 0.0],
        [1.3, 0.1, 0.2],
        [0.2, 0.9, -0.1],
        [0.3, 0.2, 1.1],
    ];
    let t = WhitneyTet::new(p, 0).unwrap();
    let vol = {
        let e: Vec<[f64; 3]> = (1..4).map(|i| sub(p[i], p[0])).collect();
        let c = [
            e[1][1] * e[2][2] - e[1][2] * e[2][1],
            e[1][2] * e[2][0] - e[1][0] * e[2][2],
            e[1][0] * e[2][1] - e[1][1] * e[2][0],
        ];
        dot(e[0], c) / 6.0
    };
    assert!((t.volume - vol).abs() < 1e-15 && (t.basis3() * vol - 1.0).abs() < 1e-12);
    // ∇λᵢ · (pⱼ − p₀) = δᵢⱼ − δᵢ₀
    for i in 0..4 {
        for j in 1..4 {
            let expect = f64::from(u8::from(i == j)) - f64::from(u8::from(i == 0));
            assert!((dot(t.grads[i], sub(p[j], p[0])) - expect).abs() < 1e-12);
        }
    }
    // line integrals of the edge forms: δ (2-point Gauss, exact for the linear field)
    let g = 0.5 / 3f64.sqrt();
    for (a, &[i, j]) in TET_EDGES.iter().enumerate() {
        let d = sub(p[j], p[i]);
        let mut integral = [0.0; 6];
        for s in [0.5 - g, 0.5 + g] {
            let mut bary = [0.0; 4];
            bary[i] = 1.0 - s;
            bary[j] = s;
            assert!((t.basis0(bary).iter().sum::<f64>() - 1.0).abs() < 1e-15);
            for (b, w) in t.basis1(bary).iter().enumerate() {
                integral[b] += 0.5 * dot(*w, d);
            }
        }
        for (b, v) in integral.iter().enumerate() {
            let expect = if a == b { 1.0 } else { 0.0 };
            assert!((v - expect).abs() < 1e-12, "edge {a}, basis {b}: {v}");
        }
    }
    // fluxes of the face forms: δ (centroid rule, exact for the linear field)
    for (a, &[i, j, k]) in TET_FACES.iter().enumerate() {
        let (u, v) = (sub(p[j], p[i]), sub(p[k], p[i]));
        let n = [
            0.5 * (u[1] * v[2] - u[2] * v[1]),
            0.5 * (u[2] * v[0] - u[0] * v[2]),
            0.5 * (u[0] * v[1] - u[1] * v[0]),
        ];
        let mut bary = [0.0; 4];
        for c in [i, j, k] {
            bary[c] = 1.0 / 3.0;
        }
        for (b, w) in t.basis2(bary).iter().enumerate() {
            let expect = if a == b { 1.0 } else { 0.0 };
            assert!((dot(*w, n) - expect).abs() < 1e-12, "face {a}, basis {b}");
        }
    }
    // a flat tetrahedron is named
    let flat = [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]];
    assert!(matches!(
        WhitneyTet::new(flat, 7),
        Err(DecError::DegenerateCell { k: 3, cell: 7, .. })
    ));
}
