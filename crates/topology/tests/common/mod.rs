//! Exact helpers of the homology tests: boundaries of integer chains and ranks modulo
//! primes, computed here from the incidence alone (independent of the library's code).

#![allow(dead_code)]

use stokes_complex::{CellComplex, SimplicialComplex};

/// ∂ₖ of a sparse k-chain, densely, from the complex's incidence (i128: no overflow here).
pub fn boundary_of<C: CellComplex + ?Sized>(c: &C, k: usize, chain: &[(usize, i64)]) -> Vec<i128> {
    if k == 0 {
        return Vec::new();
    }
    let b = c.boundary(k).unwrap();
    let mut out = vec![0i128; b.nrows()];
    for &(cell, x) in chain {
        assert!(cell < b.ncols(), "cell {cell} out of range");
        for (r, s) in b.column(cell) {
            out[r] += x as i128 * s as i128;
        }
    }
    out
}

/// The rank modulo the prime `p` of the matrix with the given dense columns (entries i128),
/// by Gaussian elimination.
pub fn rank_mod(p: u64, cols: &[Vec<i128>]) -> usize {
    let pm = p as i128;
    let mut basis: Vec<(usize, Vec<u64>)> = Vec::new(); // (pivot index, normalised column)
    let inv = |a: u64| -> u64 {
        // a^(p−2) mod p
        let (mut r, mut b, mut e) = (1u128, a as u128, p - 2);
        while e > 0 {
            if e & 1 == 1 {
                r = r * b % p as u128;
            }
            b = b * b % p as u128;
            e >>= 1;
        }
        r as u64
    };
    for c in cols {
        let mut v: Vec<u64> = c.iter().map(|&x| x.rem_euclid(pm) as u64).collect();
        for (piv, b) in &basis {
            let f = v[*piv];
            if f != 0 {
                for (x, y) in v.iter_mut().zip(b) {
                    *x = ((*x as u128 + (p as u128 - f as u128) * *y as u128) % p as u128) as u64;
                }
            }
        }
        if let Some(piv) = v.iter().position(|&x| x != 0) {
            let s = inv(v[piv]);
            for x in v.iter_mut() {
                *x = (*x as u128 * s as u128 % p as u128) as u64;
            }
            basis.push((piv, v));
        }
    }
    basis.len()
}

/// A sparse chain as a dense column of length n.
pub fn dense(n: usize, chain: &[(usize, i64)], scale: i64) -> Vec<i128> {
    let mut v = vec![0i128; n];
    for &(i, x) in chain {
        v[i] += x as i128 * scale as i128;
    }
    v
}

/// The columns of ∂ₖ₊₁ as dense vectors (none beyond the dimension).
pub fn boundary_columns<C: CellComplex + ?Sized>(c: &C, k: usize) -> Vec<Vec<i128>> {
    if k >= c.dim() {
        return Vec::new();
    }
    (0..c.num_cells(k + 1))
        .map(|j| boundary_of(c, k + 1, &[(j, 1)]))
        .collect()
}

pub const BIG_PRIME: u64 = 2_305_843_009_213_693_951; // 2⁶¹ − 1

/// A Moore space M(Z/t, 1): a triangulated disk whose boundary circle of 3t edges is wound
/// t times around a triangle (outer vertex i ↦ i mod 3); H₁ = Z/t, H₂ = 0.
pub fn moore_space(t: u32) -> SimplicialComplex {
    let n = 3 * t; // ring length
    let centre = 3;
    let r = |i: u32| 4 + i % n;
    let b = |i: u32| i % 3;
    let mut faces = Vec::new();
    for i in 0..n {
        faces.push([centre, r(i), r(i + 1)]);
        faces.push([r(i), r(i + 1), b(i)]);
        faces.push([r(i + 1), b(i), b(i + 1)]);
    }
    SimplicialComplex::new(4 + n as usize, &faces).unwrap()
}
