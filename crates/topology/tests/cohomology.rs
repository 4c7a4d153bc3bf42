//! Cohomology by slicing: closedness, periods against the independent intersection numbers,
//! the dual basis, harmonic representatives with the same periods, and bad input.

use stokes_complex::{CellComplex, Embedded, SurfaceMesh, generators};
use stokes_dec::{Barycentric, Calculus, D1, Dim2, Form, Primal};
use stokes_topology::cohomology::{
    cohomology_basis, dual_basis, integrate, period, period_matrix, slicing_form,
};
use stokes_topology::harmonic::{harmonic_basis_from_cohomology, harmonic_representatives};
use stokes_topology::hodge::ExactSolver;
use stokes_topology::holomorphic::{PeriodMatrix, holomorphic_basis, riemann_period_matrix};
use stokes_topology::{EdgePath, TopologyError, homology_generators, intersection_matrix};

/// d₁ω per face, from the face boundaries (independent of the calculus).
fn curl(mesh: &SurfaceMesh, w: &[f64]) -> Vec<f64> {
    let b2 = mesh.boundary(2).unwrap();
    (0..mesh.num_faces())
        .map(|f| b2.column(f).map(|(e, s)| s as f64 * w[e]).sum())
        .collect()
}

fn check_closed_surface(s: &Embedded<SurfaceMesh>, genus: usize) {
    let mesh = s.complex();
    let b = cohomology_basis(mesh).unwrap();
    assert_eq!(b.loops.len(), 2 * genus);
    assert_eq!(b.forms.len(), 2 * genus);
    // closed exactly: values are integers, d₁ω = 0 with no rounding
    for w in &b.forms {
        assert!(curl(mesh, w).iter().all(|&x| x == 0.0));
        assert!(w.iter().all(|&x| x == x.round()));
        assert!(w.iter().any(|&x| x != 0.0));
    }
    // the periods are the intersection numbers computed by the cycles module
    let im = intersection_matrix(mesh, &b.loops).unwrap();
    for i in 0..2 * genus {
        assert_eq!(b.periods[i][i], 0.0);
        for j in 0..2 * genus {
            assert_eq!(b.periods[i][j], im[i][j] as f64, "P[{i}][{j}]");
        }
    }
    // the dual basis integrates to the identity on the loops
    let dual = dual_basis(&b.loops, &b.forms).unwrap();
    let p = period_matrix(&b.loops, &dual).unwrap();
    for (i, row) in p.iter().enumerate() {
        for (j, &x) in row.iter().enumerate() {
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((x - want).abs() < 1e-12, "dual P[{i}][{j}] = {x}");
        }
    }
    for w in &dual {
        assert!(curl(mesh, w).iter().all(|x| x.abs() < 1e-12));
    }
}

#[test]
fn slicing_on_torus_genus_two_and_three() {
    check_closed_surface(&generators::torus(2.0, 0.6, 14, 8).unwrap(), 1);
    check_closed_surface(&generators::genus_surface(2, 1).unwrap(), 2);
    check_closed_surface(&generators::genus_surface(3, 1).unwrap(), 3);
}

/// The edge from a to b with its sign.
fn step(mesh: &SurfaceMesh, a: usize, b: usize) -> (usize, i8) {
    let (lo, hi, s) = if a < b { (a, b, 1) } else { (b, a, -1) };
    let e = (0..mesh.num_edges())
        .find(|&e| mesh.edge_vertices(e) == [lo as u32, hi as u32])
        .unwrap();
    (e, s)
}

fn path(mesh: &SurfaceMesh, vs: &[usize]) -> EdgePath {
    EdgePath {
        vertices: vs.to_vec(),
        edges: vs.windows(2).map(|w| step(mesh, w[0], w[1])).collect(),
    }
}

#[test]
fn meridian_and_longitude_of_the_torus() {
    // vertex (i, j) = j + n·i; the meridian i = 0 runs around the tube, the longitude j = 0
    // around the z axis; they meet once, at vertex 0
    let (m, n) = (10, 7);
    let t = generators::torus(2.0, 0.6, m, n).unwrap();
    let mesh = t.complex();
    let mer: Vec<usize> = (0..=n).map(|j| j % n).collect();
    let lon: Vec<usize> = (0..=m).map(|i| n * (i % m)).collect();
    let (mer, lon) = (path(mesh, &mer), path(mesh, &lon));
    let w_mer = slicing_form(mesh, &mer).unwrap();
    let w_lon = slicing_form(mesh, &lon).unwrap();
    assert_eq!(period(&w_mer, &mer).unwrap(), 0.0);
    assert_eq!(period(&w_lon, &lon).unwrap(), 0.0);
    let a = period(&w_mer, &lon).unwrap();
    let b = period(&w_lon, &mer).unwrap();
    assert_eq!(a.abs(), 1.0);
    assert_eq!(a, -b, "intersection numbers are antisymmetric");
    // the documented convention: longitude · meridian = +1 (intersection_matrix's doc)
    let im = intersection_matrix(mesh, &[lon.clone(), mer.clone()]).unwrap();
    assert_eq!(im[0][1], 1);
    assert_eq!(integrate(&lon, &w_mer).unwrap(), im[0][1] as f64);
    // the slicing form of the meridian is nonzero only at edges leaving the meridian: n of
    // them per side-fan, none on the meridian itself
    for (e, &x) in w_mer.iter().enumerate() {
        if x != 0.0 {
            let [a, b] = mesh.edge_vertices(e);
            assert!(
                (a as usize) < n || (b as usize) < n,
                "edge {e} is away from the loop"
            );
        }
    }
    for &(e, _) in &mer.edges {
        assert_eq!(w_mer[e], 0.0);
    }
    // a loop homologous to the meridian (shifted to i = 3) has the same periods
    let mer3: Vec<usize> = (0..=n).map(|j| j % n + 3 * n).collect();
    let mer3 = path(mesh, &mer3);
    assert_eq!(period(&w_lon, &mer3).unwrap(), b);
    assert_eq!(period(&w_mer, &mer3).unwrap(), 0.0);
}

#[test]
fn harmonic_representatives_keep_the_periods() {
    let g2 = generators::genus_surface(2, 1).unwrap();
    for barycentric in [false, true] {
        let calc = if barycentric {
            Calculus::<_, Dim2>::with_dual(&g2, Barycentric).unwrap()
        } else {
            Calculus::<_, Dim2>::new(&g2).unwrap()
        };
        let (b, h) = harmonic_basis_from_cohomology(&calc, g2.complex()).unwrap();
        assert_eq!(h.forms.len(), 4);
        assert!(h.closed_residual < 1e-12, "{}", h.closed_residual);
        assert!(h.coclosed_residual < 1e-9, "{}", h.coclosed_residual);
        let p = period_matrix(&b.loops, &h.forms).unwrap();
        for i in 0..4 {
            for j in 0..4 {
                assert!((p[i][j] - b.periods[i][j]).abs() < 1e-10, "P[{i}][{j}]");
            }
        }
        // and the same through the generic entry point
        let exact = ExactSolver::new(&calc).unwrap();
        let forms: Vec<Form<D1, Primal>> = b
            .forms
            .iter()
            .map(|w| calc.form(w.clone()).unwrap())
            .collect();
        let again = harmonic_representatives(&exact, &forms).unwrap();
        for (x, y) in again.iter().zip(&h.forms) {
            assert!(x.add_scaled(-1.0, y).unwrap().max_abs() < 1e-12);
        }
    }
}

#[test]
fn surfaces_with_boundary_and_bad_input() {
    // the annulus: the loop around the hole meets no other cycle, so its slicing form is
    // exact and the period matrix [0] is singular (slicing pairs H₁ with relative cycles)
    let annulus = generators::annulus(0.5, 1.0, 4, 16).unwrap();
    let mesh = annulus.complex();
    let b = cohomology_basis(mesh).unwrap();
    assert_eq!(b.loops.len(), 1);
    assert_eq!(b.periods, vec![vec![0.0]]);
    assert!(curl(mesh, &b.forms[0]).iter().all(|&x| x == 0.0));
    assert!(matches!(
        dual_basis(&b.loops, &b.forms),
        Err(TopologyError::SingularMatrix { .. })
    ));
    // a non-orientable surface has no slicing forms
    let klein = generators::klein_bottle(8, 6).unwrap();
    assert!(cohomology_basis(klein.complex()).is_err());
    // a loop visiting a vertex twice, an open path, a wrong edge: typed errors
    let t = generators::torus(2.0, 0.6, 8, 6).unwrap();
    let mesh = t.complex();
    let loops = homology_generators(mesh).unwrap();
    let twice = path(mesh, &[0, 1, 2, 1, 0]);
    assert!(matches!(
        slicing_form(mesh, &twice),
        Err(TopologyError::BadPath { .. })
    ));
    let open = path(mesh, &[0, 1, 2]);
    assert!(slicing_form(mesh, &open).is_err());
    assert!(period(&vec![0.0; mesh.num_edges()], &open).is_err());
    let mut wrong = loops[0].clone();
    wrong.edges[0].0 = (wrong.edges[0].0 + 1) % mesh.num_edges();
    assert!(slicing_form(mesh, &wrong).is_err());
    let mut out = loops[0].clone();
    out.edges[0].0 = mesh.num_edges();
    assert!(integrate(&out, &vec![0.0; mesh.num_edges()]).is_err());
}

/// τ on the genus-2 surface at one resolution: (symmetry error, double-conjugation error,
/// smallest eigenvalue of Im τ, τ).
fn genus_two_periods(resolution: usize, barycentric: bool) -> (f64, f64, f64, PeriodMatrix) {
    periods_of(
        &generators::genus_surface(2, resolution).unwrap(),
        barycentric,
    )
}

/// τ of a closed surface: (symmetry error, double-conjugation error, smallest eigenvalue of
/// Im τ, τ).
fn periods_of(s: &Embedded<SurfaceMesh>, barycentric: bool) -> (f64, f64, f64, PeriodMatrix) {
    let calc = if barycentric {
        Calculus::<_, Dim2>::with_dual(s, Barycentric).unwrap()
    } else {
        Calculus::<_, Dim2>::new(s).unwrap()
    };
    let (b, h) = harmonic_basis_from_cohomology(&calc, s.complex()).unwrap();
    let holo = holomorphic_basis(&calc, &h.forms).unwrap();
    let im: Vec<Vec<f64>> = b.periods.clone();
    let tau = riemann_period_matrix(&b.loops, &im, &h.forms, &holo).unwrap();
    let ev = tau.imaginary_eigenvalues();
    (
        tau.symmetry_error(),
        holo.double_conjugation_error(),
        ev[0],
        tau,
    )
}

/// On the genus-2 surface at resolutions 1, 2, 4 (circumcentric dual): Im τ is positive
/// definite and the discretisation errors shrink under refinement — measured:
/// max|Λ² + I| = 0.266, 0.087, 0.028 (ratios 3.06, 3.07: rate ≈ 1.6 in the mesh size, as
/// docs/topology.md states), and Im τ₁₁ = 1.687, 1.562, 1.518 (successive differences
/// shrinking by 2.9: rate ≈ 1.5); smallest eigenvalue of Im τ 1.35, 1.27, 1.25.
///
/// The symmetry error is that of Re τ alone: Im τ is symmetric by construction (S = WΛᵀ is
/// the symmetric wedge-star matrix, and Im(τᵢⱼ − τⱼᵢ) is S's antisymmetric part), Re τ only up
/// to discretisation error in general (see `period_matrix_of_an_irregular_surface`). On this
/// generated surface the symmetry swapping its handles makes Re τ symmetric to rounding.
#[test]
fn period_matrix_of_genus_two_converges() {
    let mut conj = Vec::new();
    let mut im11 = Vec::new();
    for r in [1, 2, 4] {
        let (s, c, lo, tau) = genus_two_periods(r, false);
        assert!(s < 1e-12, "Re τ symmetric: {s:e}");
        assert!(lo > 1.2, "Im τ positive definite: smallest eigenvalue {lo}");
        conj.push(c);
        im11.push(tau.im[0][0]);
    }
    // rate ≥ 1.54 for ⋆⋆ = −1 (2^1.54 ≈ 2.9)
    assert!(
        conj[0] / conj[1] > 2.9 && conj[1] / conj[2] > 2.9,
        "{conj:?}"
    );
    assert!(conj[2] < 0.03, "{conj:?}");
    // Im τ converges: successive differences shrink by at least 2.8 (rate ≥ 1.49)
    let (d1, d2) = ((im11[1] - im11[0]).abs(), (im11[2] - im11[1]).abs());
    assert!(d2 * 2.8 < d1, "{im11:?}");
    // the barycentric dual gives the same kind of matrix (measured: Im τ's smallest
    // eigenvalue 1.21)
    let (s, _, lo, _) = genus_two_periods(2, true);
    assert!(s < 1e-12 && lo > 1.1, "{s:e} {lo}");
}

/// On a genus-2 surface with its symmetry broken (stretched and jittered vertices), Re τ is
/// symmetric only up to discretisation error — measured max |Re τ₁₂ − Re τ₂₁| = 4.1·10⁻⁴
/// (circumcentric; double-conjugation error 0.10) and 8.9·10⁻⁵ (barycentric; 0.042) — while
/// Im τ stays symmetric to rounding, by construction.
#[test]
fn period_matrix_of_an_irregular_surface() {
    let s = generators::genus_surface(2, 2).unwrap();
    let mut state = 12345u64;
    let mut jitter = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        0.05 * (((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5)
    };
    let p: Vec<[f64; 3]> = s
        .positions()
        .iter()
        .map(|q| {
            [
                1.3 * q[0] + jitter(),
                q[1] + jitter(),
                0.8 * q[2] + jitter(),
            ]
        })
        .collect();
    let s = Embedded::new(s.complex().clone(), p).unwrap();
    for (barycentric, re_bound, conj_bound) in [(false, 1e-3, 0.12), (true, 2e-4, 0.05)] {
        let (_, c, lo, tau) = periods_of(&s, barycentric);
        let re = (tau.re[0][1] - tau.re[1][0]).abs();
        let im = (tau.im[0][1] - tau.im[1][0]).abs();
        assert!(re > 1e-6 && re < re_bound, "Re τ asymmetry {re:e}");
        assert!(im < 1e-13, "Im τ asymmetry {im:e}");
        assert!(c < conj_bound && lo > 1.0, "{c} {lo}");
    }
}

#[test]
fn canonical_basis_is_symplectic() {
    use stokes_topology::holomorphic::canonical_basis;
    // the intersection matrix of the genus-3 tree-cotree loops (not canonical in general)
    let s = generators::genus_surface(3, 1).unwrap();
    let loops = homology_generators(s.complex()).unwrap();
    let im: Vec<Vec<f64>> = intersection_matrix(s.complex(), &loops)
        .unwrap()
        .into_iter()
        .map(|r| r.into_iter().map(|x| x as f64).collect())
        .collect();
    let (a, b) = canonical_basis(&im).unwrap();
    assert_eq!((a.len(), b.len()), (3, 3));
    let form = |u: &[f64], v: &[f64]| -> f64 {
        (0..6)
            .map(|i| (0..6).map(|j| u[i] * im[i][j] * v[j]).sum::<f64>())
            .sum()
    };
    for i in 0..3 {
        for j in 0..3 {
            let d = if i == j { 1.0 } else { 0.0 };
            assert!((form(&a[i], &b[j]) - d).abs() < 1e-12);
            assert!(form(&a[i], &a[j]).abs() < 1e-12);
            assert!(form(&b[i], &b[j]).abs() < 1e-12);
        }
    }
    // a degenerate form is refused
    let zero = vec![vec![0.0; 2]; 2];
    assert!(matches!(
        canonical_basis(&zero),
        Err(TopologyError::SingularMatrix { .. })
    ));
}
