//! Scaling of the DEC kernels (issue #10) on UV tori of 16k, 64k and 256k triangles, four
//! times larger each: the cotangent Laplacian and masses (`cotan::assemble`), and the same
//! followed by a sparse Cholesky factor-and-solve of `L x = b` on the closed surface
//! (`PoissonSolver`: `L + εM` factorised with AMD ordering, constants as null space, one
//! solve with refinement). The benchmark id's value is the number of triangles;
//! `scripts/bench-scaling.sh` fits the exponent p of t ≈ c·nᵖ across the three sizes.

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use stokes_dec::cotan;
use stokes_dec::solve::PoissonSolver;

fn scaling(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10);
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    // 2·nu·nv triangles: 16,384, 65,536, 262,144
    for (nu, nv) in [(128, 64), (256, 128), (512, 256)] {
        let mesh = stokes_complex::generators::torus(1.0, 0.3, nu, nv).expect("torus");
        let tris = mesh.triangles().expect("a triangle mesh");
        let (nv_, pos) = (mesh.num_vertices(), mesh.positions());
        // a right-hand side with zero sum (compatible with the constants in the kernel)
        let b: Vec<f64> = (0..nv_).map(|i| ((i % 7) as f64) - 3.0).collect();
        let size = tris.len();
        g.bench_function(BenchmarkId::new("dec: cotan::assemble", size), |bench| {
            bench.iter(|| cotan::assemble(nv_, black_box(pos), black_box(&tris)).expect("L"))
        });
        g.bench_function(
            BenchmarkId::new("dec: cotan::assemble + Cholesky factor + solve", size),
            |bench| {
                bench.iter(|| {
                    let c = cotan::assemble(nv_, black_box(pos), black_box(&tris)).expect("L");
                    let s = PoissonSolver::new(&c.laplacian, &c.mass_barycentric).expect("factor");
                    s.solve(black_box(&b)).expect("solve")
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
