//! Test matrices and independent reference computations shared by the solve tests.

use super::*;
use faer::sparse::Triplet;

pub(crate) fn from_triplets(n: usize, t: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
    let t: Vec<_> = t
        .iter()
        .map(|&(row, col, val)| Triplet { row, col, val })
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}

/// The 5-point Laplacian on an `m × m` grid with zero Dirichlet boundary (SPD), times
/// `scale` on the diagonal part: diag `4·diag_scale`, off-diagonal −1.
pub(crate) fn grid(m: usize, diag: f64) -> SparseColMat<usize, f64> {
    let id = |i: usize, j: usize| i * m + j;
    let mut t = Vec::new();
    for i in 0..m {
        for j in 0..m {
            t.push((id(i, j), id(i, j), diag));
            if i + 1 < m {
                t.push((id(i, j), id(i + 1, j), -1.0));
                t.push((id(i + 1, j), id(i, j), -1.0));
            }
            if j + 1 < m {
                t.push((id(i, j), id(i, j + 1), -1.0));
                t.push((id(i, j + 1), id(i, j), -1.0));
            }
        }
    }
    from_triplets(m * m, &t)
}

/// The graph Laplacian of a cycle of `n` vertices with edge weights `c(i)` on edge
/// (i, i+1): symmetric PSD, kernel = constants.
pub(crate) fn ring(n: usize, c: impl Fn(usize) -> f64) -> SparseColMat<usize, f64> {
    let mut t = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        let w = c(i);
        t.extend([(i, i, w), (j, j, w), (i, j, -w), (j, i, -w)]);
    }
    from_triplets(n, &t)
}

/// The graph Laplacian of an `m × m` torus grid (periodic 5-point stencil).
pub(crate) fn torus(m: usize) -> SparseColMat<usize, f64> {
    let id = |i: usize, j: usize| (i % m) * m + (j % m);
    let mut t = Vec::new();
    for i in 0..m {
        for j in 0..m {
            for (a, b) in [(id(i, j), id(i + 1, j)), (id(i, j), id(i, j + 1))] {
                t.extend([(a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)]);
            }
        }
    }
    from_triplets(m * m, &t)
}

/// `A x` with every stored entry (full storage), independent of the code under test.
pub(crate) fn matvec(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    for j in 0..a.ncols() {
        let r = a.symbolic().col_range(j);
        for (&i, &v) in a.symbolic().row_idx()[r.clone()].iter().zip(&a.val()[r]) {
            y[i] += v * x[j];
        }
    }
    y
}

pub(crate) fn rel_residual(a: &SparseColMat<usize, f64>, x: &[f64], b: &[f64]) -> f64 {
    let ax = matvec(a, x);
    let r: Vec<f64> = ax.iter().zip(b).map(|(p, q)| p - q).collect();
    norm2(&r) / norm2(b)
}

pub(crate) fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// A deterministic pseudo-random sequence in [-1, 1).
pub(crate) fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

pub(crate) fn rhs(n: usize, seed: u64) -> Vec<f64> {
    let mut r = lcg(seed);
    (0..n).map(|_| r()).collect()
}
