//! Ambrosio–Tortorelli restoration of a 512 × 512 image, grey and colour, with the full
//! default schedule (ε = 2, 1, 0.5, 0.25, at most 10 alternations each, λ = 0.01,
//! α = 0.1): issue 8's targets are under 5 s on one core, colour under 1.5× grey. The input
//! is the synthetic scene of `synthetic::shapes` with Gaussian noise σ = 0.1.
//!
//! `cargo bench -p stokes-phasefield --bench at` (set `AT_BENCH_SOLVERS=1` to also time the
//! direct and the Cholesky-preconditioned strategies, which take tens of seconds each).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::{SolverStrategy, synthetic};

fn restore(c: &mut Criterion) {
    let n = 512;
    let mut g = c.benchmark_group("at_512");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(60));
    for (name, channels) in [("grey", 1), ("colour", 3)] {
        let clean = synthetic::shapes(n, n, channels);
        let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 2024), 8).unwrap();
        let options = RestoreOptions::default();
        // one run outside the timing, to report the quality and the counters
        let r = images::restore(&noisy, None, &options, |_| {}).unwrap();
        let p0 = images::psnr(&noisy, &clean).unwrap();
        let p1 = images::psnr(&images::quantize(&r.u, 8).unwrap(), &clean).unwrap();
        eprintln!(
            "{name}: PSNR {p0:.2} → {p1:.2} dB, {} alternations, CG iterations u {} v {}",
            r.report.iterations, r.report.u_stats.cg_iterations, r.report.v_stats.cg_iterations
        );
        g.bench_function(name, |b| {
            b.iter(|| images::restore(black_box(&noisy), None, &options, |_| {}).unwrap())
        });
    }
    if std::env::var_os("AT_BENCH_SOLVERS").is_some() {
        let clean = synthetic::shapes(n, n, 1);
        let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 2024), 8).unwrap();
        for (name, solver) in [
            ("grey_direct", SolverStrategy::Direct),
            (
                "grey_cholesky_pcg",
                SolverStrategy::Pcg {
                    rtol: 1e-6,
                    refactor_after: 12,
                    max_iterations: 40,
                },
            ),
        ] {
            let options = RestoreOptions {
                solver,
                ..RestoreOptions::default()
            };
            g.bench_function(name, |b| {
                b.iter(|| images::restore(black_box(&noisy), None, &options, |_| {}).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, restore);
criterion_main!(benches);
