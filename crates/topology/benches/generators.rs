//! Homology generators on a 1M-triangle torus (issue 5 target: generators well under 1 s,
//! generators + harmonic basis under 2 s, one core): the breadth-first tree-cotree, its
//! loops, the Erickson–Whittlesey shortest basis, π₁ loops at a vertex, intersection numbers,
//! the cut graph and cut mesh; and the O(n² log n) optimal basis on a 4k-triangle torus.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stokes_complex::{EdgeLengths, generators};

fn bench(c: &mut Criterion) {
    let torus = generators::torus(1.0, 0.3, 1000, 500).expect("torus"); // 1,000,000 triangles
    let len = EdgeLengths::from_embedding(&torus).expect("lengths");
    let mut g = c.benchmark_group("generators");
    g.sample_size(10);
    g.bench_function("tree-cotree, torus 1M triangles", |b| {
        b.iter(|| stokes_topology::tree_cotree(black_box(&torus)).expect("tree-cotree"))
    });
    g.bench_function("homology generators, torus 1M triangles", |b| {
        b.iter(|| stokes_topology::homology_generators(black_box(&torus)).expect("generators"))
    });
    g.bench_function("shortest homology basis, torus 1M triangles", |b| {
        b.iter(|| {
            stokes_topology::shortest_homology_basis(black_box(&torus), len.as_slice())
                .expect("shortest")
        })
    });
    g.bench_function("fundamental group at a vertex, torus 1M triangles", |b| {
        b.iter(|| {
            stokes_topology::fundamental_group_generators(black_box(&torus), 123_456).expect("pi1")
        })
    });
    let loops = stokes_topology::homology_generators(&torus).expect("generators");
    g.bench_function("intersection matrix, torus 1M triangles", |b| {
        b.iter(|| stokes_topology::intersection_matrix(black_box(&torus), &loops).expect("I"))
    });
    g.bench_function("cut graph, torus 1M triangles", |b| {
        b.iter(|| stokes_topology::cut_graph(black_box(&torus)).expect("cut"))
    });
    let cut = stokes_topology::cut_graph(&torus).expect("cut");
    g.bench_function("cut mesh, torus 1M triangles", |b| {
        b.iter(|| stokes_topology::cut_mesh(black_box(&torus), &cut).expect("cut mesh"))
    });
    let small = generators::torus(1.0, 0.3, 50, 40).expect("torus"); // 2,000 vertices
    let small_len = EdgeLengths::from_embedding(&small).expect("lengths");
    g.bench_function("optimal homology basis, torus 4k triangles", |b| {
        b.iter(|| {
            stokes_topology::optimal_homology_basis(black_box(&small), small_len.as_slice())
                .expect("optimal")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
