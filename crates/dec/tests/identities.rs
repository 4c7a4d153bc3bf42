//! The algebraic identities of the calculus, exactly or to rounding, on every complex type.

use stokes_complex::{
    Adjacency, BinaryVolume, CellComplex, CubicalComplex, DigitalSurface, EdgeLengths, Embedding,
    SurfaceMesh, generators,
};
use stokes_dec::*;

mod common;
use common::{jitter, rand_vec};

fn assert_zero(m: &Matrix, what: &str) {
    for (i, j, v) in m.triplets() {
        assert!(v == 0.0, "{what}: entry ({i}, {j}) = {v}");
    }
}

fn assert_close(a: &Matrix, b: &Matrix, tol: f64, what: &str) {
    let (da, db) = (a.to_dense(), b.to_dense());
    assert_eq!(da.len(), db.len(), "{what}: rows");
    let scale = da
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1.0);
    for (i, (ra, rb)) in da.iter().zip(&db).enumerate() {
        for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
            assert!(
                (x - y).abs() <= tol * scale,
                "{what}: ({i}, {j}) {x} vs {y}"
            );
        }
    }
}

fn surface_identities<G: Geometry>(calc: &Calculus<G, Dim2>, name: &str) {
    // d∘d = 0 and d̃∘d̃ = 0, exactly
    assert_zero(
        (&calc.d::<D1>().unwrap() * &calc.d::<D0>().unwrap()).matrix(),
        name,
    );
    assert_zero(
        (&calc.dual_d::<D1>().unwrap() * &calc.dual_d::<D0>().unwrap()).matrix(),
        name,
    );
    // ⋆̃⋆ = (−1)^{k(n−k)}
    let one = |k: usize| if k * (2 - k) % 2 == 0 { 1.0 } else { -1.0 };
    let checks: [(Matrix, f64); 3] = [
        (
            (&calc.dual_star::<D2>().unwrap() * &calc.star::<D0>().unwrap())
                .matrix()
                .clone(),
            one(0),
        ),
        (
            (&calc.dual_star::<D1>().unwrap() * &calc.star::<D1>().unwrap())
                .matrix()
                .clone(),
            one(1),
        ),
        (
            (&calc.dual_star::<D0>().unwrap() * &calc.star::<D2>().unwrap())
                .matrix()
                .clone(),
            one(2),
        ),
    ];
    for (m, s) in checks {
        for v in m.diagonal().expect("diagonal stays diagonal") {
            assert!((v - s).abs() < 1e-12, "{name}: ⋆̃⋆ = {v}, want {s}");
        }
    }
    // δ = (−1)^{n(k+1)+1} ⋆̃ d̃ ⋆, and δ is the adjoint of d
    let sign = |k: usize| {
        if (2 * (k + 1) + 1) % 2 == 0 {
            1.0
        } else {
            -1.0
        }
    };
    let formula1 = &(&calc.dual_star::<D2>().unwrap() * &calc.dual_d::<D1>().unwrap())
        * &calc.star::<D1>().unwrap();
    assert_close(
        calc.codifferential::<D1>().unwrap().matrix(),
        &formula1.matrix().scale(sign(1)),
        1e-12,
        name,
    );
    let formula2 = &(&calc.dual_star::<D1>().unwrap() * &calc.dual_d::<D0>().unwrap())
        * &calc.star::<D2>().unwrap();
    assert_close(
        calc.codifferential::<D2>().unwrap().matrix(),
        &formula2.matrix().scale(sign(2)),
        1e-12,
        name,
    );
    assert_close(
        calc.adjoint(&calc.d::<D0>().unwrap()).unwrap().matrix(),
        calc.codifferential::<D1>().unwrap().matrix(),
        1e-12,
        name,
    );
    for seed in 0..3 {
        let a = calc
            .form::<D0, Primal>(rand_vec(calc.num_cells(0), seed))
            .unwrap();
        let b = calc
            .form::<D1, Primal>(rand_vec(calc.num_cells(1), seed + 10))
            .unwrap();
        let c = calc
            .form::<D2, Primal>(rand_vec(calc.num_cells(2), seed + 20))
            .unwrap();
        let d0 = calc.d::<D0>().unwrap();
        let d1 = calc.d::<D1>().unwrap();
        let lhs = calc.inner(&(&d0 * &a), &b).unwrap();
        let rhs = calc
            .inner(&a, &(&calc.codifferential::<D1>().unwrap() * &b))
            .unwrap();
        assert!(
            (lhs - rhs).abs() <= 1e-10 * lhs.abs().max(1.0),
            "{name}: ⟨dα,β⟩ {lhs} ⟨α,δβ⟩ {rhs}"
        );
        let lhs = calc.inner(&(&d1 * &b), &c).unwrap();
        let rhs = calc
            .inner(&b, &(&calc.codifferential::<D2>().unwrap() * &c))
            .unwrap();
        assert!(
            (lhs - rhs).abs() <= 1e-10 * lhs.abs().max(1.0),
            "{name}: ⟨dβ,γ⟩ {lhs} ⟨β,δγ⟩ {rhs}"
        );
        // Δ is positive semidefinite for the Hodge inner products
        let lap1 = calc.laplace_de_rham::<D1>().unwrap();
        assert!(
            calc.inner(&b, &(&lap1 * &b)).unwrap() >= -1e-10,
            "{name}: Δ₁ not PSD"
        );
        let lap0 = calc.laplace_de_rham::<D0>().unwrap();
        assert!(
            calc.inner(&a, &(&lap0 * &a)).unwrap() >= -1e-10,
            "{name}: Δ₀ not PSD"
        );
    }
    // Δ₀ kills constants; the bare Laplacian is ⋆₀Δ₀
    let ones = calc
        .form::<D0, Primal>(vec![1.0; calc.num_cells(0)])
        .unwrap();
    assert!((&calc.laplace_de_rham::<D0>().unwrap() * &ones).max_abs() < 1e-10);
    assert_close(
        calc.laplacian().unwrap().matrix(),
        (&calc.mass().unwrap() * &calc.laplace_de_rham::<D0>().unwrap()).matrix(),
        1e-12,
        name,
    );
}

fn flat_torus(n: usize) -> Intrinsic<SurfaceMesh> {
    // periodic equilateral lattice: vertex (i, j) = i + n j; all edges of length 1
    let v = |i: usize, j: usize| ((i % n) + n * (j % n)) as u32;
    let mut tris = Vec::new();
    for j in 0..n {
        for i in 0..n {
            tris.push([v(i, j), v(i + 1, j), v(i, j + 1)]);
            tris.push([v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    let mesh = SurfaceMesh::from_triangles(n * n, &tris).unwrap();
    let lengths = EdgeLengths::new(&mesh, vec![1.0; mesh.num_cells(1)]).unwrap();
    Intrinsic::new(mesh, lengths).unwrap()
}

#[test]
fn identities_on_surfaces() {
    surface_identities(
        &Calculus::<_, Dim2>::new(generators::icosphere(2).unwrap()).unwrap(),
        "icosphere",
    );
    // UV tori and ring disks have cyclic quads, whose diagonals get ⋆₁ = 0 (cot α + cot β = 0):
    // jitter them so that every star is invertible
    let torus = jitter(generators::torus(1.0, 0.4, 16, 10).unwrap(), 0.01, 99);
    surface_identities(&Calculus::<_, Dim2>::new(torus).unwrap(), "jittered torus");
    let disk = jitter(generators::disk(4, 12).unwrap(), 0.005, 99);
    surface_identities(&Calculus::<_, Dim2>::new(disk).unwrap(), "jittered disk");
    surface_identities(
        &Calculus::<_, Dim2>::new(CubicalComplex::grid(&[5, 4], 0.5).unwrap()).unwrap(),
        "pixel grid",
    );
    let vol = BinaryVolume::from_fn([3, 3, 2], |x, y, _| x + y < 4).unwrap();
    surface_identities(
        &Calculus::<_, Dim2>::new(DigitalSurface::new(&vol, 1.0, Adjacency::Object6).unwrap())
            .unwrap(),
        "digital surface",
    );
    surface_identities(
        &Calculus::<_, Dim2>::new(flat_torus(6)).unwrap(),
        "flat torus",
    );
    surface_identities(
        &Calculus::<_, Dim2>::with_dual(generators::icosphere(1).unwrap(), Barycentric).unwrap(),
        "barycentric icosphere",
    );
}

#[test]
fn identities_on_volumes() {
    let cube = generators::cube_tetrahedra(2, 1.0).unwrap();
    let calc = Calculus::<_, Dim3>::new(&cube).unwrap();
    let bary = Calculus::<_, Dim3>::with_dual(&cube, Barycentric).unwrap();
    let grid = Calculus::<_, Dim3>::new(CubicalComplex::grid(&[3, 2, 2], 1.0).unwrap()).unwrap();
    fn check<G: Geometry>(calc: &Calculus<G, Dim3>, name: &str) {
        assert_zero(
            (&calc.d::<D1>().unwrap() * &calc.d::<D0>().unwrap()).matrix(),
            name,
        );
        assert_zero(
            (&calc.d::<D2>().unwrap() * &calc.d::<D1>().unwrap()).matrix(),
            name,
        );
        assert_zero(
            (&calc.dual_d::<D1>().unwrap() * &calc.dual_d::<D0>().unwrap()).matrix(),
            name,
        );
        assert_zero(
            (&calc.dual_d::<D2>().unwrap() * &calc.dual_d::<D1>().unwrap()).matrix(),
            name,
        );
        let b = calc
            .form::<D1, Primal>(rand_vec(calc.num_cells(1), 3))
            .unwrap();
        let c = calc
            .form::<D2, Primal>(rand_vec(calc.num_cells(2), 4))
            .unwrap();
        let t = calc
            .form::<D3, Primal>(rand_vec(calc.num_cells(3), 5))
            .unwrap();
        let lhs = calc.inner(&(&calc.d::<D1>().unwrap() * &b), &c).unwrap();
        let rhs = calc
            .inner(&b, &(&calc.codifferential::<D2>().unwrap() * &c))
            .unwrap();
        assert!((lhs - rhs).abs() <= 1e-10 * lhs.abs().max(1.0), "{name}");
        let lhs = calc.inner(&(&calc.d::<D2>().unwrap() * &c), &t).unwrap();
        let rhs = calc
            .inner(&c, &(&calc.codifferential::<D3>().unwrap() * &t))
            .unwrap();
        assert!((lhs - rhs).abs() <= 1e-10 * lhs.abs().max(1.0), "{name}");
        // ⋆̃⋆ = (−1)^{k(3−k)} = +1 in dimension 3
        let m = &calc.dual_star::<D2>().unwrap() * &calc.star::<D1>().unwrap();
        for v in m.matrix().diagonal().unwrap() {
            assert!((v - 1.0).abs() < 1e-12, "{name}");
        }
    }
    // the Kuhn cube has zero circumcentric dual volumes on some cells: only d-identities there
    assert_zero(
        (&calc.d::<D2>().unwrap() * &calc.d::<D1>().unwrap()).matrix(),
        "tets",
    );
    check(&bary, "barycentric tets");
    check(&grid, "voxel grid");
}

/// Stokes' theorem, discretely exact: d of exact edge integrals of a smooth 1-form equals the
/// exact face integrals of its derivative; one degree up on tetrahedra.
#[test]
fn geometric_stokes() {
    // ω = F·dx with F linear: F(p) = A p + c, dω = curl F (constant) · n dA
    let a = [[0.3, -1.2, 0.7], [2.0, 0.1, -0.4], [-0.5, 0.9, 1.1]];
    let c = [0.2, -0.3, 0.5];
    let f = |p: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|i| a[i][0] * p[0] + a[i][1] * p[1] + a[i][2] * p[2] + c[i])
    };
    let curl = [a[2][1] - a[1][2], a[0][2] - a[2][0], a[1][0] - a[0][1]];
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    for mesh in [
        generators::icosphere(2).unwrap(),
        generators::torus(1.0, 0.3, 12, 8).unwrap(),
    ] {
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let omega: Vec<f64> = (0..mesh.num_cells(1))
            .map(|e| {
                let v = mesh.cell_vertices(1, e);
                let (p, q) = (
                    mesh.vertex_position(v[0] as usize),
                    mesh.vertex_position(v[1] as usize),
                );
                let mid = std::array::from_fn(|i| 0.5 * (p[i] + q[i]));
                dot(f(mid), std::array::from_fn(|i| q[i] - p[i])) // exact for linear F
            })
            .collect();
        let omega = calc.form::<D1, Primal>(omega).unwrap();
        let d_omega = &calc.d::<D1>().unwrap() * &omega;
        for (t, &v) in d_omega.values().iter().enumerate() {
            let exact = dot(curl, mesh.face_vector_area(t));
            assert!((v - exact).abs() < 1e-12, "face {t}: {v} vs {exact}");
        }
    }
    // β = B·n dA with B linear, dβ = div B dV
    let cube = generators::cube_tetrahedra(2, 1.0).unwrap();
    let calc = Calculus::<_, Dim3>::new(&cube).unwrap();
    let div = a[0][0] + a[1][1] + a[2][2];
    let beta: Vec<f64> = (0..cube.num_cells(2))
        .map(|t| {
            let v = cube.cell_vertices(2, t);
            let p: Vec<[f64; 3]> = v
                .iter()
                .map(|&i| cube.vertex_position(i as usize))
                .collect();
            let centroid = std::array::from_fn(|i| (p[0][i] + p[1][i] + p[2][i]) / 3.0);
            dot(f(centroid), cube.face_vector_area(t)) // exact for linear B
        })
        .collect();
    let d_beta = &calc.d::<D2>().unwrap() * &calc.form::<D2, Primal>(beta).unwrap();
    for (t, &v) in d_beta.values().iter().enumerate() {
        let q: Vec<[f64; 3]> = cube
            .cell_vertices(3, t)
            .iter()
            .map(|&i| cube.vertex_position(i as usize))
            .collect();
        let e: Vec<[f64; 3]> = (1..4)
            .map(|i| std::array::from_fn(|x| q[i][x] - q[0][x]))
            .collect();
        let vol = (e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1])
            - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0])
            + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]))
            / 6.0;
        assert!(
            (v - div * vol).abs() < 1e-12,
            "tet {t}: {v} vs {}",
            div * vol
        );
    }
}

#[test]
fn mismatches_are_errors() {
    let a = Calculus::<_, Dim2>::new(generators::icosphere(1).unwrap()).unwrap();
    let b = Calculus::<_, Dim2>::new(generators::icosphere(1).unwrap()).unwrap();
    let fa = a.zero_form::<D0, Primal>();
    let db = b.d::<D0>().unwrap();
    assert!(matches!(db.apply(&fa), Err(DecError::WrongComplex { .. })));
    assert!(matches!(
        db.compose(&a.identity()),
        Err(DecError::WrongComplex { .. })
    ));
    assert!(matches!(
        a.form::<D1, Primal>(vec![0.0; 3]),
        Err(DecError::LengthMismatch {
            expected: 120,
            got: 3,
            ..
        })
    ));
    assert!(matches!(
        a.form::<D0, Primal>(vec![f64::NAN; 42]),
        Err(DecError::NonFinite { index: 0, .. })
    ));
    assert!(matches!(
        Calculus::<_, Dim3>::new(generators::icosphere(1).unwrap()),
        Err(DecError::DimensionMismatch {
            expected: 3,
            got: 2
        })
    ));
    // a user-written operator composes like a built-in one
    let twice: Operator<Primal1, Primal1> = a
        .operator(Matrix::Diagonal(vec![2.0; a.num_cells(1)]))
        .unwrap();
    let f = a.form::<D0, Primal>(rand_vec(42, 1)).unwrap();
    let g = &(&twice * &a.d::<D0>().unwrap()) * &f;
    let h = 2.0 * &(&a.d::<D0>().unwrap() * &f);
    assert_eq!(g, h);
    assert!(
        a.operator::<Primal0, Primal1>(Matrix::Diagonal(vec![1.0; 5]))
            .is_err()
    );
}
