//! Ambrosio–Tortorelli on images: what issue 8 asks of the model, measured.

use stokes_complex::{CellComplex, Image, generators};
use stokes_dec::{Calculus, Dim2};
use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::{
    Alpha, AtModel, PhaseFieldError, Preconditioner, Schedule, SolverStrategy, Step, Variant,
    synthetic,
};

/// The scene of `synthetic::shapes` with Gaussian noise σ = 0.1 (fixed seed), 8-bit.
fn noisy_scene(n: usize, channels: usize, seed: u64) -> (Image, Image) {
    let clean = synthetic::shapes(n, n, channels);
    let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, seed), 8).unwrap();
    (clean, noisy)
}

fn psnr8(u: &Image, reference: &Image) -> f64 {
    images::psnr(&images::quantize(u, 8).unwrap(), reference).unwrap()
}

#[test]
fn denoising_gains_17_db_and_v_marks_the_true_edges() {
    let n = 96;
    let (clean, noisy) = noisy_scene(n, 1, 11);
    let r = images::restore(&noisy, None, &RestoreOptions::default(), |_| {}).unwrap();
    let before = images::psnr(&noisy, &clean).unwrap();
    let after = psnr8(&r.u, &clean);
    assert!(
        (19.0..21.5).contains(&before),
        "σ = 0.1 noise is about 20 dB: {before}"
    );
    // measured 20.20 → 37.66 dB (+17.46)
    eprintln!("96² grey, seed 11: PSNR {before:.2} → {after:.2}");
    assert!(after >= before + 17.0, "PSNR {before:.2} → {after:.2}");

    let labels = synthetic::scene_labels(n, n);
    let edges = synthetic::edge_pixels(&labels, n, n);
    let dist = synthetic::distance_to(&edges, n, n);
    let (mut low, mut n_edge, mut high, mut n_flat) = (0, 0, 0, 0);
    for p in 0..n * n {
        if edges[p] {
            n_edge += 1;
            low += usize::from(r.pixel_v[p] < 0.5);
        }
        if dist[p] >= 2 {
            n_flat += 1;
            high += usize::from(r.pixel_v[p] > 0.5);
        }
    }
    assert!(n_edge > 300 && n_flat > 5000);
    let (low, high) = (low as f64 / n_edge as f64, high as f64 / n_flat as f64);
    eprintln!("v < 0.5 on {low:.4} of the edge pixels, > 0.5 on {high:.4} of the flat ones");
    // measured 0.9989 and 1.0000
    assert!(low >= 0.995, "v < 0.5 on only {low:.4} of the edge pixels");
    assert!(
        high >= 0.999,
        "v > 0.5 on only {high:.4} of the flat pixels"
    );
    // the image border is no discontinuity (natural boundary condition)
    let border: Vec<usize> = (0..n * n)
        .filter(|&p| {
            let (x, y) = (p % n, p / n);
            (x == 0 || y == 0 || x == n - 1 || y == n - 1) && dist[p] >= 2
        })
        .collect();
    assert!(border.len() > 300);
    assert!(
        border.iter().all(|&p| r.pixel_v[p] > 0.8),
        "v dips along the border"
    );
    // the discontinuity map is an image of the same size
    let e = r.edge_image();
    assert_eq!((e.width(), e.height(), e.channels()), (n, n, 1));
}

#[test]
fn energy_never_increases_at_fixed_epsilon_and_lambda() {
    let (_, noisy) = noisy_scene(48, 1, 3);
    let strategies = [
        SolverStrategy::default(),
        SolverStrategy::Direct,
        SolverStrategy::Pcg {
            rtol: 1e-9,
            refactor_after: 4,
            max_iterations: 30,
        },
        SolverStrategy::Cg {
            rtol: 1e-6,
            max_iterations: 5000,
            preconditioner: Preconditioner::Jacobi,
        },
    ];
    for variant in [Variant::U2V0, Variant::U0V1] {
        for solver in strategies {
            let options = RestoreOptions {
                variant,
                solver,
                schedule: Schedule {
                    lambdas: vec![0.02, 0.01],
                    ..Schedule::default()
                },
                ..RestoreOptions::default()
            };
            let r = images::restore(&noisy, None, &options, |_| {}).unwrap();
            let recs = &r.report.records;
            // a Start record, then a U and a V record per alternation, for every stage
            assert_eq!(recs.len(), r.report.stages.len() + 2 * r.report.iterations);
            assert_eq!(r.report.stages.len(), 8);
            let mut steps = 0;
            for w in recs.windows(2) {
                let (a, b) = (&w[0], &w[1]);
                if b.step == Step::Start {
                    continue;
                }
                assert_eq!((a.epsilon, a.lambda), (b.epsilon, b.lambda));
                let (ea, eb) = (a.energy.total(), b.energy.total());
                assert!(
                    eb <= ea * (1.0 + 1e-10),
                    "{variant} {solver:?}: energy rose from {ea} to {eb} at ε = {}, step {:?}",
                    b.epsilon,
                    b.step
                );
                steps += 1;
            }
            assert!(steps >= 16);
            // the first record is the initial state u = g, v = 1: no fidelity, v-gradient or
            // v-potential energy, only the cross term of the noisy data
            let e = recs[0].energy;
            assert_eq!(recs[0].step, Step::Start);
            assert_eq!((e.fidelity, e.v_gradient, e.v_potential), (0.0, 0.0, 0.0));
            assert!(e.smoothness > 0.0);
            // the v step reports its change
            for rec in recs {
                assert_eq!(rec.max_dv.is_some(), rec.step == Step::V);
            }
        }
    }
}

#[test]
fn colour_equals_grey_when_the_channels_are_equal() {
    // With n equal channels the functional is n·(grey fidelity + grey cross term) + λ(v
    // terms): colour at λ is grey at λ/n.
    let (_, grey) = noisy_scene(48, 1, 5);
    let rgb =
        Image::from_channels(48, 48, &[grey.channel(0), grey.channel(0), grey.channel(0)]).unwrap();
    for variant in [Variant::U2V0, Variant::U0V1] {
        let colour_opts = RestoreOptions {
            variant,
            schedule: Schedule {
                lambdas: vec![0.03],
                ..Schedule::default()
            },
            ..RestoreOptions::default()
        };
        let grey_opts = RestoreOptions {
            variant,
            schedule: Schedule {
                lambdas: vec![0.01],
                ..Schedule::default()
            },
            ..RestoreOptions::default()
        };
        let c = images::restore(&rgb, None, &colour_opts, |_| {}).unwrap();
        let g = images::restore(&grey, None, &grey_opts, |_| {}).unwrap();
        assert_eq!(c.u.channels(), 3);
        let dv =
            c.v.iter()
                .zip(&g.v)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
        assert!(dv < 1e-5, "{variant}: v differs by {dv:e}");
        for ch in 0..3 {
            let du =
                c.u.channel(ch)
                    .iter()
                    .zip(g.u.data())
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
            assert!(du < 1e-5, "{variant}: channel {ch} differs by {du:e}");
        }
        assert_eq!(c.report.iterations, g.report.iterations);
    }
}

#[test]
fn both_layouts_improve_psnr() {
    let (clean, noisy) = noisy_scene(64, 1, 9);
    let before = images::psnr(&noisy, &clean).unwrap();
    // measured: 20.27 → 36.05 dB (u2v0), 34.23 dB (u0v1)
    for (variant, gain) in [(Variant::U2V0, 15.5), (Variant::U0V1, 13.5)] {
        let options = RestoreOptions {
            variant,
            ..RestoreOptions::default()
        };
        let r = images::restore(&noisy, None, &options, |_| {}).unwrap();
        let after = psnr8(&r.u, &clean);
        eprintln!("64² grey, seed 9, {variant}: PSNR {before:.2} → {after:.2}");
        assert!(
            after >= before + gain,
            "{variant}: {before:.2} → {after:.2}"
        );
    }
}

#[test]
fn inpainting_restores_a_masked_stripe() {
    // three vertical bands and a disk, a horizontal stripe of 8 rows unknown
    let n = 64;
    let level = |x: usize, y: usize| {
        let (dx, dy) = (x as f64 - 40.0, y as f64 - 14.0);
        if dx * dx + dy * dy < 64.0 {
            0.5
        } else if x < 20 {
            0.2
        } else if x < 44 {
            0.8
        } else {
            0.4
        }
    };
    let clean: Vec<f64> = (0..n * n).map(|p| level(p % n, p / n)).collect();
    let image = Image::new(n, n, 1, clean.clone()).unwrap();
    let masked = |p: usize| (28..36).contains(&(p / n));
    let mask = Image::new(
        n,
        n,
        1,
        (0..n * n)
            .map(|p| if masked(p) { 0.0 } else { 1.0 })
            .collect(),
    )
    .unwrap();
    let options = RestoreOptions {
        schedule: Schedule {
            epsilons: vec![4.0, 2.0, 1.0, 0.5, 0.25],
            ..Schedule::default()
        },
        ..RestoreOptions::default()
    };
    let r = images::restore(&image, Some(&mask), &options, |_| {}).unwrap();
    let (mut err, mut count) = (0.0, 0);
    for p in (0..n * n).filter(|&p| masked(p)) {
        err += (r.u.data()[p] - clean[p]).abs();
        count += 1;
    }
    let mae = err / count as f64;
    eprintln!("inpainting: mean absolute error {mae:.4} in the stripe");
    // measured 0.0058 in the stripe and 0.0059 outside
    assert!(mae < 0.008, "mean absolute error {mae} in the stripe");
    // known pixels stay close to the data
    let outside = (0..n * n)
        .filter(|&p| !masked(p))
        .map(|p| (r.u.data()[p] - clean[p]).abs())
        .sum::<f64>()
        / (n * n - count) as f64;
    eprintln!("inpainting: mean absolute error {outside:.4} outside");
    assert!(outside < 0.008, "{outside}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let (_, noisy) = noisy_scene(16, 1, 1);
    let small = Image::new(15, 16, 1, vec![1.0; 15 * 16]).unwrap();
    assert!(matches!(
        images::restore(&noisy, Some(&small), &RestoreOptions::default(), |_| {}),
        Err(PhaseFieldError::SizeMismatch {
            what: "mask",
            got_width: 15,
            ..
        })
    ));
    for (alpha, lambda, eps) in [(0.0, 0.01, 1.0), (0.1, -1.0, 1.0), (0.1, 0.01, 0.0)] {
        let options = RestoreOptions {
            alpha,
            schedule: Schedule {
                lambdas: vec![lambda],
                epsilons: vec![eps],
                ..Schedule::default()
            },
            ..RestoreOptions::default()
        };
        assert!(matches!(
            images::restore(&noisy, None, &options, |_| {}),
            Err(PhaseFieldError::NonPositive { .. })
        ));
    }
    let no_iter = RestoreOptions {
        schedule: Schedule {
            max_iter: 0,
            ..Schedule::default()
        },
        ..RestoreOptions::default()
    };
    assert!(matches!(
        images::restore(&noisy, None, &no_iter, |_| {}),
        Err(PhaseFieldError::InvalidParameter { .. })
    ));
    // PSNR against a reference of another size
    assert!(images::psnr(&noisy, &small).is_err());
    // the model itself
    let grid = noisy.grid(1.0).unwrap();
    let calc = Calculus::<_, Dim2>::new(&grid).unwrap();
    assert!(matches!(
        AtModel::new(&calc, Variant::U2V0, &[vec![0.0; 255]], Alpha::Uniform(1.0)),
        Err(PhaseFieldError::LengthMismatch { .. })
    ));
    assert!(matches!(
        AtModel::new(&calc, Variant::U2V0, &[], Alpha::Uniform(1.0)),
        Err(PhaseFieldError::InvalidParameter { .. })
    ));
    assert!(matches!(
        AtModel::new(
            &calc,
            Variant::U2V0,
            &[vec![0.0; 256]],
            Alpha::PerCell(vec![0.0; 256])
        ),
        Err(PhaseFieldError::InvalidParameter { name: "alpha", .. })
    ));
    let mut at =
        AtModel::new(&calc, Variant::U2V0, &[vec![0.5; 256]], Alpha::Uniform(1.0)).unwrap();
    assert!(matches!(
        at.solve_v(0.5, 0.0),
        Err(PhaseFieldError::NonPositive { name: "lambda", .. })
    ));
    assert!(at.set_v(vec![1.0; 3]).is_err());
}

#[test]
fn the_same_model_runs_on_a_triangle_mesh() {
    // u2v0 on the circumcentric calculus of a sphere: a face function that jumps at the
    // equator, as the primal 2-form of its integrals (value × face area = value / ⋆₂)
    let sphere = generators::icosphere(3).unwrap();
    let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
    let nf = sphere.num_cells(2);
    let star2 = calc.star::<stokes_dec::D2>().unwrap();
    let star2 = star2.matrix().diagonal().unwrap().to_vec();
    let centre_z = |f: usize| {
        let vs = sphere.cell_vertices(2, f);
        vs.iter()
            .map(|&v| sphere.positions()[v as usize][2])
            .sum::<f64>()
            / 3.0
    };
    let g: Vec<f64> = (0..nf)
        .map(|f| {
            if centre_z(f) > 0.0 {
                1.0 / star2[f]
            } else {
                0.0
            }
        })
        .collect();
    let mut at = AtModel::new(&calc, Variant::U2V0, &[g], Alpha::Uniform(1.0)).unwrap();
    let schedule = Schedule {
        epsilons: vec![0.2, 0.1, 0.05],
        lambdas: vec![0.01],
        ..Schedule::default()
    };
    let report = at.solve(&schedule, |_| {}).unwrap();
    assert!(report.iterations >= 3);
    let z = |v: usize| sphere.positions()[v][2];
    let v = at.v();
    let near: Vec<f64> = (0..v.len())
        .filter(|&i| z(i).abs() < 0.08)
        .map(|i| v[i])
        .collect();
    let far: Vec<f64> = (0..v.len())
        .filter(|&i| z(i).abs() > 0.5)
        .map(|i| v[i])
        .collect();
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    assert!(!near.is_empty() && !far.is_empty());
    assert!(
        mean(&near) < 0.5 && mean(&far) > 0.9,
        "{} {}",
        mean(&near),
        mean(&far)
    );
    // v on the arbitrarily oriented edges of a mesh: the star-variance regularity (issue 17)
    let face_data = vec![vec![0.0; sphere.num_cells(0)]];
    assert!(AtModel::new(&calc, Variant::U0V1, &face_data, Alpha::Uniform(1.0)).is_ok());
}

/// The README's example: the 96² grey scene, σ = 0.1, seed 7, restored with the defaults
/// gives "37.4 dB (input 20.3)".
#[test]
fn the_readme_example_restores_to_37_db() {
    let (clean, noisy) = noisy_scene(96, 1, 7);
    let r = images::restore(&noisy, None, &RestoreOptions::default(), |_| {}).unwrap();
    let (before, after) = (images::psnr(&noisy, &clean).unwrap(), psnr8(&r.u, &clean));
    eprintln!("README example: PSNR {before:.2} → {after:.2}");
    assert!((before - 20.3).abs() < 0.05, "input {before}");
    assert!(after >= 37.0, "{before:.2} → {after:.2}");
}
