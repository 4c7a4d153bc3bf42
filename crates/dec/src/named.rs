//! Operators by name, for command lines and bindings: the same matrices as the typed API.
//!
//! One registry holds them: the table [`BUILTINS`] of the built-in operators (name pattern,
//! description, builder), from which [`OPERATOR_NAMES`], [`Calculus::operator_by_name`] and
//! `stokes operator --list` all read, plus the operators a user registers on a calculus
//! with [`Calculus::register_operator`] (cached like the built-in ones, listed by
//! [`Calculus::operator_names`]). Adding a built-in operator is one entry of the table.

use crate::DecError;
use crate::calculus::Calculus;
use crate::degree::Dimension;
use crate::geometry::Geometry;
use crate::matrix::Matrix;
use crate::operator::{Operator, Space};
use std::sync::{Arc, PoisonError};

/// Which cells index the rows or the columns of a named operator: the primal cells of a
/// degree (dual j-forms are indexed by the primal (n−j)-cells).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellIndex {
    /// The degree of the indexing primal cells.
    pub degree: usize,
    /// True when the entries are values of a dual form.
    pub dual: bool,
}

impl CellIndex {
    /// The cells indexing a form of the space `S` in dimension `n`: the primal k-cells of a
    /// primal k-form, the primal (n−k)-cells of a dual k-form.
    pub fn of_space<S: Space>(n: usize) -> CellIndex {
        if S::IS_DUAL {
            CellIndex {
                degree: n - S::DEGREE,
                dual: true,
            }
        } else {
            CellIndex {
                degree: S::DEGREE,
                dual: false,
            }
        }
    }
}

/// "primal k-cells" or "dual cells of the primal k-cells".
impl std::fmt::Display for CellIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.dual {
            write!(f, "dual cells of the primal {}-cells", self.degree)
        } else {
            write!(f, "primal {}-cells", self.degree)
        }
    }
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

/// The matrix builders of a calculus, without its type parameters: what the table of
/// built-in operators calls.
trait Builders {
    fn n(&self) -> usize;
    fn unsupported(&self, name: &str, reason: String) -> DecError;
    fn d(&self, k: usize) -> Arc<Matrix>;
    fn dual_d(&self, j: usize) -> Arc<Matrix>;
    fn star(&self, k: usize) -> Result<Arc<Matrix>, DecError>;
    fn star_inv(&self, k: usize) -> Result<Arc<Matrix>, DecError>;
    fn codiff(&self, k: usize) -> Result<Arc<Matrix>, DecError>;
    fn laplacian(&self, k: usize) -> Result<Arc<Matrix>, DecError>;
    fn m01(&self) -> Result<Arc<Matrix>, DecError>;
    fn whitney_mass1(&self) -> Result<Matrix, DecError>;
    fn wedge01(&self, beta: &[f64]) -> Result<Matrix, DecError>;
    fn wedge11(&self, beta: &[f64]) -> Result<Matrix, DecError>;
}

impl<G: Geometry, N: Dimension> Builders for Calculus<G, N> {
    fn n(&self) -> usize {
        N::N
    }
    fn unsupported(&self, name: &str, reason: String) -> DecError {
        DecError::Unsupported {
            operator: name.to_string(),
            dual: self.dual_name().to_string(),
            reason,
        }
    }
    fn d(&self, k: usize) -> Arc<Matrix> {
        self.d_shared(k)
    }
    fn dual_d(&self, j: usize) -> Arc<Matrix> {
        self.dual_d_matrix(j)
    }
    fn star(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        self.star_matrix(k)
    }
    fn star_inv(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        self.star_inv_matrix(k)
    }
    fn codiff(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        self.codiff_matrix(k)
    }
    fn laplacian(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        self.laplacian_matrix(k)
    }
    fn m01(&self) -> Result<Arc<Matrix>, DecError> {
        self.m01_matrix()
    }
    fn whitney_mass1(&self) -> Result<Matrix, DecError> {
        self.whitney_mass1_matrix()
    }
    fn wedge01(&self, beta: &[f64]) -> Result<Matrix, DecError> {
        self.wedge_operator01_matrix(beta)
    }
    fn wedge11(&self, beta: &[f64]) -> Result<Matrix, DecError> {
        if N::N < 2 {
            return Err(unknown_form_operator(self, "wedge11"));
        }
        self.wedge_operator11_matrix(beta)
    }
}

/// The degrees a built-in operator takes: `min ≤ k ≤ n − below_n`, and the message naming
/// the range (`{n}` stands for the dimension).
#[derive(Clone, Copy, Debug)]
struct DegreeRange {
    min: usize,
    below_n: usize,
    needs: &'static str,
}

/// One built-in operator: its name (with `k` for a degree digit between `prefix` and
/// `suffix` when `degrees` is set), its description and its builder.
#[derive(Clone, Copy)]
pub struct Builtin {
    prefix: &'static str,
    suffix: &'static str,
    degrees: Option<DegreeRange>,
    /// The name as listed (`dk`, `stark-inv`, `laplacian`, …).
    pub name: &'static str,
    /// The one-line description.
    pub description: &'static str,
    build: fn(&dyn Builders, usize) -> Result<NamedOperator, DecError>,
}

impl std::fmt::Debug for Builtin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Builtin({})", self.name)
    }
}

impl Builtin {
    /// The degree in `name` if this entry is called so (`None` if not this entry; `Some(0)`
    /// for an entry without degree).
    fn matches(&self, name: &str) -> Option<usize> {
        match self.degrees {
            None => (name == self.prefix).then_some(0),
            Some(_) => parse_degree(name, self.prefix, self.suffix),
        }
    }
}

const fn p(degree: usize) -> CellIndex {
    CellIndex {
        degree,
        dual: false,
    }
}

/// The cells indexing dual j-forms in dimension n.
const fn dl(n: usize, j: usize) -> CellIndex {
    CellIndex {
        degree: n - j,
        dual: true,
    }
}

fn out(matrix: Arc<Matrix>, rows: CellIndex, cols: CellIndex) -> Result<NamedOperator, DecError> {
    Ok(NamedOperator { matrix, rows, cols })
}

const fn with_degree(
    prefix: &'static str,
    suffix: &'static str,
    name: &'static str,
    degrees: DegreeRange,
    description: &'static str,
    build: fn(&dyn Builders, usize) -> Result<NamedOperator, DecError>,
) -> Builtin {
    Builtin {
        prefix,
        suffix,
        degrees: Some(degrees),
        name,
        description,
        build,
    }
}

const fn fixed(
    name: &'static str,
    description: &'static str,
    build: fn(&dyn Builders, usize) -> Result<NamedOperator, DecError>,
) -> Builtin {
    Builtin {
        prefix: name,
        suffix: "",
        degrees: None,
        name,
        description,
        build,
    }
}

const BELOW_N: DegreeRange = DegreeRange {
    min: 0,
    below_n: 1,
    needs: "d_k needs k < {n}",
};
const UP_TO_N: DegreeRange = DegreeRange {
    min: 0,
    below_n: 0,
    needs: "⋆_k needs k ≤ {n}",
};

/// The built-in operators, in the order `stokes operator --list` shows them: the one place
/// that names, describes and builds each of them.
pub const BUILTINS: &[Builtin] = &[
    with_degree(
        "d",
        "",
        "dk",
        BELOW_N,
        "exterior derivative d_k = ∂_{k+1}ᵀ on primal k-forms (k < n)",
        |c, k| out(c.d(k), p(k + 1), p(k)),
    ),
    with_degree(
        "dual-d",
        "",
        "dual-dk",
        DegreeRange {
            needs: "dual d_j needs j < {n}",
            ..BELOW_N
        },
        "dual exterior derivative (−1)^{n−k} ∂_{n−k} on dual k-forms (k < n)",
        |c, j| out(c.dual_d(j), dl(c.n(), j + 1), dl(c.n(), j)),
    ),
    with_degree(
        "star",
        "",
        "stark",
        UP_TO_N,
        "Hodge star ⋆_k = diag(|⋆σ|/|σ|), primal k → dual n−k",
        |c, k| out(c.star(k)?, dl(c.n(), c.n() - k), p(k)),
    ),
    with_degree(
        "star",
        "-inv",
        "stark-inv",
        UP_TO_N,
        "inverse Hodge star ⋆_k⁻¹, dual n−k → primal k",
        |c, k| out(c.star_inv(k)?, p(k), dl(c.n(), c.n() - k)),
    ),
    with_degree(
        "codiff",
        "",
        "codiffk",
        DegreeRange {
            min: 1,
            below_n: 0,
            needs: "δ_k needs 1 ≤ k ≤ {n}",
        },
        "codifferential δ_k = ⋆_{k−1}⁻¹ d_{k−1}ᵀ ⋆_k (1 ≤ k ≤ n)",
        |c, k| out(c.codiff(k)?, p(k - 1), p(k)),
    ),
    with_degree(
        "hodge-laplacian",
        "",
        "hodge-laplaciank",
        DegreeRange {
            needs: "Δ_k needs k ≤ {n}",
            ..UP_TO_N
        },
        "Laplace–de Rham Δ_k = dδ + δd, positive semidefinite",
        |c, k| out(c.laplacian(k)?, p(k), p(k)),
    ),
    fixed(
        "laplacian",
        "bare cotangent Laplacian d₀ᵀ ⋆₁ d₀ (no ⋆₀⁻¹, no boundary condition)",
        |c, _| {
            let d0 = c.d(0);
            let m = d0.transpose()?.compose(&*c.star(1)?)?.compose(&d0)?;
            out(Arc::new(m), dl(c.n(), c.n()), p(0))
        },
    ),
    fixed(
        "mass",
        "mass matrix ⋆₀ (circumcentric, barycentric lumped or mixed Voronoi)",
        |c, _| out(c.star(0)?, dl(c.n(), c.n()), p(0)),
    ),
    fixed("gradient", "d₀", |c, _| out(c.d(0), p(1), p(0))),
    fixed("divergence", "−δ₁", |c, _| {
        out(Arc::new(c.codiff(1)?.scale(-1.0)), p(0), p(1))
    }),
    fixed("curl", "⋆₂ d₁ (n ≥ 2)", |c, _| {
        if c.n() < 2 {
            return Err(unknown_operator(c, "curl"));
        }
        let m = c.star(2)?.compose(&c.d(1))?;
        out(Arc::new(m), dl(c.n(), c.n() - 2), p(1))
    }),
    fixed("m01", "vertex-to-edge averaging ½|d₀|", |c, _| {
        out(c.m01()?, p(1), p(0))
    }),
    fixed(
        "whitney-mass1",
        "Whitney (Galerkin) 1-form mass matrix ∫ W_a · W_b, primal 1 → dual 1 (triangle surfaces)",
        |c, _| out(Arc::new(c.whitney_mass1()?), dl(c.n(), c.n() - 1), p(1)),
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

/// The `(name, description)` pairs of a table of built-ins, at compile time (a macro, as
/// the two tables have different types and const fns cannot be generic over their fields).
macro_rules! names_of {
    ($table:expr) => {{
        const L: usize = $table.len();
        let mut names = [("", ""); L];
        let mut i = 0;
        while i < L {
            names[i] = ($table[i].name, $table[i].description);
            i += 1;
        }
        names
    }};
}

/// The operator names with a one-line description; `k` stands for a degree digit (the
/// names and descriptions of [`BUILTINS`]).
pub const OPERATOR_NAMES: &[(&str, &str)] = &names_of!(BUILTINS);

fn parse_degree(name: &str, prefix: &str, suffix: &str) -> Option<usize> {
    let mid = name.strip_prefix(prefix)?.strip_suffix(suffix)?;
    if mid.len() == 1 {
        mid.parse().ok()
    } else {
        None
    }
}

fn unknown_operator(c: &dyn Builders, name: &str) -> DecError {
    c.unsupported(
        name,
        "unknown operator name (stokes operator --list shows them)".to_string(),
    )
}

/// An operator a user defines, registered by type with
/// [`Calculus::register_operator`]: its name, description, domain, codomain and builder.
///
/// The builder is a function of the calculus alone (no state), so a calculus holds only a
/// function pointer per registered operator: it keeps no data of the builder alive and
/// borrows nothing beyond what the calculus itself borrows.
///
/// ```
/// use stokes_dec::{Calculus, DecError, Dim2, D0, D1, Form, Geometry, Operator, OperatorBuilder, Primal};
/// /// dδ on primal 1-forms: the exact part of the 1-form Laplacian.
/// struct DCodiff;
/// impl<G: Geometry> OperatorBuilder<G, Dim2> for DCodiff {
///     const NAME: &'static str = "d-codiff1";
///     const DESCRIPTION: &'static str = "dδ on primal 1-forms";
///     type Input = Form<D1, Primal>;
///     type Output = Form<D1, Primal>;
///     fn build(c: &Calculus<G, Dim2>) -> Result<Operator<Self::Input, Self::Output>, DecError> {
///         let Ok(d0) = c.d::<D0>();
///         d0.compose(&c.codifferential::<D1>()?)
///     }
/// }
/// let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
/// calc.register_operator::<DCodiff>().unwrap();
/// let op = calc.operator_by_name("d-codiff1").unwrap();
/// assert_eq!(op.matrix.nrows(), calc.num_cells(1));
/// let typed = calc.named_operator::<Form<D1, Primal>, Form<D1, Primal>>("d-codiff1").unwrap();
/// assert_eq!(typed.matrix().ncols(), calc.num_cells(1));
/// assert!(calc.operator_names().iter().any(|(n, _)| n == "d-codiff1"));
/// ```
pub trait OperatorBuilder<G: Geometry, N: Dimension> {
    /// The name it is found by (non-empty, no white space, not a built-in name).
    const NAME: &'static str;
    /// The one-line description listed with the name.
    const DESCRIPTION: &'static str;
    /// The domain.
    type Input: Space;
    /// The codomain.
    type Output: Space;
    /// Builds the operator (called once per calculus; the result is cached).
    ///
    /// # Errors
    /// Whatever building it reports.
    fn build(calc: &Calculus<G, N>) -> Result<Operator<Self::Input, Self::Output>, DecError>;
}

/// An operator registered on a calculus: its name, description, the cells indexing its rows
/// and columns, and its (stateless) builder.
pub(crate) struct Registered<G: Geometry, N: Dimension> {
    name: &'static str,
    description: &'static str,
    rows: CellIndex,
    cols: CellIndex,
    build: fn(&Calculus<G, N>) -> Result<Arc<Matrix>, DecError>,
}

impl<G: Geometry, N: Dimension> Clone for Registered<G, N> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<G: Geometry, N: Dimension> Copy for Registered<G, N> {}

fn erased<G: Geometry, N: Dimension, B: OperatorBuilder<G, N>>(
    calc: &Calculus<G, N>,
) -> Result<Arc<Matrix>, DecError> {
    Ok(B::build(calc)?.shared_matrix())
}

impl<G: Geometry, N: Dimension> Calculus<G, N> {
    /// The operator called `name`: a built-in one (see [`OPERATOR_NAMES`]: `d0`, `star1`,
    /// `star1-inv`, `codiff2`, `hodge-laplacian1`, `laplacian`, `mass`, `m01`, …) or one
    /// registered with [`register_operator`](Self::register_operator).
    ///
    /// # Errors
    /// [`DecError::Unsupported`] for an unknown name or a degree out of range, and whatever
    /// building the operator reports.
    pub fn operator_by_name(&self, name: &str) -> Result<NamedOperator, DecError> {
        let n = N::N;
        for entry in BUILTINS {
            let Some(k) = entry.matches(name) else {
                continue;
            };
            if let Some(r) = entry.degrees {
                if k < r.min || k + r.below_n > n {
                    let reason = r.needs.replace("{n}", &n.to_string());
                    return Err(self.unsupported(name, reason));
                }
            }
            return (entry.build)(self, k);
        }
        if let Some(r) = self.registered_operator(name) {
            let matrix = self.cached_named(r.name, || (r.build)(self))?;
            return out(matrix, r.rows, r.cols);
        }
        Err(unknown_operator(self, name))
    }

    /// The operator called `name` (as [`operator_by_name`](Self::operator_by_name)) as a
    /// typed map `A → B`.
    ///
    /// # Errors
    /// As [`operator_by_name`](Self::operator_by_name); [`DecError::Unsupported`] if the
    /// operator does not map `A` to `B`.
    pub fn named_operator<A: Space, B: Space>(
        &self,
        name: &str,
    ) -> Result<Operator<A, B>, DecError> {
        let op = self.operator_by_name(name)?;
        let (rows, cols) = (
            CellIndex::of_space::<B>(N::N),
            CellIndex::of_space::<A>(N::N),
        );
        if op.rows != rows || op.cols != cols {
            return Err(self.unsupported(
                name,
                format!(
                    "it maps {} to {}, not {} to {}",
                    op.cols, op.rows, cols, rows
                ),
            ));
        }
        Ok(Operator::from_matrix(op.matrix, self.id()))
    }

    /// Registers the operator `B` (see [`OperatorBuilder`]): built on first request, then
    /// cached like the built-in ones; [`operator_by_name`](Self::operator_by_name) and
    /// [`named_operator`](Self::named_operator) return it and
    /// [`operator_names`](Self::operator_names) lists it after the built-in ones.
    ///
    /// # Errors
    /// [`DecError::OperatorName`] for an empty name, one with white space, or one already
    /// taken (by a built-in operator or an earlier registration).
    pub fn register_operator<B: OperatorBuilder<G, N>>(&self) -> Result<(), DecError> {
        let name = B::NAME;
        let refuse = |reason: &'static str| {
            Err(DecError::OperatorName {
                name: name.to_string(),
                reason,
            })
        };
        if name.is_empty() || name.chars().any(char::is_whitespace) {
            return refuse("a name is non-empty and has no white space");
        }
        if BUILTINS.iter().any(|b| b.matches(name).is_some()) {
            return refuse("it is the name of a built-in operator");
        }
        let entry = Registered {
            name,
            description: B::DESCRIPTION,
            rows: CellIndex::of_space::<B::Output>(N::N),
            cols: CellIndex::of_space::<B::Input>(N::N),
            build: erased::<G, N, B>,
        };
        let mut all = self
            .registered()
            .write()
            .unwrap_or_else(PoisonError::into_inner);
        if all.iter().any(|r| r.name == name) {
            return refuse("an operator of this name is already registered");
        }
        all.push(entry);
        Ok(())
    }

    /// Every operator name with its description: the built-in ones ([`OPERATOR_NAMES`],
    /// `k` standing for a degree digit), then the registered ones in registration order.
    pub fn operator_names(&self) -> Vec<(String, String)> {
        let mut names: Vec<(String, String)> = OPERATOR_NAMES
            .iter()
            .map(|(n, d)| (n.to_string(), d.to_string()))
            .collect();
        let all = self
            .registered()
            .read()
            .unwrap_or_else(PoisonError::into_inner);
        names.extend(
            all.iter()
                .map(|r| (r.name.to_string(), r.description.to_string())),
        );
        names
    }

    /// The registration called `name` (the registry is only locked to push or copy an entry,
    /// so a poisoned lock still holds consistent entries).
    fn registered_operator(&self, name: &str) -> Option<Registered<G, N>> {
        let all = self
            .registered()
            .read()
            .unwrap_or_else(PoisonError::into_inner);
        all.iter().find(|r| r.name == name).copied()
    }
}

/// One built-in operator that needs a given primal form β (name, description, builder).
#[derive(Clone, Copy)]
pub struct FormBuiltin {
    /// The name.
    pub name: &'static str,
    /// The one-line description.
    pub description: &'static str,
    build: fn(&dyn Builders, &[f64]) -> Result<NamedOperator, DecError>,
}

impl std::fmt::Debug for FormBuiltin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FormBuiltin({})", self.name)
    }
}

/// The built-in operators that need a given primal form β: the one place that names,
/// describes and builds them.
pub const FORM_BUILTINS: &[FormBuiltin] = &[
    FormBuiltin {
        name: "wedge01",
        description: "f ↦ f ∧ β for a primal 1-form β: diag(β) M01 (primal 0 → primal 1)",
        build: |c, b| out(Arc::new(c.wedge01(b)?), p(1), p(0)),
    },
    FormBuiltin {
        name: "wedge11",
        description: "α ↦ α ∧ β for a primal 1-form β: Hirani's wedge on triangles (primal 1 → primal 2)",
        build: |c, b| out(Arc::new(c.wedge11(b)?), p(2), p(1)),
    },
];

/// The operators that need a given primal form β (one value per cell of its degree), with a
/// one-line description: see [`Calculus::operator_by_name_with_form`] (the names and
/// descriptions of [`FORM_BUILTINS`]).
pub const FORM_OPERATOR_NAMES: &[(&str, &str)] = &names_of!(FORM_BUILTINS);

fn unknown_form_operator(c: &dyn Builders, name: &str) -> DecError {
    c.unsupported(
        name,
        "unknown operator name for a given form (wedge01, wedge11)".to_string(),
    )
}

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
        if let Some(i) = beta.iter().position(|v| !v.is_finite()) {
            return Err(DecError::NonFinite {
                what: "the form β",
                index: i,
            });
        }
        match FORM_BUILTINS.iter().find(|b| b.name == name) {
            Some(b) => (b.build)(self, beta),
            None => Err(unknown_form_operator(self, name)),
        }
    }
}
