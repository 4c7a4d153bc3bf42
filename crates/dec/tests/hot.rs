//! Hodge-optimised duals: the affine map w ↦ ⋆₁(w) against the weighted dual (exactly and by
//! finite differences), the ⋆₂ energy against weighted circumcentres placed independently,
//! optimality of the result, linear precision, and the reduction of negative ⋆₁ entries and
//! the Poisson error on an irregular torus.

use std::f64::consts::TAU;
use stokes_complex::{CellComplex, Embedded, SurfaceMesh, generators};
use stokes_dec::hot::{
    HotOptions, negative_floor, objective, optimise_weights, star1_affine, star2_energy,
};
use stokes_dec::solve::PoissonSolver;
use stokes_dec::*;

mod common;
use common::{Lcg, sheared_grid};

const R: f64 = 1.0;
const RT: f64 = 0.4;

/// The torus(R = 1, r = 0.4) with its (u, v) samples moved by up to `jitter` of the parameter
/// spacing (by [`Lcg`] from `seed`): every vertex on the smooth torus, the triangles irregular.
fn irregular_torus(m: usize, n: usize, jitter: f64, seed: u64) -> Embedded<SurfaceMesh> {
    let t = generators::torus(R, RT, m, n).unwrap();
    let mut rng = Lcg(seed);
    let mut pos = Vec::with_capacity(m * n);
    for i in 0..m {
        for j in 0..n {
            let u = TAU * (i as f64 + jitter * rng.next()) / m as f64;
            let v = TAU * (j as f64 + jitter * rng.next()) / n as f64;
            let rho = R + RT * v.cos();
            pos.push([rho * u.cos(), rho * u.sin(), RT * v.sin()]);
        }
    }
    let (mesh, _) = t.into_parts();
    Embedded::new(mesh, pos).unwrap()
}

fn random_weights(n: usize, scale: f64, seed: u64) -> Vec<f64> {
    let mut rng = Lcg(seed);
    (0..n).map(|_| scale * rng.next()).collect()
}

/// ⋆₁ of the weighted dual of `w`, from the volumes of [`Weighted`].
fn weighted_star1(g: &dyn Geometry, w: &[f64]) -> Vec<f64> {
    let v = Weighted::new(w.to_vec()).unwrap().volumes(g).unwrap();
    let d = v.dual[1].as_ref().unwrap();
    d.iter().zip(&v.primal[1]).map(|(a, b)| a / b).collect()
}

fn mean_edge(g: &dyn Geometry) -> f64 {
    (0..g.num_cells(1)).map(|e| g.edge_length(e)).sum::<f64>() / g.num_cells(1) as f64
}

fn negatives(s: &[f64]) -> usize {
    s.iter().filter(|&&x| x < 0.0).count()
}

#[test]
fn the_affine_map_is_the_weighted_star_for_random_weights() {
    let sphere = generators::icosphere(2).unwrap();
    let grid = sheared_grid(8, 0.2, 0.3, 2);
    let torus = irregular_torus(24, 12, 0.3, 5);
    for (name, g) in [
        ("icosphere", &sphere as &dyn Geometry),
        ("jittered grid", &grid as &dyn Geometry),
        ("irregular torus", &torus as &dyn Geometry),
    ] {
        let map = star1_affine(g).unwrap();
        assert_eq!(map.num_edges(), g.num_cells(1));
        assert_eq!(map.num_vertices(), g.num_cells(0));
        // at zero weights: the circumcentric ⋆₁
        let circ = weighted_star1(g, &vec![0.0; g.num_cells(0)]);
        let c = Circumcentric.volumes(g).unwrap();
        for e in 0..g.num_cells(1) {
            let want = c.dual[1].as_ref().unwrap()[e] / c.primal[1][e];
            assert!((map.base()[e] - want).abs() < 1e-12, "{name}: edge {e}");
            assert!((circ[e] - want).abs() < 1e-12);
        }
        let h2 = mean_edge(g).powi(2);
        for seed in 0..3 {
            let w = random_weights(g.num_cells(0), 0.3 * h2, 10 + seed);
            let want = weighted_star1(g, &w);
            let got = map.evaluate(&w).unwrap();
            let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for e in 0..want.len() {
                assert!(
                    (got[e] - want[e]).abs() <= 1e-11 * scale,
                    "{name}: edge {e}: {} vs {}",
                    got[e],
                    want[e]
                );
            }
            // and the weights really moved ⋆₁
            assert!(want.iter().zip(&circ).any(|(a, b)| (a - b).abs() > 1e-3));
        }
        // columns of A by central differences of the weighted dual (independent of A's
        // formula: ⋆₁ is affine, so the difference quotient is exact up to round-off)
        let a = map.matrix().unwrap().to_dense();
        let w = random_weights(g.num_cells(0), 0.3 * h2, 42);
        let step = 1e-3 * h2;
        for v in [0, g.num_cells(0) / 3, g.num_cells(0) - 1] {
            let (mut wp, mut wm) = (w.clone(), w.clone());
            wp[v] += step;
            wm[v] -= step;
            let (sp, sm) = (weighted_star1(g, &wp), weighted_star1(g, &wm));
            for e in 0..g.num_cells(1) {
                let fd = (sp[e] - sm[e]) / (2.0 * step);
                assert!(
                    (fd - a[e][v]).abs() <= 1e-6 * (1.0 + a[e][v].abs()),
                    "{name}: ∂⋆₁[{e}]/∂w[{v}]: {fd} by differences, {} in A",
                    a[e][v]
                );
            }
        }
        // each row sums to zero (a constant weight changes nothing), at most 4 entries
        for e in 0..map.num_edges() {
            let row: Vec<(usize, f64)> = map.row(e).collect();
            assert!(row.len() <= 4);
            let sum: f64 = row.iter().map(|x| x.1).sum();
            let size: f64 = row.iter().map(|x| x.1.abs()).sum();
            assert!(sum.abs() <= 1e-12 * size, "{name}: row {e} sums to {sum}");
        }
    }
}

#[test]
fn star2_energy_matches_weighted_circumcentres_placed_independently() {
    let torus = irregular_torus(16, 8, 0.3, 3);
    let w = random_weights(torus.num_cells(0), 0.2 * mean_edge(&torus).powi(2), 4);
    for weights in [vec![0.0; torus.num_cells(0)], w] {
        let centres = Weighted::new(weights.clone())
            .unwrap()
            .dual_vertices(&torus)
            .unwrap();
        let pos = torus.positions();
        let mut want = 0.0;
        for (t, tri) in torus.complex().triangles().unwrap().iter().enumerate() {
            let p = tri.map(|v| pos[v as usize]);
            let area = {
                let (a, b) = (
                    [0, 1, 2].map(|x| p[1][x] - p[0][x]),
                    [0, 1, 2].map(|x| p[2][x] - p[0][x]),
                );
                let n = [
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ];
                0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
            };
            let d2: f64 = (0..3)
                .map(|x| (centres[t][x] - (p[0][x] + p[1][x] + p[2][x]) / 3.0).powi(2))
                .sum();
            want += area * d2;
        }
        let got = star2_energy(&torus, &weights).unwrap();
        assert!((got - want).abs() <= 1e-10 * want, "{got} vs {want}");
    }
}

/// For every triangle, |c_t(w) − c_t(0)| / R_t: the distance of the weighted circumcentre of
/// `w` from the circumcentre, in circumradii (both placed by [`Weighted::dual_vertices`]).
fn circumcircle_ratios(mesh: &Embedded<SurfaceMesh>, w: &[f64]) -> Vec<f64> {
    let weighted = Weighted::new(w.to_vec())
        .unwrap()
        .dual_vertices(mesh)
        .unwrap();
    let circum = Weighted::new(vec![0.0; w.len()])
        .unwrap()
        .dual_vertices(mesh)
        .unwrap();
    let pos = mesh.positions();
    let dist = |a: [f64; 3], b: [f64; 3]| (0..3).map(|x| (a[x] - b[x]).powi(2)).sum::<f64>().sqrt();
    let tris = mesh.complex().triangles().unwrap();
    (0..tris.len())
        .map(|t| dist(weighted[t], circum[t]) / dist(circum[t], pos[tris[t][0] as usize]))
        .collect()
}

fn within_circumcircles(mesh: &Embedded<SurfaceMesh>, w: &[f64], kappa: f64) -> bool {
    circumcircle_ratios(mesh, w).iter().all(|&r| r < kappa)
}

#[test]
fn the_optimum_is_a_minimum_of_the_stated_objective() {
    // a planar grid (positivity feasible: no bound) and a torus (the circumcircle bound)
    let grid = sheared_grid(16, 0.2, 0.3, 6);
    let torus = irregular_torus(30, 15, 0.35, 8);
    let opts = HotOptions::default();
    for (name, mesh, bound) in [("grid", &grid, false), ("torus", &torus, true)] {
        let r = optimise_weights(mesh, &opts).unwrap();
        assert!(r.converged, "{name}: {r:?}");
        assert_eq!(r.circumcircle_bound, bound, "{name}");
        let f = |w: &[f64]| objective(mesh, w, &opts).unwrap().iter().sum::<f64>();
        let f_opt = f(&r.weights);
        assert!((f_opt - r.objective[1]).abs() <= 1e-12 * f_opt);
        assert!(f_opt < r.objective[0]);
        assert!((f(&vec![0.0; mesh.num_cells(0)]) - r.objective[0]).abs() <= 1e-12 * f_opt);
        // no feasible random direction decreases F beyond the duality gap (F is convex on a
        // convex set: a lower value anywhere would show a descent direction at the optimum)
        let h2 = mean_edge(mesh).powi(2);
        // with the bound, the segments to feasible points (random small weights inside the
        // bound) stay feasible (a convex set) and may not decrease F either
        let mut tried = 0;
        for seed in 0..40 {
            let d = random_weights(mesh.num_cells(0), h2, 100 + seed);
            for eps in [1e-2, 1e-3, 1e-4] {
                let w: Vec<f64> = if bound {
                    let mut scale = 0.1;
                    while !within_circumcircles(
                        mesh,
                        &d.iter().map(|x| scale * x).collect::<Vec<_>>(),
                        opts.circumcircle,
                    ) {
                        scale *= 0.5;
                    }
                    r.weights
                        .iter()
                        .zip(&d)
                        .map(|(a, b)| (1.0 - eps) * a + eps * scale * b)
                        .collect()
                } else {
                    r.weights.iter().zip(&d).map(|(a, b)| a + eps * b).collect()
                };
                assert!(!bound || within_circumcircles(mesh, &w, opts.circumcircle));
                tried += 1;
                assert!(
                    f(&w) >= f_opt * (1.0 - 1e-5),
                    "{name}, seed {seed}, ε {eps}: F {} below the optimum {f_opt}",
                    f(&w)
                );
            }
        }
        assert!(tried > 20, "{name}: only {tried} feasible trials");
        // the reported counts are those of the affine map at the weights
        let s = star1_affine(mesh).unwrap();
        assert_eq!(negatives(s.base()), r.negative_before);
        assert_eq!(
            negatives(&s.evaluate(&r.weights).unwrap()),
            r.negative_after
        );
        assert_eq!(r.negative_after == 0, !bound);
    }
}

/// L x at the interior vertices of a planar mesh, for x each coordinate function, relative to
/// Σ|L||x|.
fn linear_precision_defect(calc: &Calculus<&Embedded<SurfaceMesh>, Dim2>) -> f64 {
    let mesh = *calc.geometry();
    let l = calc.laplacian().unwrap().matrix().to_dense();
    let mut worst: f64 = 0.0;
    for x in 0..2 {
        let f: Vec<f64> = mesh.positions().iter().map(|p| p[x]).collect();
        for (i, row) in l.iter().enumerate() {
            if mesh.complex().is_boundary_vertex(i) {
                continue;
            }
            let lx: f64 = row.iter().zip(&f).map(|(a, b)| a * b).sum();
            let size: f64 = row.iter().zip(&f).map(|(a, b)| (a * b).abs()).sum();
            worst = worst.max(lx.abs() / size);
        }
    }
    worst
}

/// The smallest signed area of the triangles of a planar mesh (positive: nothing folded).
fn min_signed_area(mesh: &Embedded<SurfaceMesh>) -> f64 {
    let pos = mesh.positions();
    let mut least = f64::INFINITY;
    for tri in mesh.complex().triangles().unwrap() {
        let p = tri.map(|v| pos[v as usize]);
        let a = 0.5
            * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1])
                - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
        least = least.min(a);
    }
    least
}

#[test]
fn after_optimisation_the_laplacian_keeps_linear_precision_on_planar_meshes() {
    for (shear, jitter, seed) in [(0.0, 0.35, 1), (0.4, 0.3, 2), (-0.3, 0.3, 3)] {
        let grid = sheared_grid(12, shear, jitter, seed);
        assert!(min_signed_area(&grid) > 0.0, "a folded test mesh");
        let report = optimise_weights(&grid, &HotOptions::default()).unwrap();
        assert!(report.converged);
        // the weights are far from zero: the test is not the circumcentric one again
        let h2 = mean_edge(&grid).powi(2);
        assert!(report.weights.iter().any(|w| w.abs() > 1e-2 * h2));
        let calc = Calculus::<_, Dim2>::with_dual(&grid, report.dual()).unwrap();
        let defect = linear_precision_defect(&calc);
        assert!(defect < 1e-10, "shear {shear}: relative |L x| {defect:e}");
    }
}

#[test]
fn where_a_positive_power_dual_exists_it_is_found() {
    // a jittered planar grid: hundreds of negative cotangent weights, all removable
    let grid = sheared_grid(40, 0.0, 0.3, 9);
    assert!(min_signed_area(&grid) > 0.0);
    let r = optimise_weights(&grid, &HotOptions::default()).unwrap();
    println!(
        "jittered grid, {} triangles: negative ⋆₁ {} → {}, min {:.3} → {:.3}, {} steps",
        grid.num_cells(2),
        r.negative_before,
        r.negative_after,
        r.min_star1[0],
        r.min_star1[1],
        r.iterations
    );
    assert!(r.negative_before > 500, "{}", r.negative_before);
    assert!(r.converged && !r.circumcircle_bound);
    assert_eq!(r.negative_after, 0);
    // the margin is met up to the duality gap
    assert!(
        r.min_star1[1] > 0.99 * HotOptions::default().margin,
        "{}",
        r.min_star1[1]
    );
    // and the dual structure gives exactly these stars
    let calc = Calculus::<_, Dim2>::with_dual(&grid, Hot::default()).unwrap();
    let star1 = calc.star::<D1>().unwrap();
    let want = star1_affine(&grid).unwrap().evaluate(&r.weights).unwrap();
    for (a, b) in star1.matrix().diagonal().unwrap().iter().zip(&want) {
        assert!((a - b).abs() < 1e-9 * b.abs().max(1.0));
    }
}

#[test]
fn on_delaunay_meshes_no_negative_entry_appears() {
    // the equilateral-ish lattice (shear 0.5 of the grid: the short diagonal) and a sphere
    let lattice = sheared_grid(12, -0.5, 0.05, 4);
    let sphere = generators::icosphere(3).unwrap();
    for (name, g) in [
        ("lattice", &lattice as &dyn Geometry),
        ("icosphere", &sphere as &dyn Geometry),
    ] {
        let r = optimise_weights(g, &HotOptions::default()).unwrap();
        assert_eq!(r.negative_before, 0, "{name}: the input is Delaunay");
        assert!(r.converged);
        assert_eq!(r.negative_after, 0, "{name}");
        assert!(r.min_star1[1] > 0.0);
    }
}

/// −Δ_S u = f on the torus(R, r): u = sin v + cos 2u, Δ sin v = −sin v / r² − sin v cos v /
/// (r ρ), Δ cos 2u = −4 cos 2u / ρ², ρ = R + r cos v. Returns the relative mass-weighted L²
/// error of the discrete solution (lumped barycentric mass for both the load and the error),
/// or the error of the solve.
fn torus_poisson_error(
    mesh: &Embedded<SurfaceMesh>,
    dual: impl DualStructure + 'static,
) -> Result<f64, DecError> {
    let calc = Calculus::<_, Dim2>::with_dual(mesh, dual)?;
    let l = calc.laplacian()?.to_faer()?;
    let bary = Calculus::<_, Dim2>::with_dual(mesh, Barycentric)?;
    let m = bary.mass()?.matrix().diagonal().unwrap().to_vec();
    let (mut exact, mut f) = (Vec::new(), Vec::new());
    for p in mesh.positions() {
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let (u, v) = (p[1].atan2(p[0]), p[2].atan2(rho - R));
        exact.push(v.sin() + (2.0 * u).cos());
        f.push(
            v.sin() / (RT * RT)
                + v.sin() * v.cos() / (RT * rho)
                + 4.0 * (2.0 * u).cos() / (rho * rho),
        );
    }
    let b: Vec<f64> = f.iter().zip(&m).map(|(a, b)| a * b).collect();
    let x = PoissonSolver::new(&l, &m)?.solve(&b)?;
    let total: f64 = m.iter().sum();
    let mean: f64 = exact.iter().zip(&m).map(|(a, b)| a * b).sum::<f64>() / total;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..x.len() {
        num += m[i] * (x[i] - (exact[i] - mean)).powi(2);
        den += m[i] * (exact[i] - mean).powi(2);
    }
    Ok((num / den).sqrt())
}

#[test]
fn on_an_irregular_torus_far_fewer_negative_entries() {
    // 10,000 triangles, every vertex on the smooth torus, the (u, v) samples jittered by 30 %
    let torus = irregular_torus(100, 50, 0.3, 7);
    assert_eq!(torus.num_cells(2), 10_000);
    let opts = HotOptions::default();
    let start = std::time::Instant::now();
    let r = optimise_weights(&torus, &opts).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let before = torus_poisson_error(&torus, Circumcentric).unwrap();
    let after = torus_poisson_error(&torus, r.dual()).unwrap();
    println!(
        "irregular torus: negative ⋆₁ {} → {}, min ⋆₁ {:.3} → {:.3}, ⋆₂ energy {:.4} → {:.4}, \
         {} Newton steps ({}converged, circumcircle bound {}) in {seconds:.2} s; \
         Poisson relative L² error {before:.3e} → {after:.3e}",
        r.negative_before,
        r.negative_after,
        r.min_star1[0],
        r.min_star1[1],
        r.star2_energy[0],
        r.star2_energy[1],
        r.iterations,
        if r.converged { "" } else { "not " },
        r.circumcircle_bound
    );
    assert!(r.converged);
    assert!(
        (2400..2700).contains(&r.negative_before),
        "{}",
        r.negative_before
    );
    // measured 2532 → 859
    assert!(
        2 * r.negative_after < r.negative_before,
        "{} → {}",
        r.negative_before,
        r.negative_after
    );
    assert!(r.min_star1[1] > r.min_star1[0]);
    // positivity is infeasible here, so the bound was used: every weighted circumcentre within
    // κ R of the circumcentre (placed independently), hence L is semidefinite and the Poisson
    // solve above factorised L + εM
    assert!(r.circumcircle_bound);
    assert!(within_circumcircles(
        &torus,
        &r.weights,
        opts.circumcircle * (1.0 + 1e-9)
    ));
    // the cotangent Laplacian is the P1 finite-element one, second-order accurate on any
    // mesh: the power dual trades accuracy for positivity here (measured 1.3e-3 → 6.1e-3)
    assert!(before < 2e-3 && after < 1e-2, "{before} → {after}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let tets = generators::cube_tetrahedra(2, 1.0).unwrap();
    assert!(matches!(
        optimise_weights(&tets, &HotOptions::default()),
        Err(DecError::Unsupported { .. })
    ));
    let sphere = generators::icosphere(1).unwrap();
    let mut o = HotOptions::default();
    o.circumcircle = 1.5;
    assert!(matches!(
        optimise_weights(&sphere, &o),
        Err(DecError::InvalidParameter {
            name: "circumcircle",
            ..
        })
    ));
    let mut o = HotOptions::default();
    o.penalty = f64::NAN;
    assert!(matches!(
        optimise_weights(&sphere, &o),
        Err(DecError::InvalidParameter {
            name: "penalty",
            ..
        })
    ));
    assert!(matches!(
        objective(&sphere, &[0.0; 3], &HotOptions::default()),
        Err(DecError::LengthMismatch { .. })
    ));
    // a precomputed dual on another mesh is refused, naming the count
    let r = optimise_weights(&sphere, &HotOptions::default()).unwrap();
    let other = generators::icosphere(2).unwrap();
    assert!(matches!(
        Calculus::<_, Dim2>::with_dual(&other, r.dual())
            .unwrap()
            .star::<D1>(),
        Err(DecError::LengthMismatch { .. })
    ));
}

#[test]
fn round_off_zeros_are_not_negative() {
    // the polar disk's ring quadrilaterals are cocircular: cot α + cot β = 0 up to round-off
    let disk = generators::disk(8, 24).unwrap();
    let s = star1_affine(&disk).unwrap();
    let tiny = s.base().iter().filter(|&&x| x < 0.0).count();
    assert!(tiny > 50, "{tiny}");
    assert!(s.base().iter().all(|&x| x > negative_floor(s.base())));
    let r = optimise_weights(&disk, &HotOptions::default()).unwrap();
    assert_eq!((r.negative_before, r.negative_after), (0, 0));
    assert!(!r.circumcircle_bound);
}
