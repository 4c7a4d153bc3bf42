//! Spectra on a calculus: the Hodge pencils, the Laplace and Hodge spectra, eigenforms.

use super::*;

// ---------------------------------------------------------------------------------------------
// On a calculus

impl<G: Geometry, N: Dimension> Calculus<G, N> {
    /// The symmetric pencil of the Laplace–de Rham operator on primal k-forms,
    /// `(⋆ₖΔₖ, ⋆ₖ)` with `⋆ₖΔₖ = ⋆ₖ dₖ₋₁ ⋆ₖ₋₁⁻¹ dₖ₋₁ᵀ ⋆ₖ + dₖᵀ ⋆ₖ₊₁ dₖ` (exactly symmetric;
    /// for k = 0 the bare Laplacian `L = d₀ᵀ⋆₁d₀`). `(⋆ₖΔₖ) x = λ ⋆ₖ x` is `Δₖ x = λ x`.
    ///
    /// # Errors
    /// As [`star`](Self::star) and [`star_inv`](Self::star_inv).
    pub fn hodge_pencil<D: InDim<N>>(
        &self,
    ) -> Result<(SparseColMat<usize, f64>, MassMatrix), DecError> {
        let k = D::K;
        let n = N::N;
        let star = self.star_matrix(k)?;
        let mut total: Option<Matrix> = None;
        if k < n {
            let d = self.d_matrix(k)?;
            let t = d
                .transpose()?
                .compose(&*self.star_matrix(k + 1)?)?
                .compose(&d)?;
            total = Some(t);
        }
        if k > 0 {
            let d = self.d_matrix(k - 1)?;
            let sd = star.compose(&d)?;
            let t = sd
                .compose(&*self.star_inv_matrix(k - 1)?)?
                .compose(&sd.transpose()?)?;
            total = Some(match total {
                Some(a) => a.add(&t)?,
                None => t,
            });
        }
        let a = total.ok_or(DecError::LinearAlgebra("empty Laplacian".into()))?;
        let a = a.add(&a.transpose()?)?.scale(0.5);
        Ok((a.to_sparse()?, MassMatrix::from(&*star)))
    }

    /// The `k` smallest eigenpairs of Δ₀: `L φ = λ ⋆₀ φ` with this calculus's ⋆₀ (positive
    /// semidefinite convention: the smooth Laplace–Beltrami eigenvalues are −λ), kernel
    /// included.
    ///
    /// # Errors
    /// As [`hodge_spectrum`](Self::hodge_spectrum).
    pub fn laplace_spectrum(&self, k: usize, opts: &EigenOptions) -> Result<EigenPairs, DecError>
    where
        crate::D0: InDim<N>,
    {
        self.hodge_spectrum::<crate::D0>(k, opts)
    }

    /// The `k` smallest eigenpairs of the Laplace–de Rham operator Δ on primal `D`-forms, as
    /// `(⋆Δ) x = λ ⋆ x` ([`hodge_pencil`](Self::hodge_pencil)); eigenvectors
    /// ⋆-orthonormal.
    ///
    /// # Errors
    /// [`DecError::Unsupported`] where a star entry is not positive; as
    /// [`hodge_pencil`](Self::hodge_pencil) and [`smallest_eigenpairs`].
    pub fn hodge_spectrum<D: InDim<N>>(
        &self,
        k: usize,
        opts: &EigenOptions,
    ) -> Result<EigenPairs, DecError> {
        let (a, m) = self.hodge_pencil::<D>()?;
        if let MassMatrix::Diagonal(d) = &m {
            if let Some(i) = d.iter().position(|&x| !(x > 0.0)) {
                return Err(DecError::Unsupported {
                    operator: format!("the spectrum of Δ{}", D::K),
                    dual: self.dual_name().into(),
                    reason: format!(
                        "⋆{} of cell {i} is {:e}; the eigenproblem (⋆Δ) x = λ ⋆ x needs positive \
                         stars (a well-centred mesh, or the barycentric dual)",
                        D::K,
                        d[i]
                    ),
                });
            }
        }
        smallest_eigenpairs(&a, &m, k, opts)
    }

    /// The exact eigenform dφ of Δ₁ from an eigenfunction φ of Δ₀ (Δ₁dφ = dΔ₀φ), scaled to
    /// unit ⋆₁-norm.
    ///
    /// # Errors
    /// [`DecError::LengthMismatch`]; [`DecError::LinearAlgebra`] if dφ vanishes (below 10⁻⁸
    /// of |d| |φ|: φ constant on every component, and the kernel has no exact eigenform).
    pub fn exact_eigenform(&self, phi: &[f64]) -> Result<Form<D1, Primal>, DecError>
    where
        D1: InDim<N>,
    {
        let d = self.d_matrix(0)?;
        self.check_len(phi, 0)?;
        self.unit_one_form(d.apply(phi), apply_abs(&d, phi))
    }

    /// The coexact eigenform δψ = ⋆₁⁻¹ d₁ᵀ ⋆₂ ψ of Δ₁ from an eigenvector ψ of Δ₂ (Δ₁δψ =
    /// δΔ₂ψ; on a surface ψ is a function on the dual vertices, the MIT lecture's φ̃ = ⋆ψ, and δψ
    /// is its ⋆d̃φ̃ up to sign), scaled to unit ⋆₁-norm.
    ///
    /// # Errors
    /// As [`exact_eigenform`](Self::exact_eigenform), with [`codifferential`](Self::codifferential)'s.
    pub fn coexact_eigenform(&self, psi: &[f64]) -> Result<Form<D1, Primal>, DecError>
    where
        D1: InDim<N>,
        D2: InDim<N>,
    {
        let delta = self.codiff_matrix(2)?;
        self.check_len(psi, 2)?;
        self.unit_one_form(delta.apply(psi), apply_abs(&delta, psi))
    }

    /// `‖Δω − λω‖ / ‖ω‖` in the ⋆-norm of primal `D`-forms: how far `ω` is from being an
    /// eigenform of Δ with eigenvalue `λ`.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for a form of another calculus; as
    /// [`laplace_de_rham`](Self::laplace_de_rham).
    pub fn eigenform_residual<D: InDim<N>>(
        &self,
        lambda: f64,
        form: &Form<D, Primal>,
    ) -> Result<f64, DecError> {
        let x = form.values();
        let lap = self.laplacian_matrix(D::K)?;
        let r: Vec<f64> = lap
            .apply(x)
            .iter()
            .zip(x)
            .map(|(a, b)| a - lambda * b)
            .collect();
        let rf = self.form::<D, Primal>(r)?;
        let num = self.inner(&rf, &rf)?;
        let den = self.inner(form, form)?;
        Ok((num.max(0.0) / den).sqrt())
    }

    /// The Hodge energies of a primal `D`-form relative to its norm:
    /// `(‖δω‖² / ‖ω‖², ‖dω‖² / ‖ω‖²)`. An eigenform with eigenvalue λ > 0 is exact when the
    /// first is λ and the second 0, coexact the other way round; harmonic when both vanish.
    ///
    /// # Errors
    /// As [`eigenform_residual`](Self::eigenform_residual).
    pub fn hodge_energies<D: InDim<N>>(
        &self,
        form: &Form<D, Primal>,
    ) -> Result<(f64, f64), DecError> {
        let (k, n) = (D::K, N::N);
        let x = form.values();
        let den = self.inner(form, form)?;
        let exact = if k > 0 {
            let y = self.codiff_matrix(k)?.apply(x);
            let w = self.star_matrix(k - 1)?;
            let w = w.diagonal().expect("stars are diagonal");
            y.iter().zip(w).map(|(a, s)| a * a * s).sum::<f64>()
        } else {
            0.0
        };
        let coexact = if k < n {
            let y = self.d_matrix(k)?.apply(x);
            let w = self.star_matrix(k + 1)?;
            let w = w.diagonal().expect("stars are diagonal");
            y.iter().zip(w).map(|(a, s)| a * a * s).sum::<f64>()
        } else {
            0.0
        };
        Ok((exact / den, coexact / den))
    }

    fn check_len(&self, x: &[f64], k: usize) -> Result<(), DecError> {
        let want = self.num_cells(k);
        if x.len() != want {
            return Err(DecError::LengthMismatch {
                what: "eigenvector",
                expected: want,
                got: x.len(),
            });
        }
        Ok(())
    }

    /// `w / ‖w‖⋆`, or an error when `w` is zero up to the cancellation in computing it
    /// (`bound` = |D| |x| for `w = D x`).
    fn unit_one_form(&self, mut w: Vec<f64>, bound: Vec<f64>) -> Result<Form<D1, Primal>, DecError>
    where
        D1: InDim<N>,
    {
        let star = self.star_matrix(1)?;
        let s = star.diagonal().expect("stars are diagonal");
        let norm = |w: &[f64]| {
            w.iter()
                .zip(s)
                .map(|(a, b)| a * a * b.abs())
                .sum::<f64>()
                .sqrt()
        };
        let nm = norm(&w);
        if !(nm > 1e-8 * norm(&bound)) {
            return Err(DecError::LinearAlgebra(
                "the eigenform is zero (a kernel vector has no exact or coexact eigenform)".into(),
            ));
        }
        w.iter_mut().for_each(|v| *v /= nm);
        self.form::<D1, Primal>(w)
    }
}

/// `|D| |x|` (entrywise absolute values).
fn apply_abs(m: &Matrix, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; m.nrows()];
    for (i, j, v) in m.triplets() {
        y[i] += (v * x[j]).abs();
    }
    y
}
