//! Conjugate harmonic forms, holomorphic 1-forms and the Riemann period matrix (Gu 2024,
//! "Holomorphic 1-form Basis", equations (12)–(13)).
//!
//! # Conjugation
//!
//! For a basis ω₁, …, ω₂g of harmonic 1-forms, the Hodge star of each is (in the smooth case)
//! again harmonic, ⋆ωᵢ = Σⱼ λᵢⱼ ωⱼ. Wedging with ωₖ and integrating over M (seed (13)):
//!
//! Sₖᵢ := ∫_M ωₖ ∧ ⋆ωᵢ = Σⱼ λᵢⱼ ∫_M ωₖ ∧ ωⱼ =: Σⱼ Wₖⱼ λᵢⱼ, i.e. S = W Λᵀ,
//!
//! with W the (antisymmetric, invertible) wedge matrix — the discrete wedge
//! [`Calculus::wedge11`] summed over the faces — and S the (symmetric, positive definite)
//! wedge-star matrix Sₖᵢ = Σₑ ωₖ(e) ωᵢ(e) ⋆₁(e) ([`Calculus::wedge_star11`]). So
//! Λᵀ = W⁻¹S, a 2g × 2g dense solve. Smoothly ⋆⋆ = −1 on 1-forms, so Λ² = −I; discretely
//! this holds up to the discretisation error of ⋆₁ (it shrinks under refinement; see
//! [`HolomorphicBasis::double_conjugation_error`]). The holomorphic forms are
//! φᵢ = ωᵢ + √−1 ⋆ωᵢ.
//!
//! # The period matrix
//!
//! From the intersection matrix Iᵢⱼ = γᵢ·γⱼ of the homology loops (unimodular on a closed
//! surface), [`canonical_basis`] builds a symplectic basis a₁, …, a_g, b₁, …, b_g of H₁(M; R)
//! with aᵢ·bⱼ = δᵢⱼ and aᵢ·aⱼ = bᵢ·bⱼ = 0 (symplectic Gram–Schmidt; each cycle a real
//! combination of the loops, integral whenever the pivots are ±1, as for tree-cotree
//! generators). The holomorphic forms normalised on the a-cycles, ∫_{aⱼ} ζᵢ = δᵢⱼ, are found
//! among the φ = ω + √−1⋆ω (ω real harmonic) by solving ∫_{aⱼ} ω = δᵢⱼ, ∫_{aⱼ} ⋆ω = 0
//! (2g real equations); the **period matrix** is τᵢⱼ = ∫_{bⱼ} ζᵢ, i.e. τ = A⁻¹B for the
//! a- and b-period matrices of any basis of holomorphic forms. By the Riemann bilinear
//! relations τ is symmetric with positive definite imaginary part. Discretely:
//!
//! - Im τ is symmetric **by construction**, to rounding, on any mesh: with ζᵢ = ω(xᵢ) +
//!   √−1 ⋆ω(xᵢ) and the wedge exact on closed cochains, Im(τⱼᵢ − τᵢⱼ) = ∫ ω(xᵢ) ∧ ⋆ω(xⱼ) −
//!   ∫ ω(xⱼ) ∧ ⋆ω(xᵢ) = xᵢᵀ (S − Sᵀ) xⱼ, and S = WΛᵀ is the symmetric wedge-star matrix.
//!   No test can fail on it; [`PeriodMatrix::symmetry_error`] therefore measures Re τ.
//! - Re τ is symmetric only up to the discretisation error: Re(τⱼᵢ − τᵢⱼ) =
//!   xᵢᵀ (W − ΛWΛᵀ) xⱼ vanishes when Λ² = −I, which holds only up to the error of ⋆₁ (on
//!   a symmetric mesh, such as the generated genus-g surfaces, it can vanish by symmetry).
//! - Im τ is positive definite (an inequality, not a construction), tested on refined and
//!   irregular meshes.
//!
//! With the orientation conventions of stokes (⋆ rotates a
//! tangent vector by +90° with respect to the face orientation, aᵢ·bᵢ = +1 as in
//! [`intersection_matrix`](crate::intersection_matrix)), Im τ comes out positive definite.

use crate::cohomology::{EdgeValues, dense_solve, period_matrix};
use crate::{EdgePath, TopologyError};
use stokes_dec::{Calculus, D1, Dim2, Form, Geometry, Primal};

/// The conjugation data of a harmonic basis (see the [module documentation](self)).
#[derive(Clone, Debug)]
pub struct HolomorphicBasis {
    /// Λ: ⋆ωᵢ = Σⱼ Λ\[i\]\[j\] ωⱼ.
    pub conjugation: Vec<Vec<f64>>,
    /// W\[i\]\[j\] = ∫_M ωᵢ ∧ ωⱼ (antisymmetric).
    pub wedge: Vec<Vec<f64>>,
    /// S\[i\]\[j\] = ∫_M ωᵢ ∧ ⋆ωⱼ = ⟨ωᵢ, ωⱼ⟩ (symmetric).
    pub wedge_star: Vec<Vec<f64>>,
    /// The conjugate forms ⋆ωᵢ = Σⱼ Λ\[i\]\[j\] ωⱼ (the imaginary parts of φᵢ = ωᵢ + √−1 ⋆ωᵢ).
    pub conjugates: Vec<Form<D1, Primal>>,
}

impl HolomorphicBasis {
    /// max |Λ² + I|: how far the discrete conjugation is from ⋆⋆ = −1.
    pub fn double_conjugation_error(&self) -> f64 {
        let l = &self.conjugation;
        let n = l.len();
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let v: f64 = (0..n).map(|k| l[i][k] * l[k][j]).sum();
                let want = if i == j { -1.0 } else { 0.0 };
                worst = worst.max((v - want).abs());
            }
        }
        worst
    }
}

/// The conjugates of a basis of harmonic 1-forms on a surface and the holomorphic basis
/// φᵢ = ωᵢ + √−1 ⋆ωᵢ (Gu 2024, (12)–(13); see the [module documentation](self)).
///
/// # Errors
/// [`TopologyError::SingularMatrix`] if the wedge matrix W is singular (the forms are not a
/// basis of the harmonic forms of a closed surface); the errors of the wedge products.
pub fn holomorphic_basis<G: Geometry>(
    calc: &Calculus<G, Dim2>,
    harmonic: &[Form<D1, Primal>],
) -> Result<HolomorphicBasis, TopologyError> {
    let n = harmonic.len();
    let mut wedge = vec![vec![0.0; n]; n];
    let mut wedge_star = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            if j > i {
                let w: f64 = calc
                    .wedge11(&harmonic[i], &harmonic[j])?
                    .values()
                    .iter()
                    .sum();
                wedge[i][j] = w;
                wedge[j][i] = -w;
            }
            if j >= i {
                let s = calc.wedge_star11(&harmonic[i], &harmonic[j])?;
                wedge_star[i][j] = s;
                wedge_star[j][i] = s;
            }
        }
    }
    // S = W Λᵀ
    let lt = dense_solve("wedge", &wedge, &wedge_star)?;
    let conjugation: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| lt[j][i]).collect()).collect();
    let conjugates = conjugation
        .iter()
        .map(|row| {
            let mut v = vec![0.0; calc.num_cells(1)];
            for (c, h) in row.iter().zip(harmonic) {
                for (x, y) in v.iter_mut().zip(h.values()) {
                    *x += c * y;
                }
            }
            calc.form::<D1, Primal>(v)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(HolomorphicBasis {
        conjugation,
        wedge,
        wedge_star,
        conjugates,
    })
}

/// A symplectic basis a₁..a_g, b₁..b_g of H₁(M; R) from the intersection matrix
/// Iᵢⱼ = γᵢ·γⱼ of 2g loops: rows of coefficients over the loops with aᵢ·bⱼ = δᵢⱼ,
/// aᵢ·aⱼ = bᵢ·bⱼ = 0 (symplectic Gram–Schmidt, pivoting on the largest |ω(u, v)|).
///
/// # Errors
/// [`TopologyError::SingularMatrix`] if the form I is degenerate (not a closed surface's
/// homology basis), [`TopologyError::Hodge`] if I is not square of even size.
#[allow(clippy::type_complexity)]
pub fn canonical_basis(
    intersection: &[Vec<f64>],
) -> Result<(Vec<Vec<f64>>, Vec<Vec<f64>>), TopologyError> {
    let n = intersection.len();
    if n % 2 == 1 || intersection.iter().any(|r| r.len() != n) {
        return Err(TopologyError::Hodge {
            what: "canonical basis",
            reason: format!("the intersection matrix must be square of even size, got {n} rows"),
        });
    }
    let form = |u: &[f64], v: &[f64]| -> f64 {
        let mut s = 0.0;
        for i in 0..n {
            if u[i] != 0.0 {
                for j in 0..n {
                    s += u[i] * intersection[i][j] * v[j];
                }
            }
        }
        s
    };
    let mut rest: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    while !rest.is_empty() {
        let u = rest.remove(0);
        let (k, val) = rest.iter().enumerate().map(|(k, v)| (k, form(&u, v))).fold(
            (usize::MAX, 0.0f64),
            |acc, x| {
                if x.1.abs() > acc.1.abs() { x } else { acc }
            },
        );
        if k == usize::MAX || val.abs() < 1e-9 {
            return Err(TopologyError::SingularMatrix {
                what: "intersection",
                n,
                pivot: a.len(),
                value: val.abs(),
            });
        }
        let v: Vec<f64> = rest.remove(k).iter().map(|x| x / val).collect();
        for w in &mut rest {
            let (wb, wa) = (form(w, &v), form(w, &u));
            for i in 0..n {
                w[i] += -wb * u[i] + wa * v[i];
            }
        }
        a.push(u);
        b.push(v);
    }
    Ok((a, b))
}

/// The Riemann period matrix τ = A⁻¹B of a closed surface (see the [module
/// documentation](self)).
#[derive(Clone, Debug)]
pub struct PeriodMatrix {
    /// The a-cycles as coefficient rows over the loops.
    pub a_cycles: Vec<Vec<f64>>,
    /// The b-cycles as coefficient rows over the loops.
    pub b_cycles: Vec<Vec<f64>>,
    /// Re τ (g × g).
    pub re: Vec<Vec<f64>>,
    /// Im τ (g × g).
    pub im: Vec<Vec<f64>>,
}

impl PeriodMatrix {
    /// max |τᵢⱼ − τⱼᵢ| (0 for the smooth period matrix). Im τ is symmetric by construction
    /// (see the [module documentation](self)), so this is the asymmetry of Re τ: a
    /// discretisation error, not a rounding error.
    pub fn symmetry_error(&self) -> f64 {
        let g = self.re.len();
        let mut e = 0.0f64;
        for i in 0..g {
            for j in 0..g {
                e = e
                    .max((self.re[i][j] - self.re[j][i]).abs())
                    .max((self.im[i][j] - self.im[j][i]).abs());
            }
        }
        e
    }

    /// The eigenvalues of the symmetric part of Im τ, ascending (all > 0 for a period matrix;
    /// NaN if the dense eigensolver does not converge).
    pub fn imaginary_eigenvalues(&self) -> Vec<f64> {
        let g = self.im.len();
        let sym: Vec<Vec<f64>> = (0..g)
            .map(|i| {
                (0..g)
                    .map(|j| 0.5 * (self.im[i][j] + self.im[j][i]))
                    .collect()
            })
            .collect();
        symmetric_eigenvalues(sym)
    }
}

/// The eigenvalues of a small symmetric matrix (faer's self-adjoint eigensolver), ascending;
/// NaN where the eigensolver does not converge (as for a matrix with NaN entries).
fn symmetric_eigenvalues(a: Vec<Vec<f64>>) -> Vec<f64> {
    let n = a.len();
    let m = faer::Mat::from_fn(n, n, |i, j| a[i][j]);
    let mut e = m
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .unwrap_or_else(|_| vec![f64::NAN; n]);
    e.sort_by(f64::total_cmp);
    e
}

/// The period matrix τ of a closed surface from its homology loops, their intersection
/// matrix, a harmonic basis and its conjugation (see the [module documentation](self)).
///
/// # Errors
/// [`TopologyError::SingularMatrix`] for a degenerate intersection form or a singular
/// normalisation system; [`TopologyError::Hodge`] for mismatched sizes; the errors of
/// [`period_matrix`].
pub fn riemann_period_matrix<F: EdgeValues>(
    loops: &[EdgePath],
    intersection: &[Vec<f64>],
    harmonic: &[F],
    holomorphic: &HolomorphicBasis,
) -> Result<PeriodMatrix, TopologyError> {
    let n = loops.len();
    if harmonic.len() != n || holomorphic.conjugation.len() != n {
        return Err(TopologyError::Hodge {
            what: "period matrix",
            reason: format!(
                "{n} loops need {n} harmonic forms, got {} (conjugation {})",
                harmonic.len(),
                holomorphic.conjugation.len()
            ),
        });
    }
    let g = n / 2;
    let (a, b) = canonical_basis(intersection)?;
    let p = period_matrix(loops, harmonic)?; // p[l][k] = ∫_{γ_l} ω_k
    let lam = &holomorphic.conjugation;
    // periods of a cycle c (coefficients over loops) of ω_k and of ⋆ω_k
    let per = |c: &[f64]| -> (Vec<f64>, Vec<f64>) {
        let w: Vec<f64> = (0..n)
            .map(|k| (0..n).map(|l| c[l] * p[l][k]).sum())
            .collect();
        let sw: Vec<f64> = (0..n)
            .map(|k| (0..n).map(|l| lam[k][l] * w[l]).sum())
            .collect();
        (w, sw)
    };
    // rows: ∫_{a_j} ω (j < g), ∫_{a_j} ⋆ω (j < g); unknowns x_k (ω = Σ x_k ω_k)
    let mut m = Vec::with_capacity(n);
    let mut conj = Vec::with_capacity(g);
    for aj in &a {
        let (w, sw) = per(aj);
        m.push(w);
        conj.push(sw);
    }
    m.extend(conj);
    let rhs: Vec<Vec<f64>> = (0..n)
        .map(|r| (0..g).map(|i| if r == i { 1.0 } else { 0.0 }).collect())
        .collect();
    let x = dense_solve("a-period normalisation", &m, &rhs)?; // x[k][i]
    let mut re = vec![vec![0.0; g]; g];
    let mut im = vec![vec![0.0; g]; g];
    for (j, bj) in b.iter().enumerate() {
        let (w, sw) = per(bj);
        for i in 0..g {
            re[i][j] = (0..n).map(|k| x[k][i] * w[k]).sum();
            im[i][j] = (0..n).map(|k| x[k][i] * sw[k]).sum();
        }
    }
    Ok(PeriodMatrix {
        a_cycles: a,
        b_cycles: b,
        re,
        im,
    })
}
