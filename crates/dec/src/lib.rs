//! stokes-dec (in progress)
#![warn(missing_docs)]
mod calculus;
pub mod cotan;
mod degree;
mod dual;
mod error;
mod form;
mod geometry;
mod matrix;
mod named;
mod operator;
pub mod solve;

pub use calculus::{Calculus, N0Complement};
pub use degree::{
    D0, D1, D2, D3, Degree, Dim1, Dim2, Dim3, Dimension, Dual, InDim, Pred, Primal, Primality, Succ,
};
pub use dual::{Barycentric, Circumcentric, DualStructure, MixedVoronoi, Volumes};
pub use error::DecError;
pub use form::{Dual0, Dual1, Dual2, Dual3, Form, Primal0, Primal1, Primal2, Primal3};
pub use geometry::{Geometry, Intrinsic, LocalSimplex, local_simplex};
pub use matrix::Matrix;
pub use named::{CellIndex, NamedOperator, OPERATOR_NAMES};
pub use operator::{Operator, Space};
