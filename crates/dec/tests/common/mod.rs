//! Helpers shared by the integration tests of stokes-dec (`mod common;` in each test file):
//! deterministic pseudo-random numbers and perturbed meshes.

// each test file is its own crate and uses only some of these
#![allow(dead_code)]

use stokes_complex::{Embedded, SurfaceMesh, generators};
use stokes_dec::Volumes;

/// `n` deterministic pseudo-random numbers in [−1, 1] (xorshift seeded by `seed`, on a
/// grid of step 10⁻⁶).
pub fn rand_vec(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407)
        | 1;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 2_000_001) as f64 / 1_000_000.0 - 1.0
        })
        .collect()
}

/// `m` with every coordinate of every vertex moved by `amount · rand_vec(…, seed)`.
pub fn jitter(m: Embedded<SurfaceMesh>, amount: f64, seed: u64) -> Embedded<SurfaceMesh> {
    let (mesh, pos) = m.into_parts();
    let r = rand_vec(3 * pos.len(), seed);
    let pos = pos
        .iter()
        .enumerate()
        .map(|(i, p)| std::array::from_fn(|x| p[x] + amount * r[3 * i + x]))
        .collect();
    Embedded::new(mesh, pos).unwrap()
}

/// A deterministic pseudo-random sequence in [−1, 1) (a 64-bit LCG, top 53 bits).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// An n × n grid of the unit square with its interior vertices moved by up to `jitter` of
/// the spacing (by [`Lcg`] from `seed`), then sheared by x ↦ x + `shear`·y (a parallelogram;
/// shear 0 keeps the square).
pub fn sheared_grid(n: usize, shear: f64, jitter: f64, seed: u64) -> Embedded<SurfaceMesh> {
    let g = generators::grid(n, n, 1.0, 1.0).unwrap();
    let mut rng = Lcg(seed);
    let h = 1.0 / n as f64;
    let mut pos = g.positions().to_vec();
    for (v, p) in pos.iter_mut().enumerate() {
        let (i, j) = (v % (n + 1), v / (n + 1));
        if i > 0 && i < n && j > 0 && j < n {
            p[0] += jitter * h * rng.next();
            p[1] += jitter * h * rng.next();
        }
        p[0] += shear * p[1];
    }
    let (mesh, _) = g.into_parts();
    Embedded::new(mesh, pos).unwrap()
}

/// A jittered icosphere: curved, closed, with many non-Delaunay edges.
pub fn bumpy_sphere() -> Embedded<SurfaceMesh> {
    let s = generators::icosphere(2).unwrap();
    let mut rng = Lcg(11);
    let pos: Vec<[f64; 3]> = s
        .positions()
        .iter()
        .map(|p| {
            let r = 1.0 + 0.15 * rng.next();
            let q = [
                p[0] + 0.08 * rng.next(),
                p[1] + 0.08 * rng.next(),
                p[2] + 0.08 * rng.next(),
            ];
            let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
            [r * q[0] / n, r * q[1] / n, r * q[2] / n]
        })
        .collect();
    let (mesh, _) = s.into_parts();
    Embedded::new(mesh, pos).unwrap()
}

/// Two fans of needles (angles ~10⁻⁴) along a strip of height `h`: the
/// classic bad case of intrinsic Delaunay flipping.
pub fn needle_fans(n: usize, h: f64) -> Embedded<SurfaceMesh> {
    let b = |i: usize| i as u32;
    let t = |i: usize| (n + 1 + i) as u32;
    let mut pos = Vec::new();
    for i in 0..=n {
        pos.push([i as f64, 0.0, 0.0]);
    }
    for i in 0..=n {
        pos.push([i as f64, h, 0.0]);
    }
    let mut tris = Vec::new();
    for j in 0..n {
        tris.push([b(0), t(j + 1), t(j)]);
        tris.push([t(n), b(j), b(j + 1)]);
    }
    Embedded::new(SurfaceMesh::from_triangles(pos.len(), &tris).unwrap(), pos).unwrap()
}

/// Σ_σ |σ|·|⋆σ| over the k-simplices (C(n, k) times the volume of the mesh for any dual).
pub fn primal_dual_product(v: &Volumes, k: usize) -> f64 {
    v.primal[k]
        .iter()
        .zip(v.dual[k].as_ref().unwrap())
        .map(|(a, b)| a * b)
        .sum()
}
