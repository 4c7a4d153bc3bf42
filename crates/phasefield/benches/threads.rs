//! Ambrosio–Tortorelli restoration of the 512 × 512 grey image of the `at` bench (default
//! schedule and solver) at 1 and 2 threads, explicit rayon pools: `threads_at_512/1 threads`
//! and `threads_at_512/2 threads` (issue 18: the 2-thread run ≥ 1.4× faster). The CG's
//! products, vector updates and block-Jacobi IC(0) substitutions run one block per thread.
//!
//! `cargo bench -p stokes-phasefield --bench threads`; docs/performance.md ("Threads").

use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;
use stokes_phasefield::images::{self, RestoreOptions};
use stokes_phasefield::synthetic;

fn bench(c: &mut Criterion) {
    let n = 512;
    let clean = synthetic::shapes(n, n, 1);
    let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 2024), 8).expect("8 bits");
    let options = RestoreOptions::default();
    let mut g = c.benchmark_group("threads_at_512");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(40));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        g.bench_function(format!("{threads} threads"), |b| {
            b.iter(|| {
                pool.install(|| images::restore(&noisy, None, &options, |_| {}).expect("restore"))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
