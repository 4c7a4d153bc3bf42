//! The calculus: a complex, its metric and its dual, building every operator on request.

use crate::DecError;
use crate::degree::{D0, D1, D2, Degree, Dimension, Dual, InDim, Pred, Primal, Primality, Succ};
use crate::dual::{Circumcentric, DualStructure, Volumes};
use crate::form::Form;
use crate::geometry::Geometry;
use crate::matrix::Matrix;
use crate::named::Registered;
use crate::operator::{Operator, Space};
use std::collections::HashMap;
use std::convert::Infallible;
use std::marker::PhantomData;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock, PoisonError, RwLock};

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// The operators a calculus caches, by kind and degree (or, for a registered operator, by
/// name).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Key {
    D(usize),
    DualD(usize),
    Star(usize),
    StarInv(usize),
    Codiff(usize),
    Laplacian(usize),
    M01,
    Named(String),
}

/// Discrete exterior calculus on one complex of dimension `N::N`: the complex with its metric
/// ([`Geometry`]) and a [`DualStructure`] (circumcentric by default).
///
/// Every operator is built on first request from the signed incidence of the complex and the
/// volumes of the dual structure, then cached (requests return a shared handle). All operators
/// are typed maps between [`Form`] spaces.
///
/// # Conventions
/// - dₖ = ∂ₖ₊₁ᵀ (exact integers), so d∘d = 0 exactly.
/// - ⋆ₖ = diag(|⋆σ| / |σ|): primal k-forms → dual (n−k)-forms (⋆₀ = dual areas, ⋆₁ the
///   cotangent weights ½(cot α + cot β) on triangle meshes, ⋆ₙ = 1/|σ|, as in PyDEC).
/// - The dual exterior derivative on dual j-forms is d̃ⱼ = (−1)ⁿ⁻ʲ ∂ₙ₋ⱼ (Hirani 2003), the
///   dual Hodge star ⋆̃ = (−1)ᵏ⁽ⁿ⁻ᵏ⁾ ⋆⁻¹ so that ⋆̃⋆ = (−1)ᵏ⁽ⁿ⁻ᵏ⁾ as in the smooth case.
/// - The codifferential δₖ = (−1)ⁿ⁽ᵏ⁺¹⁾⁺¹ ⋆̃ d̃ ⋆ = ⋆ₖ₋₁⁻¹ dₖ₋₁ᵀ ⋆ₖ is the adjoint of d for
///   the inner products ⟨α, β⟩ = αᵀ⋆β, and Δₖ = dδ + δd is **positive** semidefinite
///   (the MIT DEC lecture 2019 and libigl write the negative one: libigl's cotmatrix is −d₀ᵀ⋆₁d₀).
/// - Dual cells of boundary cells are clipped to the complex (no boundary terms are added):
///   the bare Laplacian d₀ᵀ⋆₁d₀ then carries natural (Neumann) boundary conditions; Dirichlet
///   conditions are imposed by [`solve_dirichlet`](crate::solve::solve_dirichlet).
///
/// ```
/// use stokes_dec::{Calculus, Dim2, D0, D1, Primal};
/// use stokes_complex::generators;
/// let calc = Calculus::<_, Dim2>::new(generators::icosphere(2).unwrap()).unwrap();
/// let d0 = calc.d::<D0>().unwrap();
/// let d1 = calc.d::<D1>().unwrap();
/// let f = calc.form::<D0, Primal>((0..calc.num_cells(0)).map(|i| i as f64).collect()).unwrap();
/// let ddf = &d1 * &(&d0 * &f);
/// assert!(ddf.max_abs() == 0.0); // d∘d = 0, exactly
/// let lap = calc.laplace_de_rham::<D0>().unwrap(); // Δ₀ = δ₁d₀ = ⋆₀⁻¹ d₀ᵀ ⋆₁ d₀
/// let one = calc.form::<D0, Primal>(vec![1.0; calc.num_cells(0)]).unwrap();
/// assert!((&lap * &one).max_abs() < 1e-12);
/// ```
pub struct Calculus<G: Geometry, N: Dimension> {
    geometry: G,
    dual: Arc<dyn DualStructure>,
    id: u64,
    volumes: OnceLock<Result<Volumes, DecError>>,
    cache: Mutex<HashMap<Key, Arc<Matrix>>>,
    registered: RwLock<Vec<Registered<G, N>>>,
    _n: PhantomData<N>,
}

impl<G: Geometry, N: Dimension> std::fmt::Debug for Calculus<G, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Calculus(dim {}, cells {:?}, {} dual)",
            N::N,
            self.geometry.cell_counts(),
            self.dual.name()
        )
    }
}

impl<G: Geometry, N: Dimension> Calculus<G, N> {
    /// The calculus with the circumcentric dual.
    ///
    /// # Errors
    /// [`DecError::DimensionMismatch`] if the complex's dimension is not `N::N`.
    pub fn new(geometry: G) -> Result<Self, DecError> {
        Self::with_dual(geometry, Circumcentric)
    }

    /// The calculus with a chosen dual structure.
    ///
    /// # Errors
    /// [`DecError::DimensionMismatch`] if the complex's dimension is not `N::N`;
    /// [`DecError::Complex`] if it does not provide its boundary operators ∂₁ … ∂ₙ (which is
    /// what makes [`d`](Self::d) and [`dual_d`](Self::dual_d) infallible).
    pub fn with_dual(geometry: G, dual: impl DualStructure + 'static) -> Result<Self, DecError> {
        if geometry.dim() != N::N {
            return Err(DecError::DimensionMismatch {
                expected: N::N,
                got: geometry.dim(),
            });
        }
        for k in 1..=N::N {
            geometry.boundary(k)?;
        }
        Ok(Calculus {
            geometry,
            dual: Arc::new(dual),
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            volumes: OnceLock::new(),
            cache: Mutex::new(HashMap::new()),
            registered: RwLock::new(Vec::new()),
            _n: PhantomData,
        })
    }

    /// The operators registered on this calculus.
    pub(crate) fn registered(&self) -> &RwLock<Vec<Registered<G, N>>> {
        &self.registered
    }

    /// The identity of this calculus (forms and operators carry it).
    pub(crate) fn id(&self) -> u64 {
        self.id
    }

    /// The complex with its metric.
    pub fn geometry(&self) -> &G {
        &self.geometry
    }

    /// The dual structure's name.
    pub fn dual_name(&self) -> &str {
        self.dual.name()
    }

    /// The number of primal k-cells.
    pub fn num_cells(&self, k: usize) -> usize {
        self.geometry.num_cells(k)
    }

    /// The primal and dual volumes (computed once).
    ///
    /// # Errors
    /// Whatever the dual structure reports (an invalid metric, an unsupported cell shape).
    pub fn volumes(&self) -> Result<&Volumes, DecError> {
        self.volumes
            .get_or_init(|| self.dual.volumes(&self.geometry))
            .as_ref()
            .map_err(Clone::clone)
    }

    fn space_len<S: Space>(&self) -> usize {
        if S::IS_DUAL {
            self.num_cells(N::N - S::DEGREE)
        } else {
            self.num_cells(S::DEGREE)
        }
    }

    /// A form from its values (one per primal k-cell; for a dual k-form one per primal
    /// (n−k)-cell).
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`], [`DecError::NonFinite`].
    pub fn form<D: Degree + InDim<N>, P: Primality>(
        &self,
        values: Vec<f64>,
    ) -> Result<Form<D, P>, DecError> {
        let n = self.space_len::<Form<D, P>>();
        if values.len() != n {
            return Err(DecError::LengthMismatch {
                what: "form values",
                expected: n,
                got: values.len(),
            });
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(DecError::NonFinite {
                what: "form values",
                index: i,
            });
        }
        Ok(Form::from_parts(values, self.id))
    }

    /// The zero form.
    pub fn zero_form<D: Degree + InDim<N>, P: Primality>(&self) -> Form<D, P> {
        Form::from_parts(vec![0.0; self.space_len::<Form<D, P>>()], self.id)
    }

    /// A user-written operator from its matrix (rows: cells of `B`, columns: cells of `A`);
    /// it composes with the built-in ones like any other.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`] if the shape does not fit the spaces.
    pub fn operator<A: Space, B: Space>(&self, m: Matrix) -> Result<Operator<A, B>, DecError> {
        let (r, c) = (self.space_len::<B>(), self.space_len::<A>());
        if m.nrows() != r || m.ncols() != c {
            return Err(DecError::LengthMismatch {
                what: "operator matrix (rows × columns)",
                expected: r * c,
                got: m.nrows() * m.ncols(),
            });
        }
        Ok(Operator::from_matrix(Arc::new(m), self.id))
    }

    /// The identity on a space.
    pub fn identity<A: Space>(&self) -> Operator<A, A> {
        Operator::from_matrix(
            Arc::new(Matrix::Diagonal(vec![1.0; self.space_len::<A>()])),
            self.id,
        )
    }

    /// The cached matrix under `key`, built by `build` on first request. The cache is only
    /// locked to look up and to insert (never while building), so a poisoned lock still holds
    /// a consistent map and is used as is.
    fn cached<E>(
        &self,
        key: Key,
        build: impl FnOnce() -> Result<Matrix, E>,
    ) -> Result<Arc<Matrix>, E> {
        let lock = || self.cache.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(m) = lock().get(&key) {
            return Ok(m.clone());
        }
        let m = Arc::new(build()?);
        lock().insert(key, m.clone());
        Ok(m)
    }

    /// A registered operator's matrix, cached under its name.
    pub(crate) fn cached_named(
        &self,
        name: &str,
        build: impl FnOnce() -> Result<Arc<Matrix>, DecError>,
    ) -> Result<Arc<Matrix>, DecError> {
        let key = Key::Named(name.to_string());
        let lock = || self.cache.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(m) = lock().get(&key) {
            return Ok(m.clone());
        }
        let m = build()?;
        lock().insert(key, m.clone());
        Ok(m)
    }

    /// ∂ₖ, which [`with_dual`](Self::with_dual) checked to exist for 1 ≤ k ≤ n.
    fn checked_boundary(&self, k: usize) -> &stokes_complex::Incidence {
        match self.geometry.boundary(k) {
            Ok(b) => b,
            // with_dual refused a geometry without ∂₁ … ∂ₙ; callers pass 1 ≤ k ≤ n
            Err(e) => unreachable!("boundary {k} was checked when the calculus was built: {e}"),
        }
    }

    fn typed<A: Space, B: Space>(&self, m: Arc<Matrix>) -> Operator<A, B> {
        Operator::from_matrix(m, self.id)
    }

    // ---- untyped builders (degrees as numbers), used by the typed API and by name ----

    /// dₖ as a matrix (n_{k+1} × n_k), k < n.
    pub(crate) fn d_shared(&self, k: usize) -> Arc<Matrix> {
        let Ok(m) = self.cached(Key::D(k), || {
            Ok::<_, Infallible>(Matrix::from_incidence(
                self.checked_boundary(k + 1),
                true,
                1.0,
            ))
        });
        m
    }

    /// dₖ as a matrix, for the builders that chain fallible steps.
    pub(crate) fn d_matrix(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        Ok(self.d_shared(k))
    }

    /// The dual exterior derivative on dual j-forms: (−1)ⁿ⁻ʲ ∂ₙ₋ⱼ, j < n.
    pub(crate) fn dual_d_matrix(&self, j: usize) -> Arc<Matrix> {
        let n = N::N;
        let Ok(m) = self.cached(Key::DualD(j), || {
            let s = if (n - j) % 2 == 0 { 1.0 } else { -1.0 };
            Ok::<_, Infallible>(Matrix::from_incidence(
                self.checked_boundary(n - j),
                false,
                s,
            ))
        });
        m
    }

    fn star_values(&self, k: usize) -> Result<Vec<f64>, DecError> {
        let v = self.volumes()?;
        let dual = v
            .dual
            .get(k)
            .and_then(|d| d.as_ref())
            .ok_or_else(|| DecError::Unsupported {
                operator: format!("star{k}"),
                dual: self.dual.name().into(),
                reason: format!("it defines no dual volumes in degree {k}"),
            })?;
        let primal = &v.primal[k];
        let mut out = Vec::with_capacity(primal.len());
        for (i, (&p, &d)) in primal.iter().zip(dual).enumerate() {
            if !(p.is_finite() && p > 0.0) {
                return Err(DecError::DegenerateCell {
                    k,
                    cell: i,
                    volume: p,
                });
            }
            out.push(d / p);
        }
        Ok(out)
    }

    /// ⋆ₖ = diag(|⋆σ|/|σ|).
    pub(crate) fn star_matrix(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        self.cached(Key::Star(k), || Ok(Matrix::Diagonal(self.star_values(k)?)))
    }

    /// ⋆ₖ⁻¹ = diag(|σ|/|⋆σ|).
    pub(crate) fn star_inv_matrix(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        self.cached(Key::StarInv(k), || {
            let s = self.star_values(k)?;
            // a dual volume at rounding level (cot α + cot β cancelling) counts as zero
            let tiny = 1e-12 * s.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let mut inv = Vec::with_capacity(s.len());
            for (i, &x) in s.iter().enumerate() {
                if x.abs() <= tiny || !x.is_finite() {
                    return Err(DecError::DegenerateDualCell {
                        k,
                        cell: i,
                        volume: x,
                    });
                }
                inv.push(1.0 / x);
            }
            Ok(Matrix::Diagonal(inv))
        })
    }

    /// δₖ = ⋆ₖ₋₁⁻¹ dₖ₋₁ᵀ ⋆ₖ.
    pub(crate) fn codiff_matrix(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        self.cached(Key::Codiff(k), || {
            let dt = Matrix::from_incidence(self.geometry.boundary(k)?, false, 1.0);
            self.star_inv_matrix(k - 1)?
                .compose(&dt)?
                .compose(&*self.star_matrix(k)?)
        })
    }

    /// Δₖ = dₖ₋₁δₖ + δₖ₊₁dₖ.
    pub(crate) fn laplacian_matrix(&self, k: usize) -> Result<Arc<Matrix>, DecError> {
        let n = N::N;
        self.cached(Key::Laplacian(k), || {
            let mut total: Option<Matrix> = None;
            if k > 0 {
                let t = self.d_matrix(k - 1)?.compose(&*self.codiff_matrix(k)?)?;
                total = Some(t);
            }
            if k < n {
                let t = self.codiff_matrix(k + 1)?.compose(&*self.d_matrix(k)?)?;
                total = Some(match total {
                    Some(a) => a.add(&t)?,
                    None => t,
                });
            }
            total.ok_or(DecError::LinearAlgebra("empty Laplacian".into()))
        })
    }

    /// d₀ᵀ ⋆₁ d₀ by sparse products: the slow, obvious route, kept as the oracle of the edge
    /// assembly in [`laplacian`](Self::laplacian).
    pub(crate) fn laplacian_by_composition(&self) -> Result<Matrix, DecError> {
        let d0 = self.d_matrix(0)?;
        d0.transpose()?
            .compose(&*self.star_matrix(1)?)?
            .compose(&d0)
    }

    /// M01 = ½|d₀|.
    pub(crate) fn m01_matrix(&self) -> Result<Arc<Matrix>, DecError> {
        self.cached(Key::M01, || {
            let d0 = self.d_matrix(0)?;
            let mut t = d0.triplets();
            for e in &mut t {
                e.2 = 0.5 * e.2.abs();
            }
            Matrix::from_triplets(d0.nrows(), d0.ncols(), &t)
        })
    }

    // ---- the typed API ----

    /// The exterior derivative dₖ = ∂ₖ₊₁ᵀ on primal k-forms.
    ///
    /// `d` on a degree without successor in this dimension does not compile:
    ///
    /// ```compile_fail,E0277
    /// use stokes_dec::{Calculus, Dim2, D2};
    /// let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
    /// let _ = calc.d::<D2>(); // there are no 3-forms on a surface
    /// ```
    ///
    /// ```
    /// use stokes_dec::{Calculus, Dim2, D1};
    /// let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
    /// let _ = calc.d::<D1>().unwrap();
    /// ```
    ///
    /// # Errors
    /// Never: the error type is [`Infallible`] ([`with_dual`](Self::with_dual) checked the
    /// incidence), so `let Ok(d0) = calc.d::<D0>();` is irrefutable and `.unwrap()` cannot
    /// panic; the `Result` keeps the calls written as `calc.d::<D0>()?` compiling.
    pub fn d<D: Succ>(&self) -> Result<Operator<Form<D, Primal>, Form<D::Next, Primal>>, Infallible>
    where
        D::Next: InDim<N>,
    {
        Ok(self.typed(self.d_shared(D::K)))
    }

    /// The dual exterior derivative d̃ⱼ = (−1)ⁿ⁻ʲ ∂ₙ₋ⱼ on dual j-forms (Hirani's sign, which
    /// makes δ = (−1)ⁿ⁽ᵏ⁺¹⁾⁺¹ ⋆̃ d̃ ⋆ the adjoint of d).
    ///
    /// # Errors
    /// Never, as [`d`](Self::d).
    pub fn dual_d<D: Succ + InDim<N>>(
        &self,
    ) -> Result<Operator<Form<D, Dual>, Form<D::Next, Dual>>, Infallible>
    where
        D::Next: InDim<N>,
    {
        Ok(self.typed(self.dual_d_matrix(D::K)))
    }

    /// The Hodge star ⋆ₖ = diag(|⋆σ|/|σ|): primal k-forms → dual (n−k)-forms.
    ///
    /// # Errors
    /// [`DecError::DegenerateCell`] for a cell of zero volume; whatever the dual structure
    /// reports.
    pub fn star<D: InDim<N>>(
        &self,
    ) -> Result<Operator<Form<D, Primal>, Form<D::Complement, Dual>>, DecError> {
        Ok(self.typed(self.star_matrix(D::K)?))
    }

    /// The inverse ⋆ₖ⁻¹ = diag(|σ|/|⋆σ|): dual (n−k)-forms → primal k-forms (no sign; see
    /// [`dual_star`](Self::dual_star) for the signed dual Hodge star).
    ///
    /// # Errors
    /// [`DecError::DegenerateDualCell`] where a dual volume is zero, or below 10⁻¹² of the
    /// largest star entry (rounding noise: two right angles opposite an edge give a zero
    /// cotangent weight).
    pub fn star_inv<D: InDim<N>>(
        &self,
    ) -> Result<Operator<Form<D::Complement, Dual>, Form<D, Primal>>, DecError> {
        Ok(self.typed(self.star_inv_matrix(D::K)?))
    }

    /// The dual Hodge star ⋆̃ on dual j-forms: (−1)ᵏ⁽ⁿ⁻ᵏ⁾ ⋆ₖ⁻¹ with k = n − j, so that
    /// ⋆̃ ∘ ⋆ = (−1)ᵏ⁽ⁿ⁻ᵏ⁾ on primal k-forms.
    ///
    /// # Errors
    /// As [`star_inv`](Self::star_inv).
    pub fn dual_star<D: InDim<N>>(
        &self,
    ) -> Result<Operator<Form<D, Dual>, Form<D::Complement, Primal>>, DecError> {
        let k = N::N - D::K;
        let m = self.star_inv_matrix(k)?;
        let m = if (k * (N::N - k)) % 2 == 1 {
            Arc::new(m.scale(-1.0))
        } else {
            m
        };
        Ok(self.typed(m))
    }

    /// The codifferential δₖ = ⋆ₖ₋₁⁻¹ dₖ₋₁ᵀ ⋆ₖ (= (−1)ⁿ⁽ᵏ⁺¹⁾⁺¹ ⋆̃ d̃ ⋆), the adjoint of dₖ₋₁:
    /// ⟨dα, β⟩ = ⟨α, δβ⟩.
    ///
    /// # Errors
    /// As [`star`](Self::star) and [`star_inv`](Self::star_inv).
    pub fn codifferential<D: Pred + InDim<N>>(
        &self,
    ) -> Result<Operator<Form<D, Primal>, Form<D::Prev, Primal>>, DecError> {
        Ok(self.typed(self.codiff_matrix(D::K)?))
    }

    /// The Laplace–de Rham operator Δₖ = dδ + δd on primal k-forms, positive semidefinite
    /// (Δ₀ = δ₁d₀ = ⋆₀⁻¹ d₀ᵀ ⋆₁ d₀; the smooth Laplace–Beltrami operator is −Δ₀).
    ///
    /// # Errors
    /// As [`codifferential`](Self::codifferential).
    pub fn laplace_de_rham<D: InDim<N>>(
        &self,
    ) -> Result<Operator<Form<D, Primal>, Form<D, Primal>>, DecError> {
        Ok(self.typed(self.laplacian_matrix(D::K)?))
    }

    /// The bare cotangent Laplacian L = d₀ᵀ ⋆₁ d₀ (the stiffness matrix: no ⋆₀⁻¹, no
    /// boundary condition; positive semidefinite; libigl's cotmatrix is −L). It maps primal
    /// 0-forms to dual n-forms (integrated values per dual cell). Assembled from the edges
    /// and ⋆₁ in `O(#edges)` by [`crate::cotan::laplacian_from_edge_weights`] (the product
    /// d₀ᵀ⋆₁d₀ is its oracle test), for every dual and complex.
    ///
    /// # Errors
    /// As [`star`](Self::star).
    pub fn laplacian(
        &self,
    ) -> Result<Operator<Form<D0, Primal>, Form<N0Complement<N>, Dual>>, DecError>
    where
        D0: InDim<N>,
    {
        let m = self.cached(Key::Laplacian(usize::MAX), || {
            let star1 = self.star_matrix(1)?;
            let Matrix::Diagonal(w) = &*star1 else {
                return self.laplacian_by_composition();
            };
            let b1 = self.geometry.boundary(1)?;
            let edges: Vec<[u32; 2]> = (0..b1.ncols())
                .map(|e| {
                    let mut it = b1.column(e).map(|(v, _)| v as u32);
                    let a = it.next().unwrap_or(0);
                    [a, it.next().unwrap_or(a)]
                })
                .collect();
            Ok(Matrix::Sparse(crate::cotan::laplacian_from_edge_weights(
                self.num_cells(0),
                &edges,
                w,
            )?))
        })?;
        Ok(self.typed(m))
    }

    /// The mass matrix M = ⋆₀ (the dual areas: circumcentric by default, lumped with the
    /// barycentric dual, Meyer et al.'s mixed areas with [`MixedVoronoi`](crate::MixedVoronoi)).
    ///
    /// # Errors
    /// As [`star`](Self::star).
    pub fn mass(&self) -> Result<Operator<Form<D0, Primal>, Form<N0Complement<N>, Dual>>, DecError>
    where
        D0: InDim<N>,
    {
        Ok(self.typed(self.star_matrix(0)?))
    }

    /// The gradient d₀ (a primal 1-form: differences along edges).
    ///
    /// # Errors
    /// Never, as [`d`](Self::d) (the error type stays [`DecError`] for compatibility).
    pub fn gradient(&self) -> Result<Operator<Form<D0, Primal>, Form<D1, Primal>>, DecError>
    where
        D1: InDim<N>,
    {
        Ok(self.typed(self.d_shared(0)))
    }

    /// The divergence −δ₁ = −⋆₀⁻¹ d₀ᵀ ⋆₁ (so that div ∘ grad = −Δ₀ is the Laplace–Beltrami
    /// operator with the smooth sign).
    ///
    /// # Errors
    /// As [`codifferential`](Self::codifferential).
    pub fn divergence(&self) -> Result<Operator<Form<D1, Primal>, Form<D0, Primal>>, DecError>
    where
        D1: InDim<N>,
    {
        Ok(self.typed(Arc::new(self.codiff_matrix(1)?.scale(-1.0))))
    }

    /// The curl ⋆₂d₁ of a primal 1-form: its circulation around each 2-cell divided by the
    /// cell's area, a dual (n−2)-form (on a surface, one value per face at its dual vertex).
    ///
    /// # Errors
    /// As [`star`](Self::star).
    pub fn curl(
        &self,
    ) -> Result<Operator<Form<D1, Primal>, Form<<D2 as InDim<N>>::Complement, Dual>>, DecError>
    where
        D2: InDim<N>,
    {
        let m = self.star_matrix(2)?.compose(&*self.d_matrix(1)?)?;
        Ok(self.typed(Arc::new(m)))
    }

    /// The averaging operator M01 = ½|d₀|: the mean of the two endpoint values on each edge
    /// (Foare, Lachaud, Talbot 2016's M01, used by Ambrosio–Tortorelli to put vertex fields on
    /// edges).
    ///
    /// # Errors
    /// As [`d`](Self::d).
    pub fn m01(&self) -> Result<Operator<Form<D0, Primal>, Form<D1, Primal>>, DecError>
    where
        D1: InDim<N>,
    {
        Ok(self.typed(self.m01_matrix()?))
    }

    /// The weights w of the inner product ⟨α, β⟩ = Σ wᵢ αᵢ βᵢ on a form space: ⋆ₖ on primal
    /// k-forms, ⋆ₙ₋ⱼ⁻¹ on dual j-forms (both positive where the dual is well centred).
    ///
    /// # Errors
    /// As [`star`](Self::star) and [`star_inv`](Self::star_inv).
    pub fn inner_product_weights<S: Space>(&self) -> Result<Arc<Matrix>, DecError> {
        if S::IS_DUAL {
            self.star_inv_matrix(N::N - S::DEGREE)
        } else {
            self.star_matrix(S::DEGREE)
        }
    }

    /// The L² inner product ⟨α, β⟩ = αᵀ ⋆ β (primal) or αᵀ ⋆⁻¹ β (dual).
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for forms of another calculus; as
    /// [`inner_product_weights`](Self::inner_product_weights).
    pub fn inner<D: Degree, P: Primality>(
        &self,
        a: &Form<D, P>,
        b: &Form<D, P>,
    ) -> Result<f64, DecError> {
        if a.owner() != self.id || b.owner() != self.id {
            return Err(DecError::WrongComplex { what: "a form" });
        }
        let w = self.inner_product_weights::<Form<D, P>>()?;
        let w = w
            .diagonal()
            .ok_or(DecError::LinearAlgebra("non-diagonal star".into()))?;
        Ok(a.values()
            .iter()
            .zip(b.values())
            .zip(w)
            .map(|((x, y), w)| x * w * y)
            .sum())
    }

    /// The adjoint of an operator for the inner products of its spaces:
    /// A* = W_A⁻¹ Aᵀ W_B, so that ⟨A α, β⟩ = ⟨α, A* β⟩.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for an operator of another calculus; as
    /// [`inner_product_weights`](Self::inner_product_weights) (the weights must be invertible).
    pub fn adjoint<A: Space, B: Space>(
        &self,
        op: &Operator<A, B>,
    ) -> Result<Operator<B, A>, DecError> {
        if op.owner() != self.id {
            return Err(DecError::WrongComplex {
                what: "an operator",
            });
        }
        let wa = self.inner_product_weights::<A>()?;
        let wa_inv = match wa.diagonal() {
            Some(d) => {
                if let Some(i) = d.iter().position(|&x| x == 0.0) {
                    return Err(DecError::DegenerateDualCell {
                        k: A::DEGREE,
                        cell: i,
                        volume: 0.0,
                    });
                }
                Matrix::Diagonal(d.iter().map(|x| 1.0 / x).collect())
            }
            None => return Err(DecError::LinearAlgebra("non-diagonal star".into())),
        };
        let m = wa_inv
            .compose(&op.matrix().transpose()?)?
            .compose(&*self.inner_product_weights::<B>()?)?;
        Ok(self.typed(Arc::new(m)))
    }

    /// The transpose of an operator's matrix, typed by the duality between primal k-chains
    /// and dual (n−k)-forms (a k-form's dual space is indexed by the same k-cells): the
    /// transpose of A : Ωᵃ → Ωᵇ maps dual (n−b)-forms to dual (n−a)-forms (and dual forms to
    /// primal ones). No sign is applied: dₖᵀ = ∂ₖ₊₁ while the dual derivative carries
    /// (−1)ⁿ⁻ʲ. Use [`adjoint`](Self::adjoint) for the transpose with respect to the Hodge
    /// inner products.
    ///
    /// ```
    /// use stokes_dec::{Calculus, Dim2, D0, D1, Dual, Form, Operator};
    /// let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
    /// // d₀ᵀ takes dual 1-forms to dual 2-forms: −1 times the dual derivative d̃₁
    /// let d0t: Operator<Form<D1, Dual>, Form<stokes_dec::D2, Dual>> = calc.transpose(&calc.d::<D0>().unwrap()).unwrap();
    /// let dual = calc.dual_d::<D1>().unwrap();
    /// assert_eq!(d0t.matrix().to_dense(), dual.matrix().scale(-1.0).to_dense());
    /// ```
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for an operator of another calculus.
    pub fn transpose<Da: InDim<N>, Pa: Primality, Db: InDim<N>, Pb: Primality>(
        &self,
        op: &Operator<Form<Da, Pa>, Form<Db, Pb>>,
    ) -> Result<
        Operator<Form<Db::Complement, Pb::Opposite>, Form<Da::Complement, Pa::Opposite>>,
        DecError,
    > {
        if op.owner() != self.id {
            return Err(DecError::WrongComplex {
                what: "an operator",
            });
        }
        Ok(self.typed(Arc::new(op.matrix().transpose()?)))
    }

    /// The vertices on the boundary of the complex (the vertices of its boundary facets), in
    /// increasing order: where Dirichlet conditions go.
    pub fn boundary_vertices(&self) -> Vec<usize> {
        let n = N::N;
        let mut mark = vec![false; self.num_cells(0)];
        for f in self.geometry.boundary_facets() {
            for v in self.geometry.cell_vertices(n - 1, f) {
                mark[v as usize] = true;
            }
        }
        (0..mark.len()).filter(|&v| mark[v]).collect()
    }
}

/// n − 0 = n: the degree of the dual forms the mass matrix and the bare Laplacian produce.
pub type N0Complement<N> = <D0 as InDim<N>>::Complement;

#[cfg(test)]
mod tests;
