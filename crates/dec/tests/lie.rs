//! Interior product and Lie derivative: exact cases (constant forms, the sign of i_X on
//! 2-forms), L_X f = i_X d f computed two ways, Cartan's formula commuting with d, and second
//! order convergence of L_X α to the smooth Lie derivative on refined grids away from the
//! boundary.

use stokes_complex::{CellComplex, Embedded, Embedding, SurfaceMesh, generators};
use stokes_dec::*;

mod common;
use common::rand_vec;

/// Stored endpoints (tail, head) of every edge, from ∂₁.
fn ends<C: CellComplex>(c: &C) -> Vec<(usize, usize)> {
    let d1 = c.boundary(1).unwrap();
    (0..d1.ncols())
        .map(|e| {
            let v: Vec<(usize, i8)> = d1.column(e).collect();
            if v[0].1 < 0 {
                (v[0].0, v[1].0)
            } else {
                (v[1].0, v[0].0)
            }
        })
        .collect()
}

/// 5-point Gauss–Legendre on [0, 1].
const GAUSS: [(f64, f64); 5] = [
    (0.046_910_077_030_668, 0.118_463_442_528_095),
    (0.230_765_344_947_158, 0.239_314_335_249_683),
    (0.5, 0.284_444_444_444_444),
    (0.769_234_655_052_842, 0.239_314_335_249_683),
    (0.953_089_922_969_332, 0.118_463_442_528_095),
];

/// The de Rham map of the smooth 1-form a₁ dx + a₂ dy.
fn de_rham(mesh: &Embedded<SurfaceMesh>, a: impl Fn(f64, f64) -> [f64; 2]) -> Vec<f64> {
    ends(mesh)
        .iter()
        .map(|&(t, h)| {
            let (p, q) = (mesh.vertex_position(t), mesh.vertex_position(h));
            let d = [q[0] - p[0], q[1] - p[1]];
            GAUSS
                .iter()
                .map(|&(s, w)| {
                    let v = a(p[0] + s * d[0], p[1] + s * d[1]);
                    w * (v[0] * d[0] + v[1] * d[1])
                })
                .sum()
        })
        .collect()
}

#[test]
fn exact_cases_and_the_sign_on_2_forms() {
    let grid = generators::grid(5, 4, 1.0, 0.8).unwrap();
    let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
    let p = grid.positions();
    let x: Vec<[f64; 3]> = p
        .iter()
        .map(|q| [0.3 + q[0] - 0.5 * q[1], -0.2 + 0.25 * q[0] + q[1], 0.0])
        .collect();
    // i_X of the constant form c₁dx + c₂dy is c·X at every vertex
    let c = [1.5, -0.7];
    let lin = calc
        .form::<D0, Primal>(p.iter().map(|q| c[0] * q[0] + c[1] * q[1]).collect())
        .unwrap();
    let alpha = &calc.d::<D0>().unwrap() * &lin;
    let ia = calc.interior_product1(&x, &alpha).unwrap();
    for (v, val) in ia.values().iter().enumerate() {
        let expect = c[0] * x[v][0] + c[1] * x[v][1];
        assert!((val - expect).abs() < 1e-12, "vertex {v}");
    }
    // i_∂x (dx∧dy) = dy: the sign of i_X β = ⋆(⋆β ∧ X♭) is +
    let area: Vec<f64> = (0..calc.num_cells(2))
        .map(|f| grid.face_vector_area(f)[2])
        .collect();
    let dxdy = calc.form::<D2, Primal>(area.clone()).unwrap();
    let ex = vec![[1.0, 0.0, 0.0]; calc.num_cells(0)];
    let dy = calc.interior_product2(&ex, &dxdy).unwrap();
    for (e, &(t, h)) in ends(&grid).iter().enumerate() {
        assert!(
            (dy.values()[e] - (p[h][1] - p[t][1])).abs() < 1e-14,
            "edge {e}"
        );
    }
    // a constant density b dx∧dy and a linear X: (i_X β)(e) = b ∫_e (X₁ dy − X₂ dx), exact
    let b = 2.5;
    let beta = calc
        .form::<D2, Primal>(area.iter().map(|a| b * a).collect())
        .unwrap();
    let ib = calc.interior_product2(&x, &beta).unwrap();
    for (e, &(t, h)) in ends(&grid).iter().enumerate() {
        let m: [f64; 2] = std::array::from_fn(|k| 0.5 * (x[t][k] + x[h][k]));
        let d = [p[h][0] - p[t][0], p[h][1] - p[t][1]];
        let expect = b * (m[0] * d[1] - m[1] * d[0]);
        assert!((ib.values()[e] - expect).abs() < 1e-13, "edge {e}");
    }
}

#[test]
fn lie_of_functions_two_ways_and_cartan() {
    // on a curved surface, X tangent: project a field onto the vertex normals' planes
    let sphere = generators::icosphere(2).unwrap();
    let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
    let x: Vec<[f64; 3]> = sphere
        .positions()
        .iter()
        .map(|p| {
            let w = [-p[1], p[0], 0.3 * p[2]];
            let n = p.map(|c| c / (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt());
            let wn = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
            std::array::from_fn(|k| w[k] - wn * n[k])
        })
        .collect();
    let f = calc
        .form::<D0, Primal>(rand_vec(calc.num_cells(0), 3))
        .unwrap();
    let (d0, d1) = (calc.d::<D0>().unwrap(), calc.d::<D1>().unwrap());
    let df = &d0 * &f;
    let a = calc.lie_derivative0(&x, &f).unwrap();
    let b = calc.interior_product1(&x, &df).unwrap();
    let scale = a.max_abs().max(1.0);
    assert!(
        (&a - &b).unwrap().max_abs() < 1e-12 * scale,
        "L_X f = i_X d f"
    );
    // L_X d f = d L_X f, and L_X dα = d L_X α
    let l1 = calc.lie_derivative1(&x, &df).unwrap();
    assert!((&l1 - &(&d0 * &a)).unwrap().max_abs() < 1e-11 * scale);
    let alpha = calc
        .form::<D1, Primal>(rand_vec(calc.num_cells(1), 4))
        .unwrap();
    let lhs = calc.lie_derivative2(&x, &(&d1 * &alpha)).unwrap();
    let rhs = &d1 * &calc.lie_derivative1(&x, &alpha).unwrap();
    assert!((&lhs - &rhs).unwrap().max_abs() < 1e-12 * lhs.max_abs().max(1.0));
    // errors
    assert!(matches!(
        calc.interior_product1(&x[1..], &alpha),
        Err(DecError::LengthMismatch { .. })
    ));
    let mut bad = x.clone();
    bad[7][2] = f64::INFINITY;
    assert!(matches!(
        calc.lie_derivative1(&bad, &alpha),
        Err(DecError::NonFinite { index: 7, .. })
    ));
}

fn field(p: [f64; 3]) -> [f64; 2] {
    [1.0 + p[0] - 0.5 * p[1], 0.5 + p[0] / 3.0 + 0.25 * p[1]]
}
fn alpha(x: f64, y: f64) -> [f64; 2] {
    [x.sin() * y.cos(), x * y * y]
}

/// The relative discrete L² error of L_X α on the edges away from the boundary, and on all
/// edges, on the n × n grid of the unit square.
fn lie_error(n: usize) -> (f64, f64) {
    let grid = generators::grid(n, n, 1.0, 1.0).unwrap();
    let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
    let p = grid.positions();
    let x: Vec<[f64; 3]> = p
        .iter()
        .map(|q| {
            let v = field(*q);
            [v[0], v[1], 0.0]
        })
        .collect();
    let a = calc.form::<D1, Primal>(de_rham(&grid, alpha)).unwrap();
    let got = calc.lie_derivative1(&x, &a).unwrap();
    // smooth: L_X α = d(α(X)) + i_X dα, dα = (y² + sin x sin y) dx∧dy,
    // i_X (c dx∧dy) = c (X₁ dy − X₂ dx)
    let phi = |q: [f64; 3]| {
        let (a, v) = (alpha(q[0], q[1]), field(q));
        a[0] * v[0] + a[1] * v[1]
    };
    let idalpha = de_rham(&grid, |x, y| {
        let c = y * y + x.sin() * y.sin();
        let v = field([x, y, 0.0]);
        [-c * v[1], c * v[0]]
    });
    let boundary = calc.boundary_vertices();
    let mut on_b = vec![false; p.len()];
    for v in boundary {
        on_b[v] = true;
    }
    let (mut ei, mut ni, mut ea, mut na) = (0.0, 0.0, 0.0, 0.0);
    for (e, &(t, h)) in ends(&grid).iter().enumerate() {
        let exact = phi(p[h]) - phi(p[t]) + idalpha[e];
        let err = got.values()[e] - exact;
        ea += err * err;
        na += exact * exact;
        if !on_b[t] && !on_b[h] {
            ei += err * err;
            ni += exact * exact;
        }
    }
    ((ei / ni).sqrt(), (ea / na).sqrt())
}

#[test]
fn lie_derivative_converges() {
    let ns = [8usize, 16, 32, 64];
    let errs: Vec<(f64, f64)> = ns.iter().map(|&n| lie_error(n)).collect();
    // least-squares slope of log(err) against log(h)
    let fit = |pick: &dyn Fn(&(f64, f64)) -> f64| {
        let pts: Vec<(f64, f64)> = ns
            .iter()
            .zip(&errs)
            .map(|(&n, e)| ((1.0 / n as f64).ln(), pick(e).ln()))
            .collect();
        let m = pts.len() as f64;
        let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
        let (mx, my) = (sx / m, sy / m);
        let num: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let den: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
        num / den
    };
    let interior = fit(&|e| e.0);
    let all = fit(&|e| e.1);
    println!("errors {errs:?}; fitted rate interior {interior:.2}, all edges {all:.2}");
    // docs/dec.md: rate 2.0 away from the boundary (measured 2.00; relative error 5.5e-3 →
    // 8.7e-5 from n = 8 to 64), 0.5 over all edges (measured 0.50)
    assert!(interior >= 1.9, "rate {interior} (errors {errs:?})");
    // the boundary layer (one-sided vertex stars) limits the rate over all edges to ½
    assert!(all >= 0.45, "rate over all edges {all} (errors {errs:?})");
    assert!(errs[3].0 < 1e-4, "{errs:?}");
}
