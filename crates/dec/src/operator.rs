//! Typed linear operators between form spaces.

use crate::DecError;
use crate::degree::{Degree, Primality};
use crate::form::Form;
use crate::matrix::Matrix;
use std::marker::PhantomData;
use std::sync::Arc;

/// A space of discrete forms: what an operator maps from and to.
pub trait Space: Sized + 'static {
    /// The degree.
    const DEGREE: usize;
    /// True for dual forms.
    const IS_DUAL: bool;
    #[doc(hidden)]
    fn space_values(&self) -> &[f64];
    #[doc(hidden)]
    fn space_owner(&self) -> u64;
    #[doc(hidden)]
    fn space_make(values: Vec<f64>, owner: u64) -> Self;
}

impl<D: Degree, P: Primality> Space for Form<D, P> {
    const DEGREE: usize = D::K;
    const IS_DUAL: bool = P::IS_DUAL;
    fn space_values(&self) -> &[f64] {
        self.values()
    }
    fn space_owner(&self) -> u64 {
        self.owner()
    }
    fn space_make(values: Vec<f64>, owner: u64) -> Self {
        Form::from_parts(values, owner)
    }
}

/// A linear map from forms of type `A` to forms of type `B` on one complex, as a diagonal
/// or sparse matrix (rows: the cells of `B`, columns: the cells of `A`).
///
/// Built-in operators come from a [`Calculus`](crate::Calculus), which caches them; cloning
/// an operator shares its matrix. Operators compose with `*` (a product whose types must
/// chain), add with `+`, scale with `f64 * op`, and apply to forms with `op * &form` or
/// [`apply`](Self::apply). A user-written operator
/// ([`Calculus::operator`](crate::Calculus::operator)) composes exactly like a built-in one.
///
/// Composing operators whose types do not chain does not compile:
///
/// ```compile_fail,E0308
/// use stokes_dec::{Calculus, Dim2, D0, D1};
/// let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
/// let d0 = calc.d::<D0>().unwrap();
/// let _ = &d0 * &d0; // d₀ after d₀: a 1-form is not a 0-form
/// ```
///
/// while d₁ after d₀ does, and is zero:
///
/// ```
/// use stokes_dec::{Calculus, Dim2, D0, D1};
/// let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
/// let dd = &calc.d::<D1>().unwrap() * &calc.d::<D0>().unwrap();
/// assert!(dd.matrix().triplets().iter().all(|&(_, _, v)| v == 0.0));
/// ```
pub struct Operator<A: Space, B: Space> {
    matrix: Arc<Matrix>,
    owner: u64,
    _m: PhantomData<fn(A) -> B>,
}

impl<A: Space, B: Space> Clone for Operator<A, B> {
    fn clone(&self) -> Self {
        Operator {
            matrix: self.matrix.clone(),
            owner: self.owner,
            _m: PhantomData,
        }
    }
}

impl<A: Space, B: Space> std::fmt::Debug for Operator<A, B> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Operator({}{} → {}{}, {}×{}{})",
            if A::IS_DUAL { "dual " } else { "" },
            A::DEGREE,
            if B::IS_DUAL { "dual " } else { "" },
            B::DEGREE,
            self.matrix.nrows(),
            self.matrix.ncols(),
            if self.matrix.diagonal().is_some() {
                ", diagonal"
            } else {
                ""
            }
        )
    }
}

impl<A: Space, B: Space> Operator<A, B> {
    pub(crate) fn from_matrix(matrix: Arc<Matrix>, owner: u64) -> Self {
        Operator {
            matrix,
            owner,
            _m: PhantomData,
        }
    }

    /// The matrix.
    pub fn matrix(&self) -> &Matrix {
        &self.matrix
    }

    /// The shared handle to the matrix (the calculus caches it).
    pub(crate) fn shared_matrix(&self) -> Arc<Matrix> {
        self.matrix.clone()
    }

    /// The matrix as a faer sparse matrix (a diagonal is expanded).
    ///
    /// # Errors
    /// [`DecError::LinearAlgebra`] if faer cannot allocate it.
    pub fn to_faer(&self) -> Result<faer::sparse::SparseColMat<usize, f64>, DecError> {
        self.matrix.to_sparse()
    }

    pub(crate) fn owner(&self) -> u64 {
        self.owner
    }

    /// `self ∘ rhs`: first `rhs`, then `self`.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for operators of different calculi.
    pub fn compose<Z: Space>(&self, rhs: &Operator<Z, A>) -> Result<Operator<Z, B>, DecError> {
        if self.owner != rhs.owner {
            return Err(DecError::WrongComplex {
                what: "an operator",
            });
        }
        Ok(Operator::from_matrix(
            Arc::new(self.matrix.compose(&rhs.matrix)?),
            self.owner,
        ))
    }

    /// `self + rhs`.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for operators of different calculi.
    pub fn try_add(&self, rhs: &Self) -> Result<Self, DecError> {
        if self.owner != rhs.owner {
            return Err(DecError::WrongComplex {
                what: "an operator",
            });
        }
        Ok(Operator::from_matrix(
            Arc::new(self.matrix.add(&rhs.matrix)?),
            self.owner,
        ))
    }

    /// `c · self`.
    pub fn scaled(&self, c: f64) -> Self {
        Operator::from_matrix(Arc::new(self.matrix.scale(c)), self.owner)
    }

    /// Applies the operator to a form.
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] if the form belongs to another calculus.
    pub fn apply(&self, x: &A) -> Result<B, DecError> {
        if x.space_owner() != self.owner {
            return Err(DecError::WrongComplex { what: "a form" });
        }
        Ok(B::space_make(
            self.matrix.apply(x.space_values()),
            self.owner,
        ))
    }
}

impl<A: Space, B: Space, C: Space> std::ops::Mul<&Operator<A, B>> for &Operator<B, C> {
    type Output = Operator<A, C>;
    /// Composition `self ∘ rhs`.
    ///
    /// # Panics
    /// If the operators belong to different calculi (use [`Operator::compose`] to get an
    /// error instead).
    fn mul(self, rhs: &Operator<A, B>) -> Operator<A, C> {
        match self.compose(rhs) {
            Ok(op) => op,
            Err(e) => panic!("{e}"),
        }
    }
}

impl<A: Space, B: Space> std::ops::Mul<&A> for &Operator<A, B> {
    type Output = B;
    /// Application to a form.
    ///
    /// # Panics
    /// If the form belongs to another calculus (use [`Operator::apply`] to get an error).
    fn mul(self, rhs: &A) -> B {
        match self.apply(rhs) {
            Ok(f) => f,
            Err(e) => panic!("{e}"),
        }
    }
}

impl<A: Space, B: Space> std::ops::Add for &Operator<A, B> {
    type Output = Operator<A, B>;
    /// The sum.
    ///
    /// # Panics
    /// If the operators belong to different calculi (use [`Operator::try_add`]).
    fn add(self, rhs: Self) -> Operator<A, B> {
        match self.try_add(rhs) {
            Ok(op) => op,
            Err(e) => panic!("{e}"),
        }
    }
}

impl<A: Space, B: Space> std::ops::Sub for &Operator<A, B> {
    type Output = Operator<A, B>;
    /// The difference.
    ///
    /// # Panics
    /// If the operators belong to different calculi.
    fn sub(self, rhs: Self) -> Operator<A, B> {
        match self.try_add(&rhs.scaled(-1.0)) {
            Ok(op) => op,
            Err(e) => panic!("{e}"),
        }
    }
}

impl<A: Space, B: Space> std::ops::Mul<&Operator<A, B>> for f64 {
    type Output = Operator<A, B>;
    fn mul(self, rhs: &Operator<A, B>) -> Operator<A, B> {
        rhs.scaled(self)
    }
}
