//! Exit statuses: 0 success, 1 bad input (a file, a mesh, a parameter), 2 usage (clap's
//! own status for unknown flags and missing arguments), 3 numerical failure (a system that
//! is not positive definite or is singular, an iteration that did not converge).

use std::error::Error;
use stokes_dec::DecError;
use stokes_fields::FieldsError;
use stokes_phasefield::PhaseFieldError;
use stokes_topology::TopologyError;

/// Bad input.
pub const BAD_INPUT: u8 = 1;
/// A numerical failure.
pub const NUMERICAL: u8 = 3;

fn dec_is_numerical(e: &DecError) -> bool {
    matches!(
        e,
        DecError::NotPositiveDefinite { .. }
            | DecError::Singular { .. }
            | DecError::NoConvergence { .. }
            | DecError::FlipLimit { .. }
            | DecError::LinearAlgebra(_)
    )
}

/// Whether the error (or the library error it wraps) is a numerical failure.
pub fn is_numerical(e: &(dyn Error + 'static)) -> bool {
    if let Some(e) = e.downcast_ref::<DecError>() {
        return dec_is_numerical(e);
    }
    if let Some(e) = e.downcast_ref::<FieldsError>() {
        return match e {
            FieldsError::Dec(d) => dec_is_numerical(d),
            FieldsError::Topology(TopologyError::Dec(d)) => dec_is_numerical(d),
            FieldsError::RicciNoConvergence { .. }
            | FieldsError::RicciLineSearch { .. }
            | FieldsError::RicciFlipLimit { .. } => true,
            _ => false,
        };
    }
    if let Some(e) = e.downcast_ref::<TopologyError>() {
        return match e {
            TopologyError::Dec(d) => dec_is_numerical(d),
            TopologyError::SingularMatrix { .. } => true,
            _ => false,
        };
    }
    if let Some(e) = e.downcast_ref::<PhaseFieldError>() {
        return match e {
            PhaseFieldError::Dec(d) => dec_is_numerical(d),
            PhaseFieldError::NotConverged { .. } | PhaseFieldError::NonFiniteResult { .. } => true,
            _ => false,
        };
    }
    false
}

/// The exit status for an error of a command.
pub fn code(e: &(dyn Error + 'static)) -> u8 {
    if is_numerical(e) {
        NUMERICAL
    } else {
        BAD_INPUT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numerical_failures_are_told_apart_from_bad_input() {
        let singular: Box<dyn Error> = Box::new(DecError::NoConvergence {
            what: "an eigensolver".into(),
            residual: 1.0,
            tolerance: 1e-10,
        });
        assert_eq!(code(&*singular), NUMERICAL);
        let wrapped: Box<dyn Error> = Box::new(TopologyError::Dec(DecError::NotPositiveDefinite {
            pivot: 3,
            n: 10,
        }));
        assert_eq!(code(&*wrapped), NUMERICAL);
        // a NaN where a regularised normal should be is a numerical failure too
        let nan: Box<dyn Error> = Box::new(PhaseFieldError::NonFiniteResult {
            what: "regularised vector",
            cell: 4,
        });
        assert_eq!(code(&*nan), NUMERICAL);
        let capped: Box<dyn Error> = Box::new(FieldsError::RicciNoConvergence {
            iterations: 1,
            max_error: 0.2,
            tolerance: 1e-10,
            limiting_face: Some(7),
        });
        assert_eq!(code(&*capped), NUMERICAL);
        let bad: Box<dyn Error> = "no such file".into();
        assert_eq!(code(&*bad), BAD_INPUT);
        let bad: Box<dyn Error> = Box::new(TopologyError::NonOrientable);
        assert_eq!(code(&*bad), BAD_INPUT);
    }
}
