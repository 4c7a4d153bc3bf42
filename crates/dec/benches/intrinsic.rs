//! Benchmark of intrinsic Delaunay flipping on a ~1M-triangle mesh with about 10% obtuse
//! triangles: a triangular lattice (equilateral triangles, 712 × 708 vertices) with every
//! interior vertex moved at random; target: `flip_to_delaunay` under 1 s on one core. The
//! setup prints the obtuse fraction and the number of flips.
//!
//! A harder case too: a 708 × 708 square grid sheared by x += 0.6·y, whose every diagonal is
//! the long one (about 500k flips, every triangle obtuse).
//!
//! Also measured: the whole `intrinsic_delaunay_laplacian` (flips plus the cotangent assembly
//! on the result) on the same mesh.
//!
//! Every flip keeps the correspondence with the input (signposts), so `flip_to_delaunay_*` is
//! intrinsic Delaunay *with correspondence* (target: under 1 s); `common_subdivision_*` traces
//! every flipped edge over the input and builds the common subdivision of the flipped
//! triangulation (target: under 2 s).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stokes_complex::{EdgeLengths, Embedded, SurfaceMesh};
use stokes_dec::{IntrinsicTriangulation, intrinsic_delaunay_laplacian};

struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// A jittered triangular lattice of `nx × ny` vertices: `2(nx−1)(ny−1)` triangles.
fn lattice(nx: usize, ny: usize, jitter: f64) -> Embedded<SurfaceMesh> {
    let mut rng = SplitMix(7);
    let h = 3f64.sqrt() / 2.0;
    let mut pos = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let mut p = [i as f64 + 0.5 * (j % 2) as f64, j as f64 * h, 0.0];
            if i > 0 && j > 0 && i + 1 < nx && j + 1 < ny {
                p[0] += jitter * rng.next();
                p[1] += jitter * rng.next();
            }
            pos.push(p);
        }
    }
    let id = |i: usize, j: usize| (i + nx * j) as u32;
    let mut tris = Vec::with_capacity(2 * (nx - 1) * (ny - 1));
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            if j % 2 == 0 {
                tris.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                tris.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
                tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            }
        }
    }
    let mesh = SurfaceMesh::from_triangles(pos.len(), &tris).expect("lattice");
    Embedded::new(mesh, pos).expect("positions")
}

fn obtuse_fraction(t: &IntrinsicTriangulation) -> f64 {
    let obtuse = t
        .corner_opposite_lengths()
        .iter()
        .filter(|l| {
            let m = l[0].max(l[1]).max(l[2]);
            let s: f64 = l.iter().map(|x| x * x).sum();
            2.0 * m * m > s
        })
        .count();
    obtuse as f64 / t.triangles().len() as f64
}

fn bench(c: &mut Criterion) {
    let mesh = lattice(712, 708, 0.25);
    let lengths = EdgeLengths::from_embedding(&mesh).expect("lengths");
    let input = IntrinsicTriangulation::new(mesh.complex(), lengths.as_slice()).expect("idt");
    let mut probe = input.clone();
    let flips = probe.flip_to_delaunay().expect("flips");
    eprintln!(
        "{} triangles, {:.1}% obtuse, {} edges, {} flips ({:.1}% obtuse after)",
        input.triangles().len(),
        100.0 * obtuse_fraction(&input),
        input.lengths().len(),
        flips,
        100.0 * obtuse_fraction(&probe),
    );
    let mut g = c.benchmark_group("intrinsic");
    g.sample_size(10);
    g.bench_function("flip_to_delaunay_1M", |b| {
        b.iter_batched(
            || input.clone(),
            |mut t| black_box(t.flip_to_delaunay().expect("flips")),
            BatchSize::LargeInput,
        )
    });
    let sheared = {
        let grid = stokes_complex::generators::grid(708, 708, 708.0, 708.0).expect("grid");
        let pos: Vec<[f64; 3]> = grid
            .positions()
            .iter()
            .map(|p| [p[0] + 0.6 * p[1], p[1], 0.0])
            .collect();
        let (m, _) = grid.into_parts();
        let m = Embedded::new(m, pos).expect("positions");
        IntrinsicTriangulation::from_embedded(&m).expect("idt")
    };
    let mut probe = sheared.clone();
    let flips = probe.flip_to_delaunay().expect("flips");
    eprintln!(
        "sheared grid: {} triangles, {:.1}% obtuse, {} flips ({:.1}% obtuse after)",
        sheared.triangles().len(),
        100.0 * obtuse_fraction(&sheared),
        flips,
        100.0 * obtuse_fraction(&probe),
    );
    g.bench_function("flip_to_delaunay_1M_sheared", |b| {
        b.iter_batched(
            || sheared.clone(),
            |mut t| black_box(t.flip_to_delaunay().expect("flips")),
            BatchSize::LargeInput,
        )
    });
    let mut flipped = input.clone();
    flipped.flip_to_delaunay().expect("flips");
    let sub = flipped.common_subdivision().expect("subdivision");
    eprintln!(
        "jittered lattice: common subdivision of {} polygons, {} vertices",
        sub.num_faces(),
        sub.num_vertices()
    );
    g.bench_function("common_subdivision_1M", |b| {
        b.iter(|| black_box(flipped.common_subdivision().expect("subdivision")))
    });
    let mut flipped = sheared.clone();
    flipped.flip_to_delaunay().expect("flips");
    g.bench_function("common_subdivision_1M_sheared", |b| {
        b.iter(|| black_box(flipped.common_subdivision().expect("subdivision")))
    });
    g.bench_function("intrinsic_delaunay_laplacian_1M", |b| {
        b.iter(|| {
            black_box(
                intrinsic_delaunay_laplacian(mesh.complex(), lengths.as_slice(), None)
                    .expect("laplacian"),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
