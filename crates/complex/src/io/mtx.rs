//! Matrix Market coordinate files (`.mtx`), for sparse operators: incidence matrices, Hodge
//! stars, Laplacians.
//!
//! **Write.** The banner `%%MatrixMarket matrix coordinate real|integer general|symmetric`, a
//! comment line, the size line `nrows ncols nnz`, then one line `i j value` per entry with
//! 1-based indices, in the order given. Real values are printed in Rust's shortest round-trip
//! form (`0.1`, `-0.0`, `1e-300`, `inf`, `NaN`), so reading gives back the same bits. Entries are
//! written as given: repeated entries are not summed (readers of the format add them up).
//! For [`Symmetry::Symmetric`] the matrix must be square and only the lower triangle
//! (`i >= j`) is given, as the format requires.
//!
//! **Read.** [`read_coordinate`] accepts the fields `real`, `double`, `integer` and `pattern`
//! (every value 1) and the symmetries `general`, `symmetric` and `skew-symmetric`, expanding the
//! latter two to both triangles; `%` comment lines are skipped. The `array` format and the
//! `complex` and `hermitian` kinds are [`IoError::Unsupported`].

use super::text::{Tokens, bounded, lines, show, words};
use super::{IoError, write_err};
use crate::Incidence;
use std::io::{BufWriter, Write};

const FORMAT: &str = "Matrix Market";

/// Which triangle of the matrix a file stores.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Symmetry {
    /// Every entry is stored.
    #[default]
    General,
    /// The matrix is symmetric; only entries with `row >= col` are stored.
    Symmetric,
}

fn unsupported(message: String) -> IoError {
    IoError::Unsupported {
        format: FORMAT,
        message,
    }
}

fn check_entries<T>(
    nrows: usize,
    ncols: usize,
    entries: &[(usize, usize, T)],
    symmetry: Symmetry,
) -> Result<(), IoError> {
    if symmetry == Symmetry::Symmetric && nrows != ncols {
        return Err(unsupported(format!(
            "a symmetric matrix must be square, not {nrows} × {ncols}"
        )));
    }
    for (k, &(i, j, _)) in entries.iter().enumerate() {
        if i >= nrows || j >= ncols {
            return Err(unsupported(format!(
                "entry {k} at ({i}, {j}) is outside the {nrows} × {ncols} matrix"
            )));
        }
        if symmetry == Symmetry::Symmetric && i < j {
            return Err(unsupported(format!(
                "entry {k} at ({i}, {j}) is above the diagonal; a symmetric file stores the lower triangle"
            )));
        }
    }
    Ok(())
}

fn write_entries<T: Copy>(
    w: &mut dyn Write,
    field: &str,
    nrows: usize,
    ncols: usize,
    entries: &[(usize, usize, T)],
    symmetry: Symmetry,
    value: impl Fn(&mut dyn Write, T) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    let sym = match symmetry {
        Symmetry::General => "general",
        Symmetry::Symmetric => "symmetric",
    };
    writeln!(w, "%%MatrixMarket matrix coordinate {field} {sym}")?;
    writeln!(w, "% written by stokes-complex")?;
    writeln!(w, "{nrows} {ncols} {}", entries.len())?;
    for &(i, j, v) in entries {
        write!(w, "{} {} ", i as u64 + 1, j as u64 + 1)?;
        value(&mut w, v)?;
        writeln!(w)?;
    }
    w.flush()
}

/// Writes a real sparse matrix: `entries` are `(row, col, value)`, 0-based (collected first,
/// for the count). See the [module documentation](self).
///
/// # Errors
/// [`IoError::Unsupported`] for an entry outside the matrix, and for
/// [`Symmetry::Symmetric`] a matrix that is not square or an entry above the diagonal;
/// [`IoError::Io`] (with an empty path) when writing fails.
pub fn write_coordinate(
    w: &mut dyn Write,
    nrows: usize,
    ncols: usize,
    entries: impl IntoIterator<Item = (usize, usize, f64)>,
    symmetry: Symmetry,
) -> Result<(), IoError> {
    let entries: Vec<_> = entries.into_iter().collect();
    check_entries(nrows, ncols, &entries, symmetry)?;
    write_entries(w, "real", nrows, ncols, &entries, symmetry, |w, v| {
        write!(w, "{v:?}")
    })
    .map_err(write_err)
}

/// Writes an integer sparse matrix (`coordinate integer`), as [`write_coordinate`].
///
/// # Errors
/// As [`write_coordinate`].
pub fn write_integer(
    w: &mut dyn Write,
    nrows: usize,
    ncols: usize,
    entries: impl IntoIterator<Item = (usize, usize, i64)>,
    symmetry: Symmetry,
) -> Result<(), IoError> {
    let entries: Vec<_> = entries.into_iter().collect();
    check_entries(nrows, ncols, &entries, symmetry)?;
    write_entries(w, "integer", nrows, ncols, &entries, symmetry, |w, v| {
        write!(w, "{v}")
    })
    .map_err(write_err)
}

/// Writes a signed incidence matrix (a boundary operator ∂ₖ: one row per (k−1)-cell, one
/// column per k-cell) as `coordinate integer general`, column by column.
///
/// # Errors
/// [`IoError::Io`] (with an empty path) when writing fails.
pub fn write_incidence(w: &mut dyn Write, incidence: &Incidence) -> Result<(), IoError> {
    write_integer(
        w,
        incidence.nrows(),
        incidence.ncols(),
        incidence.triplets().map(|(i, j, s)| (i, j, s as i64)),
        Symmetry::General,
    )
}

fn parse_error(line: usize, message: String) -> IoError {
    IoError::Parse {
        format: FORMAT,
        line,
        message,
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Field {
    Real,
    Integer,
    Pattern,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    General,
    Symmetric,
    Skew,
}

/// Reads a coordinate Matrix Market file: `(nrows, ncols, entries)` with 0-based
/// `(row, col, value)` entries in file order, symmetric and skew-symmetric files expanded (each
/// off-diagonal entry followed by its mirror image). See the [module documentation](self).
///
/// # Errors
/// [`IoError::Parse`] with the line for a bad banner or size line, a token that is not a
/// number, an index outside the matrix, a diagonal entry in a skew-symmetric file, more entries
/// than declared; [`IoError::Truncated`] for fewer; [`IoError::Unsupported`] for `array`,
/// `complex`, `hermitian` and objects other than `matrix`.
#[allow(clippy::type_complexity)]
pub fn read_coordinate(bytes: &[u8]) -> Result<(usize, usize, Vec<(usize, usize, f64)>), IoError> {
    let Some((_, banner)) = lines(bytes).next() else {
        return Err(IoError::Truncated {
            format: FORMAT,
            message: "empty file".into(),
        });
    };
    let body_start = bytes
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |i| i + 1);
    let ws: Vec<Vec<u8>> = words(banner).map(|w| w.to_ascii_lowercase()).collect();
    if ws.first().map(Vec::as_slice) != Some(b"%%matrixmarket") || ws.len() != 5 {
        return Err(parse_error(
            1,
            "expected the banner `%%MatrixMarket matrix coordinate FIELD SYMMETRY`".into(),
        ));
    }
    if ws[1] != b"matrix" {
        return Err(unsupported(format!("object `{}`", show(&ws[1]))));
    }
    if ws[2] != b"coordinate" {
        return Err(unsupported(format!(
            "format `{}` (only coordinate is read)",
            show(&ws[2])
        )));
    }
    let field = match ws[3].as_slice() {
        b"real" | b"double" => Field::Real,
        b"integer" => Field::Integer,
        b"pattern" => Field::Pattern,
        other => return Err(unsupported(format!("field `{}`", show(other)))),
    };
    let kind = match ws[4].as_slice() {
        b"general" => Kind::General,
        b"symmetric" => Kind::Symmetric,
        b"skew-symmetric" => Kind::Skew,
        other => return Err(unsupported(format!("symmetry `{}`", show(other)))),
    };
    let mut t = Tokens::new(&bytes[body_start..], 2, Some(b'%'), FORMAT);
    let size = |t: &mut Tokens<'_>, what: &str| -> Result<usize, IoError> {
        let (tok, line) = t.expect(what)?;
        super::text::parse_u64(tok)
            .and_then(|v| usize::try_from(v).ok())
            .ok_or_else(|| parse_error(line, format!("expected {what}, found `{}`", show(tok))))
    };
    let nrows = size(&mut t, "the row count")?;
    let ncols = size(&mut t, "the column count")?;
    let nnz = size(&mut t, "the entry count")?;
    if kind != Kind::General && nrows != ncols {
        return Err(parse_error(
            2,
            format!("a symmetric matrix must be square, not {nrows} × {ncols}"),
        ));
    }
    let mut entries = Vec::with_capacity(bounded(nnz as u64, t.remaining(), 4));
    for _ in 0..nnz {
        let (ti, line) = t.expect("a row index")?;
        let (tj, _) = t.expect("a column index")?;
        let index = |tok: &[u8], n: usize, what: &str| {
            super::text::parse_u64(tok)
                .filter(|&v| v >= 1 && v <= n as u64)
                .map(|v| v as usize - 1)
                .ok_or_else(|| {
                    parse_error(line, format!("{what} `{}` is not in 1..={n}", show(tok)))
                })
        };
        let i = index(ti, nrows, "row index")?;
        let j = index(tj, ncols, "column index")?;
        let v = match field {
            Field::Real => t.f64("a value")?,
            Field::Integer => t.i64("a value")? as f64,
            Field::Pattern => 1.0,
        };
        entries.push((i, j, v));
        match kind {
            Kind::General => {}
            Kind::Symmetric if i != j => entries.push((j, i, v)),
            Kind::Symmetric => {}
            Kind::Skew if i != j => entries.push((j, i, -v)),
            Kind::Skew => {
                return Err(parse_error(
                    line,
                    "a skew-symmetric file has a diagonal entry".into(),
                ));
            }
        }
    }
    if !t.at_end() {
        let line = t.peek_line();
        return Err(parse_error(
            line,
            format!("more entries than the {nnz} declared"),
        ));
    }
    Ok((nrows, ncols, entries))
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{AWKWARD, fuzz_config, mutations, token_soup};
    use super::*;
    use crate::{CellComplex, FaceList, SurfaceMesh};
    use proptest::prelude::*;

    fn bits(e: &[(usize, usize, f64)]) -> Vec<(usize, usize, u64)> {
        e.iter().map(|&(i, j, v)| (i, j, v.to_bits())).collect()
    }

    #[test]
    fn round_trips() {
        let entries: Vec<(usize, usize, f64)> = AWKWARD
            .iter()
            .enumerate()
            .map(|(k, &v)| (k % 3, k % 4, if k % 2 == 0 { v } else { -v }))
            .chain([(2, 3, f64::INFINITY), (0, 0, f64::NAN)])
            .collect();
        let mut out = Vec::new();
        write_coordinate(&mut out, 3, 4, entries.iter().copied(), Symmetry::General).unwrap();
        assert!(out.starts_with(b"%%MatrixMarket matrix coordinate real general\n"));
        let (r, c, back) = read_coordinate(&out).unwrap();
        assert_eq!((r, c), (3, 4));
        assert_eq!(bits(&back), bits(&entries));

        let lower = vec![(0, 0, 2.0), (1, 0, -0.1), (2, 2, 1e-300), (2, 1, 7.0)];
        let mut out = Vec::new();
        write_coordinate(&mut out, 3, 3, lower.clone(), Symmetry::Symmetric).unwrap();
        let (_, _, back) = read_coordinate(&out).unwrap();
        assert_eq!(
            back,
            vec![
                (0, 0, 2.0),
                (1, 0, -0.1),
                (0, 1, -0.1),
                (2, 2, 1e-300),
                (2, 1, 7.0),
                (1, 2, 7.0)
            ]
        );

        let ints = vec![(0, 1, i64::MAX), (1, 0, -5), (1, 1, 0)];
        let mut out = Vec::new();
        write_integer(&mut out, 2, 2, ints, Symmetry::General).unwrap();
        assert!(out.starts_with(b"%%MatrixMarket matrix coordinate integer general\n"));
        let (_, _, back) = read_coordinate(&out).unwrap();
        assert_eq!(
            back,
            vec![(0, 1, i64::MAX as f64), (1, 0, -5.0), (1, 1, 0.0)]
        );

        // empty matrices
        let mut out = Vec::new();
        write_coordinate(&mut out, 0, 5, [], Symmetry::General).unwrap();
        assert_eq!(read_coordinate(&out).unwrap(), (0, 5, vec![]));
    }

    fn incidence_file() -> (Incidence, Vec<u8>) {
        let m = SurfaceMesh::new(4, &FaceList::from_triangles(&[[0, 1, 2], [0, 2, 3]])).unwrap();
        let d2 = m.boundary(2).unwrap().clone();
        let mut out = Vec::new();
        write_incidence(&mut out, &d2).unwrap();
        (d2, out)
    }

    #[test]
    fn incidence_round_trip_and_cuts() {
        let (d2, out) = incidence_file();
        let (r, c, back) = read_coordinate(&out).unwrap();
        assert_eq!((r, c), (d2.nrows(), d2.ncols()));
        let expect: Vec<(usize, usize, f64)> =
            d2.triplets().map(|(i, j, s)| (i, j, s as f64)).collect();
        assert_eq!(back, expect);
        // the file ends in a sign (1 or -1): every cut before its end must fail
        for k in 0..out.len() {
            let r = read_coordinate(&out[..k]);
            if super::super::text::all_space(&out[k..]) {
                assert_eq!(r.unwrap().2, expect);
            } else {
                assert!(r.is_err(), "cut at {k}");
            }
        }
    }

    #[test]
    fn writer_refusals() {
        let e = |r: Result<(), IoError>| assert!(matches!(r, Err(IoError::Unsupported { .. })));
        e(write_coordinate(
            &mut Vec::new(),
            2,
            2,
            [(2, 0, 1.0)],
            Symmetry::General,
        ));
        e(write_coordinate(
            &mut Vec::new(),
            2,
            2,
            [(0, 2, 1.0)],
            Symmetry::General,
        ));
        e(write_coordinate(
            &mut Vec::new(),
            2,
            2,
            [(0, 1, 1.0)],
            Symmetry::Symmetric,
        ));
        e(write_coordinate(
            &mut Vec::new(),
            2,
            3,
            [(1, 0, 1.0)],
            Symmetry::Symmetric,
        ));
        e(write_integer(
            &mut Vec::new(),
            1,
            1,
            [(0, 1, 1)],
            Symmetry::General,
        ));
    }

    const HAND: &str = "%%MatrixMarket MATRIX Coordinate Pattern General\n% comment\n%\n\n3 3 2\n1 1\n% inside\n3 2\n";

    #[test]
    fn reads_hand_written() {
        assert_eq!(
            read_coordinate(HAND.as_bytes()).unwrap(),
            (3, 3, vec![(0, 0, 1.0), (2, 1, 1.0)])
        );
        let skew = "%%MatrixMarket matrix coordinate integer skew-symmetric\r\n2 2 1\r\n2 1 -3\r\n";
        assert_eq!(
            read_coordinate(skew.as_bytes()).unwrap(),
            (2, 2, vec![(1, 0, -3.0), (0, 1, 3.0)])
        );
        let real = "%%MatrixMarket matrix coordinate double general\n1 1 1\n1 1 2.5e-3";
        assert_eq!(
            read_coordinate(real.as_bytes()).unwrap(),
            (1, 1, vec![(0, 0, 2.5e-3)])
        );
    }

    #[test]
    fn rejects_malformed_input() {
        let line = |b: &str| match read_coordinate(b.as_bytes()) {
            Err(IoError::Parse { line, .. }) => line,
            other => panic!("expected a parse error for {b:?}, got {other:?}"),
        };
        let h = "%%MatrixMarket matrix coordinate real general\n";
        assert_eq!(
            line("%MatrixMarket matrix coordinate real general\n1 1 0\n"),
            1
        );
        assert_eq!(line("%%MatrixMarket matrix coordinate real\n1 1 0\n"), 1);
        assert_eq!(line(&format!("{h}2 x 1\n1 1 1\n")), 2);
        assert_eq!(line(&format!("{h}2 2 1\n0 1 1\n")), 3);
        assert_eq!(line(&format!("{h}2 2 1\n1 3 1\n")), 3);
        assert_eq!(line(&format!("{h}2 2 1\n1 1 one\n")), 3);
        assert_eq!(line(&format!("{h}2 2 1\n1 1 1\n2 2 2\n")), 4);
        assert_eq!(
            line("%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n1 1 1\n"),
            3
        );
        assert_eq!(
            line("%%MatrixMarket matrix coordinate real symmetric\n2 3 0\n"),
            2
        );
        assert_eq!(
            line("%%MatrixMarket matrix coordinate integer general\n2 2 1\n1 1 1.5\n"),
            3
        );
        for u in [
            "array real general",
            "coordinate complex general",
            "coordinate real hermitian",
        ] {
            let f = format!("%%MatrixMarket matrix {u}\n1 1 0\n");
            assert!(
                matches!(
                    read_coordinate(f.as_bytes()),
                    Err(IoError::Unsupported { .. })
                ),
                "{u}"
            );
        }
        assert!(matches!(
            read_coordinate(b""),
            Err(IoError::Truncated { .. })
        ));
        assert!(matches!(
            read_coordinate(format!("{h}2 2 2\n1 1 1\n").as_bytes()),
            Err(IoError::Truncated { .. })
        ));
        let start = std::time::Instant::now();
        assert!(matches!(
            read_coordinate(
                format!("{h}1000000000 1000000000 18446744073709551615\n1 1 1\n").as_bytes()
            ),
            Err(IoError::Truncated { .. }) | Err(IoError::Parse { .. })
        ));
        assert!(matches!(
            read_coordinate(format!("{h}10 10 1000000000000000\n1 1 1\n").as_bytes()),
            Err(IoError::Truncated { .. })
        ));
        assert!(start.elapsed().as_secs() < 1);
    }

    const VOCAB: &[&str] = &[
        "1",
        "2",
        "0",
        "-1",
        "3",
        "%",
        "1.5",
        "nan",
        "x",
        "99999999999999999999",
        "\n",
    ];

    proptest! {
        #![proptest_config(fuzz_config(3000))]

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            let _ = read_coordinate(&bytes);
        }

        #[test]
        fn random_bodies_never_panic(
            body in token_soup(VOCAB, 40),
            banner in 0..4usize,
        ) {
            let b = ["real general", "integer symmetric", "pattern skew-symmetric", "double general"][banner];
            let mut f = format!("%%MatrixMarket matrix coordinate {b}\n").into_bytes();
            f.extend_from_slice(&body);
            let _ = read_coordinate(&f);
        }

        #[test]
        fn mutated_files_never_panic(bytes in mutations(incidence_file().1, 8)) {
            let _ = read_coordinate(&bytes);
        }
    }
}
