//! Factor-and-solve benchmarks of the solve layer (issue "DEC operator algebra, part 1"):
//! (M + tL) x = b on a 1M-triangle torus (500k unknowns) and the 5-point Laplacian of a
//! 1024² grid (1M unknowns), end to end (ordering, symbolic, numeric, solve) and numeric
//! refactorisation alone. The maintainers compare with CHOLMOD (OpenBLAS) on the same
//! matrices.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::sparse::{SparseColMat, Triplet};
use std::hint::black_box;
use stokes_dec::cotan;
use stokes_dec::solve::{Factorization, Ordering, SpdSolver};

fn torus_system(n_major: usize, n_minor: usize, t: f64) -> SparseColMat<usize, f64> {
    let mesh = stokes_complex::generators::torus(1.0, 0.3, n_major, n_minor).expect("torus");
    let tris = mesh.triangles().expect("a triangle mesh");
    let c = cotan::assemble(mesh.num_vertices(), mesh.positions(), &tris).expect("assemble");
    let l = &c.laplacian;
    let mut trips = Vec::with_capacity(l.compute_nnz());
    let (cp, ri, v) = (l.symbolic().col_ptr(), l.symbolic().row_idx(), l.val());
    for j in 0..l.ncols() {
        for p in cp[j]..cp[j + 1] {
            let m = if ri[p] == j {
                c.mass_barycentric[j]
            } else {
                0.0
            };
            trips.push(Triplet {
                row: ri[p],
                col: j,
                val: m + t * v[p],
            });
        }
    }
    SparseColMat::try_new_from_triplets(l.nrows(), l.ncols(), &trips).expect("matrix")
}

fn grid_laplacian(n: usize) -> SparseColMat<usize, f64> {
    // the 5-point stencil on an n × n vertex grid with Dirichlet boundary (SPD)
    let id = |i: usize, j: usize| i + n * j;
    let mut t = Vec::with_capacity(5 * n * n);
    for j in 0..n {
        for i in 0..n {
            t.push(Triplet {
                row: id(i, j),
                col: id(i, j),
                val: 4.0,
            });
            if i + 1 < n {
                t.push(Triplet {
                    row: id(i + 1, j),
                    col: id(i, j),
                    val: -1.0,
                });
                t.push(Triplet {
                    row: id(i, j),
                    col: id(i + 1, j),
                    val: -1.0,
                });
            }
            if j + 1 < n {
                t.push(Triplet {
                    row: id(i, j + 1),
                    col: id(i, j),
                    val: -1.0,
                });
                t.push(Triplet {
                    row: id(i, j),
                    col: id(i, j + 1),
                    val: -1.0,
                });
            }
        }
    }
    SparseColMat::try_new_from_triplets(n * n, n * n, &t).expect("matrix")
}

fn bench_system(c: &mut Criterion, name: &str, a: &SparseColMat<usize, f64>) {
    let b: Vec<f64> = (0..a.nrows())
        .map(|i| ((i * 7919) % 1000) as f64 / 1000.0)
        .collect();
    let mut g = c.benchmark_group(name);
    g.sample_size(10);
    g.bench_function("analyse + factor + solve", |bench| {
        bench.iter(|| {
            let s = SpdSolver::new(black_box(a)).expect("factor");
            s.solve(&b).expect("solve")
        })
    });
    let mut s = SpdSolver::new(a).expect("factor");
    eprintln!(
        "{name}: supernodal = {}, factor entries = {}",
        s.is_supernodal(),
        s.factor_len()
    );
    let vals = a.val().to_vec();
    g.bench_function("numeric refactor", |bench| {
        bench.iter(|| s.refactor_values(black_box(&vals)).expect("refactor"))
    });
    let mut x = b.clone();
    g.bench_function("solve", |bench| {
        bench.iter(|| {
            x.copy_from_slice(&b);
            s.solve_in_place(black_box(&mut x)).expect("solve")
        })
    });
    g.finish();
}

/// AMD against nested dissection ([`Ordering::NestedDissection`]): end to end (ordering,
/// symbolic, numeric, solve) and the numeric refactorisation alone, with nnz(L) of each.
fn bench_orderings(c: &mut Criterion, name: &str, a: &SparseColMat<usize, f64>) {
    let b: Vec<f64> = (0..a.nrows())
        .map(|i| ((i * 7919) % 1000) as f64 / 1000.0)
        .collect();
    let vals = a.val().to_vec();
    let mut g = c.benchmark_group(format!("{name}_ordering"));
    g.sample_size(10);
    for (label, ord) in [("amd", Ordering::Amd), ("nd", Ordering::NestedDissection)] {
        let mut s = SpdSolver::with_ordering(a, Factorization::Llt, ord).expect("factor");
        eprintln!("{name} {label}: nnz(L) = {}", s.factor_len());
        g.bench_function(format!("{label}: analyse + factor + solve"), |bench| {
            bench.iter(|| {
                let s = SpdSolver::with_ordering(black_box(a), Factorization::Llt, ord)
                    .expect("factor");
                s.solve(&b).expect("solve")
            })
        });
        g.bench_function(format!("{label}: numeric refactor"), |bench| {
            bench.iter(|| s.refactor_values(black_box(&vals)).expect("refactor"))
        });
    }
    g.bench_function("nd ordering alone", |bench| {
        bench.iter(|| stokes_dec::ordering::nested_dissection(black_box(a).symbolic()))
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let torus = torus_system(1000, 500, 1e-3);
    bench_orderings(c, "torus_1m_M_plus_tL", &torus);
    bench_system(c, "torus_1m_M_plus_tL", &torus);
    let grid = grid_laplacian(1024);
    bench_orderings(c, "grid_1024_5point", &grid);
    bench_system(c, "grid_1024_5point", &grid);
}

criterion_group!(solve_benches, benches);
criterion_main!(solve_benches);
