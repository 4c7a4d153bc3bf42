//! Ambrosio–Tortorelli restoration of a 512 × 512 image, grey and colour, with the full
//! default schedule (ε = 2, 1, 0.5, 0.25, at most 10 alternations each, λ = 0.01,
//! α = 0.1): issue 8's targets are under 5 s on one core, colour under 1.5× grey. The input
//! is the synthetic scene of `synthetic::shapes` with Gaussian noise σ = 0.1.
//!
//! `cargo bench -p stokes-phasefield --bench at`. Set `AT_BENCH_SOLVERS=1` to also time, on
//! the grey image, the other strategies of the solver table of docs/phasefield.md — `Direct`
//! (`at_512/grey_direct`), CG preconditioned by the last Cholesky factor
//! (`at_512/grey_cholesky_pcg`), CG with Jacobi (`at_512/grey_cg_jacobi`) — and the u0v1
//! layout with the default solver (`at_512/grey_u0v1`); they take from 5 to 40 s a run.
//!
//! Before each timing one untimed run prints the PSNR before and after, the alternations, the
//! CG iterations and Cholesky factorisations of the u- and v-systems and the time of each:
//! the quality and counter figures of the table.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_complex::Image;
use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::{Preconditioner, SolverStrategy, Variant, synthetic};

/// Restores `noisy` once and prints what the run did.
fn report(name: &str, noisy: &Image, clean: &Image, options: &RestoreOptions) {
    let r = images::restore(noisy, None, options, |_| {}).unwrap();
    let p0 = images::psnr(noisy, clean).unwrap();
    let p1 = images::psnr(&images::quantize(&r.u, 8).unwrap(), clean).unwrap();
    let (u, v) = (&r.report.u_stats, &r.report.v_stats);
    let iterations = u.cg_iterations + v.cg_iterations;
    let factorizations = u.factorizations + v.factorizations;
    let per = |seconds: f64, count: usize| {
        if count == 0 {
            "—".to_string()
        } else {
            format!("{:.2} ms", 1e3 * seconds / count as f64)
        }
    };
    eprintln!(
        "{name}: PSNR {p0:.2} → {p1:.2} dB, {} alternations, CG iterations u {} v {} ({} each), \
         Cholesky factorisations u {} v {} ({} each), {:.2} s factorising (complete or \
         incomplete), {:.2} s total (untimed run)",
        r.report.iterations,
        u.cg_iterations,
        v.cg_iterations,
        per(u.solve_seconds + v.solve_seconds, iterations),
        u.factorizations,
        v.factorizations,
        per(u.factor_seconds + v.factor_seconds, factorizations),
        u.factor_seconds + v.factor_seconds,
        r.report.seconds
    );
}

fn restore(c: &mut Criterion) {
    let n = 512;
    let mut g = c.benchmark_group("at_512");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(60));
    for (name, channels) in [("grey", 1), ("colour", 3)] {
        let clean = synthetic::shapes(n, n, channels);
        let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 2024), 8).unwrap();
        let options = RestoreOptions::default();
        report(name, &noisy, &clean, &options);
        g.bench_function(name, |b| {
            b.iter(|| images::restore(black_box(&noisy), None, &options, |_| {}).unwrap())
        });
    }
    if std::env::var_os("AT_BENCH_SOLVERS").is_some() {
        let clean = synthetic::shapes(n, n, 1);
        let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 2024), 8).unwrap();
        let with_solver = |solver| RestoreOptions {
            solver,
            ..RestoreOptions::default()
        };
        for (name, options) in [
            ("grey_direct", with_solver(SolverStrategy::Direct)),
            (
                "grey_cholesky_pcg",
                with_solver(SolverStrategy::Pcg {
                    rtol: 1e-6,
                    refactor_after: 12,
                    max_iterations: 40,
                }),
            ),
            (
                "grey_cg_jacobi",
                with_solver(SolverStrategy::Cg {
                    rtol: 1e-6,
                    max_iterations: 5000,
                    preconditioner: Preconditioner::Jacobi,
                }),
            ),
            (
                "grey_u0v1",
                RestoreOptions {
                    variant: Variant::U0V1,
                    ..RestoreOptions::default()
                },
            ),
        ] {
            report(name, &noisy, &clean, &options);
            g.bench_function(name, |b| {
                b.iter(|| images::restore(black_box(&noisy), None, &options, |_| {}).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, restore);
criterion_main!(benches);
