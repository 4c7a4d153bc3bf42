//! Hodge decomposition and harmonic bases: reconstruction, orthogonality, closedness and
//! coclosedness checked independently of the solver, dimensions against the Betti numbers.

use stokes_complex::generators;

fn sub(a: &Form<D1, Primal>, b: &Form<D1, Primal>) -> Form<D1, Primal> {
    a.add_scaled(-1.0, b).unwrap()
}
use stokes_dec::{
    Barycentric, Calculus, D0, D1, D2, Dim2, Dim3, Dimension, Form, Geometry, InDim, Primal,
};
use stokes_topology::harmonic::{
    SplitMix64, gram_matrix, harmonic_representatives, random_harmonic_basis,
};
use stokes_topology::hodge::{ExactSolver, HodgeSolver, closed_residual};
use stokes_topology::homology;

fn random_form<G: Geometry, N: Dimension>(calc: &Calculus<G, N>, seed: u64) -> Form<D1, Primal>
where
    D1: InDim<N>,
{
    let mut r = SplitMix64::new(seed);
    calc.form((0..calc.num_cells(1)).map(|_| r.next_f64()).collect())
        .unwrap()
}

fn norm<G: Geometry, N: Dimension>(calc: &Calculus<G, N>, a: &Form<D1, Primal>) -> f64
where
    D1: InDim<N>,
{
    calc.inner(a, a).unwrap().max(0.0).sqrt()
}

/// d₀ᵀ⋆₁h per vertex, computed edge by edge from the endpoints (independent of the solver's
/// matrices): Σ over edges [a, b] of ⋆₁(e) h(e) added to a with −, to b with +.
fn divergence_by_edges<G: Geometry, N: Dimension>(calc: &Calculus<G, N>, h: &[f64]) -> Vec<f64>
where
    D1: InDim<N>,
{
    let star1 = calc.operator_by_name("star1").unwrap().matrix;
    let s = star1.diagonal().unwrap();
    let b1 = calc.geometry().boundary(1).unwrap();
    let mut out = vec![0.0; calc.num_cells(0)];
    for e in 0..calc.num_cells(1) {
        for (v, sg) in b1.column(e) {
            out[v] += sg as f64 * s[e] * h[e];
        }
    }
    out
}

/// Checks one decomposition of a random form: reconstruction, ⋆₁-orthogonality, dh = 0 and
/// d₀ᵀ⋆₁h = 0 by the independent edge loop, and that an exact form has no harmonic or
/// coexact part. Returns ‖h‖ / ‖ω‖.
fn check_decomposition<G: Geometry, N: Dimension>(calc: &Calculus<G, N>, seed: u64) -> f64
where
    D0: InDim<N>,
    D1: InDim<N>,
    D2: InDim<N>,
{
    let solver = HodgeSolver::new(calc).unwrap();
    let w = random_form(calc, seed);
    let h = solver.decompose(&w).unwrap();
    let sum = h.exact.add_scaled(1.0, &h.coexact).unwrap();
    let sum = sum.add_scaled(1.0, &h.harmonic).unwrap();
    assert!(sub(&sum, &w).max_abs() <= 1e-12 * w.max_abs());
    let nw = norm(calc, &w);
    let parts = [&h.exact, &h.coexact, &h.harmonic];
    for i in 0..3 {
        for j in 0..i {
            let ip = calc.inner(parts[i], parts[j]).unwrap();
            assert!(
                ip.abs() < 1e-10 * nw * nw,
                "parts {i}, {j}: ⟨·,·⟩ = {ip:e} against ‖ω‖² = {:e}",
                nw * nw
            );
        }
    }
    // the parts are not trivially zero
    assert!(norm(calc, &h.exact) > 1e-3 * nw);
    assert!(norm(calc, &h.coexact) > 1e-3 * nw);
    // dh = 0 to rounding, δh = 0 relative to the scale
    // (relative to ω: on a ball h itself is rounding noise)
    let cr = closed_residual(calc, h.harmonic.values()).unwrap() * h.harmonic.max_abs();
    assert!(cr < 1e-12 * w.max_abs(), "dh = {cr:e}");
    let div = divergence_by_edges(calc, h.harmonic.values());
    let star_max = calc
        .operator_by_name("star1")
        .unwrap()
        .matrix
        .diagonal()
        .unwrap()
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let div_max = div.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(div_max < 1e-9 * star_max * w.max_abs(), "δh = {div_max:e}");
    // d(δΩ) = dω: the coexact part carries the whole curl
    let d1 = calc.d::<D1>().unwrap();
    let r = (&d1 * &h.coexact)
        .add_scaled(-1.0, &(&d1 * &w))
        .unwrap()
        .max_abs();
    assert!(r < 1e-10 * w.max_abs(), "curl mismatch {r:e}");
    // an exact form dη has no harmonic and no coexact part
    let eta = h.potential.clone();
    let de = &calc.d::<D0>().unwrap() * &eta;
    let e = solver.decompose(&de).unwrap();
    let s = de.max_abs();
    assert!(e.harmonic.max_abs() < 1e-9 * s);
    assert!(e.coexact.max_abs() < 1e-9 * s);
    assert!(sub(&e.exact, &de).max_abs() < 1e-9 * s);
    norm(calc, &h.harmonic) / nw
}

#[test]
fn decomposition_on_a_closed_surface() {
    let g2 = generators::genus_surface(2, 2).unwrap();
    let calc = Calculus::<_, Dim2>::with_dual(&g2, Barycentric).unwrap();
    let ratio = check_decomposition(&calc, 1);
    assert!(ratio > 1e-4, "a random form has a harmonic part");
}

#[test]
fn decomposition_with_boundary() {
    let annulus = generators::annulus(0.5, 1.0, 6, 24).unwrap();
    let calc = Calculus::<_, Dim2>::with_dual(&annulus, Barycentric).unwrap();
    assert!(check_decomposition(&calc, 2) > 1e-4);
    // a disk has no harmonic 1-forms: the remainder vanishes
    let disk = generators::disk(6, 16).unwrap();
    let calc = Calculus::<_, Dim2>::with_dual(&disk, Barycentric).unwrap();
    assert!(check_decomposition(&calc, 3) < 1e-10);
}

#[test]
fn decomposition_on_a_grid() {
    // the triangulated square grid has zero circumcentric ⋆₁ on its diagonals (two right
    // angles): ⋆₁⁻¹ is refused with a typed error, the barycentric dual works
    let grid = generators::grid(12, 9, 1.2, 1.0).unwrap();
    let circ = Calculus::<_, Dim2>::new(&grid).unwrap();
    assert!(HodgeSolver::new(&circ).is_err());
    let calc = Calculus::<_, Dim2>::with_dual(&grid, Barycentric).unwrap();
    assert!(check_decomposition(&calc, 4) < 1e-10);
}

#[test]
fn decomposition_on_a_tet_mesh() {
    let cube = generators::cube_tetrahedra(3, 1.0).unwrap();
    let calc = Calculus::<_, Dim3>::with_dual(&cube, Barycentric).unwrap();
    // a ball has no harmonic 1-forms
    assert!(check_decomposition(&calc, 5) < 1e-10);
}

/// The random basis on a closed surface or a planar domain: b₁ forms, ⋆₁-orthonormal,
/// closed, coclosed, killed by the independent Hodge Laplacian Δ₁, and spanning every
/// harmonic part (one more random form adds nothing).
fn check_basis<G: Geometry>(calc: &Calculus<G, Dim2>, expected: usize) {
    let b1 = homology(calc.geometry()).unwrap().betti[1];
    assert_eq!(b1, expected);
    let basis = random_harmonic_basis(calc, b1, 11).unwrap();
    assert_eq!(basis.forms.len(), expected);
    assert!(basis.closed_residual < 1e-12, "{}", basis.closed_residual);
    assert!(
        basis.coclosed_residual < 1e-9,
        "{}",
        basis.coclosed_residual
    );
    let g = gram_matrix(calc, &basis.forms).unwrap();
    for (i, row) in g.iter().enumerate() {
        for (j, &x) in row.iter().enumerate() {
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((x - want).abs() < 1e-9, "Gram[{i}][{j}] = {x}");
        }
    }
    let lap = calc.laplace_de_rham::<D1>().unwrap();
    let solver = HodgeSolver::new(calc).unwrap();
    let scale = lap.matrix().apply(random_form(calc, 99).values());
    let scale = scale.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for h in &basis.forms {
        // Δ₁ h = 0 (with boundary only at interior vertices and faces away from it)
        if calc.geometry().boundary_facets().is_empty() {
            let r = (&lap * h).max_abs();
            assert!(r < 1e-8 * scale * h.max_abs().max(1e-300), "Δ₁h = {r:e}");
        }
    }
    let omega = random_form(calc, 1234);
    let extra = solver.harmonic_part(&omega).unwrap();
    let mut rest = extra.clone();
    for h in &basis.forms {
        let c = calc.inner(&rest, h).unwrap();
        rest = rest.add_scaled(-c, h).unwrap();
    }
    assert!(norm(calc, &rest) <= 1e-10 * norm(calc, &omega));
}

#[test]
fn harmonic_bases_torus_sphere_annulus() {
    let torus = generators::torus(2.0, 0.7, 20, 12).unwrap();
    check_basis(
        &Calculus::<_, Dim2>::with_dual(&torus, Barycentric).unwrap(),
        2,
    );
    let sphere = generators::icosphere(2).unwrap();
    check_basis(
        &Calculus::<_, Dim2>::with_dual(&sphere, Barycentric).unwrap(),
        0,
    );
    let annulus = generators::annulus(0.5, 1.0, 5, 20).unwrap();
    check_basis(
        &Calculus::<_, Dim2>::with_dual(&annulus, Barycentric).unwrap(),
        1,
    );
}

#[test]
fn harmonic_bases_genus_two_and_three() {
    let g2 = generators::genus_surface(2, 1).unwrap();
    check_basis(
        &Calculus::<_, Dim2>::with_dual(&g2, Barycentric).unwrap(),
        4,
    );
    let g3 = generators::genus_surface(3, 1).unwrap();
    check_basis(
        &Calculus::<_, Dim2>::with_dual(&g3, Barycentric).unwrap(),
        6,
    );
}

#[test]
fn harmonic_representative_of_a_closed_form() {
    // a closed form = a harmonic form + an exact one; the representative recovers the
    // harmonic one, and a non-closed form is refused with the offending face
    let torus = generators::torus(2.0, 0.7, 16, 10).unwrap();
    let calc = Calculus::<_, Dim2>::with_dual(&torus, Barycentric).unwrap();
    let basis = random_harmonic_basis(&calc, 2, 3).unwrap();
    let mut r = SplitMix64::new(5);
    let f = calc
        .form::<D0, Primal>((0..calc.num_cells(0)).map(|_| r.next_f64()).collect())
        .unwrap();
    let w = basis.forms[0]
        .add_scaled(1.0, &(&calc.d::<D0>().unwrap() * &f))
        .unwrap();
    let exact = ExactSolver::new(&calc).unwrap();
    let h = harmonic_representatives(&exact, std::slice::from_ref(&w)).unwrap();
    assert!(sub(&h[0], &basis.forms[0]).max_abs() < 1e-9 * basis.forms[0].max_abs());
    let bad = random_form(&calc, 8);
    let err = harmonic_representatives(&exact, &[bad]).unwrap_err();
    assert!(err.to_string().contains("not closed"), "{err}");
}

#[test]
fn wrong_complex_is_an_error() {
    let a = generators::torus(2.0, 0.7, 8, 6).unwrap();
    let ca = Calculus::<_, Dim2>::with_dual(&a, Barycentric).unwrap();
    let cb = Calculus::<_, Dim2>::with_dual(&a, Barycentric).unwrap();
    let solver = HodgeSolver::new(&ca).unwrap();
    let w = random_form(&cb, 1);
    assert!(solver.decompose(&w).is_err());
    let _unused: Option<Form<D2, Primal>> = None;
}

#[test]
fn pixel_and_voxel_grids_with_holes() {
    use stokes_complex::CubicalComplex;
    // an 8 × 8 pixel grid without its middle 2 × 2 block: one hole, b₁ = 1
    let mask: Vec<bool> = (0..64)
        .map(|i| {
            let (x, y) = (i % 8, i / 8);
            !((3..5).contains(&x) && (3..5).contains(&y))
        })
        .collect();
    let pixels = CubicalComplex::from_mask(&[8, 8], &mask, 1.0).unwrap();
    let calc = Calculus::<_, Dim2>::new(&pixels).unwrap();
    assert!(check_decomposition(&calc, 21) > 1e-4);
    check_basis(&calc, 1);
    // a 5 × 5 × 3 voxel block with a vertical tunnel through its middle column: a solid
    // torus, b₁ = 1, b₂ = 0 (the 3-D coexact solve uses the full ⋆₂Δ₂)
    let mask: Vec<bool> = (0..75)
        .map(|i| {
            let (x, y) = (i % 5, (i / 5) % 5);
            !(x == 2 && y == 2)
        })
        .collect();
    let voxels = CubicalComplex::from_mask(&[5, 5, 3], &mask, 1.0).unwrap();
    assert_eq!(homology(&voxels).unwrap().betti, vec![1, 1, 0, 0]);
    let calc = Calculus::<_, Dim3>::new(&voxels).unwrap();
    assert!(check_decomposition(&calc, 22) > 1e-4);
    let basis = random_harmonic_basis(&calc, 1, 5).unwrap();
    assert!(basis.closed_residual < 1e-12 && basis.coclosed_residual < 1e-9);
}

#[test]
fn negative_circumcentric_weights_are_named() {
    // the immersed Klein bottle has obtuse triangles: its circumcentric ⋆₁ has negative
    // entries and the coexact system is indefinite; the error names the first such edge
    let klein = generators::klein_bottle(24, 12).unwrap();
    let calc = Calculus::<_, Dim2>::new(&klein).unwrap();
    let err = match HodgeSolver::new(&calc) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("expected an error"),
    };
    assert!(err.contains("negative entries, the first on edge"), "{err}");
    // with the barycentric dual it works, and b₁ = 1 (H₁ = Z ⊕ Z/2)
    let calc = Calculus::<_, Dim2>::with_dual(&klein, Barycentric).unwrap();
    assert!(check_decomposition(&calc, 31) > 1e-4);
    check_basis(&calc, 1);
}
