//! The spectrum benchmark of issue 11: the 20 smallest eigenpairs of Δ₀ (the cotangent
//! Laplacian with the mixed Voronoi mass, `L φ = λ M φ`) on a 100k-triangle torus
//! (`torus(1.0, 0.3, 316, 158)`: 49 928 vertices, 99 856 triangles), end to end: the shifted
//! factorisation, the block Krylov–Schur iteration and the residual check of every pair. The
//! target is under 3 s on one core; the maintainers compare with scipy's shift-invert eigsh
//! on the same matrices (`L` and `M` can be written with `stokes operator`).
//!
//! Before the criterion samples, one run prints its timing, eigenvalues, residuals and solve
//! count; `SPECTRUM_BENCH_BLOCKS=4,8,12` also times other block sizes.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::sparse::SparseColMat;
use std::hint::black_box;
use std::time::Instant;
use stokes_dec::cotan;
use stokes_dec::spectrum::{EigenOptions, MassMatrix, smallest_eigenpairs};

fn torus_pencil(n_major: usize, n_minor: usize) -> (SparseColMat<usize, f64>, MassMatrix) {
    let mesh = stokes_complex::generators::torus(1.0, 0.3, n_major, n_minor).expect("torus");
    let tris = mesh.triangles().expect("a triangle mesh");
    let c = cotan::assemble(mesh.num_vertices(), mesh.positions(), &tris).expect("assemble");
    (c.laplacian, MassMatrix::Diagonal(c.mass_voronoi))
}

fn bench(c: &mut Criterion) {
    let (l, m) = torus_pencil(316, 158);
    let k = 20;
    let opts = EigenOptions::default();
    let t = Instant::now();
    let pairs = smallest_eigenpairs(&l, &m, k, &opts).expect("eigenpairs");
    let secs = t.elapsed().as_secs_f64();
    let worst = pairs.residuals.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "spectrum: {} vertices, {k} smallest eigenpairs of L φ = λ M φ in {secs:.3} s \
         ({} solves, {} restarts, shift {:.3e}, worst residual {worst:.2e})",
        l.nrows(),
        pairs.solves,
        pairs.restarts,
        pairs.shift.unwrap_or(f64::NAN)
    );
    eprintln!("eigenvalues: {:.6?}", pairs.values);
    if let Ok(list) = std::env::var("SPECTRUM_BENCH_BLOCKS") {
        for b in list
            .split(',')
            .filter_map(|s| s.trim().parse::<usize>().ok())
        {
            let o = EigenOptions {
                block_size: Some(b),
                ..Default::default()
            };
            let t = Instant::now();
            let p = smallest_eigenpairs(&l, &m, k, &o).expect("eigenpairs");
            eprintln!(
                "  block {b:2}: {:.3} s, {} solves, {} restarts",
                t.elapsed().as_secs_f64(),
                p.solves,
                p.restarts
            );
        }
    }
    if let Ok(list) = std::env::var("SPECTRUM_BENCH_GRID") {
        // "b:m,b:m,...": block size and basis size
        for item in list.split(',') {
            let mut it = item
                .split(':')
                .filter_map(|s| s.trim().parse::<usize>().ok());
            let (Some(b), Some(mm)) = (it.next(), it.next()) else {
                continue;
            };
            let o = EigenOptions {
                block_size: Some(b),
                basis_size: Some(mm),
                ..Default::default()
            };
            let t = Instant::now();
            let p = smallest_eigenpairs(&l, &m, k, &o).expect("eigenpairs");
            eprintln!(
                "  block {b:2} basis {mm:3}: {:.3} s, {} solves, {} restarts",
                t.elapsed().as_secs_f64(),
                p.solves,
                p.restarts
            );
        }
    }
    let mut g = c.benchmark_group("spectrum");
    g.sample_size(10);
    g.bench_function(
        "torus 100k triangles: 20 smallest eigenpairs of Δ₀",
        |b| {
            b.iter(|| {
                smallest_eigenpairs(black_box(&l), black_box(&m), k, &opts).expect("eigenpairs")
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
