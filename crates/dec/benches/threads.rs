//! The thread benchmarks of issue 18, each at 1 and 2 threads (explicit rayon pools; the
//! speed-up is the ratio of the two lines of a group): `threads_cotan_1m` (L and the masses
//! of a 1M-triangle torus), `threads_factor_solve_torus_250k` (analysis, numeric LLᵀ and a
//! solve of M + tL, nested dissection), `threads_spectrum_100k` (the 20 smallest eigenpairs
//! of a 100k-triangle torus) and `threads_pcg_grid_512` (conjugate gradients with IC(0) on a
//! 512² 5-point system, the iteration of the image denoiser: block-Jacobi IC(0) with
//! Eisenstat's trick, one block per thread).
//!
//! `cargo bench -p stokes-dec --bench threads`. With one thread every group runs the
//! sequential code; docs/performance.md ("Threads") has the figures.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::sparse::{SparseColMat, Triplet};
use std::hint::black_box;
use std::time::Duration;
use stokes_dec::cotan;
use stokes_dec::solve::{
    Factorization, GramSystem, Ordering, Pcg, Preconditioner, SpdSolver, SystemSolver,
};
use stokes_dec::spectrum::{EigenOptions, MassMatrix, smallest_eigenpairs};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
}

fn torus(n_major: usize, n_minor: usize) -> cotan::CotanMatrices {
    let mesh = stokes_complex::generators::torus(1.0, 0.3, n_major, n_minor).expect("torus");
    let tris = mesh.triangles().expect("a triangle mesh");
    cotan::assemble(mesh.num_vertices(), mesh.positions(), &tris).expect("assemble")
}

/// The 5-point Laplacian of an `m × m` grid plus `shift` on the diagonal.
fn grid(m: usize, shift: f64) -> SparseColMat<usize, f64> {
    let mut t = Vec::new();
    for i in 0..m {
        for j in 0..m {
            let a = i * m + j;
            let mut deg = 0.0;
            for (p, q) in [(i + 1, j), (i, j + 1)] {
                if p < m && q < m {
                    let b = p * m + q;
                    t.push(Triplet::new(a, b, -1.0));
                    t.push(Triplet::new(b, a, -1.0));
                }
            }
            for (p, q) in [
                (i + 1, j),
                (i, j + 1),
                (i.wrapping_sub(1), j),
                (i, j.wrapping_sub(1)),
            ] {
                if p < m && q < m {
                    deg += 1.0;
                }
            }
            t.push(Triplet::new(a, a, deg + shift));
        }
    }
    SparseColMat::try_new_from_triplets(m * m, m * m, &t).expect("grid")
}

fn bench(c: &mut Criterion) {
    let mesh = stokes_complex::generators::torus(1.0, 0.3, 1000, 500).expect("torus");
    let tris = mesh.triangles().expect("a triangle mesh");
    let mut g = c.benchmark_group("threads_cotan_1m");
    g.sample_size(20);
    for threads in [1, 2] {
        let pool = pool(threads);
        g.bench_function(format!("{threads} threads"), |b| {
            b.iter(|| {
                pool.install(|| cotan::assemble(mesh.num_vertices(), mesh.positions(), &tris))
            })
        });
    }
    g.finish();

    let t = torus(500, 250);
    let mut m_plus_tl = t.laplacian.clone();
    let mass = &t.mass_voronoi;
    {
        let (cp, ri) = (
            t.laplacian.symbolic().col_ptr().to_vec(),
            t.laplacian.symbolic().row_idx().to_vec(),
        );
        let v = m_plus_tl.val_mut();
        for j in 0..mass.len() {
            for p in cp[j]..cp[j + 1] {
                v[p] *= 1e-3;
                if ri[p] == j {
                    v[p] += mass[j];
                }
            }
        }
    }
    let b: Vec<f64> = (0..mass.len()).map(|i| (i as f64 * 0.37).sin()).collect();
    let mut g = c.benchmark_group("threads_factor_solve_torus_250k");
    g.sample_size(10);
    for threads in [1, 2] {
        let pool = pool(threads);
        g.bench_function(format!("{threads} threads"), |bench| {
            bench.iter(|| {
                pool.install(|| {
                    let s = SpdSolver::with_ordering(
                        &m_plus_tl,
                        Factorization::Llt,
                        Ordering::NestedDissection,
                    )
                    .expect("factor");
                    black_box(s.solve(&b).expect("solve"))
                })
            })
        });
    }
    g.finish();

    let p = torus(316, 158);
    let (l, m) = (p.laplacian, MassMatrix::Diagonal(p.mass_voronoi));
    let mut g = c.benchmark_group("threads_spectrum_100k");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(20));
    for threads in [1, 2] {
        let pool = pool(threads);
        g.bench_function(format!("{threads} threads"), |bench| {
            bench
                .iter(|| pool.install(|| smallest_eigenpairs(&l, &m, 20, &EigenOptions::default())))
        });
    }
    g.finish();

    let a = grid(512, 0.05);
    let sys = GramSystem::from_sparse(&a).expect("system");
    let rhs = vec![
        (0..a.nrows())
            .map(|i| ((i * 7) % 13) as f64 - 6.0)
            .collect::<Vec<_>>(),
    ];
    let mut g = c.benchmark_group("threads_pcg_grid_512");
    g.sample_size(10);
    for threads in [1, 2] {
        let pool = pool(threads);
        // the blocks of IC(0) follow the thread count at its analysis
        let mut cg = pool.install(|| {
            let mut cg = Pcg::new(1e-6, 5000, Preconditioner::IncompleteCholesky);
            cg.refactor(&sys).expect("IC(0)");
            cg
        });
        g.bench_function(format!("{threads} threads"), |bench| {
            bench.iter(|| {
                pool.install(|| {
                    let mut x = vec![vec![0.0; a.nrows()]];
                    black_box(cg.solve(&sys, &rhs, &mut x).expect("solve"))
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
