//! Operators by name, for command lines and bindings: the same matrices as the typed API.

use crate::DecError;
use crate::calculus::Calculus;
use crate::degree::Dimension;
use crate::geometry::Geometry;
use crate::matrix::Matrix;
use std::sync::Arc;

/// Which cells index the rows or the columns of a named operator: the primal cells of a
/// degree (dual j-forms are indexed by the primal (n−j)-cells).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellIndex {
    /// The degree of the indexing primal cells.
    pub degree: usize,
    /// True when the entries are values of a dual form.
    pub dual: bool,
}

/// A named operator's matrix and what indexes it.
#[derive(Clone, Debug)]
pub struct NamedOperator {
    /// The matrix.
    pub matrix: Arc<Matrix>,
    /// What the rows are.
    pub rows: CellIndex,
    /// What the columns are.
    pub cols: CellIndex,
}

/// The operator names with a one-line description; `k` stands for a degree digit.
pub const OPERATOR_NAMES: &[(&str, &str)] = &[
    (
        "dk",
        "exterior derivative d_k = ∂_{k+1}ᵀ on primal k-forms (k < n)",
    ),
    (
        "dual-dk",
        "dual exterior derivative (−1)^{n−k} ∂_{n−k} on dual k-forms (k < n)",
    ),
    (
        "stark",
        "Hodge star ⋆_k = diag(|⋆σ|/|σ|), primal k → dual n−k",
    ),
    ("stark-inv", "inverse Hodge star ⋆_k⁻¹, dual n−k → primal k"),
    (
        "codiffk",
        "codifferential δ_k = ⋆_{k−1}⁻¹ d_{k−1}ᵀ ⋆_k (1 ≤ k ≤ n)",
    ),
    (
        "hodge-laplaciank",
        "Laplace–de Rham Δ_k = dδ + δd, positive semidefinite",
    ),
    (
        "laplacian",
        "bare cotangent Laplacian d₀ᵀ ⋆₁ d₀ (no ⋆₀⁻¹, no boundary condition)",
    ),
    (
        "mass",
        "mass matrix ⋆₀ (circumcentric, barycentric lumped or mixed Voronoi)",
    ),
    ("gradient", "d₀"),
    ("divergence", "−δ₁"),
    ("curl", "⋆₂ d₁ (n ≥ 2)"),
    ("m01", "vertex-to-edge averaging ½|d₀|"),
    (
        "whitney-mass1",
        "Whitney (Galerkin) 1-form mass matrix ∫ W_a · W_b, primal 1 → dual 1 (triangle surfaces)",
    ),
];

/// The operators a calculus on an intrinsic triangulation provides in the input's indexing:
/// those indexed by vertices only (its edges and triangles are not the input's).
pub const VERTEX_OPERATOR_NAMES: &[&str] = &[
    "laplacian",
    "mass",
    "star0",
    "star0-inv",
    "hodge-laplacian0",
];

fn parse_degree(name: &str, prefix: &str, suffix: &str) -> Option<usize> {
    let mid = name.strip_prefix(prefix)?.strip_suffix(suffix)?;
    if mid.len() == 1 {
        mid.parse().ok()
    } else {
        None
    }
}

impl<G: Geometry, N: Dimension> Calculus<G, N> {
    /// The operator called `name` (see [`OPERATOR_NAMES`]: `d0`, `star1`, `star1-inv`,
    /// `codiff2`, `hodge-laplacian1`, `laplacian`, `mass`, `m01`, …).
    ///
    /// # Errors
    /// [`DecError::Unsupported`] for an unknown name or a degree out of range, and whatever
    /// building the operator reports.
    pub fn operator_by_name(&self, name: &str) -> Result<NamedOperator, DecError> {
        let n = N::N;
        let p = |degree| CellIndex {
            degree,
            dual: false,
        };
        let dl = |j: usize| CellIndex {
            degree: n - j,
            dual: true,
        };
        let unknown = |why: String| DecError::Unsupported {
            operator: name.to_string(),
            dual: self.dual_name().to_string(),
            reason: why,
        };
        let out = |matrix, rows, cols| Ok(NamedOperator { matrix, rows, cols });
        if let Some(j) = parse_degree(name, "dual-d", "") {
            if j >= n {
                return Err(unknown(format!("dual d_j needs j < {n}")));
            }
            return out(self.dual_d_matrix(j)?, dl(j + 1), dl(j));
        }
        if let Some(k) = parse_degree(name, "d", "") {
            if k >= n {
                return Err(unknown(format!("d_k needs k < {n}")));
            }
            return out(self.d_matrix(k)?, p(k + 1), p(k));
        }
        if let Some(k) = parse_degree(name, "star", "-inv") {
            if k > n {
                return Err(unknown(format!("⋆_k needs k ≤ {n}")));
            }
            return out(self.star_inv_matrix(k)?, p(k), dl(n - k));
        }
        if let Some(k) = parse_degree(name, "star", "") {
            if k > n {
                return Err(unknown(format!("⋆_k needs k ≤ {n}")));
            }
            return out(self.star_matrix(k)?, dl(n - k), p(k));
        }
        if let Some(k) = parse_degree(name, "codiff", "") {
            if k == 0 || k > n {
                return Err(unknown(format!("δ_k needs 1 ≤ k ≤ {n}")));
            }
            return out(self.codiff_matrix(k)?, p(k - 1), p(k));
        }
        if let Some(k) = parse_degree(name, "hodge-laplacian", "") {
            if k > n {
                return Err(unknown(format!("Δ_k needs k ≤ {n}")));
            }
            return out(self.laplacian_matrix(k)?, p(k), p(k));
        }
        match name {
            "laplacian" => {
                let d0 = self.d_matrix(0)?;
                let m = d0
                    .transpose()?
                    .compose(&*self.star_matrix(1)?)?
                    .compose(&d0)?;
                out(Arc::new(m), dl(n), p(0))
            }
            "mass" => out(self.star_matrix(0)?, dl(n), p(0)),
            "gradient" => out(self.d_matrix(0)?, p(1), p(0)),
            "divergence" => out(Arc::new(self.codiff_matrix(1)?.scale(-1.0)), p(0), p(1)),
            "curl" if n >= 2 => {
                let m = self.star_matrix(2)?.compose(&*self.d_matrix(1)?)?;
                out(Arc::new(m), dl(n - 2), p(1))
            }
            "m01" => out(self.m01_matrix()?, p(1), p(0)),
            "whitney-mass1" => out(Arc::new(self.whitney_mass1_matrix()?), dl(n - 1), p(1)),
            _ => Err(unknown(
                "unknown operator name (stokes operator --list shows them)".to_string(),
            )),
        }
    }
}

/// The operators that need a given primal form β (one value per cell of its degree), with a
/// one-line description: see [`Calculus::operator_by_name_with_form`].
pub const FORM_OPERATOR_NAMES: &[(&str, &str)] = &[
    (
        "wedge01",
        "f ↦ f ∧ β for a primal 1-form β: diag(β) M01 (primal 0 → primal 1)",
    ),
    (
        "wedge11",
        "α ↦ α ∧ β for a primal 1-form β: Hirani's wedge on triangles (primal 1 → primal 2)",
    ),
];

impl<G: Geometry, N: Dimension> Calculus<G, N> {
    /// The operator called `name` that depends on a primal form β given by its values (see
    /// [`FORM_OPERATOR_NAMES`]): `wedge01` (f ↦ f ∧ β, the matrix of
    /// [`wedge_operator01`](Calculus::wedge_operator01)) and `wedge11` (α ↦ α ∧ β, the
    /// matrix of [`wedge_operator11`](Calculus::wedge_operator11)), β a primal 1-form.
    ///
    /// # Errors
    /// [`DecError::Unsupported`] for an unknown name or `wedge11` on a non-simplicial complex
    /// or with n < 2; [`DecError::LengthMismatch`] if β has not one value per edge;
    /// [`DecError::NonFinite`] naming the first non-finite value of β.
    pub fn operator_by_name_with_form(
        &self,
        name: &str,
        beta: &[f64],
    ) -> Result<NamedOperator, DecError> {
        let p = |degree| CellIndex {
            degree,
            dual: false,
        };
        if let Some(i) = beta.iter().position(|v| !v.is_finite()) {
            return Err(DecError::NonFinite {
                what: "the form β",
                index: i,
            });
        }
        let out = |matrix: Matrix, rows, cols| {
            Ok(NamedOperator {
                matrix: Arc::new(matrix),
                rows,
                cols,
            })
        };
        match name {
            "wedge01" => out(self.wedge_operator01_matrix(beta)?, p(1), p(0)),
            "wedge11" if N::N >= 2 => out(self.wedge_operator11_matrix(beta)?, p(2), p(1)),
            _ => Err(DecError::Unsupported {
                operator: name.to_string(),
                dual: self.dual_name().to_string(),
                reason: "unknown operator name for a given form (wedge01, wedge11)".to_string(),
            }),
        }
    }
}
