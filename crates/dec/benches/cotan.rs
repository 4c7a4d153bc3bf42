//! Benchmark of the cotangent Laplacian and mass matrix assembly on a 1M-triangle torus.
//! Target: `cotan::assemble` under 50 ms on one core; compared with the same matrices built
//! through faer's general triplet constructor (`SparseColMat::try_new_from_triplets`).
//!
//! Besides the regular torus (vertices and triangles in grid order), two harder orders of the
//! same mesh: every triangle's corners rotated at random (the buckets fill in an irregular
//! order; obtuse corners move around), and the vertices relabelled by a random permutation
//! (no memory locality at all; real meshes are far better ordered than that).

use criterion::{Criterion, criterion_group, criterion_main};
use faer::sparse::{SparseColMat, Triplet};
use std::hint::black_box;
use stokes_dec::cotan;

/// A UV torus with `nu × nv` vertices and `2·nu·nv` triangles (a regular grid of quads, each
/// split along one diagonal).
fn torus(nu: usize, nv: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (big, small) = (1.0, 0.3);
    let mut positions = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = std::f64::consts::TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = std::f64::consts::TAU * j as f64 / nv as f64;
            let r = big + small * v.cos();
            positions.push([r * u.cos(), r * u.sin(), small * v.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + (j % nv)) as u32;
    let mut triangles = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    (positions, triangles)
}

/// The workspace's deterministic generator (SplitMix64) for the shuffled variants.
use stokes_complex::random::SplitMix64 as SplitMix;

/// The same mesh with each triangle's corners rotated by a random amount (same orientation,
/// same locality, but the entries reach their buckets in an irregular order).
fn rotate_corners(triangles: &[[u32; 3]], seed: u64) -> Vec<[u32; 3]> {
    let mut rng = SplitMix::new(seed);
    triangles
        .iter()
        .map(|&[a, b, c]| match rng.below(3) {
            0 => [a, b, c],
            1 => [b, c, a],
            _ => [c, a, b],
        })
        .collect()
}

/// The same mesh with its vertices relabelled by a random permutation (no locality at all).
fn shuffle_vertices(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    seed: u64,
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let n = positions.len();
    let mut rng = SplitMix::new(seed);
    let mut perm: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        perm.swap(i, rng.below(i + 1));
    }
    let mut p = vec![[0.0; 3]; n];
    for (old, &new) in perm.iter().enumerate() {
        p[new as usize] = positions[old];
    }
    let t = triangles
        .iter()
        .map(|tri| tri.map(|v| perm[v as usize]))
        .collect();
    (p, t)
}

/// The textbook assembly: twelve triplets per triangle, one general triplet-to-CSC
/// conversion, masses accumulated alongside.
fn naive_triplets(
    n: usize,
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
) -> (SparseColMat<usize, f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let mut trips = Vec::with_capacity(12 * triangles.len());
    let mut bary = vec![0.0; n];
    let mut voronoi = vec![0.0; n];
    let mut circ = vec![0.0; n];
    for tri in triangles {
        let p = tri.map(|v| positions[v as usize]);
        let mut cot = [0.0; 3];
        let mut sq = [0.0; 3];
        let mut area = 0.0;
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let u = sub(p[j], p[i]);
            let v = sub(p[k], p[i]);
            let c = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let twice = dot(c, c).sqrt();
            cot[i] = dot(u, v) / twice;
            area = 0.5 * twice;
            let e = sub(p[k], p[j]);
            sq[i] = dot(e, e);
        }
        let obtuse = cot.iter().any(|&c| c < 0.0);
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let (a, b) = (tri[j] as usize, tri[k] as usize);
            let w = 0.5 * cot[i];
            trips.push(Triplet::new(a, b, -w));
            trips.push(Triplet::new(b, a, -w));
            trips.push(Triplet::new(a, a, w));
            trips.push(Triplet::new(b, b, w));
            let vi = tri[i] as usize;
            let c = 0.125 * (sq[k] * cot[k] + sq[j] * cot[j]);
            bary[vi] += area / 3.0;
            circ[vi] += c;
            voronoi[vi] += if !obtuse {
                c
            } else if cot[i] < 0.0 {
                area / 2.0
            } else {
                area / 4.0
            };
        }
    }
    let l = SparseColMat::try_new_from_triplets(n, n, &trips).expect("triplets");
    (l, bary, voronoi, circ)
}

fn check_same(n: usize, positions: &[[f64; 3]], triangles: &[[u32; 3]]) {
    let fast = cotan::assemble(n, positions, triangles).expect("assemble");
    let (l, bary, voronoi, circ) = naive_triplets(n, positions, triangles);
    let (a, b) = (fast.laplacian.as_ref(), l.as_ref());
    assert_eq!(a.symbolic().col_ptr(), b.symbolic().col_ptr());
    assert_eq!(a.symbolic().row_idx(), b.symbolic().row_idx());
    let close = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .all(|(p, q)| (p - q).abs() <= 1e-12 * (1.0 + q.abs()))
    };
    assert!(close(a.val(), b.val()));
    assert!(close(&fast.mass_barycentric, &bary));
    assert!(close(&fast.mass_voronoi, &voronoi));
    assert!(close(&fast.mass_circumcentric, &circ));
}

fn cotan_1m(c: &mut Criterion) {
    // 1000 × 500 × 2 = 1,000,000 triangles, 500,000 vertices.
    let (positions, triangles) = torus(1000, 500);
    let n = positions.len();
    let rotated = rotate_corners(&triangles, 7);
    let (shuffled_p, shuffled_t) = shuffle_vertices(&positions, &triangles, 11);
    check_same(n, &positions, &triangles);
    check_same(n, &positions, &rotated);
    check_same(n, &shuffled_p, &shuffled_t);
    eprintln!(
        "torus: {} vertices, {} triangles, nnz(L) = {}",
        n,
        triangles.len(),
        cotan::assemble(n, &positions, &triangles)
            .expect("assemble")
            .laplacian
            .compute_nnz()
    );

    let mut g = c.benchmark_group("cotan_1m");
    g.sample_size(20);
    g.bench_function("assemble", |b| {
        b.iter(|| cotan::assemble(n, black_box(&positions), black_box(&triangles)).expect("L"))
    });
    g.bench_function("assemble (corners rotated at random)", |b| {
        b.iter(|| cotan::assemble(n, black_box(&positions), black_box(&rotated)).expect("L"))
    });
    // The slow ones: fewer samples.
    g.sample_size(10);
    g.bench_function("assemble (vertices shuffled at random)", |b| {
        b.iter(|| cotan::assemble(n, black_box(&shuffled_p), black_box(&shuffled_t)).expect("L"))
    });
    g.bench_function("naive try_new_from_triplets", |b| {
        b.iter(|| naive_triplets(n, black_box(&positions), black_box(&triangles)))
    });
    g.finish();
}

criterion_group!(benches, cotan_1m);
criterion_main!(benches);
