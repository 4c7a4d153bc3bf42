//! Scaling of Ambrosio–Tortorelli restoration (issue #10): the grey synthetic scene of
//! `synthetic::shapes` with Gaussian noise σ = 0.1, restored with the default schedule
//! (ε = 2, 1, 0.5, 0.25, α = 0.1, λ = 0.01, CG with IC(0)) at 64², 128² and 256² pixels,
//! four times larger each. The benchmark id's value is the number of pixels;
//! `scripts/bench-scaling.sh` fits the exponent p of t ≈ c·nᵖ across the three sizes.

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::synthetic;

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    let options = RestoreOptions::default();
    for n in [64, 128, 256] {
        let clean = synthetic::shapes(n, n, 1);
        let noisy =
            images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 2024), 8).expect("quantize");
        g.bench_with_input(
            BenchmarkId::new("phasefield: AT restore, grey n×n", n * n),
            &noisy,
            |b, noisy| {
                b.iter(|| images::restore(black_box(noisy), None, &options, |_| {}).expect("AT"))
            },
        );
    }
    g.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
