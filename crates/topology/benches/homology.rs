//! Betti numbers and torsion over Z, through the reduction by coreductions and collapses
//! (issue 18 targets, one core: 1M-triangle torus ≤ 0.17 s, Kuhn cube of 105k tetrahedra
//! ≤ 0.1 s, 128³ voxel solid with tunnels, ≈ 17M cells, ≤ 1.5 s), with the unreduced Smith
//! normal form as the baseline (`unreduced`, the issue 5 figures), and the generator chains
//! in every degree through the reduction.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stokes_complex::{BinaryVolume, CellComplex, generators};

/// A 128³ block of voxels drilled through along z by three square tunnels of side 8:
/// H = (Z, Z³, 0, 0).
fn tunnelled_block() -> BinaryVolume {
    let n = 128;
    BinaryVolume::from_fn([n; 3], |x, y, _| {
        !(0..3).any(|t| {
            let cx = 20 + 36 * t;
            (cx..cx + 8).contains(&x) && (60..68).contains(&y)
        })
    })
    .expect("voxels")
}

fn bench(c: &mut Criterion) {
    let torus = generators::torus(1.0, 0.3, 1000, 500).expect("torus");
    let cube = generators::cube_tetrahedra(26, 1.0).expect("cube"); // 6·26³ = 105,456 tets
    let solid = tunnelled_block().to_cubical(1.0).expect("cubical");
    for (name, x) in [
        ("torus", &torus as &dyn CellComplex),
        ("cube", &cube),
        ("solid", &solid),
    ] {
        let s = stokes_topology::reduction_summary(x).expect("summary");
        let h = stokes_topology::homology(x).expect("homology");
        println!(
            "{name}: cells {:?} ({} in all), left for the Smith form {:?}, {} coreductions, \
             {} collapses, {} critical vertices; betti {:?}",
            s.cells,
            s.cells.iter().sum::<usize>(),
            s.remaining,
            s.coreductions,
            s.collapses,
            s.critical_vertices,
            h.betti
        );
    }
    let mut g = c.benchmark_group("homology");
    g.sample_size(10);
    g.bench_function("torus, 1M triangles", |b| {
        b.iter(|| stokes_topology::homology(black_box(&torus)).expect("homology"))
    });
    g.bench_function("cube, 105k tetrahedra", |b| {
        b.iter(|| stokes_topology::homology(black_box(&cube)).expect("homology"))
    });
    g.bench_function("voxel solid 128³ with 3 tunnels, 17M cells", |b| {
        b.iter(|| stokes_topology::homology(black_box(&solid)).expect("homology"))
    });
    g.bench_function("generators in every degree, torus 1M triangles", |b| {
        b.iter(|| stokes_topology::homology_generators_all(black_box(&torus)).expect("gens"))
    });
    g.bench_function("unreduced, torus 1M triangles", |b| {
        b.iter(|| stokes_topology::homology_unreduced(black_box(&torus)).expect("homology"))
    });
    g.bench_function("unreduced, cube, 105k tetrahedra", |b| {
        b.iter(|| stokes_topology::homology_unreduced(black_box(&cube)).expect("homology"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
