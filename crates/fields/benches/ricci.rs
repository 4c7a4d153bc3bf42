//! Ricci flow on a ~100k-triangle genus-0 mesh (a cube with 91 × 91 squares per side
//! projected to the sphere: 49 688 vertices, 99 372 triangles) with its 8 corners as cones
//! of a quarter turn, to max |K − K̄| < 1e-10; and, for the ratio, one sparse Cholesky
//! factor-and-solve (symbolic analysis included) of the cotangent Laplacian of the same mesh
//! with one vertex pinned.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::sparse::{SparseColMat, Triplet};
use std::hint::black_box;
use stokes_complex::{EdgeLengths, Embedded, SurfaceMesh, generators};
use stokes_dec::cotan;
use stokes_dec::solve::SpdSolver;
use stokes_fields::ricci::{Cone, RicciOptions, ricci_flow};

/// The cotangent Laplacian with vertex 0 removed (SPD).
fn pinned_laplacian(s: &Embedded<SurfaceMesh>) -> SparseColMat<usize, f64> {
    let tris = s.triangles().expect("triangles");
    let c = cotan::assemble(s.num_vertices(), s.positions(), &tris).expect("cotan");
    let l = &c.laplacian;
    let (cp, ri, v) = (l.symbolic().col_ptr(), l.symbolic().row_idx(), l.val());
    let mut t = Vec::with_capacity(l.compute_nnz());
    for j in 1..l.ncols() {
        for p in cp[j]..cp[j + 1] {
            if ri[p] != 0 {
                t.push(Triplet::new(ri[p] - 1, j - 1, v[p]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(l.nrows() - 1, l.ncols() - 1, &t).expect("matrix")
}

fn bench(c: &mut Criterion) {
    let (s, corners) = generators::cube_sphere(91).expect("cube sphere");
    let lengths = EdgeLengths::from_embedding(&s).expect("lengths");
    let cones: Vec<Cone> = corners.iter().map(|&v| Cone::quarter_turns(v, 1)).collect();
    let options = RicciOptions::default();
    // one timed run: the time between consecutive iteration events is one Newton step
    // (assembly, factorisation, solve, line search with its Delaunay flips)
    let start = std::time::Instant::now();
    let mut stamps = Vec::new();
    let flat = ricci_flow(s.complex(), &lengths, &cones, &options, |e| {
        stamps.push((e.iteration, e.flips, start.elapsed().as_secs_f64()))
    })
    .expect("flow");
    let total = start.elapsed().as_secs_f64();
    for w in stamps.windows(2) {
        eprintln!(
            "  step {}: {:.1} ms (flips so far {})",
            w[1].0,
            1e3 * (w[1].2 - w[0].2),
            w[1].1
        );
    }
    eprintln!(
        "  setup (validation, first Delaunay pass, first evaluation): {:.1} ms; total {:.1} ms",
        1e3 * stamps[0].2,
        1e3 * total
    );
    eprintln!(
        "cube sphere: {} vertices, {} triangles: {} Newton steps, {} flips, max |K − K̄| = {:e}",
        s.num_vertices(),
        s.num_faces(),
        flat.iterations(),
        flat.flips().len(),
        flat.max_curvature_error()
    );
    let mut g = c.benchmark_group("ricci");
    g.sample_size(10);
    g.bench_function("yamabe_flow_100k_8_cones", |b| {
        b.iter(|| {
            black_box(ricci_flow(s.complex(), &lengths, &cones, &options, |_| {}).expect("flow"))
        })
    });
    let a = pinned_laplacian(&s);
    let rhs: Vec<f64> = (0..a.nrows()).map(|i| ((i % 7) as f64) - 3.0).collect();
    g.bench_function("spd_factor_and_solve_100k", |b| {
        b.iter(|| {
            let solver = SpdSolver::new(&a).expect("factor");
            black_box(solver.solve(&rhs).expect("solve"))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
