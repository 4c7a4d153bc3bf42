//! Ambrosio–Tortorelli on every complex (issue 17): 2-D results unchanged by the
//! dimension-generic model, volumes, tetrahedral meshes, graphs, energy monotonicity.

use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::{Schedule, Variant, synthetic};

/// Today's figures (recorded on main before the model became dimension-generic): the
/// 64² RGB scene, σ = 0.1, seed 3, default parameters, 10 alternations per ε at most.
#[test]
fn two_dimensional_results_are_unchanged() {
    let clean = synthetic::shapes(64, 64, 3);
    let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 3), 8).unwrap();
    for variant in [Variant::U2V0, Variant::U0V1] {
        let options = RestoreOptions {
            variant,
            schedule: Schedule {
                max_iter: 10,
                ..Schedule::default()
            },
            ..RestoreOptions::default()
        };
        let r = images::restore(&noisy, None, &options, |_| {}).unwrap();
        let psnr = images::psnr(&images::quantize(&r.u, 8).unwrap(), &clean).unwrap();
        let e = r.report.final_energy().unwrap().total();
        let dv: Vec<f64> = r.report.stages.iter().map(|s| s.max_dv).collect();
        eprintln!(
            "{variant}: psnr {psnr:.10} energy {e:.12e} iterations {} dv {dv:?}",
            r.report.iterations
        );
        let (psnr0, e0, dv0) = match variant {
            Variant::U2V0 => (
                35.0530077945,
                1.583665747688e1,
                [
                    0.14566295131398604,
                    0.06429408624456084,
                    0.2112088231129035,
                    0.4156371258635111,
                ],
            ),
            _ => (
                37.3079033016,
                1.602456575736e1,
                [
                    0.20355008699534693,
                    0.12860526218683277,
                    0.3311832216724283,
                    0.0003095963486234865,
                ],
            ),
        };
        assert!(
            (psnr - psnr0).abs() < 1e-8,
            "{variant}: PSNR {psnr} vs {psnr0}"
        );
        assert!((e - e0).abs() < 1e-9 * e0, "{variant}: energy {e} vs {e0}");
        assert_eq!(r.report.iterations, 40);
        for (a, b) in dv.iter().zip(dv0) {
            assert!((a - b).abs() < 1e-9, "{variant}: max|Δv| {a} vs {b}");
        }
    }
}

use stokes_phasefield::graph::{self, GraphOptions, GraphProblem};

/// RMS error before and after, the fraction of jump edges with v < 0.5 and of the others
/// with v > 0.5.
fn graph_scores(p: &GraphProblem, options: &GraphOptions) -> (f64, f64, f64, f64) {
    let r = graph::restore_graph(
        &p.graph,
        None,
        std::slice::from_ref(&p.noisy),
        options,
        |_| {},
    )
    .unwrap();
    let (before, after) = (
        graph::rms(&p.noisy, &p.clean),
        graph::rms(&r.u[0], &p.clean),
    );
    let ne = p.graph.edges().len();
    let jumps: Vec<usize> = (0..ne).filter(|&e| p.crosses(e)).collect();
    let low = jumps.iter().filter(|&&e| r.v[e] < 0.5).count() as f64 / jumps.len() as f64;
    let others = ne - jumps.len();
    let high = (0..ne).filter(|&e| !p.crosses(e) && r.v[e] > 0.5).count() as f64 / others as f64;
    (before, after, low, high)
}

/// A 2,000-vertex path in five constant pieces of 400 (jumps 0.3, 0.2, 0.4, 0.3), σ = 0.1,
/// restored with the graph defaults (measured: RMS 6.5× lower for seed 1, 6.6× for seed 2;
/// every jump edge cut, every other edge kept).
#[test]
fn a_path_in_five_pieces_with_graph_defaults() {
    for seed in [1, 2] {
        let p = graph::path_in_pieces(5, 400, &[0.0, 0.3, 0.1, 0.5, 0.2], 0.1, seed).unwrap();
        let (before, after, low, high) = graph_scores(&p, &GraphOptions::default());
        eprintln!("path seed {seed}: RMS {before:.4} → {after:.4}, cut {low}, kept {high}");
        assert!(before >= 4.0 * after, "RMS {before} → {after}");
        assert!(low == 1.0 && high >= 0.95, "{low} {high}");
    }
}

/// Two 300-vertex random communities (about 6 edges per vertex, 40 crossing edges, randomly
/// oriented), signal 0 / 1, σ = 0.15, with the graph defaults (measured: RMS 14.9× and 28×
/// lower for seeds 11 and 12).
#[test]
fn two_communities_with_graph_defaults() {
    for seed in [11, 12] {
        let p = graph::two_communities(300, 6, 40, 0.15, seed).unwrap();
        let (before, after, low, high) = graph_scores(&p, &GraphOptions::default());
        eprintln!("communities seed {seed}: RMS {before:.4} → {after:.4}, cut {low}, kept {high}");
        assert!(before >= 4.0 * after, "RMS {before} → {after}");
        assert!(low == 1.0 && high >= 0.95, "{low} {high}");
    }
}

use stokes_complex::{CellComplex, CubicalComplex, generators};
use stokes_dec::{Calculus, Dim1, Dim3};
use stokes_phasefield::synthetic::Rng;
use stokes_phasefield::volumes;
use stokes_phasefield::{Alpha, AtModel, Report, Step, tets};

/// At fixed ε and λ no step raises the energy (each minimises a convex quadratic).
fn assert_monotone(report: &Report, what: &str) {
    for w in report.records.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if b.step == Step::Start {
            continue;
        }
        let (ea, eb) = (a.energy.total(), b.energy.total());
        assert!(
            eb <= ea * (1.0 + 1e-9) + 1e-12,
            "{what}: energy rose from {ea} to {eb} at ε {} iteration {} ({:?})",
            b.epsilon,
            b.iteration,
            b.step
        );
    }
}

#[test]
fn energy_never_increases_in_any_dimension() {
    // graphs: AT^{1,0} and AT^{0,1} (star variance: random orientations) on communities
    let comm = graph::two_communities(40, 6, 5, 0.15, 4).unwrap();
    let calc = Calculus::<_, Dim1>::new(&comm.graph).unwrap();
    let edge_data = vec![
        (0..comm.graph.num_cells(1))
            .map(|e| (e % 7) as f64 / 7.0)
            .collect(),
    ];
    for (variant, data) in [
        (Variant::U0V1, vec![comm.noisy.clone()]),
        (Variant::U2V0, edge_data),
    ] {
        let mut m = AtModel::new(&calc, variant, &data, Alpha::Uniform(0.05)).unwrap();
        let r = m.solve(&Schedule::default(), |_| {}).unwrap();
        assert_monotone(&r, &format!("graph {variant}"));
    }
    // volumes: AT^{3,0} and AT^{0,1} on a 6³ grid
    let grid = CubicalComplex::grid(&[6, 6, 6], 1.0).unwrap();
    let calc = Calculus::<_, Dim3>::new(&grid).unwrap();
    let mut rng = Rng::new(5);
    for variant in [Variant::U2V0, Variant::U0V1] {
        let n = grid.num_cells(variant.u_degree_in(3));
        let data = vec![(0..n).map(|_| rng.uniform()).collect()];
        let mut m = AtModel::new(&calc, variant, &data, Alpha::Uniform(0.1)).unwrap();
        let r = m.solve(&Schedule::default(), |_| {}).unwrap();
        assert_monotone(&r, &format!("voxels {variant}"));
    }
    // tetrahedra
    let cube = generators::cube_tetrahedra(2, 1.0).unwrap();
    let data = vec![(0..cube.num_cells(3)).map(|_| rng.uniform()).collect()];
    let r = tets::restore_tets(&cube, &data, &tets::TetOptions::default(), |_| {}).unwrap();
    assert_monotone(&r.report, "tetrahedra");
}

/// The star variance equals ⟨δ₁v, diag(c)δ₁v⟩₀ on a path oriented along itself: the same
/// run, once on the path and once with every other edge reversed (Hodge form refused,
/// star variance used), gives the same u and v.
#[test]
fn star_variance_is_the_hodge_term_on_an_oriented_path() {
    let p = graph::path_in_pieces(3, 30, &[0.0, 0.6, 0.2], 0.1, 8).unwrap();
    let flipped = stokes_complex::Graph::new(
        90,
        p.graph
            .edges()
            .iter()
            .enumerate()
            .map(|(e, &[a, b])| if e % 2 == 0 { [b, a] } else { [a, b] })
            .collect(),
    )
    .unwrap();
    let o = GraphOptions::default();
    let a =
        graph::restore_graph(&p.graph, None, std::slice::from_ref(&p.noisy), &o, |_| {}).unwrap();
    let b =
        graph::restore_graph(&flipped, None, std::slice::from_ref(&p.noisy), &o, |_| {}).unwrap();
    let du = a.u[0]
        .iter()
        .zip(&b.u[0])
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    let dv =
        a.v.iter()
            .zip(&b.v)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(du < 1e-4 && dv < 1e-4, "max |Δu| {du}, max |Δv| {dv}");
    let ea = a.report.final_energy().unwrap().total();
    let eb = b.report.final_energy().unwrap().total();
    assert!((ea - eb).abs() < 1e-6 * ea, "{ea} {eb}");
}

/// Two boxes of different intensity in a 48³ volume, σ = 0.1: the test (measured:
/// PSNR 20.74 → 39.29 dB; v < 0.5 on 99.9 % of the interface corners, > 0.5 on all far ones).
#[test]
fn two_boxes_in_a_volume() {
    let n = 48;
    let box_a = |x: usize, y: usize, z: usize| {
        (6..22).contains(&x) && (6..42).contains(&y) && (6..42).contains(&z)
    };
    let box_b = |x: usize, y: usize, z: usize| {
        (26..42).contains(&x) && (6..42).contains(&y) && (6..42).contains(&z)
    };
    let mut clean = Vec::with_capacity(n * n * n);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                clean.push(if box_a(x, y, z) {
                    0.4
                } else if box_b(x, y, z) {
                    0.8
                } else {
                    0.1
                });
            }
        }
    }
    let mut rng = Rng::new(48);
    let q = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() / 255.0;
    let noisy: Vec<f64> = clean.iter().map(|c| q(c + 0.1 * rng.normal())).collect();
    // the volume default λ (measured: the image default 0.01 gives 29.8 dB and v < 0.5 on
    // only 86 % of the interface corners, the box rims staying high)
    let mut o = RestoreOptions::default();
    o.schedule.lambdas = vec![volumes::VOLUME_LAMBDA];
    let r = volumes::restore_volume([n, n, n], &noisy, None, &o, |_| {}).unwrap();
    let u8: Vec<f64> = r.u.iter().map(|&x| q(x)).collect();
    let (before, after) = (
        volumes::psnr(&noisy, &clean).unwrap(),
        volumes::psnr(&u8, &clean).unwrap(),
    );
    eprintln!("48³ two boxes: PSNR {before:.2} → {after:.2}");
    assert!(after >= before + 8.0, "PSNR {before:.2} → {after:.2}");
    // distance from corner (i, j, k) to the surfaces of the boxes (analytic)
    let surface_distance = |p: [f64; 3], lo: [f64; 3], hi: [f64; 3]| {
        let inside = (0..3).all(|a| p[a] >= lo[a] && p[a] <= hi[a]);
        if inside {
            (0..3)
                .map(|a| (p[a] - lo[a]).min(hi[a] - p[a]))
                .fold(f64::INFINITY, f64::min)
        } else {
            (0..3)
                .map(|a| (lo[a] - p[a]).max(0.0).max(p[a] - hi[a]))
                .map(|d| d * d)
                .sum::<f64>()
                .sqrt()
        }
    };
    let m = n + 1;
    let (mut on, mut on_low, mut far, mut far_high) = (0, 0, 0, 0);
    for k in 0..m {
        for j in 0..m {
            for i in 0..m {
                let p = [i as f64, j as f64, k as f64];
                let d = surface_distance(p, [6.0, 6.0, 6.0], [22.0, 42.0, 42.0])
                    .min(surface_distance(p, [26.0, 6.0, 6.0], [42.0, 42.0, 42.0]));
                let v = r.v[i + m * (j + m * k)];
                if d == 0.0 {
                    on += 1;
                    on_low += usize::from(v < 0.5);
                } else if d > 3.0 {
                    far += 1;
                    far_high += usize::from(v > 0.5);
                }
            }
        }
    }
    let (low, high) = (on_low as f64 / on as f64, far_high as f64 / far as f64);
    eprintln!(
        "v < 0.5 on {low:.4} of {on} interface corners, > 0.5 on {high:.4} of {far} far ones"
    );
    assert!(low >= 0.90 && high >= 0.95, "{low} {high}");
    assert_monotone(&r.report, "48³ volume");
}

/// A tetrahedralised cube with a field constant on each half (x < ½, x > ½) plus noise.
#[test]
fn two_halves_of_a_tetrahedral_cube() {
    let cube = generators::cube_tetrahedra(8, 1.0).unwrap();
    let pos = cube.positions();
    let nt = cube.num_cells(3);
    let centroid_x = |t: usize| {
        cube.cell_vertices(3, t)
            .iter()
            .map(|&v| pos[v as usize][0])
            .sum::<f64>()
            / 4.0
    };
    let clean: Vec<f64> = (0..nt)
        .map(|t| if centroid_x(t) < 0.5 { 0.2 } else { 0.7 })
        .collect();
    let mut rng = Rng::new(17);
    let noisy: Vec<f64> = clean.iter().map(|c| c + 0.1 * rng.normal()).collect();
    let r = tets::restore_tets(
        &cube,
        std::slice::from_ref(&noisy),
        &tets::TetOptions::default(),
        |_| {},
    )
    .unwrap();
    let (before, after) = (graph::rms(&noisy, &clean), graph::rms(&r.u[0], &clean));
    eprintln!(
        "tetrahedra: RMS {before:.4} → {after:.4} ({:.1}×)",
        before / after
    );
    assert!(before >= 4.0 * after, "RMS {before} → {after}");
    // v low on the vertices of the interface plane x = ½, high away from it
    let (mut on, mut far) = (Vec::new(), Vec::new());
    for (p, x) in pos.iter().enumerate() {
        let d = (x[0] - 0.5).abs();
        if d < 1e-9 {
            on.push(r.v[p]);
        } else if d > 0.3 {
            far.push(r.v[p]);
        }
    }
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    eprintln!("v on the interface {:.3}, far {:.3}", mean(&on), mean(&far));
    assert!(on.iter().filter(|&&v| v < 0.5).count() as f64 >= 0.9 * on.len() as f64);
    assert!(far.iter().filter(|&&v| v > 0.5).count() as f64 >= 0.95 * far.len() as f64);
}
