//! Real (co)homology from the kernel of the combinatorial Laplacian, and harmonic cocycles
//! dual to given homology generators.
//!
//! **The combinatorial Laplacian.** On the k-cochains of a cell complex (one value per
//! k-cell, the standard inner product ⟨x, y⟩ = Σ xᵢyᵢ, no metric) the combinatorial
//! Laplacian is
//!
//! ```text
//! Lₖ = ∂ₖᵀ ∂ₖ + ∂ₖ₊₁ ∂ₖ₊₁ᵀ        (∂₀ = 0, ∂ₙ₊₁ = 0)
//! ```
//!
//! with the complex's own signed incidence ∂ₖ (docs/conventions.md; the coboundary is
//! dₖ = ∂ₖ₊₁ᵀ, so Lₖ = dₖ₋₁dₖ₋₁ᵀ + dₖᵀdₖ is the Hodge Laplacian with every Hodge star the
//! identity). Its kernel is the space of *combinatorial harmonic cochains*: h with
//! ∂ₖ₊₁ᵀh = 0 (closed: a cocycle, δh = 0) and ∂ₖh = 0 (co-closed), since
//! hᵀLₖh = ‖∂ₖh‖² + ‖∂ₖ₊₁ᵀh‖². The k-cochains split orthogonally as
//! im ∂ₖ₊₁ᵀ ⊕ im ∂ₖ ⊕ ker Lₖ, so every real cohomology class (and every real homology class)
//! has exactly one harmonic representative and dim ker Lₖ = bₖ, the k-th Betti number over R
//! (the discrete Hodge theorem: B. Eckmann, *Harmonische Funktionen und Randwertaufgaben in
//! einem Komplex*, Comment. Math. Helv. 17, 1944). A harmonic cochain is at once a cocycle
//! and a cycle, so one basis of ker Lₖ is a basis of Hᵏ(C; R) and of Hₖ(C; R).
//!
//! Over R torsion disappears: the Klein bottle, with H₁(K; Z) = Z ⊕ Z/2, has b₁ = 1 over R
//! and one harmonic 1-cochain; the projective plane (H₁ = Z/2) has none in degree 1, and no
//! harmonic 2-cochain either (b₂ = 0: it is not orientable).
//!
//! **Where this is useful.** [`real_cohomology`] gives a real basis of Hᵏ in every degree of
//! any [`CellComplex`] (simplicial, polygonal, cubical, digital; any dimension; orientable or
//! not, with or without boundary) from incidence alone: no surface structure, no embedding,
//! no Hodge star, no cut graph. It suits small and medium complexes (up to some 10⁵ cells in
//! the degree asked for). For surfaces with a metric, the geometric harmonic forms of
//! [`harmonic`](crate::harmonic) (Hodge stars of a calculus) are the ones that approximate
//! smooth harmonic forms; the combinatorial ones here are the metric-free counterpart (the
//! two agree in cohomology, not as cochains).
//!
//! **Method and cost.** bₖ is taken from the exact integer [`homology`]
//! (Smith normal form), so the solver knows how many kernel vectors to find and the kernel is
//! found reliably (a numerical rank decision alone would have to guess where "zero" ends).
//! The `bₖ + 3` smallest eigenpairs of Lₖ come from the shift-invert block Krylov–Schur
//! eigensolver of [`stokes_dec::spectrum::smallest_eigenpairs`] with the identity mass
//! (one sparse Cholesky factorisation of Lₖ − σI, block size at least bₖ so that every copy
//! of the eigenvalue 0 is found); the first bₖ must be zero to round-off and the next one
//! (the spectral gap, reported) positive, else the call fails. Cost: the Smith normal forms
//! of [`homology`] (near-linear on manifold meshes), the assembly O(nnz Lₖ),
//! one factorisation O(nnz of the factor) and a few dozen block solves; memory O(nₖ·bₖ)
//! for the basis. Small problems (nₖ ≤ 96) are solved densely.
//!
//! **Dual cocycles.** Given bₖ k-cycles γ₁, …, γ_b independent in Hₖ(C; R) (for example
//! the free generators of [`homology_generators_all`](crate::homology_generators_all)),
//! [`dual_cocycles`] returns the harmonic cocycles ω₁, …, ω_b with ⟨ωⱼ, γᵢ⟩ = δᵢⱼ: with
//! H the orthonormal harmonic basis (columns hⱼ) and Γ the cycles, the pairing matrix
//! P = HᵀΓ (bₖ × bₖ) is invertible exactly when the cycles are a basis of Hₖ(C; R), and
//! Ω = H P⁻ᵀ. The pairing of a cocycle with a cycle depends only on their classes, so ωⱼ is
//! the basis of Hᵏ(C; R) dual to the classes \[γᵢ\] (Gu 2024, "Simplicial Homology and
//! Cohomology Group": the de Rham / Kronecker pairing).
//!
//! ```
//! use stokes_complex::generators;
//! use stokes_topology::real::{dual_cocycles, real_cohomology};
//! use stokes_topology::homology_generators_all;
//!
//! let torus = generators::torus(1.0, 0.4, 12, 8).unwrap();
//! let h1 = real_cohomology(&torus, 1).unwrap();
//! assert_eq!(h1.basis.len(), 2);                     // b₁ = 2
//! assert!(h1.closed_residual < 1e-10 && h1.coclosed_residual < 1e-10);
//!
//! let gens = homology_generators_all(&torus).unwrap();
//! let cycles: Vec<_> = gens.free(1).map(|g| g.chain.clone()).collect();
//! let omega = dual_cocycles(&torus, 1, &cycles).unwrap();
//! let pair = |w: &[f64], c: &[(usize, i64)]| c.iter().map(|&(e, n)| w[e] * n as f64).sum::<f64>();
//! assert!((pair(&omega[0], &cycles[0]) - 1.0).abs() < 1e-10);
//! assert!(pair(&omega[0], &cycles[1]).abs() < 1e-10);
//! ```

use crate::chains::HomologyGenerator;
use crate::{TopologyError, homology};
use faer::sparse::{SparseColMat, Triplet};
use stokes_complex::{CellComplex, ComplexError};
use stokes_dec::spectrum::{EigenOptions, MassMatrix, smallest_eigenpairs};

/// How many eigenpairs beyond bₖ [`real_cohomology`] asks for (to see the spectral gap).
const EXTRA_PAIRS: usize = 3;

/// The residual tolerance passed to the eigensolver (`‖Lx − λx‖ ≤ tol ‖L‖∞ ‖x‖`).
const EIGEN_TOL: f64 = 1e-11;

/// An eigenvalue at most this times `max(‖Lₖ‖∞, 1)` counts as zero.
const ZERO_EIGENVALUE: f64 = 1e-8;

/// A pivot of the column-normalised pairing matrix (entries ≤ 1) at most this makes it
/// singular.
const SINGULAR_PIVOT: f64 = 1e-9;

/// The number of k-cells, or [`ComplexError::DegreeOutOfRange`] beyond the dimension.
fn check_degree<C: CellComplex + ?Sized>(c: &C, k: usize) -> Result<usize, TopologyError> {
    if k > c.dim() {
        return Err(ComplexError::DegreeOutOfRange { k, dim: c.dim() }.into());
    }
    Ok(c.num_cells(k))
}

/// ∂ⱼ of `c` when it exists (1 ≤ j ≤ dim and both cell counts non-zero), checked against the
/// cell counts.
fn boundary_if_any<C: CellComplex + ?Sized>(
    c: &C,
    j: usize,
) -> Result<Option<&stokes_complex::Incidence>, TopologyError> {
    if j == 0 || j > c.dim() || c.num_cells(j) == 0 || c.num_cells(j - 1) == 0 {
        return Ok(None);
    }
    let b = c.boundary(j)?;
    if b.ncols() != c.num_cells(j) {
        return Err(TopologyError::LengthMismatch {
            what: "columns of the boundary operator (the cells of its degree)",
            expected: c.num_cells(j),
            got: b.ncols(),
        });
    }
    if b.nrows() != c.num_cells(j - 1) {
        return Err(TopologyError::LengthMismatch {
            what: "rows of the boundary operator (the cells one degree below)",
            expected: c.num_cells(j - 1),
            got: b.nrows(),
        });
    }
    Ok(Some(b))
}

/// The combinatorial (unweighted) Laplacian on k-cochains,
/// Lₖ = ∂ₖᵀ∂ₖ + ∂ₖ₊₁∂ₖ₊₁ᵀ (nₖ × nₖ, both triangles stored, explicit zeros dropped), with
/// ∂₀ = 0 and ∂ₙ₊₁ = 0: L₀ = ∂₁∂₁ᵀ is the graph Laplacian (degree minus adjacency) and
/// Lₙ = ∂ₙᵀ∂ₙ.
///
/// Entries are integers from the signed incidence of the complex (orientations and ∂ as in
/// docs/conventions.md, coboundary dₖ = ∂ₖ₊₁ᵀ):
/// * the diagonal (Lₖ)ᵢᵢ = (number of (k−1)-faces of cell i) + (number of (k+1)-cofaces);
/// * for i ≠ j, (Lₖ)ᵢⱼ = Σ_f ∂ₖ[f, i]∂ₖ[f, j] + Σ_σ ∂ₖ₊₁[i, σ]∂ₖ₊₁[j, σ] over the common
///   (k−1)-faces f and the common (k+1)-cofaces σ: each shared face or coface contributes
///   the product of the two incidence signs, +1 where both cells carry the same relative
///   orientation (as the stored orientation of f sits in ∂i and ∂j, or as i and j sit in
///   ∂σ), −1 where they carry opposite ones. So in L₁ (∂₁[a, b] = b − a) two edges
///   meeting at a vertex get −1 from it when one ends where the other starts, +1 when
///   both start or both end there; two edges of a triangle also get the product of their
///   signs in its boundary, and for [a, b], [b, c] of [a, b, c] (both + in ∂[a, b, c]) the
///   two contributions cancel. Such zero entries are not stored.
///
/// Lₖ is symmetric positive semidefinite, xᵀLₖx = ‖∂ₖx‖² + ‖∂ₖ₊₁ᵀx‖², and its kernel is the
/// harmonic k-cochains ([module documentation](self)). Cost O(Σ_f deg(f)² + Σ_σ |∂σ|²),
/// i.e. O(nnz Lₖ) on meshes of bounded degree, plus a sort.
///
/// # Errors
/// [`TopologyError::Complex`] with [`ComplexError::DegreeOutOfRange`] for k > dim, or if the
/// complex fails to give a boundary operator; [`TopologyError::LengthMismatch`] if a boundary
/// operator's size disagrees with the cell counts.
///
/// ```
/// use stokes_complex::SimplicialComplex;
/// use stokes_topology::real::combinatorial_laplacian;
/// // one triangle [0, 1, 2]
/// let t = SimplicialComplex::new(3, [[0u32, 1, 2]]).unwrap();
/// let l0 = combinatorial_laplacian(&t, 0).unwrap();
/// assert_eq!(l0[(0, 0)], 2.0);                     // vertex degree
/// assert_eq!(l0[(0, 1)], -1.0);                    // adjacency
/// // edges [0,1], [0,2], [1,2]: every shared vertex cancels against the triangle, L₁ = 3I
/// let l1 = combinatorial_laplacian(&t, 1).unwrap();
/// assert_eq!(l1.compute_nnz(), 3);
/// assert!((0..3).all(|e| l1[(e, e)] == 3.0));
/// let l2 = combinatorial_laplacian(&t, 2).unwrap();
/// assert_eq!(l2[(0, 0)], 3.0);                     // three edges, no coface
/// ```
pub fn combinatorial_laplacian<C: CellComplex + ?Sized>(
    c: &C,
    k: usize,
) -> Result<SparseColMat<usize, f64>, TopologyError> {
    let n = check_degree(c, k)?;
    // (column, row, value) contributions
    let mut t: Vec<(usize, usize, i64)> = Vec::new();
    if k >= 1 {
        if let Some(b) = boundary_if_any(c, k)? {
            // ∂ₖᵀ∂ₖ: pairs of k-cells in one row (a (k−1)-face) of ∂ₖ
            let bt = b.transpose();
            for f in 0..bt.ncols() {
                for (i, si) in bt.column(f) {
                    for (j, sj) in bt.column(f) {
                        t.push((j, i, i64::from(si) * i64::from(sj)));
                    }
                }
            }
        }
    }
    if let Some(b) = boundary_if_any(c, k + 1)? {
        // ∂ₖ₊₁∂ₖ₊₁ᵀ: pairs of k-faces of one (k+1)-cell
        for s in 0..b.ncols() {
            for (i, si) in b.column(s) {
                for (j, sj) in b.column(s) {
                    t.push((j, i, i64::from(si) * i64::from(sj)));
                }
            }
        }
    }
    t.sort_unstable_by_key(|&(j, i, _)| (j, i));
    let mut trips: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(t.len());
    let mut p = 0;
    while p < t.len() {
        let (j, i, _) = t[p];
        let mut v = 0i64;
        while p < t.len() && t[p].0 == j && t[p].1 == i {
            v += t[p].2;
            p += 1;
        }
        if v != 0 {
            trips.push(Triplet::new(i, j, v as f64));
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &trips).map_err(|e| TopologyError::Hodge {
        what: "the combinatorial Laplacian",
        reason: format!("sparse assembly failed: {e:?}"),
    })
}

/// An orthonormal basis of the combinatorial harmonic k-cochains ker Lₖ, i.e. of
/// Hᵏ(C; R) (and Hₖ(C; R)), from [`real_cohomology`].
#[derive(Clone, Debug)]
pub struct RealCohomology {
    /// The degree k.
    pub degree: usize,
    /// The number nₖ of k-cells (the length of every cochain here).
    pub num_cells: usize,
    /// bₖ cochains of length nₖ (one value per k-cell, the complex's numbering),
    /// orthonormal in the standard inner product, each closed (∂ₖ₊₁ᵀh = 0) and co-closed
    /// (∂ₖh = 0); their span is ker Lₖ. Unique up to an orthogonal change of basis.
    pub basis: Vec<Vec<f64>>,
    /// The Rayleigh quotients hᵀLₖh of the basis vectors (zero to round-off).
    pub kernel_eigenvalues: Vec<f64>,
    /// The smallest non-zero eigenvalue of Lₖ (the spectral gap above the kernel), `None`
    /// when Lₖ = 0 on the whole space (bₖ = nₖ) or nₖ = 0.
    pub gap: Option<f64>,
    /// max over the basis of ‖∂ₖ₊₁ᵀh‖₂ (how far from closed).
    pub closed_residual: f64,
    /// max over the basis of ‖∂ₖh‖₂ (how far from co-closed).
    pub coclosed_residual: f64,
}

impl RealCohomology {
    /// The Betti number bₖ over R (the number of basis cochains).
    pub fn betti(&self) -> usize {
        self.basis.len()
    }

    /// The harmonic part of a k-cochain x: its orthogonal projection Σⱼ ⟨hⱼ, x⟩ hⱼ onto
    /// ker Lₖ. For a cocycle x (∂ₖ₊₁ᵀx = 0) this is the harmonic representative of its
    /// cohomology class (x minus an exact part); for a cycle (∂ₖx = 0) that of its homology
    /// class.
    ///
    /// # Errors
    /// [`TopologyError::LengthMismatch`] if `x` does not have nₖ entries.
    pub fn harmonic_part(&self, x: &[f64]) -> Result<Vec<f64>, TopologyError> {
        let n = self.num_cells;
        if x.len() != n {
            return Err(TopologyError::LengthMismatch {
                what: "cochain (one value per k-cell)",
                expected: n,
                got: x.len(),
            });
        }
        let mut y = vec![0.0; n];
        for h in &self.basis {
            let a = dot(h, x);
            for (yi, hi) in y.iter_mut().zip(h) {
                *yi += a * hi;
            }
        }
        Ok(y)
    }

    /// The harmonic cocycles ω₁, …, ω_b dual to the k-cycles γ₁, …, γ_b:
    /// ⟨ωⱼ, γᵢ⟩ = Σ_cells ωⱼ γᵢ = δᵢⱼ, as Ω = H P⁻ᵀ with P = HᵀΓ the bₖ × bₖ pairing of this
    /// basis H with the cycles ([module documentation](self)). `c` must be the complex this
    /// basis was computed on (its ∂ₖ checks that each γᵢ is a cycle).
    ///
    /// # Errors
    /// [`TopologyError::LengthMismatch`] unless exactly bₖ cycles are given;
    /// [`TopologyError::Hodge`] for a chain of the wrong length, a cell out of range, a
    /// non-finite coefficient or a chain that is not a cycle (naming the chain and the
    /// (k−1)-cell where ∂ₖγ ≠ 0); [`TopologyError::SingularMatrix`] when the cycles are not
    /// independent in Hₖ(C; R) (P singular: a repeated class, a boundary, a torsion cycle).
    pub fn dual_cocycles<C: CellComplex + ?Sized, Z: RealChain>(
        &self,
        c: &C,
        cycles: &[Z],
    ) -> Result<Vec<Vec<f64>>, TopologyError> {
        let k = self.degree;
        let n = check_degree(c, k)?;
        let b = self.betti();
        if cycles.len() != b {
            return Err(TopologyError::LengthMismatch {
                what: "cycles (one per real Betti number bₖ)",
                expected: b,
                got: cycles.len(),
            });
        }
        if self.num_cells != n {
            return Err(TopologyError::LengthMismatch {
                what: "k-cells of the complex (not the one the basis was computed on)",
                expected: self.num_cells,
                got: n,
            });
        }
        let bd = if k >= 1 { boundary_if_any(c, k)? } else { None };
        let mut gamma = Vec::with_capacity(b);
        for (idx, z) in cycles.iter().enumerate() {
            let g = z.to_cochain(n, idx)?;
            if let Some(bd) = bd {
                let scale = g.iter().map(|v| v.abs()).fold(0.0f64, f64::max);
                let d = bd.apply_f64(&g);
                if let Some(f) = d.iter().position(|v| v.abs() > 1e-12 * (scale + 1.0) * 8.0) {
                    return Err(TopologyError::Hodge {
                        what: "dual cocycles",
                        reason: format!(
                            "chain {idx} is not a cycle: its boundary is {:e} at ({})-cell {f}",
                            d[f],
                            k - 1
                        ),
                    });
                }
            }
            gamma.push(g);
        }
        // P[j][i] = ⟨hⱼ, γᵢ⟩, columns scaled by 1/‖γᵢ‖ (which leaves P⁻¹ to undo the scale)
        let mut p = vec![vec![0.0; b]; b];
        let mut scale = vec![0.0; b];
        for (i, g) in gamma.iter().enumerate() {
            let nrm = dot(g, g).sqrt();
            if !(nrm > 0.0) {
                return Err(TopologyError::SingularMatrix {
                    what: "pairing ⟨hⱼ, γᵢ⟩ (cycle is zero)",
                    n: b,
                    pivot: i,
                    value: 0.0,
                });
            }
            scale[i] = nrm;
            for (j, h) in self.basis.iter().enumerate() {
                p[j][i] = dot(h, g) / nrm;
            }
        }
        // Q = P̃⁻¹ (P̃ = P·S⁻¹, so P⁻¹ = S⁻¹Q) by Gauss–Jordan with partial pivoting. The
        // entries of P̃ are cosines |⟨hⱼ, γᵢ⟩| / ‖γᵢ‖ ≤ 1, so an absolute pivot threshold is
        // scale-free: a pivot ≤ 10⁻⁹ means a combination of the cycles is a boundary (or
        // torsion) up to round-off.
        let q = crate::dense::lu_inverse("pairing ⟨hⱼ, γᵢ⟩", &p, SINGULAR_PIVOT)?;
        // ωⱼ = Σₗ (P⁻¹)ⱼₗ hₗ = Σₗ Q[j][l] hₗ / sⱼ
        Ok((0..b)
            .map(|j| {
                let mut w = vec![0.0; n];
                for (l, h) in self.basis.iter().enumerate() {
                    let a = q[j][l] / scale[j];
                    for (wi, hi) in w.iter_mut().zip(h) {
                        *wi += a * hi;
                    }
                }
                w
            })
            .collect())
    }
}

/// A k-chain with real (or integer) coefficients, as the pairing with cochains needs it: a
/// dense vector (one value per k-cell) or sparse (cell, coefficient) pairs such as
/// [`SparseChain`](crate::SparseChain) and [`HomologyGenerator`] (its `chain`).
pub trait RealChain {
    /// The chain as a dense vector of `n` coefficients; `index` (its position in the list
    /// given) names it in errors.
    ///
    /// # Errors
    /// [`TopologyError::Hodge`] for a wrong length, a cell ≥ n or a non-finite coefficient.
    fn to_cochain(&self, n: usize, index: usize) -> Result<Vec<f64>, TopologyError>;
}

impl RealChain for [f64] {
    fn to_cochain(&self, n: usize, index: usize) -> Result<Vec<f64>, TopologyError> {
        if self.len() != n {
            return Err(TopologyError::Hodge {
                what: "dual cocycles",
                reason: format!(
                    "chain {index} has {} coefficients, the complex has {n} cells of its degree",
                    self.len()
                ),
            });
        }
        if let Some(i) = self.iter().position(|v| !v.is_finite()) {
            return Err(TopologyError::Hodge {
                what: "dual cocycles",
                reason: format!("chain {index} has a non-finite coefficient at cell {i}"),
            });
        }
        Ok(self.to_vec())
    }
}

impl RealChain for Vec<f64> {
    fn to_cochain(&self, n: usize, index: usize) -> Result<Vec<f64>, TopologyError> {
        self.as_slice().to_cochain(n, index)
    }
}

impl RealChain for [(usize, i64)] {
    fn to_cochain(&self, n: usize, index: usize) -> Result<Vec<f64>, TopologyError> {
        let mut x = vec![0.0; n];
        for &(cell, v) in self {
            if cell >= n {
                return Err(TopologyError::Hodge {
                    what: "dual cocycles",
                    reason: format!(
                        "chain {index} names cell {cell}; the complex has {n} cells of its degree"
                    ),
                });
            }
            x[cell] += v as f64;
        }
        Ok(x)
    }
}

impl RealChain for Vec<(usize, i64)> {
    fn to_cochain(&self, n: usize, index: usize) -> Result<Vec<f64>, TopologyError> {
        self.as_slice().to_cochain(n, index)
    }
}

impl<T: RealChain + ?Sized> RealChain for &T {
    fn to_cochain(&self, n: usize, index: usize) -> Result<Vec<f64>, TopologyError> {
        (**self).to_cochain(n, index)
    }
}

impl RealChain for HomologyGenerator {
    fn to_cochain(&self, n: usize, index: usize) -> Result<Vec<f64>, TopologyError> {
        self.chain.to_cochain(n, index)
    }
}

/// An orthonormal basis of the combinatorial harmonic k-cochains ker Lₖ
/// (Lₖ = ∂ₖᵀ∂ₖ + ∂ₖ₊₁∂ₖ₊₁ᵀ, [`combinatorial_laplacian`]): one cochain per real cohomology
/// class, bₖ of them over R (torsion disappears: the Klein bottle has b₁ = 1), each closed
/// and co-closed (discrete Hodge theorem, Eckmann 1944; see the
/// [module documentation](self) for where this is useful, the method and its cost).
///
/// bₖ comes from the exact [`homology`]; the `bₖ + 3` smallest eigenpairs
/// of Lₖ (at most nₖ) from [`smallest_eigenpairs`] with the identity mass, shift-invert and
/// a block size of at least bₖ. The first bₖ eigenvalues must be zero (≤ 10⁻⁸ max(‖Lₖ‖∞, 1))
/// and the next one, [`RealCohomology::gap`], above that; the basis is then re-orthonormalised
/// (two passes of modified Gram–Schmidt) and its closed and co-closed residuals measured.
/// Degrees with bₖ = nₖ (Lₖ = 0) get the unit cochains, without a solve.
///
/// # Errors
/// As [`combinatorial_laplacian`] and [`homology`];
/// [`TopologyError::Dec`] if the eigensolver fails (no convergence);
/// [`TopologyError::Hodge`] if the computed spectrum disagrees with bₖ (fewer than bₖ zero
/// eigenvalues, or a gap that is numerically zero).
pub fn real_cohomology<C: CellComplex + ?Sized>(
    c: &C,
    k: usize,
) -> Result<RealCohomology, TopologyError> {
    let n = check_degree(c, k)?;
    let b = homology(c)?.betti[k];
    let mut out = RealCohomology {
        degree: k,
        num_cells: n,
        basis: Vec::new(),
        kernel_eigenvalues: Vec::new(),
        gap: None,
        closed_residual: 0.0,
        coclosed_residual: 0.0,
    };
    if n == 0 {
        return Ok(out);
    }
    if b == n {
        out.basis = (0..n)
            .map(|i| {
                let mut e = vec![0.0; n];
                e[i] = 1.0;
                e
            })
            .collect();
        out.kernel_eigenvalues = vec![0.0; n];
    } else {
        let l = combinatorial_laplacian(c, k)?;
        let want = (b + EXTRA_PAIRS).min(n);
        let opts = EigenOptions {
            tol: EIGEN_TOL,
            block_size: Some(want.min(8).max(b)),
            ..EigenOptions::default()
        };
        let pairs = smallest_eigenpairs(&l, &MassMatrix::identity(n), want, &opts)?;
        let zero = ZERO_EIGENVALUE * pairs.norm_a.max(1.0);
        if b > 0 && !(pairs.values[b - 1] <= zero) {
            let found = pairs.values.iter().take_while(|&&v| v <= zero).count();
            return Err(TopologyError::Hodge {
                what: "real cohomology",
                reason: format!(
                    "the eigensolver found {found} zero eigenvalues of L{k} where the exact \
                     homology has b{k} = {b} (eigenvalue {b} is {:e})",
                    pairs.values[b - 1]
                ),
            });
        }
        let gap = pairs.values[b];
        if !(gap > zero) {
            return Err(TopologyError::Hodge {
                what: "real cohomology",
                reason: format!(
                    "the spectral gap of L{k} above its {b}-dimensional kernel is {gap:e}, \
                     numerically zero: the harmonic space is ill-determined"
                ),
            });
        }
        out.gap = Some(gap);
        out.basis = (0..b).map(|j| pairs.vector(j).to_vec()).collect();
        orthonormalise(&mut out.basis);
        out.kernel_eigenvalues = out
            .basis
            .iter()
            .map(|h| {
                let lh = apply_sym(&l, h);
                dot(h, &lh)
            })
            .collect();
    }
    let down = if k >= 1 { boundary_if_any(c, k)? } else { None };
    let up = boundary_if_any(c, k + 1)?;
    for h in &out.basis {
        if let Some(d) = down {
            out.coclosed_residual = out.coclosed_residual.max(norm(&d.apply_f64(h)));
        }
        if let Some(u) = up {
            out.closed_residual = out.closed_residual.max(norm(&u.transpose().apply_f64(h)));
        }
    }
    Ok(out)
}

/// [`RealCohomology::dual_cocycles`] on a freshly computed [`real_cohomology`]`(c, k)`: the
/// harmonic cocycles ωⱼ with ⟨ωⱼ, γᵢ⟩ = δᵢⱼ for k-cycles γᵢ independent in Hₖ(C; R) (for
/// example the free generators of [`homology_generators_all`](crate::homology_generators_all);
/// dense `Vec<f64>` chains work too). Ω = H P⁻ᵀ with P = HᵀΓ; each ωⱼ is closed and
/// co-closed, and the pairing depends only on the homology classes of the γᵢ.
///
/// # Errors
/// As [`real_cohomology`] and [`RealCohomology::dual_cocycles`]
/// ([`TopologyError::SingularMatrix`] when the cycles are not independent in homology).
pub fn dual_cocycles<C: CellComplex + ?Sized, Z: RealChain>(
    c: &C,
    k: usize,
    cycles: &[Z],
) -> Result<Vec<Vec<f64>>, TopologyError> {
    real_cohomology(c, k)?.dual_cocycles(c, cycles)
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

fn norm(x: &[f64]) -> f64 {
    dot(x, x).sqrt()
}

/// `A x` for a sparse matrix with both triangles stored.
fn apply_sym(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    let ar = a.as_ref();
    for j in 0..a.ncols() {
        let xj = x[j];
        for (&i, &v) in ar.row_idx_of_col_raw(j).iter().zip(ar.val_of_col(j)) {
            y[i] += v * xj;
        }
    }
    y
}

/// Two passes of modified Gram–Schmidt (the vectors are already orthonormal to round-off,
/// from the eigensolver).
fn orthonormalise(v: &mut [Vec<f64>]) {
    for _ in 0..2 {
        for j in 0..v.len() {
            let (done, rest) = v.split_at_mut(j);
            let x = &mut rest[0];
            for q in done.iter() {
                let a = dot(q, x);
                for (xi, qi) in x.iter_mut().zip(q) {
                    *xi -= a * qi;
                }
            }
            let nrm = norm(x);
            if nrm > 0.0 {
                x.iter_mut().for_each(|xi| *xi /= nrm);
            }
        }
    }
}
