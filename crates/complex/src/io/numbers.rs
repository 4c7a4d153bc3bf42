//! Plain-text lists of numbers: files of one value per cell (a cochain, vertex weights), face
//! masks (one face id per line), and the option values of the command-line tool
//! (`VERTEX:VALUE` lists such as `--cones 0:1,17:-1`, comma-separated lists of positive
//! numbers such as `--eps 2,1,0.5`).
//!
//! **Value files** ([`read_values`]). Numbers separated by any ASCII whitespace, any number
//! per line; `#` starts a comment that runs to the end of the line. Each token is converted
//! with `str::parse::<f64>` (exact, correctly rounded) and must be finite.
//!
//! **Face masks** ([`read_face_ids`]). One 0-based face id per line; blank lines and lines
//! whose first non-blank byte is `#` are skipped; a repeated id counts once (first
//! occurrence kept); at least one id is required.
//!
//! **Vertex lists** ([`vertex_reals`], [`vertex_integers`]). Items separated by commas, blank
//! items skipped, each item `VERTEX:VALUE` with a 0-based vertex id; spaces around either
//! part are ignored. Items are numbered from 1 in error messages, blank items not counted.
//!
//! **Number lists** ([`parse_reals`], [`parse_real`], [`check_positive`]). Items separated by
//! commas (every item must be a number, as in clap's `value_delimiter = ','`), each trimmed and
//! converted with `str::parse::<f64>`; [`check_positive`] then requires every value to be
//! finite and positive, and optionally the list to decrease strictly.
//!
//! Nothing here reserves memory from a count in the input: every list grows with the tokens
//! actually read.

use super::text::{is_space, lines, show};

/// What is wrong with a list of numbers. Line numbers are 1-based; items of an option are
/// numbered from 1.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ListError {
    /// A token of a value file is not a number.
    #[error("line {line}: `{token}` is not a number")]
    NotANumber {
        /// The line.
        line: usize,
        /// The token (at most 40 characters).
        token: String,
    },
    /// A token of a value file is a number but infinite or NaN.
    #[error("line {line}: `{token}` is not finite")]
    NotFinite {
        /// The line.
        line: usize,
        /// The token.
        token: String,
    },
    /// A line of a face mask is not a 0-based integer.
    #[error("line {line}: '{token}' is not a face id (a 0-based integer)")]
    NotAFaceId {
        /// The line.
        line: usize,
        /// The line's content.
        token: String,
    },
    /// A face id of a mask is not below the number of faces.
    #[error("line {line}: face id {face} is out of range (the mesh has {faces} faces)")]
    FaceOutOfRange {
        /// The line.
        line: usize,
        /// The face id.
        face: usize,
        /// The number of faces of the mesh.
        faces: usize,
    },
    /// A face mask without any face id.
    #[error("no face id in the mask")]
    NoFaceId,
    /// An item of a vertex list is not `VERTEX:VALUE`.
    #[error("--{option}: item {item} '{text}' is not VERTEX:{value_name}")]
    NotAPair {
        /// The option (without the dashes).
        option: &'static str,
        /// The item's number, from 1.
        item: usize,
        /// The item.
        text: String,
        /// What the value is called in the usage (`VALUE`, `INDEX`).
        value_name: &'static str,
    },
    /// The vertex of an item is not a 0-based integer.
    #[error("--{option}: item {item} '{text}': bad vertex id '{vertex}'")]
    BadVertex {
        /// The option.
        option: &'static str,
        /// The item's number, from 1.
        item: usize,
        /// The item.
        text: String,
        /// The vertex part.
        vertex: String,
    },
    /// The value of an item is not a number (or, for [`vertex_integers`], not an `i32`).
    #[error("--{option}: item {item} '{text}': bad value '{value}', not {expected}")]
    BadValue {
        /// The option.
        option: &'static str,
        /// The item's number, from 1.
        item: usize,
        /// The item.
        text: String,
        /// The value part.
        value: String,
        /// What it should be, in words (`a number`, `an integer`).
        expected: &'static str,
    },
    /// The value of an item, times the scale, is infinite or NaN.
    #[error("--{option}: item {item} '{text}': the value is not finite")]
    ValueNotFinite {
        /// The option.
        option: &'static str,
        /// The item's number, from 1.
        item: usize,
        /// The item.
        text: String,
    },
    /// An item of a number list is not a number.
    #[error("'{text}' is not a number: {reason}")]
    NotANumberItem {
        /// The item.
        text: String,
        /// Why `str::parse::<f64>` refused it.
        reason: String,
    },
    /// A value that must be positive is zero, negative, infinite or NaN.
    #[error("--{option} must be positive, got {value}")]
    NotPositive {
        /// The option.
        option: &'static str,
        /// The value.
        value: f64,
    },
    /// A list that must decrease strictly does not.
    #[error("--{option} {values:?}: the values must decrease")]
    NotDecreasing {
        /// The option.
        option: &'static str,
        /// The list.
        values: Vec<f64>,
    },
}

/// The bytes of `line` before a `#` comment.
fn uncommented(line: &[u8]) -> &[u8] {
    match line.iter().position(|&b| b == b'#') {
        Some(i) => &line[..i],
        None => line,
    }
}

/// `bytes` without leading and trailing ASCII whitespace.
fn trim(bytes: &[u8]) -> &[u8] {
    let start = bytes
        .iter()
        .position(|&b| !is_space(b))
        .unwrap_or(bytes.len());
    let end = bytes
        .iter()
        .rposition(|&b| !is_space(b))
        .map_or(start, |e| e + 1);
    &bytes[start..end]
}

/// Reads a value file (see the [module documentation](self)): every number, in file order.
///
/// # Errors
/// [`ListError::NotANumber`] and [`ListError::NotFinite`], naming the line and the token.
pub fn read_values(bytes: &[u8]) -> Result<Vec<f64>, ListError> {
    let mut values = Vec::new();
    for (line, content) in lines(bytes) {
        for tok in uncommented(content)
            .split(|&b| is_space(b))
            .filter(|t| !t.is_empty())
        {
            let x: f64 = std::str::from_utf8(tok)
                .ok()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| ListError::NotANumber {
                    line,
                    token: show(tok),
                })?;
            if !x.is_finite() {
                return Err(ListError::NotFinite {
                    line,
                    token: show(tok),
                });
            }
            values.push(x);
        }
    }
    Ok(values)
}

/// Reads a face mask for a mesh of `n_faces` faces (see the [module documentation](self)):
/// the distinct face ids in order of first appearance.
///
/// # Errors
/// [`ListError::NotAFaceId`] and [`ListError::FaceOutOfRange`] naming the line;
/// [`ListError::NoFaceId`] for a mask without ids.
pub fn read_face_ids(bytes: &[u8], n_faces: usize) -> Result<Vec<usize>, ListError> {
    let mut ids = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for (line, content) in lines(bytes) {
        let s = trim(content);
        if s.is_empty() || s.starts_with(b"#") {
            continue;
        }
        let face: usize = std::str::from_utf8(s)
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| ListError::NotAFaceId {
                line,
                token: show(s),
            })?;
        if face >= n_faces {
            return Err(ListError::FaceOutOfRange {
                line,
                face,
                faces: n_faces,
            });
        }
        if seen.insert(face) {
            ids.push(face);
        }
    }
    if ids.is_empty() {
        return Err(ListError::NoFaceId);
    }
    Ok(ids)
}

/// The non-blank items of a vertex list, each split at its first `:`, with their numbers.
fn vertex_items<'a>(
    text: &'a str,
    option: &'static str,
    value_name: &'static str,
) -> impl Iterator<Item = Result<(usize, &'a str, usize, &'a str), ListError>> + 'a {
    text.split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .enumerate()
        .map(move |(i, item)| {
            let number = i + 1;
            let Some((v, x)) = item.split_once(':') else {
                return Err(ListError::NotAPair {
                    option,
                    item: number,
                    text: show(item.as_bytes()),
                    value_name,
                });
            };
            let vertex: usize = v.trim().parse().map_err(|_| ListError::BadVertex {
                option,
                item: number,
                text: show(item.as_bytes()),
                vertex: show(v.as_bytes()),
            })?;
            Ok((number, item, vertex, x.trim()))
        })
}

/// Parses a `VERTEX:VALUE` list of real values (see the [module documentation](self)) and
/// multiplies each value by `scale` (π/2 for a value in quarter turns, 1 for radians).
///
/// # Errors
/// [`ListError::NotAPair`], [`ListError::BadVertex`], [`ListError::BadValue`] (not a
/// number), [`ListError::ValueNotFinite`] (the value or its product with `scale` is infinite
/// or NaN), each naming the item.
pub fn vertex_reals(
    text: &str,
    option: &'static str,
    scale: f64,
) -> Result<Vec<(usize, f64)>, ListError> {
    vertex_items(text, option, "VALUE")
        .map(|it| {
            let (number, item, vertex, x) = it?;
            let value: f64 = x.parse().map_err(|_| ListError::BadValue {
                option,
                item: number,
                text: show(item.as_bytes()),
                value: show(x.as_bytes()),
                expected: "a number",
            })?;
            let scaled = value * scale;
            if !scaled.is_finite() {
                return Err(ListError::ValueNotFinite {
                    option,
                    item: number,
                    text: show(item.as_bytes()),
                });
            }
            Ok((vertex, scaled))
        })
        .collect()
}

/// Parses a `VERTEX:INDEX` list of integer values (`i32`), see the
/// [module documentation](self).
///
/// # Errors
/// [`ListError::NotAPair`], [`ListError::BadVertex`], [`ListError::BadValue`] (not an
/// integer that fits `i32`), each naming the item.
pub fn vertex_integers(text: &str, option: &'static str) -> Result<Vec<(usize, i32)>, ListError> {
    vertex_items(text, option, "INDEX")
        .map(|it| {
            let (number, item, vertex, x) = it?;
            let value: i32 = x.parse().map_err(|_| ListError::BadValue {
                option,
                item: number,
                text: show(item.as_bytes()),
                value: show(x.as_bytes()),
                expected: "an integer",
            })?;
            Ok((vertex, value))
        })
        .collect()
}

/// Parses one number of a number list: the item, trimmed, by `str::parse::<f64>` (so `inf`
/// and `NaN` are numbers here; [`check_positive`] refuses them).
///
/// # Errors
/// [`ListError::NotANumberItem`] with the item and the reason.
pub fn parse_real(text: &str) -> Result<f64, ListError> {
    text.trim()
        .parse::<f64>()
        .map_err(|e| ListError::NotANumberItem {
            text: show(text.as_bytes()),
            reason: e.to_string(),
        })
}

/// Parses a comma-separated number list: [`parse_real`] on every item (an empty item is an
/// error, as with clap's `value_delimiter = ','`).
///
/// # Errors
/// [`parse_real`]'s.
pub fn parse_reals(text: &str) -> Result<Vec<f64>, ListError> {
    text.split(',').map(parse_real).collect()
}

/// Checks that every value of the option is finite and positive and, when `decreasing`,
/// that the list decreases strictly.
///
/// # Errors
/// [`ListError::NotPositive`] naming the first bad value; [`ListError::NotDecreasing`].
pub fn check_positive(
    option: &'static str,
    values: &[f64],
    decreasing: bool,
) -> Result<(), ListError> {
    if let Some(&value) = values.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(ListError::NotPositive { option, value });
    }
    if decreasing && values.windows(2).any(|w| w[1] >= w[0]) {
        return Err(ListError::NotDecreasing {
            option,
            values: values.to_vec(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_files() {
        let v = read_values(b"1 -2.5e-3 # a comment 7\n\n\t0x\r\n").unwrap_err();
        assert_eq!(
            v,
            ListError::NotANumber {
                line: 3,
                token: "0x".into()
            }
        );
        assert_eq!(
            read_values(b"1 -2.5e-3 # 7 x\n\n\t4e1\r\n# only a comment\n-0").unwrap(),
            vec![1.0, -2.5e-3, 40.0, -0.0]
        );
        assert!(read_values(b"").unwrap().is_empty());
        assert_eq!(
            read_values(b"1\n2 inf").unwrap_err(),
            ListError::NotFinite {
                line: 2,
                token: "inf".into()
            }
        );
        assert!(matches!(
            read_values(b"1\nNaN"),
            Err(ListError::NotFinite { line: 2, .. })
        ));
        // non-UTF-8 bytes in a comment are fine, in a token they are not a number
        assert_eq!(read_values(b"3 # \xff\xfe\n").unwrap(), vec![3.0]);
        assert!(matches!(
            read_values(b"3 \xff"),
            Err(ListError::NotANumber { line: 1, .. })
        ));
        let e = read_values(b"1\n2\nseven").unwrap_err().to_string();
        assert_eq!(e, "line 3: `seven` is not a number");
    }

    #[test]
    fn value_files_round_trip_bit_exactly() {
        let values = [0.1, -0.0, 1e-310, f64::MAX, -f64::MIN_POSITIVE, 1.0 / 3.0];
        let text: String = values.iter().map(|v| format!("{v:?}\n")).collect();
        let back = read_values(text.as_bytes()).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&values));
    }

    #[test]
    fn face_masks() {
        assert_eq!(
            read_face_ids(b"3\n\n# hole\n 1 \r\n3\n0\n", 4).unwrap(),
            vec![3, 1, 0]
        );
        assert_eq!(
            read_face_ids(b"1\n2\n\n99999\n", 10).unwrap_err(),
            ListError::FaceOutOfRange {
                line: 4,
                face: 99999,
                faces: 10
            }
        );
        assert_eq!(
            read_face_ids(b"1\nseven\n", 10).unwrap_err(),
            ListError::NotAFaceId {
                line: 2,
                token: "seven".into()
            }
        );
        assert!(matches!(
            read_face_ids(b"-1", 10),
            Err(ListError::NotAFaceId { line: 1, .. })
        ));
        assert!(matches!(
            read_face_ids(b"1 2", 10),
            Err(ListError::NotAFaceId { line: 1, .. })
        ));
        assert_eq!(read_face_ids(b"# none\n\n", 10), Err(ListError::NoFaceId));
        assert_eq!(
            read_face_ids(b"0", 0).unwrap_err().to_string(),
            "line 1: face id 0 is out of range (the mesh has 0 faces)"
        );
    }

    #[test]
    fn vertex_lists() {
        let h = std::f64::consts::FRAC_PI_2;
        assert_eq!(
            vertex_reals(" 0:1, 17 : -2 ,,230:0.5,", "cones", h).unwrap(),
            vec![(0, h), (17, -2.0 * h), (230, 0.5 * h)]
        );
        assert!(vertex_reals("", "cones", h).unwrap().is_empty());
        assert_eq!(
            vertex_reals("0:1,0;1", "cones", h).unwrap_err(),
            ListError::NotAPair {
                option: "cones",
                item: 2,
                text: "0;1".into(),
                value_name: "VALUE"
            }
        );
        let e = vertex_reals("0;1", "cones", h).unwrap_err().to_string();
        assert!(e.contains("VERTEX:VALUE") && e.contains("--cones"), "{e}");
        assert!(matches!(
            vertex_reals("-1:1", "cones", h),
            Err(ListError::BadVertex { item: 1, .. })
        ));
        assert!(matches!(
            vertex_reals("1:x", "angles", 1.0),
            Err(ListError::BadValue {
                option: "angles",
                item: 1,
                ..
            })
        ));
        // finite values whose product with the scale overflows: the item is named
        assert!(matches!(
            vertex_reals("0:1.5e308,1:-1.5e308", "cones", h),
            Err(ListError::ValueNotFinite { item: 1, .. })
        ));
        assert!(matches!(
            vertex_reals("0:NaN", "angles", 1.0),
            Err(ListError::ValueNotFinite { item: 1, .. })
        ));
        assert_eq!(
            vertex_integers("5:1, 99:-1", "singularities").unwrap(),
            vec![(5, 1), (99, -1)]
        );
        assert!(matches!(
            vertex_integers("5:1.5", "singularities"),
            Err(ListError::BadValue {
                expected: "an integer",
                ..
            })
        ));
        assert!(matches!(
            vertex_integers("5:4294967296", "singularities"),
            Err(ListError::BadValue { .. })
        ));
        let e = vertex_integers("0;1", "singularities")
            .unwrap_err()
            .to_string();
        assert!(e.contains("VERTEX:INDEX"), "{e}");
    }

    #[test]
    fn positive_lists() {
        assert_eq!(parse_reals("2, 1,0.5").unwrap(), vec![2.0, 1.0, 0.5]);
        assert!(matches!(
            parse_reals("2,,1"),
            Err(ListError::NotANumberItem { .. })
        ));
        assert!(check_positive("eps", &[2.0, 1.0, 1.0], false).is_ok());
        assert_eq!(
            check_positive("lambda", &[2.0, 1.0, 1.0], true),
            Err(ListError::NotDecreasing {
                option: "lambda",
                values: vec![2.0, 1.0, 1.0]
            })
        );
        for bad in [0.0, -1.0, f64::INFINITY, f64::NAN] {
            let e = check_positive("eps", &[1.0, bad], false).unwrap_err();
            assert!(
                matches!(e, ListError::NotPositive { option: "eps", .. }),
                "{bad}"
            );
            assert!(e.to_string().contains("positive"));
        }
        assert!(check_positive("eps", &[], true).is_ok());
    }
}
