//! Discrete differential forms with their degree and primality in the type.

use crate::DecError;
use crate::degree::{D0, D1, D2, D3, Degree, Dual, Primal, Primality};
use std::marker::PhantomData;

/// A discrete k-form: one real value per primal k-cell (a primal form, a cochain: the
/// integral of a smooth k-form over each cell) or per dual k-cell (a dual form, indexed by the
/// primal (n−k)-cells the dual cells belong to).
///
/// It remembers the calculus (and so the complex) it was made for: forms of different
/// complexes cannot be combined, and adding forms of different degree or primality does not
/// compile:
///
/// ```compile_fail,E0308
/// use stokes_dec::{Calculus, Dim2, D1, Primal, Dual};
/// use stokes_complex::generators;
/// let calc = Calculus::<_, Dim2>::new(generators::icosphere(1).unwrap()).unwrap();
/// let a = calc.zero_form::<D1, Primal>();
/// let b = calc.zero_form::<D1, Dual>();
/// let _ = &a + &b; // a primal 1-form plus a dual 1-form
/// ```
///
/// The same sum of two primal 1-forms compiles:
///
/// ```
/// use stokes_dec::{Calculus, Dim2, D1, Primal};
/// use stokes_complex::generators;
/// let calc = Calculus::<_, Dim2>::new(generators::icosphere(1).unwrap()).unwrap();
/// let a = calc.zero_form::<D1, Primal>();
/// let b = calc.zero_form::<D1, Primal>();
/// let c = (&a + &b).unwrap();
/// assert_eq!(c.len(), calc.num_cells(1));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Form<D: Degree, P: Primality> {
    values: Vec<f64>,
    owner: u64,
    _m: PhantomData<(D, P)>,
}

/// A primal 0-form (values at vertices).
pub type Primal0 = Form<D0, Primal>;
/// A primal 1-form (values on edges).
pub type Primal1 = Form<D1, Primal>;
/// A primal 2-form (values on faces).
pub type Primal2 = Form<D2, Primal>;
/// A primal 3-form (values on tetrahedra / voxels).
pub type Primal3 = Form<D3, Primal>;
/// A dual 0-form (values at dual vertices: per top cell).
pub type Dual0 = Form<D0, Dual>;
/// A dual 1-form.
pub type Dual1 = Form<D1, Dual>;
/// A dual 2-form.
pub type Dual2 = Form<D2, Dual>;
/// A dual 3-form.
pub type Dual3 = Form<D3, Dual>;

impl<D: Degree, P: Primality> Form<D, P> {
    pub(crate) fn from_parts(values: Vec<f64>, owner: u64) -> Self {
        Form {
            values,
            owner,
            _m: PhantomData,
        }
    }

    /// The degree k.
    pub fn degree(&self) -> usize {
        D::K
    }

    /// True for a dual form.
    pub fn is_dual(&self) -> bool {
        P::IS_DUAL
    }

    /// The values, one per cell.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values, mutable (the length cannot change).
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// The values, consuming the form.
    pub fn into_values(self) -> Vec<f64> {
        self.values
    }

    /// The number of values.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// True when there are no values (a complex without cells of this degree).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    pub(crate) fn owner(&self) -> u64 {
        self.owner
    }

    fn check_same(&self, other: &Self) -> Result<(), DecError> {
        if self.owner != other.owner {
            return Err(DecError::WrongComplex { what: "a form" });
        }
        Ok(())
    }

    /// `self + c · other` (an axpy).
    ///
    /// # Errors
    /// [`DecError::WrongComplex`] for forms of different complexes.
    pub fn add_scaled(&self, c: f64, other: &Self) -> Result<Self, DecError> {
        self.check_same(other)?;
        Ok(Self::from_parts(
            self.values
                .iter()
                .zip(&other.values)
                .map(|(a, b)| a + c * b)
                .collect(),
            self.owner,
        ))
    }

    /// `c · self`.
    pub fn scaled(&self, c: f64) -> Self {
        Self::from_parts(self.values.iter().map(|a| c * a).collect(), self.owner)
    }

    /// The largest absolute value (0 for an empty form).
    pub fn max_abs(&self) -> f64 {
        self.values.iter().fold(0.0, |m, v| m.max(v.abs()))
    }
}

impl<D: Degree, P: Primality> std::ops::Add for &Form<D, P> {
    type Output = Result<Form<D, P>, DecError>;
    /// The sum; an error for forms of different complexes.
    fn add(self, rhs: Self) -> Self::Output {
        self.add_scaled(1.0, rhs)
    }
}

impl<D: Degree, P: Primality> std::ops::Sub for &Form<D, P> {
    type Output = Result<Form<D, P>, DecError>;
    /// The difference; an error for forms of different complexes.
    fn sub(self, rhs: Self) -> Self::Output {
        self.add_scaled(-1.0, rhs)
    }
}

impl<D: Degree, P: Primality> std::ops::Mul<&Form<D, P>> for f64 {
    type Output = Form<D, P>;
    fn mul(self, rhs: &Form<D, P>) -> Form<D, P> {
        rhs.scaled(self)
    }
}

impl<D: Degree, P: Primality> std::ops::Neg for &Form<D, P> {
    type Output = Form<D, P>;
    fn neg(self) -> Form<D, P> {
        self.scaled(-1.0)
    }
}
