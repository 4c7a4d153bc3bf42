//! Small dense linear algebra (period matrices, pairings, Gram matrices) through faer's
//! dense decompositions, with the singularity check the callers report.

use crate::TopologyError;
use faer::Mat;
use faer::linalg::solvers::Solve;

/// Solves `A X = B` (A n×n, B n×k, both as rows) by faer's LU with partial pivoting.
///
/// # Errors
/// [`TopologyError::SingularMatrix`] naming the first pivot (diagonal entry of U, in
/// elimination order) of absolute value ≤ `tiny` or not finite.
pub(crate) fn lu_solve(
    what: &'static str,
    a: &[Vec<f64>],
    b: &[Vec<f64>],
    tiny: f64,
) -> Result<Vec<Vec<f64>>, TopologyError> {
    let n = a.len();
    let k = b.first().map_or(0, Vec::len);
    let am = Mat::from_fn(n, n, |i, j| a[i][j]);
    let lu = am.partial_piv_lu();
    let u = lu.U();
    for c in 0..n {
        let p = u[(c, c)].abs();
        if !(p > tiny) || !p.is_finite() {
            return Err(TopologyError::SingularMatrix {
                what,
                n,
                pivot: c,
                value: if p.is_nan() { 0.0 } else { p },
            });
        }
    }
    let bm = Mat::from_fn(n, k, |i, j| b[i][j]);
    let x = lu.solve(&bm);
    Ok((0..n)
        .map(|i| (0..k).map(|j| x[(i, j)]).collect())
        .collect())
}

/// The inverse of `A` (n×n, as rows), as [`lu_solve`] with the identity.
///
/// # Errors
/// As [`lu_solve`].
pub(crate) fn lu_inverse(
    what: &'static str,
    a: &[Vec<f64>],
    tiny: f64,
) -> Result<Vec<Vec<f64>>, TopologyError> {
    let n = a.len();
    let id: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    lu_solve(what, a, &id, tiny)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_permuted_system_and_names_the_singular_pivot() {
        // needs a row exchange: a zero in the top-left corner
        let a = vec![
            vec![0.0, 2.0, 1.0],
            vec![1.0, 1.0, 0.0],
            vec![3.0, 0.0, 1.0],
        ];
        let x_true = [1.0, -2.0, 0.5];
        let b: Vec<Vec<f64>> = a
            .iter()
            .map(|r| vec![r.iter().zip(&x_true).map(|(p, q)| p * q).sum()])
            .collect();
        let x = lu_solve("test", &a, &b, 1e-12).unwrap();
        for i in 0..3 {
            assert!((x[i][0] - x_true[i]).abs() < 1e-14);
        }
        let inv = lu_inverse("test", &a, 1e-12).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let aij: f64 = (0..3).map(|k| a[i][k] * inv[k][j]).sum();
                assert!((aij - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        // rank 1: the second pivot vanishes
        let s = vec![vec![1.0, 2.0], vec![2.0, 4.0]];
        match lu_inverse("pairing", &s, 1e-12) {
            Err(TopologyError::SingularMatrix {
                what: "pairing",
                n: 2,
                pivot: 1,
                ..
            }) => {}
            other => panic!("{other:?}"),
        }
    }
}
