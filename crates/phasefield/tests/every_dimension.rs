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
