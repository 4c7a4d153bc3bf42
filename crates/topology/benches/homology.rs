//! Betti numbers and torsion by Smith normal form (issue 5 targets: under 2 s each for a
//! 1M-triangle surface and a 100k-tetrahedron mesh, one core).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stokes_complex::generators;

fn bench(c: &mut Criterion) {
    let torus = generators::torus(1.0, 0.3, 1000, 500).expect("torus");
    let cube = generators::cube_tetrahedra(26, 1.0).expect("cube"); // 6·26³ = 105,456 tets
    let mut g = c.benchmark_group("homology");
    g.sample_size(10);
    g.bench_function("torus, 1M triangles", |b| {
        b.iter(|| stokes_topology::homology(black_box(&torus)).expect("homology"))
    });
    g.bench_function("cube, 105k tetrahedra", |b| {
        b.iter(|| stokes_topology::homology(black_box(&cube)).expect("homology"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
