//! Spectra of the discrete Laplacians against closed forms (issue 11): the sphere, flat tori
//! (hexagonal and rectangular lattices), pixel grids, the Hodge Laplacian on 1-forms with its
//! exact and coexact eigenforms, a magnetic Laplacian on a cycle (complex Hermitian), sparse
//! masses, deflation, heat kernels, and the error paths. Every returned spectrum goes through
//! [`check_pairs`]: an independent residual test and `M`-orthonormality.
//!
//! Run with `--nocapture` to see the errors and fitted rates.

use faer::c64;
use faer::sparse::{SparseColMat, Triplet};
use std::f64::consts::PI;
use stokes_complex::{CellComplex, CubicalComplex, EdgeLengths, SurfaceMesh, generators};
use stokes_dec::spectrum::{
    EigenMethod, EigenOptions, EigenPairs, HeatStepper, MassMatrix, heat_kernel_apply,
    heat_kernel_signature, smallest_eigenpairs, smallest_eigenpairs_complex,
};
use stokes_dec::{Calculus, D1, D2, DecError, Dim2, Geometry, Intrinsic, Primal};

// ---------------------------------------------------------------------------------------------
// helpers

/// The least-squares slope of log(error) against log(h).
fn fitted_rate(h: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

fn report(name: &str, h: &[f64], err: &[f64]) -> f64 {
    println!("{name}:");
    for (hi, ei) in h.iter().zip(err) {
        println!("  h = {hi:.4e}  error = {ei:.4e}");
    }
    let rate = fitted_rate(h, err);
    println!("  fitted rate = {rate:.3}");
    rate
}

fn mean_edge_length<G: Geometry>(g: &G) -> f64 {
    let n = g.num_cells(1);
    (0..n).map(|e| g.edge_length(e)).sum::<f64>() / n as f64
}

/// `y = A x` for a CSC matrix (both triangles stored), generic over the scalar.
fn spmv<T>(a: &SparseColMat<usize, T>, x: &[T]) -> Vec<T>
where
    T: Copy + Default + std::ops::Add<Output = T> + std::ops::Mul<Output = T>,
{
    let mut y = vec![T::default(); a.nrows()];
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for j in 0..a.ncols() {
        for p in cp[j]..cp[j + 1] {
            y[ri[p]] = y[ri[p]] + v[p] * x[j];
        }
    }
    y
}

fn mass_apply(m: &MassMatrix, x: &[f64]) -> Vec<f64> {
    match m {
        MassMatrix::Diagonal(d) => d.iter().zip(x).map(|(a, b)| a * b).collect(),
        MassMatrix::Sparse(s) => spmv(s, x),
    }
}

fn inf_norm<T: Copy>(a: &SparseColMat<usize, T>, abs: impl Fn(T) -> f64) -> f64 {
    let mut rows = vec![0.0; a.nrows()];
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for j in 0..a.ncols() {
        for p in cp[j]..cp[j + 1] {
            rows[ri[p]] += abs(v[p]);
        }
    }
    rows.into_iter().fold(0.0, f64::max)
}

/// The acceptance test of every computed spectrum: ascending; for every pair
/// `‖Ax − λMx‖ ≤ 1e-8 ‖A‖∞ ‖x‖`, recomputed here; `XᵀMX = I` to 1e-10.
fn check_pairs(a: &SparseColMat<usize, f64>, m: &MassMatrix, p: &EigenPairs, what: &str) {
    let norm_a = inf_norm(a, f64::abs);
    assert!(
        p.values.windows(2).all(|w| w[0] <= w[1]),
        "{what}: not ascending"
    );
    let mx: Vec<Vec<f64>> = (0..p.len()).map(|j| mass_apply(m, p.vector(j))).collect();
    for j in 0..p.len() {
        let x = p.vector(j);
        let ax = spmv(a, x);
        let r: f64 = ax
            .iter()
            .zip(&mx[j])
            .map(|(u, w)| (u - p.values[j] * w).powi(2))
            .sum::<f64>()
            .sqrt();
        let xn = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(
            r <= 1e-8 * norm_a * xn,
            "{what}: pair {j} (λ = {}) residual {:e}",
            p.values[j],
            r / (norm_a * xn)
        );
        for i in 0..p.len() {
            let g: f64 = p.vector(i).iter().zip(&mx[j]).map(|(u, w)| u * w).sum();
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((g - want).abs() < 1e-10, "{what}: (XᵀMX)[{i},{j}] = {g}");
        }
    }
}

fn check_pairs_complex(
    a: &SparseColMat<usize, c64>,
    m: &MassMatrix,
    p: &EigenPairs<c64>,
    what: &str,
) {
    let norm_a = inf_norm(a, |z: c64| z.norm());
    let w = match m {
        MassMatrix::Diagonal(d) => d.clone(),
        MassMatrix::Sparse(_) => unreachable!("diagonal masses in these tests"),
    };
    for j in 0..p.len() {
        let x = p.vector(j);
        let ax = spmv(a, x);
        let r = ax
            .iter()
            .zip(x)
            .zip(&w)
            .map(|((u, v), wi)| (u - v * (p.values[j] * wi)).norm_sqr())
            .sum::<f64>()
            .sqrt();
        let xn = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        assert!(
            r <= 1e-8 * norm_a * xn,
            "{what}: pair {j} residual {:e}",
            r / (norm_a * xn)
        );
        for i in 0..p.len() {
            let g: c64 = p
                .vector(i)
                .iter()
                .zip(x)
                .zip(&w)
                .map(|((u, v), wi)| u.conj() * v * *wi)
                .sum();
            let want = if i == j { 1.0 } else { 0.0 };
            assert!(
                (g - c64::new(want, 0.0)).norm() < 1e-10,
                "{what}: XᴴMX[{i},{j}] = {g}"
            );
        }
    }
}

/// The first `k` of a list of values, sorted.
fn smallest(mut v: Vec<f64>, k: usize) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.truncate(k);
    v
}

fn max_rel_diff(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(floor))
        .fold(0.0, f64::max)
}

/// A periodic lattice torus: vertex (i, j) = i + nx·j, triangles (i,j)(i+1,j)(i,j+1) and
/// (i+1,j)(i+1,j+1)(i,j+1); `len(di, dj)` gives the intrinsic length of the edge along
/// (di, dj) ∈ {(1, 0), (0, 1), (−1, 1)}.
fn lattice_torus(nx: usize, ny: usize, len: impl Fn(i64, i64) -> f64) -> Intrinsic<SurfaceMesh> {
    let v = |i: usize, j: usize| ((i % nx) + nx * (j % ny)) as u32;
    let mut tris = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            tris.push([v(i, j), v(i + 1, j), v(i, j + 1)]);
            tris.push([v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    let mesh = SurfaceMesh::from_triangles(nx * ny, &tris).unwrap();
    let lengths: Vec<f64> = (0..mesh.num_cells(1))
        .map(|e| {
            let ab = mesh.cell_vertices(1, e);
            let (a, b) = (ab[0] as i64, ab[1] as i64);
            let (ai, aj, bi, bj) = (a % nx as i64, a / nx as i64, b % nx as i64, b / nx as i64);
            let wrap = |d: i64, n: i64| {
                let d = d.rem_euclid(n);
                if d > n / 2 { d - n } else { d }
            };
            let (mut di, mut dj) = (wrap(bi - ai, nx as i64), wrap(bj - aj, ny as i64));
            if dj < 0 || (dj == 0 && di < 0) {
                (di, dj) = (-di, -dj);
            }
            len(di, dj)
        })
        .collect();
    let lengths = EdgeLengths::new(&mesh, lengths).unwrap();
    Intrinsic::new(mesh, lengths).unwrap()
}

/// The equilateral flat torus R²/Λ, Λ spanned by a₁ = (1, 0) and a₂ = (½, √3/2), as an n × n
/// lattice of edge length 1/n.
fn hex_torus(n: usize) -> Intrinsic<SurfaceMesh> {
    lattice_torus(n, n, |_, _| 1.0 / n as f64)
}

// ---------------------------------------------------------------------------------------------
// Δ₀ against closed forms

#[test]
fn sphere_eigenvalues_approach_l_l_plus_one_with_multiplicity_2l_plus_1() {
    let lmax = 4;
    let k = (lmax + 1) * (lmax + 1);
    let mut hs = Vec::new();
    let mut errs = Vec::new();
    for level in 2..=5 {
        let sphere = generators::icosphere(level).unwrap();
        let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
        let p = calc.laplace_spectrum(k, &EigenOptions::default()).unwrap();
        let (a, m) = calc.hodge_pencil::<stokes_dec::D0>().unwrap();
        check_pairs(&a, &m, &p, &format!("icosphere({level})"));
        assert!(p.values[0].abs() < 1e-9, "the constants: {}", p.values[0]);
        // the eigenvalues in [l², (l+1)²) are the 2l + 1 copies of l(l + 1)
        let mut worst = 0.0f64;
        for l in 1..=lmax {
            let exact = (l * (l + 1)) as f64;
            for j in l * l..(l + 1) * (l + 1) {
                let e = (p.values[j] - exact).abs() / exact;
                assert!(
                    e < 0.15,
                    "icosphere({level}): λ{j} = {} for l = {l}",
                    p.values[j]
                );
                worst = worst.max(e);
            }
        }
        hs.push(mean_edge_length(&sphere));
        errs.push(worst);
    }
    let rate = report("sphere: max relative error of λ, l ≤ 4", &hs, &errs);
    assert!(rate > 1.8 && rate < 2.5, "rate {rate}");
    assert!(errs[3] < 2e-3, "finest error {}", errs[3]);
}

#[test]
fn hexagonal_flat_torus_matches_its_discrete_and_continuous_spectra() {
    // Dual lattice Λ*: k = i b₁ + j b₂ with |k|² = (4/3)(i² − ij + j²); the torus eigenvalues
    // are 4π²|k|² (0, then three shells of 6). On the n × n lattice the plane waves are exact
    // eigenvectors: λ = (4n²/3) Σ_d (1 − cos θ_d), θ = 2π(i, j, j − i)/n.
    let k = 19;
    let mut hs = Vec::new();
    let mut errs = Vec::new();
    for n in [12, 24, 48] {
        let calc = Calculus::<_, Dim2>::new(hex_torus(n)).unwrap();
        let p = calc.laplace_spectrum(k, &EigenOptions::default()).unwrap();
        let (a, m) = calc.hodge_pencil::<stokes_dec::D0>().unwrap();
        check_pairs(&a, &m, &p, &format!("hex torus {n}"));
        let nf = n as f64;
        let mut discrete = Vec::new();
        let mut continuum = Vec::new();
        for i in 0..n as i64 {
            for j in 0..n as i64 {
                let c = |t: i64| 1.0 - (2.0 * PI * t as f64 / nf).cos();
                discrete.push(4.0 * nf * nf / 3.0 * (c(i) + c(j) + c(j - i)));
                let (a, b) = (
                    if i > n as i64 / 2 { i - n as i64 } else { i },
                    if j > n as i64 / 2 { j - n as i64 } else { j },
                );
                continuum.push(16.0 * PI * PI / 3.0 * (a * a - a * b + b * b) as f64);
            }
        }
        let discrete = smallest(discrete, k);
        let continuum = smallest(continuum, k);
        let d = max_rel_diff(&p.values, &discrete, 1.0);
        assert!(d < 1e-9, "n = {n}: discrete closed form off by {d:e}");
        hs.push(1.0 / nf);
        errs.push(max_rel_diff(&p.values[1..], &continuum[1..], 1.0));
    }
    let rate = report(
        "hexagonal torus: relative error against 4π²|k|²",
        &hs,
        &errs,
    );
    assert!((rate - 2.0).abs() < 0.1, "rate {rate}");
}

#[test]
fn rectangular_flat_torus_matches_its_discrete_and_continuous_spectra() {
    // [0, a) × [0, b) with right triangles: the diagonals get ⋆₁ = 0, L is the 5-point stencil,
    // λ = (4/hx²) sin²(πi/nx) + (4/hy²) sin²(πj/ny) → 4π²(i²/a² + j²/b²).
    let (a, b) = (1.0, 0.8);
    let k = 15;
    let mut hs = Vec::new();
    let mut errs = Vec::new();
    for n in [10, 20, 40] {
        let (nx, ny) = (n, (n * 4) / 5);
        let (hx, hy) = (a / nx as f64, b / ny as f64);
        let g = lattice_torus(nx, ny, |di, dj| match (di, dj) {
            (1, 0) => hx,
            (0, 1) => hy,
            _ => (hx * hx + hy * hy).sqrt(),
        });
        let calc = Calculus::<_, Dim2>::new(g).unwrap();
        let p = calc.laplace_spectrum(k, &EigenOptions::default()).unwrap();
        let (am, m) = calc.hodge_pencil::<stokes_dec::D0>().unwrap();
        check_pairs(&am, &m, &p, &format!("rectangle torus {n}"));
        let mut discrete = Vec::new();
        let mut continuum = Vec::new();
        for i in 0..nx as i64 {
            for j in 0..ny as i64 {
                let s = |t: i64, m: usize| (PI * t as f64 / m as f64).sin().powi(2);
                discrete.push(4.0 / (hx * hx) * s(i, nx) + 4.0 / (hy * hy) * s(j, ny));
                let wi = if i > nx as i64 / 2 { i - nx as i64 } else { i } as f64;
                let wj = if j > ny as i64 / 2 { j - ny as i64 } else { j } as f64;
                continuum.push(4.0 * PI * PI * (wi * wi / (a * a) + wj * wj / (b * b)));
            }
        }
        let d = max_rel_diff(&p.values, &smallest(discrete, k), 1.0);
        assert!(d < 1e-9, "n = {n}: discrete closed form off by {d:e}");
        hs.push(hx);
        errs.push(max_rel_diff(
            &p.values[1..],
            &smallest(continuum, k)[1..],
            1.0,
        ));
    }
    let rate = report(
        "rectangular torus: relative error against 4π²|k|²",
        &hs,
        &errs,
    );
    assert!((rate - 2.0).abs() < 0.1, "rate {rate}");
}

#[test]
fn pixel_grid_matches_the_neumann_five_point_closed_form() {
    // L = L_x ⊗ W_y + W_x ⊗ L_y and ⋆₀ = h² W_x ⊗ W_y with W = diag(½, 1, …, 1, ½) (the
    // clipped dual cells), so the products cos(πpx/nx) cos(πqy/ny) are exact eigenvectors:
    // λ = [(2 − 2cos(πp/nx)) + (2 − 2cos(πq/ny))] / h², p = 0…nx, q = 0…ny.
    for (nx, ny, h) in [(40, 30, 1.0), (25, 25, 0.2)] {
        let grid = CubicalComplex::grid(&[nx, ny], h).unwrap();
        let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
        let k = 30;
        let p = calc.laplace_spectrum(k, &EigenOptions::default()).unwrap();
        let (a, m) = calc.hodge_pencil::<stokes_dec::D0>().unwrap();
        check_pairs(&a, &m, &p, "pixel grid");
        let mut exact = Vec::new();
        for i in 0..=nx {
            for j in 0..=ny {
                let c = |t: usize, n: usize| 2.0 - 2.0 * (PI * t as f64 / n as f64).cos();
                exact.push((c(i, nx) + c(j, ny)) / (h * h));
            }
        }
        let exact = smallest(exact, k);
        let d = max_rel_diff(&p.values, &exact, 1.0 / (h * h));
        assert!(
            d < 1e-9,
            "{nx}×{ny} grid: off by {d:e}\n{:?}\n{:?}",
            p.values,
            exact
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Δ₁ and the eigenforms

#[test]
fn hodge_laplacian_on_one_forms_of_the_flat_torus() {
    // Δ₁ = dδ + δd: a 2-dimensional harmonic kernel, then the nonzero spectra of Δ₀ (exact
    // forms dφ) and of Δ₂ (coexact forms δψ) together; Δ₂ on the honeycomb of dual vertices
    // approaches Δ₀ at second order, so each nonzero eigenvalue of Δ₀ appears twice.
    let mut pairing = Vec::new();
    for n in [12, 24] {
        let calc = Calculus::<_, Dim2>::new(hex_torus(n)).unwrap();
        let opts = EigenOptions::default();
        let p0 = calc.laplace_spectrum(13, &opts).unwrap();
        let p1 = calc.hodge_spectrum::<D1>(26, &opts).unwrap();
        let p2 = calc.hodge_spectrum::<D2>(13, &opts).unwrap();
        for (d, p) in [(0, &p0), (1, &p1), (2, &p2)] {
            let (a, m) = match d {
                0 => calc.hodge_pencil::<stokes_dec::D0>().unwrap(),
                1 => calc.hodge_pencil::<D1>().unwrap(),
                _ => calc.hodge_pencil::<D2>().unwrap(),
            };
            check_pairs(&a, &m, p, &format!("hex torus {n}, Δ{d}"));
        }
        let scale = p0.values[1];
        let kernel: Vec<f64> = p1
            .values
            .iter()
            .copied()
            .filter(|l| l.abs() < 1e-8 * scale)
            .collect();
        assert_eq!(kernel.len(), 2, "n = {n}: Δ₁ kernel {:?}", &p1.values[..4]);
        // the nonzero spectrum of Δ₁ is that of Δ₀ and Δ₂ together, exactly
        let union = smallest([&p0.values[1..], &p2.values[1..]].concat(), 24);
        let d = max_rel_diff(&p1.values[2..], &union, scale);
        assert!(d < 1e-9, "n = {n}: Δ₁ vs Δ₀ ∪ Δ₂ off by {d:e}");
        // and each eigenvalue of Δ₀ appears twice, to discretisation accuracy
        let pair = max_rel_diff(&p2.values[1..], &p0.values[1..], scale);
        println!("n = {n}: max |λ(Δ₂) − λ(Δ₀)| / λ = {pair:.3e}");
        pairing.push(pair);
        // eigenforms: dφ and δψ are eigenforms of Δ₁ with the same eigenvalues
        for j in 1..13 {
            let w = calc.exact_eigenform(p0.vector(j)).unwrap();
            let r = calc.eigenform_residual(p0.values[j], &w).unwrap();
            assert!(
                r < 1e-7 * p0.values[j],
                "exact eigenform {j}: residual {r:e}"
            );
            assert!(
                calc.eigenform_residual(1.05 * p0.values[j], &w).unwrap() > 1e-3 * p0.values[j]
            );
            let (e, c) = calc.hodge_energies(&w).unwrap();
            assert!(
                (e - p0.values[j]).abs() < 1e-8 * p0.values[j] && c.abs() < 1e-12 * p0.values[j]
            );
            assert!((calc.inner(&w, &w).unwrap() - 1.0).abs() < 1e-12);

            let w = calc.coexact_eigenform(p2.vector(j)).unwrap();
            let r = calc.eigenform_residual(p2.values[j], &w).unwrap();
            assert!(
                r < 1e-7 * p2.values[j],
                "coexact eigenform {j}: residual {r:e}"
            );
            let (e, c) = calc.hodge_energies(&w).unwrap();
            assert!(
                e.abs() < 1e-12 * p2.values[j] && (c - p2.values[j]).abs() < 1e-8 * p2.values[j]
            );
        }
        // the harmonic forms have neither part
        for j in 0..2 {
            let h = calc.form::<D1, Primal>(p1.vector(j).to_vec()).unwrap();
            let (e, c) = calc.hodge_energies(&h).unwrap();
            assert!(
                e < 1e-9 * scale && c < 1e-9 * scale,
                "harmonic {j}: {e:e} {c:e}"
            );
        }
        // constants have no exact eigenform
        assert!(calc.exact_eigenform(p0.vector(0)).is_err());
    }
    let ratio = pairing[0] / pairing[1];
    assert!(
        ratio > 3.0,
        "Δ₂ → Δ₀ should converge at second order, ratio {ratio}"
    );
}

#[test]
fn non_positive_stars_are_refused() {
    // the UV torus has cyclic quads: their diagonals get ⋆₁ = 0, no mass for Δ₁
    let torus = generators::torus(1.0, 0.4, 12, 8).unwrap();
    let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
    assert!(calc.laplace_spectrum(5, &EigenOptions::default()).is_ok());
    match calc.hodge_spectrum::<D1>(5, &EigenOptions::default()) {
        Err(DecError::Unsupported { reason, .. }) => {
            assert!(reason.contains("positive"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// the solver itself

/// The magnetic Laplacian of a cycle of n vertices, edge j → j+1 carrying the phase
/// e^{iαⱼ}, scaled to a circle of length 1: H = (1/h) (2 δ − e^{iα} shift − …), M = h.
fn magnetic_cycle(n: usize, phases: &[f64]) -> (SparseColMat<usize, c64>, MassMatrix) {
    let h = 1.0 / n as f64;
    let mut t = Vec::new();
    for j in 0..n {
        let k = (j + 1) % n;
        let u = c64::new(phases[j].cos(), phases[j].sin());
        t.push(Triplet {
            row: j,
            col: j,
            val: c64::new(2.0 / h, 0.0),
        });
        t.push(Triplet {
            row: j,
            col: k,
            val: -u / h,
        });
        t.push(Triplet {
            row: k,
            col: j,
            val: -u.conj() / h,
        });
    }
    (
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap(),
        MassMatrix::Diagonal(vec![h; n]),
    )
}

#[test]
fn magnetic_laplacian_on_a_cycle_has_the_closed_form_spectrum() {
    // (Hψ)_j = (2ψ_j − e^{iα}ψ_{j+1} − e^{−iα}ψ_{j−1})/h with ψ_j = e^{2πipj/n}:
    // λ_p = (2 − 2cos(2πp/n + α))/h², α = Φ/n; gauge invariance: only the total flux Φ counts.
    let n = 400;
    let flux = 1.3;
    let k = 12;
    let (a, m) = magnetic_cycle(n, &vec![flux / n as f64; n]);
    let p = smallest_eigenpairs_complex(&a, &m, k, &EigenOptions::default()).unwrap();
    check_pairs_complex(&a, &m, &p, "magnetic cycle");
    let nf = n as f64;
    let exact = smallest(
        (0..n)
            .map(|q| (2.0 - 2.0 * (2.0 * PI * q as f64 / nf + flux / nf).cos()) * nf * nf)
            .collect(),
        k,
    );
    let d = max_rel_diff(&p.values, &exact, 1.0);
    assert!(d < 1e-9, "off by {d:e}: {:?} vs {exact:?}", p.values);
    // no kernel: the holonomy e^{iΦ} ≠ 1 lifts it; λ₀ ≈ Φ²
    assert!((p.values[0] - flux * flux).abs() < 1e-3);
    // another gauge, same flux
    let mut phases: Vec<f64> = (0..n).map(|j| ((j * 7919) % 13) as f64 * 0.37).collect();
    let s: f64 = phases.iter().sum();
    phases[0] += flux - s;
    let (a2, _) = magnetic_cycle(n, &phases);
    let p2 = smallest_eigenpairs_complex(&a2, &m, k, &EigenOptions::default()).unwrap();
    check_pairs_complex(&a2, &m, &p2, "magnetic cycle, other gauge");
    assert!(max_rel_diff(&p2.values, &exact, 1.0) < 1e-9);
    // single-vector Krylov–Schur (block size 1) on this simple spectrum
    let single = EigenOptions::<c64> {
        block_size: Some(1),
        ..Default::default()
    };
    let p1 = smallest_eigenpairs_complex(&a, &m, k, &single).unwrap();
    check_pairs_complex(&a, &m, &p1, "magnetic cycle, block size 1");
    assert!(max_rel_diff(&p1.values, &exact, 1.0) < 1e-9);
    // half a flux quantum: every eigenvalue doubly degenerate
    let (a3, _) = magnetic_cycle(n, &vec![PI / n as f64; n]);
    let p3 = smallest_eigenpairs_complex(&a3, &m, 8, &EigenOptions::default()).unwrap();
    check_pairs_complex(&a3, &m, &p3, "magnetic cycle, half flux");
    for j in 0..4 {
        let exact = (2.0 - 2.0 * ((2 * j + 1) as f64 * PI / nf).cos()) * nf * nf;
        assert!((p3.values[2 * j] - exact).abs() < 1e-9 * exact);
        assert!((p3.values[2 * j + 1] - exact).abs() < 1e-9 * exact);
    }
}

#[test]
fn krylov_agrees_with_dense_on_nonuniform_masses() {
    // complex, diagonal random mass
    let n = 150;
    let phases: Vec<f64> = (0..n).map(|j| 0.01 * j as f64).collect();
    let (a, _) = magnetic_cycle(n, &phases);
    let w: Vec<f64> = (0..n)
        .map(|j| 0.5 + ((j * 37) % 11) as f64 / 10.0)
        .collect();
    let m = MassMatrix::Diagonal(w);
    let dense = EigenOptions::<c64> {
        method: EigenMethod::Dense,
        ..Default::default()
    };
    let kry = EigenOptions::<c64> {
        method: EigenMethod::Krylov,
        ..Default::default()
    };
    let pd = smallest_eigenpairs_complex(&a, &m, 10, &dense).unwrap();
    let pk = smallest_eigenpairs_complex(&a, &m, 10, &kry).unwrap();
    check_pairs_complex(&a, &m, &pd, "dense");
    check_pairs_complex(&a, &m, &pk, "krylov");
    assert!(pd.shift.is_none() && pk.shift.is_some() && pk.solves > 0);
    assert!(max_rel_diff(&pk.values, &pd.values, 1.0) < 1e-10);

    // real, sparse consistent (P1) mass on the sphere: M_ij = |t|/12, M_ii = Σ|t|/6
    let sphere = generators::icosphere(2).unwrap();
    let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
    let l = calc.laplacian().unwrap().to_faer().unwrap();
    let mut t = Vec::new();
    for f in 0..sphere.num_cells(2) {
        let v = sphere.cell_vertices(2, f);
        let pos = sphere.positions();
        let (p0, p1, p2) = (pos[v[0] as usize], pos[v[1] as usize], pos[v[2] as usize]);
        let e1 = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let e2 = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
        let c = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let area = 0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        for &i in v.iter() {
            for &j in v.iter() {
                let val = if i == j { area / 6.0 } else { area / 12.0 };
                t.push(Triplet {
                    row: i as usize,
                    col: j as usize,
                    val,
                });
            }
        }
    }
    let mfem = MassMatrix::Sparse(SparseColMat::try_new_from_triplets(162, 162, &t).unwrap());
    let pd = smallest_eigenpairs(
        &l,
        &mfem,
        16,
        &EigenOptions {
            method: EigenMethod::Dense,
            ..Default::default()
        },
    )
    .unwrap();
    let pk = smallest_eigenpairs(
        &l,
        &mfem,
        16,
        &EigenOptions {
            method: EigenMethod::Krylov,
            ..Default::default()
        },
    )
    .unwrap();
    check_pairs(&l, &mfem, &pd, "P1 mass, dense");
    check_pairs(&l, &mfem, &pk, "P1 mass, krylov");
    assert!(pk.solves > 0);
    assert!(max_rel_diff(&pk.values, &pd.values, 1.0) < 1e-10);
    // the consistent mass gives upper bounds above l(l + 1) (Rayleigh–Ritz with P1)
    assert!(
        pk.values[1..4].iter().all(|&v| v > 2.0 && v < 2.1),
        "{:?}",
        &pk.values[1..4]
    );
}

#[test]
fn deflating_the_constants_changes_nothing_but_the_work() {
    let sphere = generators::icosphere(3).unwrap();
    let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
    let (a, m) = calc.hodge_pencil::<stokes_dec::D0>().unwrap();
    let plain = smallest_eigenpairs(&a, &m, 16, &EigenOptions::default()).unwrap();
    let opts = EigenOptions::default().deflating(vec![1.0; a.nrows()]);
    let defl = smallest_eigenpairs(&a, &m, 16, &opts).unwrap();
    check_pairs(&a, &m, &defl, "deflated");
    assert!(max_rel_diff(&defl.values, &plain.values, 1.0) < 1e-10);
    assert!(defl.values[0].abs() < 1e-12);
    // the deflated vector comes back M-normalised: 1/√(area)
    let area: f64 = match &m {
        MassMatrix::Diagonal(d) => d.iter().sum(),
        MassMatrix::Sparse(_) => unreachable!(),
    };
    assert!(
        defl.vector(0)
            .iter()
            .all(|&v| (v.abs() - area.powf(-0.5)).abs() < 1e-12)
    );
}

#[test]
fn heat_kernel_from_the_spectrum_and_by_implicit_euler() {
    let sphere = generators::icosphere(2).unwrap();
    let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
    let (a, m) = calc.hodge_pencil::<stokes_dec::D0>().unwrap();
    let n = a.nrows();
    // the whole spectrum (dense): the spectral heat kernel is then exact for every t
    let all = smallest_eigenpairs(
        &a,
        &m,
        n,
        &EigenOptions {
            method: EigenMethod::Dense,
            ..Default::default()
        },
    )
    .unwrap();
    check_pairs(&a, &m, &all, "all pairs");
    let t = 0.05;
    let hks = heat_kernel_signature(&all, &[t]);
    let verts = [0, 17, 99, 161];
    let mut errs = Vec::new();
    for steps in [100, 200, 400] {
        let mut heat = HeatStepper::new(&a, &m, t / steps as f64).unwrap();
        let k = heat.heat_kernel_signature(&verts, steps).unwrap();
        let e = verts
            .iter()
            .zip(&k)
            .map(|(&v, kv)| (kv - hks[0][v]).abs() / hks[0][v])
            .fold(0.0, f64::max);
        errs.push(e);
    }
    println!("HKS(t = {t}) implicit Euler vs spectral: {errs:?}");
    // first order in h: halving the step halves the error
    for w in errs.windows(2) {
        let r = w[0] / w[1];
        assert!(r > 1.8 && r < 2.2, "ratio {r}");
    }
    assert!(errs[2] < 1e-2);
    // HKS is about 1/(4πt) + 1/(12π) at small t on the unit sphere (all vertices alike here)
    // and it approaches the smooth sphere's 1/(4πt) (1 + t/3 + O(t²)) under refinement
    let asym = 1.0 / (4.0 * PI * t) + 1.0 / (12.0 * PI);
    let mut devs = Vec::new();
    for level in 2..=4 {
        let s = generators::icosphere(level).unwrap();
        let c = Calculus::<_, Dim2>::new(&s).unwrap();
        let (a, m) = c.hodge_pencil::<stokes_dec::D0>().unwrap();
        let mut heat = HeatStepper::new(&a, &m, t / 400.0).unwrap();
        let k = heat.heat_kernel_signature(&[0], 400).unwrap()[0];
        println!("icosphere({level}): HKS(t = {t}) = {k:.5} (smooth: {asym:.5})");
        devs.push((k - asym).abs() / asym);
    }
    assert!(
        devs[0] > devs[1] && devs[1] > devs[2] && devs[2] < 0.03,
        "{devs:?}"
    );

    // the heat flow of a 0-form: spectral vs implicit Euler
    let u0: Vec<f64> = (0..n).map(|i| ((i * 31) % 17) as f64 / 17.0).collect();
    let us = heat_kernel_apply(&all, &m, &u0, t).unwrap();
    let mut ue = u0.clone();
    let mut heat = HeatStepper::new(&a, &m, t / 400.0).unwrap();
    heat.advance(&mut ue, 400).unwrap();
    let diff = us
        .iter()
        .zip(&ue)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(diff < 5e-3, "heat flow differs by {diff}");
    // mass is conserved by both
    let total = |u: &[f64]| mass_apply(&m, u).iter().sum::<f64>();
    assert!((total(&us) - total(&u0)).abs() < 1e-10 * total(&u0));
    assert!((total(&ue) - total(&u0)).abs() < 1e-10 * total(&u0));

    // at large t a truncated spectrum (Krylov) suffices
    let few = calc
        .laplace_spectrum(
            25,
            &EigenOptions {
                method: EigenMethod::Krylov,
                ..Default::default()
            },
        )
        .unwrap();
    let big = 1.0;
    let (h1, h2) = (
        heat_kernel_signature(&few, &[big]),
        heat_kernel_signature(&all, &[big]),
    );
    let d = h1[0]
        .iter()
        .zip(&h2[0])
        .map(|(a, b)| (a - b).abs() / b)
        .fold(0.0, f64::max);
    assert!(d < 1e-10, "truncated HKS off by {d:e}");
    assert!(heat_kernel_apply(&few, &m, &u0[1..], big).is_err());
}

#[test]
fn errors_are_typed() {
    let sphere = generators::icosphere(2).unwrap();
    let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
    let (a, m) = calc.hodge_pencil::<stokes_dec::D0>().unwrap();
    let n = a.nrows();
    let o = EigenOptions::default();
    assert!(matches!(
        smallest_eigenpairs(&a, &m, n + 1, &o),
        Err(DecError::LengthMismatch { .. })
    ));
    assert!(smallest_eigenpairs(&a, &m, 0, &o).unwrap().is_empty());
    assert!(matches!(
        smallest_eigenpairs(&a, &MassMatrix::identity(n - 1), 3, &o),
        Err(DecError::LengthMismatch {
            what: "mass matrix",
            ..
        })
    ));
    let mut neg = vec![1.0; n];
    neg[5] = -1.0;
    assert_eq!(
        smallest_eigenpairs(&a, &MassMatrix::Diagonal(neg), 3, &o).unwrap_err(),
        DecError::NotPositiveDefinite { pivot: 5, n }
    );
    // only the lower triangle stored: not symmetric
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let mut t = Vec::new();
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            if ri[p] >= j {
                t.push(Triplet {
                    row: ri[p],
                    col: j,
                    val: v[p],
                });
            }
        }
    }
    let lower = SparseColMat::try_new_from_triplets(n, n, &t).unwrap();
    assert!(matches!(
        smallest_eigenpairs(&lower, &m, 3, &o),
        Err(DecError::LinearAlgebra(_))
    ));
    // −L is not semidefinite: A − σM is not positive definite
    let neg_l = SparseColMat::new(
        a.symbolic().to_owned().unwrap(),
        a.val().iter().map(|x| -x).collect(),
    );
    let kry = EigenOptions {
        method: EigenMethod::Krylov,
        ..Default::default()
    };
    assert!(matches!(
        smallest_eigenpairs(&neg_l, &m, 3, &kry),
        Err(DecError::NotPositiveDefinite { .. })
    ));
    // a shift above the smallest eigenvalue, likewise
    let high = EigenOptions {
        shift: Some(1.0),
        method: EigenMethod::Krylov,
        ..Default::default()
    };
    assert!(matches!(
        smallest_eigenpairs(&a, &m, 3, &high),
        Err(DecError::NotPositiveDefinite { .. })
    ));
    // no restarts allowed with a tiny basis: no convergence, typed
    let starved = EigenOptions {
        block_size: Some(1),
        basis_size: Some(12),
        max_restarts: 0,
        method: EigenMethod::Krylov,
        ..Default::default()
    };
    assert!(matches!(
        smallest_eigenpairs(&a, &m, 10, &starved),
        Err(DecError::NoConvergence { .. })
    ));
    // a tolerance no pair can meet
    let strict = EigenOptions {
        tol: 1e-30,
        ..Default::default()
    };
    assert!(matches!(
        smallest_eigenpairs(&a, &m, 4, &strict),
        Err(DecError::NoConvergence { .. })
    ));
    assert!(
        smallest_eigenpairs(
            &a,
            &m,
            4,
            &EigenOptions {
                tol: -1.0,
                ..Default::default()
            }
        )
        .is_err()
    );
    // dependent or wrong-length deflation vectors
    let dup = EigenOptions::default()
        .deflating(vec![1.0; n])
        .deflating(vec![2.0; n]);
    assert!(matches!(
        smallest_eigenpairs(&a, &m, 4, &dup),
        Err(DecError::LinearAlgebra(_))
    ));
    let short = EigenOptions::default().deflating(vec![1.0; n - 1]);
    assert!(matches!(
        smallest_eigenpairs(&a, &m, 4, &short),
        Err(DecError::LengthMismatch { .. })
    ));
    // NaN in A
    let mut bad = a.clone();
    bad.val_mut()[3] = f64::NAN;
    assert!(matches!(
        smallest_eigenpairs(&bad, &m, 4, &o),
        Err(DecError::NonFinite { .. })
    ));
    assert!(HeatStepper::new(&a, &m, 0.0).is_err());
    assert!(
        HeatStepper::new(&a, &m, 0.1)
            .unwrap()
            .heat_kernel_signature(&[n], 3)
            .is_err()
    );
}
