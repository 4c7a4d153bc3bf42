//! Integer homology generators in every degree (`homology_generators_all`): a 100k-triangle
//! torus, a 100k-triangle Klein bottle (a torsion generator and its witness) and a
//! 6·12³ = 10,368-tetrahedron cube.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stokes_complex::generators;

fn bench(c: &mut Criterion) {
    let torus = generators::torus(1.0, 0.3, 316, 158).expect("torus"); // 99,856 triangles
    let cube = generators::cube_tetrahedra(12, 1.0).expect("cube");
    let klein = generators::klein_bottle(316, 158).expect("klein"); // 99,856 triangles
    let mut g = c.benchmark_group("chains");
    g.sample_size(10);
    g.bench_function("generators, torus 100k triangles", |b| {
        b.iter(|| stokes_topology::homology_generators_all(black_box(&torus)).expect("generators"))
    });
    g.bench_function("homology, torus 100k triangles", |b| {
        b.iter(|| stokes_topology::homology(black_box(&torus)).expect("homology"))
    });
    g.bench_function("generators, Klein bottle 100k triangles (torsion)", |b| {
        b.iter(|| stokes_topology::homology_generators_all(black_box(&klein)).expect("generators"))
    });
    g.bench_function("generators, cube 10k tetrahedra", |b| {
        b.iter(|| stokes_topology::homology_generators_all(black_box(&cube)).expect("generators"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
