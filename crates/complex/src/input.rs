//! The input error every crate of the workspace shares: a length that does not match, a
//! value that is not finite, an index or value out of its range. Each crate's error wraps it
//! (`Input(InputError)`), so that a caller handles these three cases the same way
//! everywhere, and the checks are written once ([`check_len`], [`check_finite`],
//! [`check_index`]).

/// A bad argument: a wrong length, a non-finite value, an index or value out of range. Every
/// variant names what and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InputError {
    /// An array has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    LengthMismatch {
        /// What the array holds.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// What the array holds.
        what: &'static str,
        /// The first bad index.
        index: usize,
    },
    /// An index (a vertex, edge or face id) is not below the number of elements.
    #[error("{what} {index} does not exist (there are {len})")]
    OutOfRange {
        /// What the index refers to ("vertex", "edge", "face").
        what: &'static str,
        /// The index given.
        index: usize,
        /// The number of elements.
        len: usize,
    },
}

/// `Ok` when `got == expected`, else [`InputError::LengthMismatch`].
///
/// # Errors
/// [`InputError::LengthMismatch`].
pub fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), InputError> {
    if expected == got {
        Ok(())
    } else {
        Err(InputError::LengthMismatch {
            what,
            expected,
            got,
        })
    }
}

/// `Ok` when every value is finite, else [`InputError::NonFinite`] naming the first bad one.
///
/// # Errors
/// [`InputError::NonFinite`].
pub fn check_finite(what: &'static str, values: &[f64]) -> Result<(), InputError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(InputError::NonFinite { what, index }),
    }
}

/// `Ok` when `index < len`, else [`InputError::OutOfRange`].
///
/// # Errors
/// [`InputError::OutOfRange`].
pub fn check_index(what: &'static str, index: usize, len: usize) -> Result<(), InputError> {
    if index < len {
        Ok(())
    } else {
        Err(InputError::OutOfRange { what, index, len })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_check_names_the_offender() {
        assert_eq!(check_len("vertex values", 3, 3), Ok(()));
        let e = check_len("vertex values", 3, 2).unwrap_err();
        assert_eq!(e.to_string(), "vertex values: expected 3 values, got 2");
        assert_eq!(check_finite("u", &[1.0, 2.0]), Ok(()));
        let e = check_finite("u", &[1.0, f64::INFINITY, f64::NAN]).unwrap_err();
        assert_eq!(
            e,
            InputError::NonFinite {
                what: "u",
                index: 1
            }
        );
        assert_eq!(check_index("face", 4, 5), Ok(()));
        let e = check_index("face", 5, 5).unwrap_err();
        assert_eq!(e.to_string(), "face 5 does not exist (there are 5)");
    }
}
