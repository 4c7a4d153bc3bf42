//! Scaling of the topology kernels (issue #10) on UV tori of 16k, 64k and 256k triangles,
//! four times larger each: Betti numbers and torsion over Z (`homology`: sparse unit-pivot
//! elimination, then a dense Smith normal form of what remains) and the breadth-first
//! tree-cotree decomposition (`tree_cotree`). The benchmark id's value is the number of
//! triangles; `scripts/bench-scaling.sh` fits the exponent p of t ≈ c·nᵖ.

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_complex::generators;

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    // 2·nu·nv triangles: 16,384, 65,536, 262,144
    for (nu, nv) in [(128, 64), (256, 128), (512, 256)] {
        let torus = generators::torus(1.0, 0.3, nu, nv).expect("torus");
        let size = 2 * nu * nv;
        g.bench_function(BenchmarkId::new("topology: homology", size), |b| {
            b.iter(|| stokes_topology::homology(black_box(&torus)).expect("homology"))
        });
        g.bench_function(BenchmarkId::new("topology: tree_cotree", size), |b| {
            b.iter(|| stokes_topology::tree_cotree(black_box(&torus)).expect("tree-cotree"))
        });
    }
    g.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
