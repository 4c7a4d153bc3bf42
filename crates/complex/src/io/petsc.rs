//! PETSc binary sparse matrices, the format of `MatView` on a binary viewer and of `MatLoad`
//! (Balay et al., *PETSc/TAO Users Manual*, Argonne National Laboratory ANL-21/39, and the
//! manual pages `MatLoad` and `PetscBinaryRead`, <https://petsc.org/release/manualpages/Mat/MatLoad/>).
//!
//! **Layout.** Every number is big-endian, whatever the machine (`PetscBinaryRead` swaps bytes
//! on little-endian machines):
//!
//! | field | type | count |
//! |---|---|---|
//! | `MAT_FILE_CLASSID` = 1211216 | int32 | 1 |
//! | rows M | int32 | 1 |
//! | columns N | int32 | 1 |
//! | nonzeros nz | int32 | 1 |
//! | entries in each row | int32 | M |
//! | column index of each entry, 0-based, row by row | int32 | nz |
//! | value of each entry, in the same order | float64 | nz |
//!
//! This is the layout of the default PETSc build (32-bit `PetscInt`, real double
//! `PetscScalar`); a PETSc configured `--with-64-bit-indices` writes and reads 64-bit integers
//! instead, and a complex build complex values: neither is handled here.
//!
//! **Write.** [`write()`] sorts the entries by (row, column), stably, and adds up repeated
//! entries in the order given (`MatLoad` builds an AIJ matrix whose rows hold each column
//! once, sorted); explicit zeros are kept. Values are stored bit for bit.
//!
//! **Read.** [`read()`] checks the class id, the counts against the bytes that remain (before
//! reserving memory), that the row lengths add up to nz, that every column index is in range
//! and that the file ends after the values. Entries come back row by row, as stored.

use super::IoError;
use std::io::Write;

const FORMAT: &str = "PETSc binary";

/// PETSc's class id of a matrix in a binary file (`MAT_FILE_CLASSID` in `petscmat.h`).
pub const MAT_FILE_CLASSID: i32 = 1_211_216;

fn unsupported(message: String) -> IoError {
    IoError::Unsupported {
        format: FORMAT,
        message,
    }
}

fn parse_error(message: String) -> IoError {
    IoError::Parse {
        format: FORMAT,
        line: 0,
        message,
    }
}

fn truncated(message: String) -> IoError {
    IoError::Truncated {
        format: FORMAT,
        message,
    }
}

fn int32(what: &str, n: usize) -> Result<i32, IoError> {
    i32::try_from(n).map_err(|_| {
        unsupported(format!(
            "{what} {n} does not fit in the 32-bit integers of the format"
        ))
    })
}

/// Writes a real sparse matrix: `entries` are `(row, col, value)`, 0-based, in any order,
/// repeated entries summed. See the [module documentation](self).
///
/// # Errors
/// [`IoError::Unsupported`] for an entry outside the matrix, or a size or a number of
/// distinct entries beyond `i32::MAX`; [`IoError::Io`] (with an empty path) when writing
/// fails.
pub fn write(
    w: &mut dyn Write,
    nrows: usize,
    ncols: usize,
    entries: impl IntoIterator<Item = (usize, usize, f64)>,
) -> Result<(), IoError> {
    let mut entries: Vec<(usize, usize, f64)> = entries.into_iter().collect();
    for (k, &(i, j, _)) in entries.iter().enumerate() {
        if i >= nrows || j >= ncols {
            return Err(unsupported(format!(
                "entry {k} at ({i}, {j}) is outside the {nrows} × {ncols} matrix"
            )));
        }
    }
    // stable: repeated entries are summed in the order given
    entries.sort_by_key(|&(i, j, _)| (i, j));
    let mut merged: Vec<(usize, usize, f64)> = Vec::with_capacity(entries.len());
    for (i, j, v) in entries {
        match merged.last_mut() {
            Some(last) if (last.0, last.1) == (i, j) => last.2 += v,
            _ => merged.push((i, j, v)),
        }
    }
    let m = int32("the row count", nrows)?;
    let n = int32("the column count", ncols)?;
    let nz = int32("the number of entries", merged.len())?;
    let mut row_lengths = vec![0i32; nrows];
    for &(i, _, _) in &merged {
        row_lengths[i] += 1;
    }
    let mut out = Vec::with_capacity(16 + 4 * nrows + 12 * merged.len());
    for x in [MAT_FILE_CLASSID, m, n, nz] {
        out.extend_from_slice(&x.to_be_bytes());
    }
    for l in row_lengths {
        out.extend_from_slice(&l.to_be_bytes());
    }
    for &(_, j, _) in &merged {
        // j < ncols ≤ i32::MAX
        out.extend_from_slice(&(j as i32).to_be_bytes());
    }
    for &(_, _, v) in &merged {
        out.extend_from_slice(&v.to_be_bytes());
    }
    w.write_all(&out).map_err(super::write_err)
}

/// A cursor over the big-endian words of a file.
struct Words<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Words<'_> {
    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], IoError> {
        let Some(chunk) = self.bytes.get(self.pos..self.pos + N) else {
            return Err(truncated(format!(
                "{what} missing at byte {} ({} bytes left)",
                self.pos,
                self.remaining()
            )));
        };
        self.pos += N;
        let mut a = [0u8; N];
        a.copy_from_slice(chunk);
        Ok(a)
    }

    fn i32(&mut self, what: &str) -> Result<i32, IoError> {
        self.take::<4>(what).map(i32::from_be_bytes)
    }

    fn count(&mut self, what: &str) -> Result<usize, IoError> {
        let at = self.pos;
        let v = self.i32(what)?;
        usize::try_from(v).map_err(|_| parse_error(format!("byte {at}: {what} {v} is negative")))
    }

    /// Checks that `count` items of `size` bytes remain.
    fn need(&self, count: usize, size: usize, what: &str) -> Result<(), IoError> {
        if count.saturating_mul(size) > self.remaining() {
            return Err(truncated(format!(
                "{count} {what} declared ({} bytes) but only {} bytes follow byte {}",
                count.saturating_mul(size),
                self.remaining(),
                self.pos
            )));
        }
        Ok(())
    }
}

/// Reads a PETSc binary matrix: `(nrows, ncols, entries)` with 0-based `(row, col, value)`
/// entries, row by row in file order. See the [module documentation](self).
///
/// # Errors
/// [`IoError::Parse`] (with the byte offset in the message) for another class id, a negative
/// count, a negative row length, row lengths that do not add up to nz, a column index outside
/// the matrix, bytes after the values; [`IoError::Truncated`] when the file ends early.
#[allow(clippy::type_complexity)]
pub fn read(bytes: &[u8]) -> Result<(usize, usize, Vec<(usize, usize, f64)>), IoError> {
    let mut t = Words { bytes, pos: 0 };
    let id = t.i32("the class id")?;
    if id != MAT_FILE_CLASSID {
        return Err(parse_error(format!(
            "byte 0: class id {id} is not MAT_FILE_CLASSID {MAT_FILE_CLASSID} (not a PETSc matrix, \
             or one written with 64-bit indices or little-endian)"
        )));
    }
    let nrows = t.count("the row count")?;
    let ncols = t.count("the column count")?;
    let nz = t.count("the number of entries")?;
    t.need(nrows, 4, "row lengths")?;
    t.need(nz, 12, "entries")?;
    let mut rows = Vec::with_capacity(nz);
    for i in 0..nrows {
        let at = t.pos;
        let len = t.i32("a row length")?;
        let len = usize::try_from(len)
            .map_err(|_| parse_error(format!("byte {at}: row {i} has a negative length {len}")))?;
        if rows.len() + len > nz {
            return Err(parse_error(format!(
                "byte {at}: the row lengths add up to more than the {nz} entries declared (at row {i})"
            )));
        }
        rows.extend(std::iter::repeat_n(i, len));
    }
    if rows.len() != nz {
        return Err(parse_error(format!(
            "the row lengths add up to {}, not the {nz} entries declared",
            rows.len()
        )));
    }
    let mut cols = Vec::with_capacity(nz);
    for k in 0..nz {
        let at = t.pos;
        let j = t.i32("a column index")?;
        match usize::try_from(j) {
            Ok(j) if j < ncols => cols.push(j),
            _ => {
                return Err(parse_error(format!(
                    "byte {at}: entry {k} has column index {j}, not in 0..{ncols}"
                )));
            }
        }
    }
    let mut entries = Vec::with_capacity(nz);
    for (i, j) in rows.into_iter().zip(cols) {
        let v = f64::from_be_bytes(t.take::<8>("a value")?);
        entries.push((i, j, v));
    }
    if t.remaining() != 0 {
        return Err(parse_error(format!(
            "byte {}: {} bytes after the last value",
            t.pos,
            t.remaining()
        )));
    }
    Ok((nrows, ncols, entries))
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{AWKWARD, fuzz_config, mutations};
    use super::*;
    use proptest::prelude::*;

    fn bits(e: &[(usize, usize, f64)]) -> Vec<(usize, usize, u64)> {
        e.iter().map(|&(i, j, v)| (i, j, v.to_bits())).collect()
    }

    #[test]
    fn writes_the_documented_bytes() {
        // [[0, 2.5], [-1, 0], [0, 0]] given column by column, with an explicit zero at (2, 0)
        let mut out = Vec::new();
        write(&mut out, 3, 2, [(1, 0, -1.0), (2, 0, 0.0), (0, 1, 2.5)]).unwrap();
        let mut expect = Vec::new();
        for x in [1_211_216i32, 3, 2, 3, 1, 1, 1, 1, 0, 0] {
            expect.extend_from_slice(&x.to_be_bytes());
        }
        for v in [2.5f64, -1.0, 0.0] {
            expect.extend_from_slice(&v.to_be_bytes());
        }
        assert_eq!(out, expect);
        // the class id as PETSc's own tools see it: 00 12 7b 50
        assert_eq!(&out[..4], &[0x00, 0x12, 0x7b, 0x50]);
    }

    #[test]
    fn round_trips_and_sums_repeats() {
        let entries: Vec<(usize, usize, f64)> = AWKWARD
            .iter()
            .enumerate()
            .map(|(k, &v)| ((k * 7) % 5, (k * 3) % 4, if k % 2 == 0 { v } else { -v }))
            .chain([(4, 3, f64::INFINITY), (1, 2, f64::NAN), (3, 2, -0.0)])
            .collect();
        let mut out = Vec::new();
        write(&mut out, 5, 4, entries.iter().copied()).unwrap();
        let (r, c, back) = read(&out).unwrap();
        assert_eq!((r, c), (5, 4));
        let mut sorted = entries.clone();
        sorted.sort_by_key(|&(i, j, _)| (i, j));
        assert_eq!(
            bits(&back),
            bits(&sorted),
            "distinct entries come back bit for bit"
        );

        let mut out = Vec::new();
        write(&mut out, 2, 2, [(1, 1, 0.1), (0, 1, 1.0), (1, 1, 0.2)]).unwrap();
        assert_eq!(
            read(&out).unwrap(),
            (2, 2, vec![(0, 1, 1.0), (1, 1, 0.1 + 0.2)])
        );
        // empty rows and an empty matrix
        let mut out = Vec::new();
        write(&mut out, 3, 0, []).unwrap();
        assert_eq!(read(&out).unwrap(), (3, 0, vec![]));
    }

    #[test]
    fn refusals() {
        assert!(matches!(
            write(&mut Vec::new(), 2, 2, [(2, 0, 1.0)]),
            Err(IoError::Unsupported { .. })
        ));
        assert!(matches!(
            write(&mut Vec::new(), 1, 1 << 31, []),
            Err(IoError::Unsupported { .. })
        ));
        let good = {
            let mut out = Vec::new();
            write(&mut out, 2, 3, [(0, 2, 1.0), (1, 0, 2.0)]).unwrap();
            out
        };
        let with = |k: usize, x: i32| {
            let mut b = good.clone();
            b[4 * k..4 * k + 4].copy_from_slice(&x.to_be_bytes());
            b
        };
        let parse = |b: &[u8]| matches!(read(b), Err(IoError::Parse { .. }));
        assert!(parse(&with(0, 1_211_217)), "class id");
        assert!(parse(&with(1, -2)), "negative row count");
        assert!(parse(&with(4, 2)), "row lengths add up to 3 > 2");
        assert!(parse(&with(4, -1)), "negative row length");
        assert!(parse(&with(6, 3)), "column index 3 of 3 columns");
        assert!(parse(&with(6, -1)), "negative column index");
        let mut long = good.clone();
        long.push(0);
        assert!(parse(&long), "trailing byte");
        // the declared count is checked against the bytes before anything is reserved
        assert!(matches!(
            read(&with(3, i32::MAX)),
            Err(IoError::Truncated { .. })
        ));
        assert!(matches!(
            read(&with(1, i32::MAX)),
            Err(IoError::Truncated { .. })
        ));
        // every cut fails
        for k in 0..good.len() {
            assert!(read(&good[..k]).is_err(), "cut at {k}");
        }
    }

    proptest! {
        #![proptest_config(fuzz_config(2000))]

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
            let _ = read(&bytes);
        }

        #[test]
        fn mutated_files_never_panic(bytes in mutations({
            let mut out = Vec::new();
            write(&mut out, 3, 3, [(0, 0, 1.0), (2, 1, -2.0), (1, 2, 0.5)]).unwrap();
            out
        }, 6)) {
            let _ = read(&bytes);
        }

        #[test]
        fn random_matrices_round_trip(
            (nr, nc, entries) in (1..6usize, 1..6usize).prop_flat_map(|(nr, nc)| {
                (Just(nr), Just(nc), proptest::collection::vec((0..nr, 0..nc, -1e3..1e3f64), 0..20))
            })
        ) {
            let mut out = Vec::new();
            write(&mut out, nr, nc, entries.iter().copied()).unwrap();
            let (r, c, back) = read(&out).unwrap();
            prop_assert_eq!((r, c), (nr, nc));
            // the same matrix: dense sums in the order given
            let mut dense = vec![vec![0.0f64; nc]; nr];
            let mut seen = vec![vec![false; nc]; nr];
            for &(i, j, v) in &entries {
                dense[i][j] += v;
                seen[i][j] = true;
            }
            let mut from_file = vec![vec![0.0f64; nc]; nr];
            for &(i, j, v) in &back {
                prop_assert!(seen[i][j]);
                from_file[i][j] = v;
            }
            prop_assert_eq!(back.len(), seen.iter().flatten().filter(|&&s| s).count());
            prop_assert_eq!(from_file, dense);
        }
    }
}
