//! The discrete wedge product: formula (10) by hand, exactness on constant forms, graded
//! antisymmetry, bilinearity, the Leibniz rule on random complexes, associativity on closed
//! forms and its failure in general, fast kernels against the general formula, the operator
//! matrices, grids (Foare, Lachaud, Talbot 2016's diag(M01 f) β) and the wedge-star against the
//! cotangent formula (11).

use proptest::prelude::*;
use std::collections::{BTreeSet, HashMap};
use stokes_complex::{
    Adjacency, BinaryVolume, CellComplex, CubicalComplex, DigitalSurface, Embedded, Embedding,
    SimplicialComplex, generators,
};
use stokes_dec::*;

mod common;
use common::rand_vec;

fn close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = a.iter().chain(b).fold(1.0f64, |m, v| m.max(v.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol * scale, "{what}: [{i}] {x} vs {y}");
    }
}

/// A random simplicial complex of top dimension `dim` on `nv` vertices: `count` distinct
/// top simplices with random vertex orders, random positions.
fn random_complex(nv: usize, dim: usize, count: usize, seed: u64) -> Embedded<SimplicialComplex> {
    let r = rand_vec(3 * nv, seed);
    let mut seen = BTreeSet::new();
    let mut simplices = Vec::new();
    let mut state = seed | 1;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % 1_000_003) as f64 / 1_000_003.0
    };
    let mut tries = 0;
    while simplices.len() < count && tries < 20 * count {
        tries += 1;
        let mut s: Vec<u32> = Vec::new();
        while s.len() < dim + 1 {
            let v = ((next() * nv as f64) as u32).min(nv as u32 - 1);
            if !s.contains(&v) {
                s.push(v);
            }
        }
        let mut key = s.clone();
        key.sort_unstable();
        if seen.insert(key) {
            simplices.push(s);
        }
    }
    let positions: Vec<[f64; 3]> = (0..nv)
        .map(|i| [r[3 * i], r[3 * i + 1], r[3 * i + 2]])
        .collect();
    let c = SimplicialComplex::new(nv, &simplices).unwrap();
    Embedded::new(c, positions).unwrap()
}

#[test]
fn formula_10_on_one_triangle_by_hand() {
    let c = SimplicialComplex::new(3, [[0u32, 1, 2]]).unwrap();
    let g = Embedded::new(c, vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).unwrap();
    let calc = Calculus::<_, Dim2>::new(&g).unwrap();
    // stored edges (lexicographic): [0,1], [0,2], [1,2]
    let a = calc.form::<D1, Primal>(vec![1.0, 2.0, 3.0]).unwrap();
    let b = calc.form::<D1, Primal>(vec![4.0, -1.0, 5.0]).unwrap();
    // e₀ = [0,1], e₁ = [1,2], e₂ = [2,0]: α = (1, 3, −2), β = (4, 5, 1);
    // ⅙ det[[1, 3, −2], [4, 5, 1], [1, 1, 1]] = ⅙ (4 − 9 + 2) = −½
    let w = calc.wedge11(&a, &b).unwrap();
    assert!((w.values()[0] + 0.5).abs() < 1e-15, "{:?}", w.values());
    // Gu's (2024) final form with reversed columns (k, j, i) is the negative
    let seed_final = {
        let (al, be): ([f64; 3], [f64; 3]) = ([1.0, 3.0, -2.0], [4.0, 5.0, 1.0]);
        let det = |c: [usize; 3]| {
            al[c[0]] * (be[c[1]] - be[c[2]]) - al[c[1]] * (be[c[0]] - be[c[2]])
                + al[c[2]] * (be[c[0]] - be[c[1]])
        };
        det([2, 1, 0]) / 6.0
    };
    assert!((seed_final - 0.5).abs() < 1e-15);
    // the other orientation of the same triangle gives +½
    let c2 = SimplicialComplex::new(3, [[0u32, 2, 1]]).unwrap();
    let g2 = Embedded::new(c2, vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).unwrap();
    let calc2 = Calculus::<_, Dim2>::new(&g2).unwrap();
    let a2 = calc2.form::<D1, Primal>(vec![1.0, 2.0, 3.0]).unwrap();
    let b2 = calc2.form::<D1, Primal>(vec![4.0, -1.0, 5.0]).unwrap();
    assert!((calc2.wedge11(&a2, &b2).unwrap().values()[0] - 0.5).abs() < 1e-15);
    // and the general formula agrees
    let r = calc.wedge_reference(&a, &b).unwrap();
    assert!((r.values()[0] + 0.5).abs() < 1e-15);
}

#[test]
fn constant_forms_are_exact() {
    // α = d(a·x), β = d(b·x) on a planar mesh: ∫_σ α∧β = (a₁b₂ − a₂b₁)·area, exactly
    let disk = generators::disk(3, 9).unwrap();
    let calc = Calculus::<_, Dim2>::new(&disk).unwrap();
    let lin = |a: [f64; 2]| {
        calc.form::<D0, Primal>(
            disk.positions()
                .iter()
                .map(|p| a[0] * p[0] + a[1] * p[1])
                .collect(),
        )
        .unwrap()
    };
    let d0 = calc.d::<D0>().unwrap();
    let (a, b) = ([0.3, -1.2], [2.0, 0.7]);
    let w = calc.wedge11(&(&d0 * &lin(a)), &(&d0 * &lin(b))).unwrap();
    let cross = a[0] * b[1] - a[1] * b[0];
    for f in 0..calc.num_cells(2) {
        let area = disk.face_vector_area(f)[2];
        assert!((w.values()[f] - cross * area).abs() < 1e-14, "face {f}");
    }
}

fn random_form<D: Degree + InDim<N>, G: Geometry, N: Dimension>(
    calc: &Calculus<G, N>,
    seed: u64,
) -> Form<D, Primal> {
    let n = calc.num_cells(D::K);
    calc.form::<D, Primal>(rand_vec(n, seed)).unwrap()
}

fn leibniz_2d<G: Geometry>(calc: &Calculus<G, Dim2>, seed: u64) {
    let (d0, d1) = (calc.d::<D0>().unwrap(), calc.d::<D1>().unwrap());
    let f = random_form::<D0, _, _>(calc, seed);
    let g = random_form::<D0, _, _>(calc, seed + 1);
    let b = random_form::<D1, _, _>(calc, seed + 2);
    // d(fg) = df ∧ g + f ∧ dg
    let lhs = &d0 * &calc.wedge(&f, &g).unwrap();
    let rhs =
        (&calc.wedge(&(&d0 * &f), &g).unwrap() + &calc.wedge(&f, &(&d0 * &g)).unwrap()).unwrap();
    close(lhs.values(), rhs.values(), 1e-13, "d(f g)");
    // d(f ∧ β) = df ∧ β + f ∧ dβ
    let lhs = &d1 * &calc.wedge01(&f, &b).unwrap();
    let rhs =
        (&calc.wedge11(&(&d0 * &f), &b).unwrap() + &calc.wedge(&f, &(&d1 * &b)).unwrap()).unwrap();
    close(lhs.values(), rhs.values(), 1e-13, "d(f ∧ β)");
    // d(β ∧ f) = dβ ∧ f − β ∧ df
    let lhs = &d1 * &calc.wedge(&b, &f).unwrap();
    let rhs =
        (&calc.wedge(&(&d1 * &b), &f).unwrap() - &calc.wedge11(&b, &(&d0 * &f)).unwrap()).unwrap();
    close(lhs.values(), rhs.values(), 1e-13, "d(β ∧ f)");
}

fn leibniz_3d<G: Geometry>(calc: &Calculus<G, Dim3>, seed: u64) {
    let (d0, d1, d2) = (
        calc.d::<D0>().unwrap(),
        calc.d::<D1>().unwrap(),
        calc.d::<D2>().unwrap(),
    );
    let f = random_form::<D0, _, _>(calc, seed);
    let a = random_form::<D1, _, _>(calc, seed + 1);
    let b = random_form::<D1, _, _>(calc, seed + 2);
    let s = random_form::<D2, _, _>(calc, seed + 3);
    // d(α ∧ β) = dα ∧ β − α ∧ dβ  (3-forms)
    let lhs = &d2 * &calc.wedge11(&a, &b).unwrap();
    let rhs =
        (&calc.wedge(&(&d1 * &a), &b).unwrap() - &calc.wedge(&a, &(&d1 * &b)).unwrap()).unwrap();
    close(lhs.values(), rhs.values(), 1e-13, "d(α ∧ β) in 3-D");
    // d(f ∧ σ) = df ∧ σ + f ∧ dσ
    let lhs = &d2 * &calc.wedge(&f, &s).unwrap();
    let rhs =
        (&calc.wedge(&(&d0 * &f), &s).unwrap() + &calc.wedge(&f, &(&d2 * &s)).unwrap()).unwrap();
    close(lhs.values(), rhs.values(), 1e-13, "d(f ∧ σ)");
    // d(f ∧ α) = df ∧ α + f ∧ dα  (2-forms, on the triangles of a tet mesh)
    let lhs = &d1 * &calc.wedge01(&f, &a).unwrap();
    let rhs =
        (&calc.wedge11(&(&d0 * &f), &a).unwrap() + &calc.wedge(&f, &(&d1 * &a)).unwrap()).unwrap();
    close(lhs.values(), rhs.values(), 1e-13, "d(f ∧ α) in 3-D");
}

fn algebra_2d<G: Geometry>(calc: &Calculus<G, Dim2>, seed: u64) {
    let f = random_form::<D0, _, _>(calc, seed);
    let a = random_form::<D1, _, _>(calc, seed + 1);
    let b = random_form::<D1, _, _>(calc, seed + 2);
    let c = random_form::<D1, _, _>(calc, seed + 3);
    let s = random_form::<D2, _, _>(calc, seed + 4);
    // graded antisymmetry
    let ab = calc.wedge11(&a, &b).unwrap();
    let ba = calc.wedge11(&b, &a).unwrap();
    close(ab.values(), (-&ba).values(), 1e-14, "α∧β = −β∧α");
    close(
        calc.wedge(&f, &a).unwrap().values(),
        calc.wedge(&a, &f).unwrap().values(),
        1e-14,
        "f∧α = α∧f",
    );
    assert!(calc.wedge11(&a, &a).unwrap().max_abs() < 1e-15, "α∧α = 0");
    // bilinearity
    let lhs = calc.wedge11(&(&a + &c.scaled(2.5)).unwrap(), &b).unwrap();
    let rhs = ab.add_scaled(2.5, &calc.wedge11(&c, &b).unwrap()).unwrap();
    close(lhs.values(), rhs.values(), 1e-13, "linear in α");
    let lhs = calc.wedge11(&a, &b.add_scaled(-3.0, &c).unwrap()).unwrap();
    let rhs = ab.add_scaled(-3.0, &calc.wedge11(&a, &c).unwrap()).unwrap();
    close(lhs.values(), rhs.values(), 1e-13, "linear in β");
    // fast kernels = the general formula
    close(
        ab.values(),
        calc.wedge_reference(&a, &b).unwrap().values(),
        1e-14,
        "1∧1 fast",
    );
    close(
        calc.wedge01(&f, &a).unwrap().values(),
        calc.wedge_reference(&f, &a).unwrap().values(),
        1e-14,
        "0∧1 fast",
    );
    close(
        calc.wedge(&a, &f).unwrap().values(),
        calc.wedge_reference(&a, &f).unwrap().values(),
        1e-14,
        "1∧0 fast",
    );
    close(
        calc.wedge(&f, &s).unwrap().values(),
        calc.wedge_reference(&f, &s).unwrap().values(),
        1e-14,
        "0∧2 fast",
    );
    close(
        calc.wedge(&s, &f).unwrap().values(),
        calc.wedge_reference(&s, &f).unwrap().values(),
        1e-14,
        "2∧0 fast",
    );
    // operators
    let op11 = calc.wedge_operator11(&b).unwrap();
    close(
        (&op11 * &a).values(),
        ab.values(),
        1e-14,
        "wedge_operator11",
    );
    let op01 = calc.wedge_operator01(&a).unwrap();
    close(
        (&op01 * &f).values(),
        calc.wedge01(&f, &a).unwrap().values(),
        1e-14,
        "wedge_operator01",
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn leibniz_and_algebra_on_random_2_complexes(seed in 0u64..1_000_000, nv in 5usize..12, count in 3usize..20) {
        let g = random_complex(nv, 2, count, seed);
        let calc = Calculus::<_, Dim2>::new(&g).unwrap();
        leibniz_2d(&calc, seed);
        algebra_2d(&calc, seed + 10);
    }

    #[test]
    fn leibniz_on_random_3_complexes(seed in 0u64..1_000_000, nv in 5usize..10, count in 2usize..14) {
        let g = random_complex(nv, 3, count, seed);
        let calc = Calculus::<_, Dim3>::new(&g).unwrap();
        leibniz_3d(&calc, seed);
        // fast kernels against the general formula in 3-D
        let f = random_form::<D0, _, _>(&calc, seed + 5);
        let a = random_form::<D1, _, _>(&calc, seed + 6);
        let b = random_form::<D1, _, _>(&calc, seed + 7);
        let t = random_form::<D3, _, _>(&calc, seed + 8);
        close(calc.wedge11(&a, &b).unwrap().values(),
              calc.wedge_reference(&a, &b).unwrap().values(), 1e-14, "1∧1 on tets");
        close(calc.wedge(&f, &t).unwrap().values(),
              calc.wedge_reference(&f, &t).unwrap().values(), 1e-14, "0∧3 on tets");
        // (−1)^{1·2} = +1: α ∧ σ = σ ∧ α
        let s = random_form::<D2, _, _>(&calc, seed + 9);
        close(calc.wedge(&a, &s).unwrap().values(),
              calc.wedge(&s, &a).unwrap().values(), 1e-14, "α∧σ = σ∧α");
    }
}

#[test]
fn leibniz_on_meshes() {
    let torus = generators::torus(1.0, 0.4, 9, 7).unwrap();
    let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
    leibniz_2d(&calc, 3);
    algebra_2d(&calc, 4);
    let cube = generators::cube_tetrahedra(2, 1.0).unwrap();
    let calc3 = Calculus::<_, Dim3>::new(&cube).unwrap();
    leibniz_3d(&calc3, 5);
}

#[test]
fn integrals_on_a_closed_surface() {
    let torus = generators::torus(1.0, 0.4, 12, 8).unwrap();
    let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
    let d0 = calc.d::<D0>().unwrap();
    let w = random_form::<D1, _, _>(&calc, 7);
    // ∫ ω ∧ ω = 0 (pointwise, by antisymmetry)
    assert!(
        calc.wedge11(&w, &w)
            .unwrap()
            .values()
            .iter()
            .sum::<f64>()
            .abs()
            < 1e-14
    );
    // ∫ df ∧ ω = ∫ d(f ω) − ∫ f dω, and ∫ d(·) = 0 on a closed surface (Stokes + Leibniz)
    let f = random_form::<D0, _, _>(&calc, 8);
    let dw = &calc.d::<D1>().unwrap() * &w;
    let lhs: f64 = calc.wedge11(&(&d0 * &f), &w).unwrap().values().iter().sum();
    let rhs: f64 = -calc.wedge(&f, &dw).unwrap().values().iter().sum::<f64>();
    assert!((lhs - rhs).abs() < 1e-12, "{lhs} vs {rhs}");
    // ∫ df ∧ dg = 0
    let g = random_form::<D0, _, _>(&calc, 9);
    let s: f64 = calc
        .wedge11(&(&d0 * &f), &(&d0 * &g))
        .unwrap()
        .values()
        .iter()
        .sum();
    assert!(s.abs() < 1e-12, "∫ df ∧ dg = {s}");
}

#[test]
fn associativity_on_closed_forms_only() {
    let g = generators::cube_tetrahedra(2, 1.0).unwrap();
    let calc = Calculus::<_, Dim3>::new(&g).unwrap();
    let d0 = calc.d::<D0>().unwrap();
    let (f, gg, h) = (
        random_form::<D0, _, _>(&calc, 1),
        random_form::<D0, _, _>(&calc, 2),
        random_form::<D0, _, _>(&calc, 3),
    );
    let (df, dg, dh) = (&d0 * &f, &d0 * &gg, &d0 * &h);
    // (df ∧ dg) ∧ dh = df ∧ (dg ∧ dh)
    let left = calc.wedge(&calc.wedge11(&df, &dg).unwrap(), &dh).unwrap();
    let right = calc.wedge(&df, &calc.wedge11(&dg, &dh).unwrap()).unwrap();
    close(left.values(), right.values(), 1e-13, "closed 1-forms");
    assert!(left.max_abs() > 1e-3, "a non-trivial 3-form");
    // it fails for general 1-forms: an explicit counterexample
    let (a, b, c) = (
        random_form::<D1, _, _>(&calc, 4),
        random_form::<D1, _, _>(&calc, 5),
        random_form::<D1, _, _>(&calc, 6),
    );
    let left = calc.wedge(&calc.wedge11(&a, &b).unwrap(), &c).unwrap();
    let right = calc.wedge(&a, &calc.wedge11(&b, &c).unwrap()).unwrap();
    let gap = (&left - &right).unwrap().max_abs();
    assert!(gap > 1e-3, "(α∧β)∧γ − α∧(β∧γ) = {gap}");
    // and for 0-forms: (f g) ∧ α ≠ f ∧ (g ∧ α) on an edge with f, g not constant
    let a = random_form::<D1, _, _>(&calc, 7);
    let left = calc.wedge01(&calc.wedge(&f, &gg).unwrap(), &a).unwrap();
    let right = calc.wedge01(&f, &calc.wedge01(&gg, &a).unwrap()).unwrap();
    assert!((&left - &right).unwrap().max_abs() > 1e-3);
    // but closed 0-forms (constants) associate
    let one = calc
        .form::<D0, Primal>(vec![2.0; calc.num_cells(0)])
        .unwrap();
    let left = calc.wedge01(&calc.wedge(&one, &gg).unwrap(), &a).unwrap();
    let right = calc.wedge01(&one, &calc.wedge01(&gg, &a).unwrap()).unwrap();
    close(left.values(), right.values(), 1e-14, "constant 0-form");
}

#[test]
fn grids_use_m01() {
    let pixels = CubicalComplex::grid(&[5, 4], 0.5).unwrap();
    let calc = Calculus::<_, Dim2>::new(&pixels).unwrap();
    let f = random_form::<D0, _, _>(&calc, 11);
    let b = random_form::<D1, _, _>(&calc, 12);
    let mf = &calc.m01().unwrap() * &f;
    let expect: Vec<f64> = mf
        .values()
        .iter()
        .zip(b.values())
        .map(|(x, y)| x * y)
        .collect();
    close(
        calc.wedge01(&f, &b).unwrap().values(),
        &expect,
        1e-15,
        "pixels",
    );
    close(
        (&calc.wedge_operator01(&b).unwrap() * &f).values(),
        &expect,
        1e-15,
        "pixels operator",
    );
    // the 1 ∧ 1 wedge is simplicial only: a typed error on pixels
    assert!(matches!(
        calc.wedge11(&b, &b),
        Err(DecError::Unsupported { .. })
    ));
    let vol = BinaryVolume::from_fn([3, 3, 2], |x, y, _| x + y < 4).unwrap();
    let surf = DigitalSurface::new(&vol, 1.0, Adjacency::Object6).unwrap();
    let calc = Calculus::<_, Dim2>::new(&surf).unwrap();
    let f = random_form::<D0, _, _>(&calc, 13);
    let b = random_form::<D1, _, _>(&calc, 14);
    let mf = &calc.m01().unwrap() * &f;
    let expect: Vec<f64> = mf
        .values()
        .iter()
        .zip(b.values())
        .map(|(x, y)| x * y)
        .collect();
    close(
        calc.wedge01(&f, &b).unwrap().values(),
        &expect,
        1e-15,
        "digital surface",
    );
}

#[test]
fn wedge_star_is_the_cotangent_formula() {
    for (name, mesh) in [
        ("icosphere", generators::icosphere(2).unwrap()),
        ("grid", generators::grid(5, 4, 1.0, 0.7).unwrap()),
        ("torus", generators::torus(1.0, 0.4, 10, 7).unwrap()),
    ] {
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let a = random_form::<D1, _, _>(&calc, 21);
        let b = random_form::<D1, _, _>(&calc, 22);
        // independent: per face ½ Σ cot θᵢ a(eᵢ) b(eᵢ), eᵢ opposite the corner i
        let mut edge = HashMap::new();
        for e in 0..mesh.num_cells(1) {
            let mut v = mesh.cell_vertices(1, e);
            v.sort_unstable();
            edge.insert((v[0], v[1]), e);
        }
        let mut expect = 0.0;
        for f in 0..mesh.num_cells(2) {
            let v = mesh.cell_vertices(2, f);
            for i in 0..3 {
                let (p, q, r) = (v[i], v[(i + 1) % 3], v[(i + 2) % 3]);
                let (pp, pq, pr) = (
                    mesh.vertex_position(p as usize),
                    mesh.vertex_position(q as usize),
                    mesh.vertex_position(r as usize),
                );
                let u: [f64; 3] = std::array::from_fn(|k| pq[k] - pp[k]);
                let w: [f64; 3] = std::array::from_fn(|k| pr[k] - pp[k]);
                let dot = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
                let cr = [
                    u[1] * w[2] - u[2] * w[1],
                    u[2] * w[0] - u[0] * w[2],
                    u[0] * w[1] - u[1] * w[0],
                ];
                let cot = dot / (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
                let e = edge[&(q.min(r), q.max(r))];
                expect += 0.5 * cot * a.values()[e] * b.values()[e];
            }
        }
        let got = calc.wedge_star11(&a, &b).unwrap();
        assert!(
            (got - expect).abs() < 1e-12 * expect.abs().max(1.0),
            "{name}: {got} vs {expect}"
        );
        // symmetric, and ∫ α ∧ ⋆α = ⟨α, α⟩ ≥ 0
        assert!((got - calc.wedge_star11(&b, &a).unwrap()).abs() < 1e-12);
        assert!((calc.wedge_star11(&a, &a).unwrap() - calc.inner(&a, &a).unwrap()).abs() < 1e-12);
    }
}

#[test]
fn mismatches_are_errors() {
    let s1 = generators::icosphere(1).unwrap();
    let c1 = Calculus::<_, Dim2>::new(&s1).unwrap();
    let c2 = Calculus::<_, Dim2>::new(&s1).unwrap();
    let a = c1.zero_form::<D1, Primal>();
    let b = c2.zero_form::<D1, Primal>();
    let f = c2.zero_form::<D0, Primal>();
    assert!(matches!(
        c1.wedge11(&a, &b),
        Err(DecError::WrongComplex { .. })
    ));
    assert!(matches!(
        c1.wedge01(&f, &a),
        Err(DecError::WrongComplex { .. })
    ));
    assert!(matches!(
        c1.wedge_reference(&a, &b),
        Err(DecError::WrongComplex { .. })
    ));
    assert!(matches!(
        c1.wedge_operator11(&b),
        Err(DecError::WrongComplex { .. })
    ));
    assert!(matches!(
        c1.wedge_operator01(&b),
        Err(DecError::WrongComplex { .. })
    ));
    assert!(matches!(
        c1.wedge_star11(&a, &b),
        Err(DecError::WrongComplex { .. })
    ));
    // a quad face: the 1 ∧ 1 wedge needs triangles
    let faces = stokes_complex::FaceList::from_polygons(&[vec![0u32, 1, 2, 3], vec![0, 3, 4]]);
    {
        let q = stokes_complex::PolygonComplex::new(5, &faces).unwrap();
        let pos = vec![
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, 0.5, 0.0],
        ];
        let g = Embedded::new(q, pos).unwrap();
        let calc = Calculus::<_, Dim2>::new(&g).unwrap();
        let a = calc.zero_form::<D1, Primal>();
        assert!(calc.wedge11(&a, &a).is_err());
        assert!(calc.wedge01(&calc.zero_form::<D0, Primal>(), &a).is_ok());
    }
}

#[test]
fn named_operators_with_a_form() {
    let torus = generators::torus(1.0, 0.4, 8, 6).unwrap();
    let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
    let b = random_form::<D1, _, _>(&calc, 31);
    let a = random_form::<D1, _, _>(&calc, 32);
    let f = random_form::<D0, _, _>(&calc, 33);
    let op = calc
        .operator_by_name_with_form("wedge11", b.values())
        .unwrap();
    assert_eq!(
        (op.rows.degree, op.rows.dual, op.cols.degree),
        (2, false, 1)
    );
    close(
        &op.matrix.apply(a.values()),
        calc.wedge11(&a, &b).unwrap().values(),
        1e-14,
        "named wedge11",
    );
    let op = calc
        .operator_by_name_with_form("wedge01", b.values())
        .unwrap();
    close(
        &op.matrix.apply(f.values()),
        calc.wedge01(&f, &b).unwrap().values(),
        1e-14,
        "named wedge01",
    );
    assert!(matches!(
        calc.operator_by_name_with_form("wedge11", &b.values()[1..]),
        Err(DecError::LengthMismatch { .. })
    ));
    let mut bad = b.values().to_vec();
    bad[3] = f64::NAN;
    assert!(matches!(
        calc.operator_by_name_with_form("wedge01", &bad),
        Err(DecError::NonFinite { index: 3, .. })
    ));
    assert!(matches!(
        calc.operator_by_name_with_form("wedge7", b.values()),
        Err(DecError::Unsupported { .. })
    ));
    assert!(FORM_OPERATOR_NAMES.iter().any(|(n, _)| *n == "wedge11"));
}
