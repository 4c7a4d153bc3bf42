//! Convergence and spectral checks of the calculus against smooth solutions.
//!
//! Poisson problems (−Δu = f) on the unit square, the unit disk, the unit sphere and the unit
//! cube converge at second order in the mesh size h (the mean edge length); the low spectrum of
//! the Laplace–de Rham operator on 0-forms approaches l(l+1) on icospheres; the kernels of the
//! Hodge Laplacians Δ₀, Δ₁, Δ₂ have the dimensions of the Betti numbers on a flat torus and on
//! the sphere.
//!
//! Run with `--nocapture` to see the errors and fitted rates.

use faer::{Mat, Side};
use std::f64::consts::PI;
use stokes_complex::{CellComplex, EdgeLengths, SurfaceMesh, generators};
use stokes_dec::solve::{PoissonSolver, solve_dirichlet};
use stokes_dec::{Barycentric, Calculus, D0, D1, D2, Dim2, Dim3, Geometry, Intrinsic, Matrix};

// ---------------------------------------------------------------------------------------------
// helpers

/// The mean edge length: the mesh size h.
fn mean_edge_length<G: Geometry>(g: &G) -> f64 {
    let n = g.num_cells(1);
    (0..n).map(|e| g.edge_length(e)).sum::<f64>() / n as f64
}

/// The least-squares slope of log(error) against log(h).
fn fitted_rate(h: &[f64], err: &[f64]) -> f64 {
    assert_eq!(h.len(), err.len());
    assert!(h.len() >= 2, "a rate needs at least two meshes");
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Prints a convergence table and returns the fitted rate.
fn report(name: &str, h: &[f64], err: &[f64]) -> f64 {
    println!("{name}:");
    for (i, (hi, ei)) in h.iter().zip(err).enumerate() {
        if i == 0 {
            println!("  h = {hi:.5e}  error = {ei:.5e}");
        } else {
            let local = (ei / err[i - 1]).ln() / (hi / h[i - 1]).ln();
            println!("  h = {hi:.5e}  error = {ei:.5e}  local rate = {local:.3}");
        }
    }
    let rate = fitted_rate(h, err);
    println!("  fitted rate = {rate:.3}");
    rate
}

/// The diagonal of a diagonal matrix (Hodge stars are stored as diagonals).
fn diag(m: &Matrix) -> Vec<f64> {
    m.diagonal().expect("a Hodge star is diagonal").to_vec()
}

/// The weighted L² norm sqrt(Σ wᵢ eᵢ²).
fn weighted_l2(w: &[f64], e: &[f64]) -> f64 {
    w.iter().zip(e).map(|(w, e)| w * e * e).sum::<f64>().sqrt()
}

/// The eigenvalues (ascending) of an operator `a` self-adjoint for the diagonal inner product
/// `w`, from the dense symmetric matrix S = W^{1/2} A W^{−1/2}. Panics if S is not symmetric
/// (to round-off), i.e. if `a` is not self-adjoint for `w`.
fn weighted_eigenvalues(a: &Matrix, w: &[f64]) -> Vec<f64> {
    let n = a.nrows();
    assert_eq!(a.ncols(), n);
    assert_eq!(w.len(), n);
    assert!(
        w.iter().all(|&x| x > 0.0 && x.is_finite()),
        "the inner-product weights must be positive"
    );
    let s: Vec<f64> = w.iter().map(|x| x.sqrt()).collect();
    let mut m = Mat::<f64>::zeros(n, n);
    for (i, j, v) in a.triplets() {
        m[(i, j)] += s[i] * v / s[j];
    }
    let mut scale = 0.0f64;
    let mut asym = 0.0f64;
    for j in 0..n {
        for i in 0..n {
            scale = scale.max(m[(i, j)].abs());
            asym = asym.max((m[(i, j)] - m[(j, i)]).abs());
        }
    }
    assert!(
        asym <= 1e-10 * scale,
        "W^(1/2) A W^(-1/2) is not symmetric: max asymmetry {asym:e}, max entry {scale:e}"
    );
    let sym = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
    let mut ev = sym
        .self_adjoint_eigenvalues(Side::Lower)
        .expect("dense symmetric eigensolver");
    ev.sort_by(f64::total_cmp);
    ev
}

/// How many eigenvalues are zero relative to the largest (|λ| < 1e-9 · max |λ|).
fn kernel_dimension(ev: &[f64]) -> usize {
    let top = ev.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    ev.iter().filter(|v| v.abs() < 1e-9 * top).count()
}

/// A flat torus: the periodic n × n triangular lattice with every edge of length 1
/// (equilateral, hence well centred), as an intrinsic metric on a `SurfaceMesh`.
fn flat_torus(n: usize) -> Intrinsic<SurfaceMesh> {
    assert!(n >= 3, "smaller lattices repeat edges");
    let v = |i: usize, j: usize| ((i % n) + n * (j % n)) as u32;
    let mut tris = Vec::with_capacity(2 * n * n);
    for j in 0..n {
        for i in 0..n {
            // lattice vectors a = (1, 0), b = (1/2, √3/2): edges a, b and b − a
            tris.push([v(i, j), v(i + 1, j), v(i, j + 1)]);
            tris.push([v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    let mesh = SurfaceMesh::from_triangles(n * n, &tris).expect("periodic lattice");
    let lengths = EdgeLengths::new(&mesh, vec![1.0; mesh.num_cells(1)]).expect("unit lengths");
    Intrinsic::new(mesh, lengths).expect("intrinsic torus")
}

// ---------------------------------------------------------------------------------------------
// 1. Poisson on the unit square

#[test]
fn poisson_unit_square_dirichlet_converges_at_second_order() {
    let exact = |p: [f64; 3]| (PI * p[0]).sin() * (PI * p[1]).sin();
    let rhs = |p: [f64; 3]| 2.0 * PI * PI * exact(p);
    let (mut hs, mut errs) = (Vec::new(), Vec::new());
    for n in [8, 16, 32, 64] {
        let mesh = generators::grid(n, n, 1.0, 1.0).unwrap();
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let l = calc.laplacian().unwrap().to_faer().unwrap();
        let m = diag(calc.mass().unwrap().matrix());
        assert!(
            m.iter().all(|&x| x > 0.0),
            "the grid's dual areas are positive"
        );
        let pos = mesh.positions();
        let u: Vec<f64> = pos.iter().map(|&p| exact(p)).collect();
        let b: Vec<f64> = pos.iter().zip(&m).map(|(&p, mi)| mi * rhs(p)).collect();
        let fixed = calc.boundary_vertices();
        assert_eq!(fixed.len(), 4 * n, "the square's boundary vertices");
        let values: Vec<f64> = fixed.iter().map(|&i| u[i]).collect();
        let x = solve_dirichlet(&l, &b, &fixed, &values).unwrap();
        let e: Vec<f64> = x.iter().zip(&u).map(|(a, b)| a - b).collect();
        hs.push(mean_edge_length(&mesh));
        errs.push(weighted_l2(&m, &e));
    }
    let rate = report("Poisson, unit square, Dirichlet (L² error)", &hs, &errs);
    // ‖u‖ = 1/2 on the unit square; docs/dec.md: 6.5e-3 → 1.0e-4, rate 2.01
    assert!(
        errs[errs.len() - 1] < 1.05e-4,
        "finest error {:e}",
        errs[errs.len() - 1]
    );
    assert!(rate >= 1.95, "rate {rate} < 1.95");
}

// ---------------------------------------------------------------------------------------------
// 2. Poisson on the unit disk

#[test]
fn poisson_unit_disk_dirichlet_converges_at_second_order() {
    // u = cos(πr/2), u = 0 on r = 1; Δu = u'' + u'/r = −(π²/4) cos(πr/2) − (π/2r) sin(πr/2),
    // which tends to −(π²/2) at r = 0.
    let radius = |p: [f64; 3]| (p[0] * p[0] + p[1] * p[1]).sqrt();
    let exact = |p: [f64; 3]| (0.5 * PI * radius(p)).cos();
    let rhs = |p: [f64; 3]| {
        let r = radius(p);
        let q = 0.5 * PI;
        let first = if r < 1e-12 {
            q * q
        } else {
            q * (q * r).sin() / r
        };
        q * q * (q * r).cos() + first
    };
    let (mut hs, mut errs) = (Vec::new(), Vec::new());
    for (rings, sectors) in [(4, 16), (8, 32), (16, 64), (32, 128)] {
        let mesh = generators::disk(rings, sectors).unwrap();
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let l = calc.laplacian().unwrap().to_faer().unwrap();
        let m = diag(calc.mass().unwrap().matrix());
        assert!(
            m.iter().all(|&x| x > 0.0),
            "the disk's circumcentric dual areas are positive"
        );
        let pos = mesh.positions();
        let u: Vec<f64> = pos.iter().map(|&p| exact(p)).collect();
        let b: Vec<f64> = pos.iter().zip(&m).map(|(&p, mi)| mi * rhs(p)).collect();
        let fixed = calc.boundary_vertices();
        assert_eq!(fixed.len(), sectors, "the outer ring");
        let values: Vec<f64> = fixed.iter().map(|&i| u[i]).collect();
        let x = solve_dirichlet(&l, &b, &fixed, &values).unwrap();
        let e: Vec<f64> = x.iter().zip(&u).map(|(a, b)| a - b).collect();
        hs.push(mean_edge_length(&mesh));
        errs.push(weighted_l2(&m, &e));
    }
    let rate = report("Poisson, unit disk, Dirichlet (L² error)", &hs, &errs);
    // docs/dec.md: 2.0e-2 → 3.1e-4, rate 1.96
    assert!(
        errs[errs.len() - 1] < 3.2e-4,
        "finest error {:e}",
        errs[errs.len() - 1]
    );
    assert!(rate >= 1.9, "rate {rate} < 1.9");
}

// ---------------------------------------------------------------------------------------------
// 3. Poisson on the sphere

/// Solves −Δ_S u = f on icospheres of the given levels (closed surface: `PoissonSolver` with
/// the mass as weights) and returns (h, L² error after removing the weighted means).
fn sphere_poisson_errors(
    levels: std::ops::RangeInclusive<u32>,
    exact: impl Fn([f64; 3]) -> f64,
    rhs: impl Fn([f64; 3]) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    let (mut hs, mut errs) = (Vec::new(), Vec::new());
    for s in levels {
        let mesh = generators::icosphere(s).unwrap();
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let l = calc.laplacian().unwrap().to_faer().unwrap();
        let m = diag(calc.mass().unwrap().matrix());
        assert!(m.iter().all(|&x| x > 0.0));
        let pos = mesh.positions();
        let b: Vec<f64> = pos.iter().zip(&m).map(|(&p, mi)| mi * rhs(p)).collect();
        let solver = PoissonSolver::new(&l, &m).unwrap();
        let sol = solver.solve_detailed(&b).unwrap();
        // both right-hand sides used here have zero mean by the symmetry x ↦ −x of the mesh
        assert!(
            sol.relative_incompatibility() < 1e-12,
            "Σ M f should vanish by symmetry: {:e}",
            sol.relative_incompatibility()
        );
        assert!(
            sol.relative_residual < 1e-10,
            "residual {:e}",
            sol.relative_residual
        );
        let total: f64 = m.iter().sum();
        let u: Vec<f64> = pos.iter().map(|&p| exact(p)).collect();
        let mean = |v: &[f64]| v.iter().zip(&m).map(|(a, w)| a * w).sum::<f64>() / total;
        let (mean_x, mean_u) = (mean(&sol.x), mean(&u));
        let e: Vec<f64> = sol
            .x
            .iter()
            .zip(&u)
            .map(|(a, b)| (a - mean_x) - (b - mean_u))
            .collect();
        hs.push(mean_edge_length(&mesh));
        errs.push(weighted_l2(&m, &e));
    }
    (hs, errs)
}

/// u = z (Δ_S z = −2z, f = 2z). On a mesh inscribed in the unit sphere the circumcentric
/// cotangent Laplacian satisfies p_i · (L p)_i = 2 ⋆₀ᵢ exactly (each triangle contributes
/// ½ Σ cot θ (1 − p_i·p_j) = 2 × its part of the dual area), so wherever symmetry makes (L p)_i
/// radial, M⁻¹L z = 2z holds exactly: on icosphere(1) every vertex star is symmetric and the
/// discrete solution is exact (error ~1e-16, printed below). The rate is fitted on levels 2..=5.
#[test]
fn poisson_sphere_closed_surface_converges_at_second_order() {
    let (h1, e1) = sphere_poisson_errors(1..=1, |p| p[2], |p| 2.0 * p[2]);
    println!(
        "Poisson, icosphere(1), u = z: L² error {:.3e} (exact up to round-off)",
        e1[0]
    );
    assert!(e1[0] < 1e-12 && h1[0] > 0.5);
    // the identity behind it, on every level: p_i · (L p)_i = 2 ⋆₀ᵢ
    for s in 1..=3 {
        let mesh = generators::icosphere(s).unwrap();
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let l = calc.laplacian().unwrap();
        let m = diag(calc.mass().unwrap().matrix());
        let pos = mesh.positions();
        let lp: Vec<Vec<f64>> = (0..3)
            .map(|c| {
                l.matrix()
                    .apply(&pos.iter().map(|p| p[c]).collect::<Vec<_>>())
            })
            .collect();
        let worst = (0..pos.len())
            .map(|i| {
                let radial: f64 = (0..3).map(|c| pos[i][c] * lp[c][i]).sum();
                (radial - 2.0 * m[i]).abs() / m[i]
            })
            .fold(0.0f64, f64::max);
        println!("icosphere({s}): max |p·(Lp) − 2⋆₀| / ⋆₀ = {worst:.2e}");
        assert!(worst < 1e-10, "icosphere({s}): {worst:e}");
    }
    let (hs, errs) = sphere_poisson_errors(2..=5, |p| p[2], |p| 2.0 * p[2]);
    let rate = report("Poisson, unit sphere, u = z (L² error)", &hs, &errs);
    // ‖z‖ = sqrt(4π/3) ≈ 2.05; docs/dec.md: 8.9e-4 → 1.2e-5, rate 2.08
    assert!(
        errs[errs.len() - 1] < 1.25e-5,
        "finest error {:e}",
        errs[errs.len() - 1]
    );
    assert!(rate >= 2.0, "rate {rate} < 2.0");
}

/// u = xy, a degree-2 spherical harmonic (Δ_S xy = −6xy, f = 6xy), which no symmetry makes
/// exact: the generic second-order consistency error.
#[test]
fn poisson_sphere_degree_two_harmonic_converges_at_second_order() {
    let (hs, errs) = sphere_poisson_errors(1..=4, |p| p[0] * p[1], |p| 6.0 * p[0] * p[1]);
    let rate = report("Poisson, unit sphere, u = xy (L² error)", &hs, &errs);
    // ‖xy‖ = sqrt(4π/15) ≈ 0.915; measured 8.3e-2 → 1.32e-3, rate 2.03
    assert!(
        errs[errs.len() - 1] < 1.4e-3,
        "finest error {:e}",
        errs[errs.len() - 1]
    );
    assert!(rate >= 1.95, "rate {rate} < 1.95");
}

// ---------------------------------------------------------------------------------------------
// 4. The spectrum of Δ₀ on the sphere

/// The first 16 eigenvalues of the Laplace–Beltrami operator on the unit sphere, l(l+1) with
/// multiplicity 2l + 1 for l = 0..=3.
fn sphere_spectrum_16() -> Vec<f64> {
    let mut v = Vec::new();
    for l in 0..=3usize {
        for _ in 0..2 * l + 1 {
            v.push((l * (l + 1)) as f64);
        }
    }
    v
}

#[test]
fn laplace_beltrami_spectrum_on_icospheres_approaches_l_times_l_plus_one() {
    let exact = sphere_spectrum_16();
    let mut errors: Vec<Vec<f64>> = Vec::new();
    let mut spectra: Vec<Vec<f64>> = Vec::new();
    let mut seventeenth: Vec<f64> = Vec::new();
    for s in [2, 3] {
        let mesh = generators::icosphere(s).unwrap();
        let calc = Calculus::<_, Dim2>::new(&mesh).unwrap();
        let m = diag(calc.mass().unwrap().matrix());
        // L φ = λ M φ  ⇔  (M^{-1/2} L M^{-1/2}) ψ = λ ψ; Δ₀ = M⁻¹L is self-adjoint for M.
        let l = calc.laplacian().unwrap();
        let r: Vec<f64> = m.iter().map(|x| 1.0 / x.sqrt()).collect();
        let s_mat = Matrix::Diagonal(r.clone())
            .compose(l.matrix())
            .unwrap()
            .compose(&Matrix::Diagonal(r))
            .unwrap();
        let ev = weighted_eigenvalues(&s_mat, &vec![1.0; m.len()]);
        // the same spectrum through the typed Δ₀ and its own inner product
        let ev2 = weighted_eigenvalues(calc.laplace_de_rham::<D0>().unwrap().matrix(), &m);
        let first: Vec<f64> = ev[..16].to_vec();
        let err: Vec<f64> = first
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs() / b.max(1.0))
            .collect();
        println!(
            "icosphere({s}), {} vertices: first 16 eigenvalues of Δ₀",
            m.len()
        );
        for (i, (a, b)) in first.iter().zip(&exact).enumerate() {
            println!(
                "  λ{i:<2} = {a:>12.8}  (exact {b:>4})  relative error {:.3e}   via Δ₀: {:.8}",
                err[i], ev2[i]
            );
        }
        for (a, b) in first.iter().zip(&ev2) {
            assert!((a - b).abs() < 1e-8 * (1.0 + b.abs()), "{a} vs {b}");
        }
        println!(
            "  λ16 = {:.8}  (exact 20: the l = 4 eigenvalues begin)",
            ev[16]
        );
        seventeenth.push(ev[16]);
        spectra.push(first);
        errors.push(err);
    }
    let (e2, e3) = (&errors[0], &errors[1]);
    // the constants
    assert!(
        e2[0] < 1e-10 && e3[0] < 1e-10,
        "λ₀ = {}, {}",
        spectra[0][0],
        spectra[1][0]
    );
    for i in 1..16 {
        // second order: one subdivision halves h and should cut the error about 4×
        assert!(
            e3[i] < e2[i] / 3.0,
            "λ{i}: error {:e} at level 2, {:e} at level 3",
            e2[i],
            e3[i]
        );
        // docs/dec.md: 1.999999 (×3), 5.966 (×5), 11.80–11.85 (×7) at level 3 (measured
        // relative errors 4.1e-7, 5.7e-3, 1.2e-2–1.6e-2)
        let bound = match i {
            1..=3 => 1e-6,
            4..=8 => 6e-3,
            _ => 1.7e-2,
        };
        assert!(e3[i] < bound, "λ{i}: relative error {:e} at level 3", e3[i]);
    }
    // multiplicities 1, 3, 5, 7: tight clusters separated by wide gaps
    for (level, sp) in [(2, &spectra[0]), (3, &spectra[1])] {
        for &(lo, hi, target) in &[(1usize, 4usize, 2.0f64), (4, 9, 6.0), (9, 16, 12.0)] {
            let (mn, mx) = sp[lo..hi]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            let spread = (mx - mn) / target;
            println!(
                "  level {level}: cluster l(l+1) = {target}: [{mn:.8}, {mx:.8}], relative spread {spread:.2e}"
            );
            assert!(
                spread < if level == 3 { 0.01 } else { 0.03 },
                "cluster {target}: spread {spread}"
            );
            // the gaps to the neighbouring clusters are of order one
            assert!(
                sp[lo] - sp[lo - 1] > 0.25 * target,
                "gap below cluster {target}"
            );
        }
        // icosahedral symmetry keeps l = 1 (3) and l = 2 (5) exactly degenerate and splits
        // l = 3 into 3 + 4
        let groups = group_sizes(&sp[..16], 1e-8);
        println!("  level {level}: exact multiplicities {groups:?}");
        assert!(
            groups == [1, 3, 5, 3, 4] || groups == [1, 3, 5, 4, 3],
            "level {level}: multiplicities {groups:?}"
        );
    }
    // the l = 3 cluster ends at λ15: λ16 belongs to l = 4 (20)
    for (level, (sp, &next)) in [
        (2, (&spectra[0], &seventeenth[0])),
        (3, (&spectra[1], &seventeenth[1])),
    ] {
        assert!(
            next - sp[15] > 0.25 * 12.0,
            "level {level}: λ16 = {next} too close to λ15"
        );
        assert!(
            (next - 20.0).abs() < 0.15 * 20.0,
            "level {level}: λ16 = {next}"
        );
    }
}

/// The sizes of the runs of equal values (consecutive differences ≤ tol · max |v|) in a
/// sorted list.
fn group_sizes(sorted: &[f64], tol: f64) -> Vec<usize> {
    let scale = sorted.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut out = vec![1];
    for w in sorted.windows(2) {
        if w[1] - w[0] <= tol * scale {
            *out.last_mut().unwrap() += 1;
        } else {
            out.push(1);
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// 5. Kernels of the Hodge Laplacians: Betti numbers of the torus and the sphere

/// The dimensions of ker Δ₀, ker Δ₁, ker Δ₂ of a closed surface, and the smallest nonzero
/// eigenvalue of Δ₁.
fn hodge_kernels<G: Geometry>(name: &str, calc: &Calculus<G, Dim2>) -> ([usize; 3], Vec<f64>) {
    let w0 = diag(&calc.inner_product_weights::<stokes_dec::Primal0>().unwrap());
    let w1 = diag(&calc.inner_product_weights::<stokes_dec::Primal1>().unwrap());
    let w2 = diag(&calc.inner_product_weights::<stokes_dec::Primal2>().unwrap());
    for (k, w) in [(0, &w0), (1, &w1), (2, &w2)] {
        let (mn, mx) = w
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        println!("{name}: ⋆{k} in [{mn:.6e}, {mx:.6e}]");
        assert!(
            mn > 0.0,
            "{name}: ⋆{k} has a zero or negative entry ({mn:e})"
        );
    }
    let ev0 = weighted_eigenvalues(calc.laplace_de_rham::<D0>().unwrap().matrix(), &w0);
    let ev1 = weighted_eigenvalues(calc.laplace_de_rham::<D1>().unwrap().matrix(), &w1);
    let ev2 = weighted_eigenvalues(calc.laplace_de_rham::<D2>().unwrap().matrix(), &w2);
    let k = [
        kernel_dimension(&ev0),
        kernel_dimension(&ev1),
        kernel_dimension(&ev2),
    ];
    let top = |ev: &[f64]| ev.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!(
        "{name}: dim ker Δ₀, Δ₁, Δ₂ = {k:?}; Δ₁ smallest: {:?}; largest {:.4e}",
        &ev1[..8.min(ev1.len())],
        top(&ev1)
    );
    println!("{name}: Δ₀ smallest {:?}", &ev0[..4]);
    println!("{name}: Δ₂ smallest {:?}", &ev2[..4]);
    // every eigenvalue of a positive semidefinite operator is ≥ 0 (to round-off)
    for (d, ev) in [(0, &ev0), (1, &ev1), (2, &ev2)] {
        assert!(
            ev[0] > -1e-9 * top(ev),
            "{name}: Δ{d} has eigenvalue {}",
            ev[0]
        );
    }
    (k, ev1)
}

#[test]
fn hodge_laplacian_kernels_match_betti_numbers() {
    // flat torus: b = (1, 2, 1), χ = 0
    for n in [6, 8] {
        let torus = flat_torus(n);
        assert_eq!(torus.euler_characteristic(), 0);
        let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
        let name = format!("flat torus {n}×{n}");
        let (k, ev1) = hodge_kernels(&name, &calc);
        assert_eq!(k, [1, 2, 1], "{name}: kernel dimensions");
        let chi = k[0] as i64 - k[1] as i64 + k[2] as i64;
        assert_eq!(chi, torus.euler_characteristic());
        // the first nonzero eigenvalue is well separated from the harmonic ones
        assert!(ev1[2] > 1e-3, "{name}: λ₂(Δ₁) = {}", ev1[2]);
    }
    // sphere: b = (1, 0, 1), χ = 2; Δ₁'s spectrum on the unit sphere is l(l+1), l ≥ 1, each
    // twice (exact and coexact 1-forms), so its smallest eigenvalue approaches 2.
    for s in [1, 2] {
        let sphere = generators::icosphere(s).unwrap();
        let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
        let name = format!("icosphere({s})");
        let (k, ev1) = hodge_kernels(&name, &calc);
        assert_eq!(k, [1, 0, 1], "{name}: kernel dimensions");
        let chi = k[0] as i64 - k[1] as i64 + k[2] as i64;
        assert_eq!(chi, sphere.euler_characteristic());
        assert!(
            ev1[0] > 1e-3,
            "{name}: smallest eigenvalue of Δ₁ {}",
            ev1[0]
        );
        let tol = if s == 1 { 0.15 } else { 0.05 };
        for (i, &v) in ev1[..6].iter().enumerate() {
            assert!(
                (v - 2.0).abs() < tol * 2.0,
                "{name}: λ{i}(Δ₁) = {v}, expected ≈ 2"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 6. Poisson on the unit cube (tetrahedra)

#[test]
fn poisson_unit_cube_tetrahedra_converges_at_second_order() {
    let exact = |p: [f64; 3]| (PI * p[0]).sin() * (PI * p[1]).sin() * (PI * p[2]).sin();
    let rhs = |p: [f64; 3]| 3.0 * PI * PI * exact(p);
    let (mut hs, mut errs) = (Vec::new(), Vec::new());
    for n in [2, 4, 8] {
        let mesh = generators::cube_tetrahedra(n, 1.0).unwrap();
        let calc = Calculus::<_, Dim3>::new(&mesh).unwrap();
        let star1 = diag(&calc.inner_product_weights::<stokes_dec::Primal1>().unwrap());
        let zero = star1.iter().filter(|&&x| x.abs() < 1e-14).count();
        let negative = star1.iter().filter(|&&x| x < -1e-14).count();
        let mut m = diag(calc.mass().unwrap().matrix());
        let nonpositive = m.iter().filter(|&&x| x <= 0.0).count();
        println!(
            "cube_tetrahedra({n}): {} edges, ⋆₁ zero on {zero}, negative on {negative}; \
             circumcentric ⋆₀ non-positive on {nonpositive} of {} vertices",
            star1.len(),
            m.len()
        );
        if nonpositive > 0 {
            let bary = Calculus::<_, Dim3>::with_dual(&mesh, Barycentric).unwrap();
            m = diag(bary.mass().unwrap().matrix());
        }
        assert!(m.iter().all(|&x| x > 0.0));
        let total: f64 = m.iter().sum();
        assert!(
            (total - 1.0).abs() < 1e-12,
            "the dual volumes sum to {total}"
        );
        let l = calc.laplacian().unwrap().to_faer().unwrap();
        let pos = mesh.positions();
        let u: Vec<f64> = pos.iter().map(|&p| exact(p)).collect();
        let b: Vec<f64> = pos.iter().zip(&m).map(|(&p, mi)| mi * rhs(p)).collect();
        let fixed = calc.boundary_vertices();
        assert_eq!(
            fixed.len(),
            (n + 1).pow(3) - (n - 1).pow(3),
            "the cube's boundary vertices"
        );
        let values: Vec<f64> = fixed.iter().map(|&i| u[i]).collect();
        let x = solve_dirichlet(&l, &b, &fixed, &values).unwrap();
        let e: Vec<f64> = x.iter().zip(&u).map(|(a, b)| a - b).collect();
        hs.push(mean_edge_length(&mesh));
        errs.push(weighted_l2(&m, &e));
    }
    let rate = report(
        "Poisson, unit cube (Kuhn tetrahedra), Dirichlet (L² error)",
        &hs,
        &errs,
    );
    // docs/dec.md: 8.3e-2 → 4.6e-3, rate 2.15
    assert!(
        errs[errs.len() - 1] < 4.8e-3,
        "finest error {:e}",
        errs[errs.len() - 1]
    );
    assert!(rate >= 2.05, "rate {rate} < 2.05");
}
