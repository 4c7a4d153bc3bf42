//! 8-bit gray-level volumes and the DGtal `.vol` format.
//!
//! **Format.** A text header of lines `Key: value`, ended by a line holding a single `.`,
//! then exactly X·Y·Z raw bytes, one per voxel, x fastest, then y, then z. The keys `X`, `Y`,
//! `Z` (positive integers) are required. `Voxel-Size` (one value, or three equal values) gives
//! the spacing (default 1). `Version` must be 1 or 2: version 3 is DGtal's zlib-compressed
//! data, which this crate does not read ([`IoError::Unsupported`]). `Center-X`, `Center-Y`,
//! `Center-Z`, `Alpha-Color`, `Int-Endian`, `Voxel-Endian`, `Lvoxel-Endian` and unknown keys
//! are ignored. Keys are matched without regard to case; lines may end in `\r\n`. Bytes after
//! the voxel data are an error.
//!
//! **Write.** The keys DGtal writes, in its order: `Center-X`, `Center-Y`, `Center-Z` (half
//! the size, in whole voxels), `X`, `Y`, `Z`, `Voxel-Size` (the spacing, printed round-trip
//! exact), `Alpha-Color: 0`, `Voxel-Endian: 0`, `Int-Endian: 0123`, `Version: 2`, then `.`
//! and the data.

use super::text::{parse_f64, parse_u64, show, words};
use super::{IoError, read_file, write_atomic, write_err};
use crate::{BinaryVolume, ComplexError};
use std::io::{BufWriter, Write};
use std::path::Path;

const FORMAT: &str = "VOL";

/// A 3-D image of 8-bit values: `size = [nx, ny, nz]` voxels stored with x fastest, then y,
/// then z (voxel `(x, y, z)` at `x + nx·(y + ny·z)`), and the voxel spacing (the edge length
/// of a voxel).
#[derive(Clone, Debug, PartialEq)]
pub struct GrayVolume {
    /// Voxels along x, y, z.
    pub size: [usize; 3],
    /// One value per voxel, x fastest.
    pub data: Vec<u8>,
    /// The edge length of a voxel.
    pub spacing: f64,
}

impl GrayVolume {
    /// A volume from its parts.
    ///
    /// # Errors
    /// As [`check`](Self::check).
    pub fn new(size: [usize; 3], data: Vec<u8>, spacing: f64) -> Result<Self, IoError> {
        let v = GrayVolume {
            size,
            data,
            spacing,
        };
        v.check()?;
        Ok(v)
    }

    /// Checks that the parts agree.
    ///
    /// # Errors
    /// [`ComplexError::InvalidGrid`] for a zero extent, a size whose voxel count overflows, or
    /// a spacing that is not positive and finite; [`ComplexError::LengthMismatch`] when `data`
    /// does not hold `nx·ny·nz` values.
    pub fn check(&self) -> Result<(), IoError> {
        let n = voxel_count(self.size)?;
        if self.data.len() != n {
            return Err(ComplexError::LengthMismatch {
                what: "voxel values",
                expected: n,
                got: self.data.len(),
            }
            .into());
        }
        if !(self.spacing.is_finite() && self.spacing > 0.0) {
            return Err(ComplexError::InvalidGrid(format!(
                "voxel spacing {} must be positive and finite",
                self.spacing
            ))
            .into());
        }
        Ok(())
    }

    /// The value of voxel `(x, y, z)`, or `None` outside the volume.
    pub fn get(&self, x: usize, y: usize, z: usize) -> Option<u8> {
        let [nx, ny, nz] = self.size;
        if x >= nx || y >= ny || z >= nz {
            return None;
        }
        self.data.get(x + nx * (y + ny * z)).copied()
    }

    /// The voxels whose value is strictly greater than `t` (so `threshold(0)` is every
    /// non-zero voxel, and `threshold(127)` of [`from_binary`](Self::from_binary) gives the
    /// binary volume back).
    ///
    /// # Panics
    /// If the volume does not pass [`check`](Self::check)'s size tests (a zero extent, or
    /// `data` of the wrong length), which the readers and [`new`](Self::new) rule out.
    pub fn threshold(&self, t: u8) -> BinaryVolume {
        BinaryVolume::new(self.size, self.data.iter().map(|&v| v > t).collect())
            .expect("GrayVolume size and data must agree")
    }

    /// A volume with 255 where `b` is set and 0 elsewhere, spacing 1.
    pub fn from_binary(b: &BinaryVolume) -> GrayVolume {
        GrayVolume {
            size: b.size(),
            data: b.data().iter().map(|&v| if v { 255 } else { 0 }).collect(),
            spacing: 1.0,
        }
    }
}

fn voxel_count(size: [usize; 3]) -> Result<usize, ComplexError> {
    if size.contains(&0) {
        return Err(ComplexError::InvalidGrid(format!(
            "volume size {size:?} has a zero extent"
        )));
    }
    size[0]
        .checked_mul(size[1])
        .and_then(|v| v.checked_mul(size[2]))
        .ok_or_else(|| ComplexError::InvalidGrid(format!("volume size {size:?} overflows")))
}

fn parse_error(line: usize, message: String) -> IoError {
    IoError::Parse {
        format: FORMAT,
        line,
        message,
    }
}

fn trim(b: &[u8]) -> &[u8] {
    let start = b
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(b.len());
    let end = b
        .iter()
        .rposition(|c| !c.is_ascii_whitespace())
        .map_or(start, |e| e + 1);
    &b[start..end]
}

/// Parses a `.vol` file (see the [module documentation](self)).
///
/// # Errors
/// [`IoError::Parse`] with the line for a header line that is not `Key: value`, a missing or
/// invalid `X`, `Y`, `Z` or `Voxel-Size`, and (line 0) bytes after the data;
/// [`IoError::Truncated`] when the header has no `.` line or the data is shorter than
/// X·Y·Z; [`IoError::Unsupported`] for another version or anisotropic voxels.
pub fn read(bytes: &[u8]) -> Result<GrayVolume, IoError> {
    let mut size: [Option<usize>; 3] = [None; 3];
    let mut spacing = 1.0f64;
    let mut pos = 0usize;
    let mut line_no = 0usize;
    let data_start = loop {
        if pos >= bytes.len() {
            return Err(IoError::Truncated {
                format: FORMAT,
                message: "the header has no `.` line".into(),
            });
        }
        line_no += 1;
        let (line, next) = match bytes[pos..].iter().position(|&b| b == b'\n') {
            Some(i) => (&bytes[pos..pos + i], pos + i + 1),
            None => (&bytes[pos..], bytes.len()),
        };
        pos = next;
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        if line == b"." {
            break pos;
        }
        let Some(colon) = line.iter().position(|&b| b == b':') else {
            return Err(parse_error(
                line_no,
                format!("expected `Key: value`, found `{}`", show(line)),
            ));
        };
        let key = trim(&line[..colon]);
        let value = trim(&line[colon + 1..]);
        let axis = [b"X", b"Y", b"Z"]
            .iter()
            .position(|k| key.eq_ignore_ascii_case(*k));
        if let Some(a) = axis {
            let n = parse_u64(value)
                .filter(|&n| n > 0)
                .and_then(|n| usize::try_from(n).ok())
                .ok_or_else(|| {
                    parse_error(
                        line_no,
                        format!(
                            "{} must be a positive integer, found `{}`",
                            ["X", "Y", "Z"][a],
                            show(value)
                        ),
                    )
                })?;
            size[a] = Some(n);
        } else if key.eq_ignore_ascii_case(b"Voxel-Size") {
            let vals: Vec<Option<f64>> = words(value).map(parse_f64).collect();
            let bad = || {
                parse_error(
                    line_no,
                    format!(
                        "Voxel-Size must be positive numbers, found `{}`",
                        show(value)
                    ),
                )
            };
            if vals.is_empty()
                || vals.len() > 3
                || vals
                    .iter()
                    .any(|v| !v.is_some_and(|v| v.is_finite() && v > 0.0))
            {
                return Err(bad());
            }
            let first = vals[0].unwrap_or(1.0);
            if vals.iter().any(|&v| v != Some(first)) {
                return Err(IoError::Unsupported {
                    format: FORMAT,
                    message: format!("anisotropic voxels `{}`", show(value)),
                });
            }
            spacing = first;
        } else if key.eq_ignore_ascii_case(b"Version") {
            match value {
                b"1" | b"2" => {}
                b"3" => {
                    return Err(IoError::Unsupported {
                        format: FORMAT,
                        message: "compressed volumes (Version: 3)".into(),
                    });
                }
                v => {
                    return Err(IoError::Unsupported {
                        format: FORMAT,
                        message: format!("Version: {}", show(v)),
                    });
                }
            }
        }
    };
    let mut s = [0usize; 3];
    for a in 0..3 {
        s[a] = size[a].ok_or_else(|| {
            parse_error(
                line_no,
                format!("the header has no {} key", ["X", "Y", "Z"][a]),
            )
        })?;
    }
    let data = &bytes[data_start..];
    let n = s[0].checked_mul(s[1]).and_then(|v| v.checked_mul(s[2]));
    match n {
        Some(n) if n <= data.len() => {
            if n < data.len() {
                return Err(parse_error(
                    0,
                    format!(
                        "{} bytes after the {n} voxel values (at byte offset {})",
                        data.len() - n,
                        data_start + n
                    ),
                ));
            }
            Ok(GrayVolume {
                size: s,
                data: data.to_vec(),
                spacing,
            })
        }
        _ => Err(IoError::Truncated {
            format: FORMAT,
            message: format!(
                "the header declares {} × {} × {} voxels, but only {} bytes follow",
                s[0],
                s[1],
                s[2],
                data.len()
            ),
        }),
    }
}

/// Writes `vol` as a `.vol` file (see the [module documentation](self)).
///
/// # Errors
/// [`GrayVolume::check`]'s errors; [`IoError::Io`] (with an empty path) when writing fails.
pub fn write(w: &mut dyn Write, vol: &GrayVolume) -> Result<(), IoError> {
    vol.check()?;
    write_inner(w, vol).map_err(write_err)
}

fn write_inner(w: &mut dyn Write, vol: &GrayVolume) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    let [x, y, z] = vol.size;
    writeln!(
        w,
        "Center-X: {}\nCenter-Y: {}\nCenter-Z: {}",
        x / 2,
        y / 2,
        z / 2
    )?;
    writeln!(w, "X: {x}\nY: {y}\nZ: {z}")?;
    writeln!(w, "Voxel-Size: {}", vol.spacing)?;
    writeln!(
        w,
        "Alpha-Color: 0\nVoxel-Endian: 0\nInt-Endian: 0123\nVersion: 2\n."
    )?;
    w.write_all(&vol.data)?;
    w.flush()
}

/// Reads a `.vol` file.
///
/// # Errors
/// [`IoError::Io`] naming the path, and [`read`]'s errors.
pub fn read_volume(path: &Path) -> Result<GrayVolume, IoError> {
    read(&read_file(path)?)
}

/// Writes a `.vol` file atomically (through [`write_atomic`]).
///
/// # Errors
/// [`GrayVolume::check`]'s errors (before any file is created), [`IoError::Io`] naming the
/// path.
pub fn write_volume(path: &Path, vol: &GrayVolume) -> Result<(), IoError> {
    vol.check()?;
    write_atomic(path, |w| write(w, vol))
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{fuzz_config, mutations, temp_dir};
    use super::*;
    use proptest::prelude::*;

    fn sample() -> GrayVolume {
        let size = [5, 3, 4];
        let data = (0..60u32).map(|i| (i * 37 % 251) as u8).collect();
        GrayVolume::new(size, data, 0.1).unwrap()
    }

    fn written(v: &GrayVolume) -> Vec<u8> {
        let mut out = Vec::new();
        write(&mut out, v).unwrap();
        out
    }

    #[test]
    fn round_trip() {
        let v = sample();
        let bytes = written(&v);
        let text = String::from_utf8_lossy(&bytes[..bytes.len() - 60]).into_owned();
        assert_eq!(
            text,
            "Center-X: 2\nCenter-Y: 1\nCenter-Z: 2\nX: 5\nY: 3\nZ: 4\nVoxel-Size: 0.1\n\
             Alpha-Color: 0\nVoxel-Endian: 0\nInt-Endian: 0123\nVersion: 2\n.\n"
        );
        let back = read(&bytes).unwrap();
        assert_eq!(back, v);
        assert_eq!(back.spacing.to_bits(), 0.1f64.to_bits());
        assert_eq!(back.get(4, 2, 3), Some(v.data[59]));
        assert_eq!(back.get(5, 0, 0), None);
        // every cut fails (the data does not end in whitespace)
        assert!(!v.data.last().unwrap().is_ascii_whitespace());
        for k in 0..bytes.len() {
            assert!(read(&bytes[..k]).is_err(), "cut at {k}");
        }
        let mut w = GrayVolume::new([1, 1, 1], vec![0], 1.0).unwrap();
        assert!(String::from_utf8_lossy(&written(&w)).contains("Voxel-Size: 1\n"));
        w.spacing = 1e-300;
        assert_eq!(read(&written(&w)).unwrap(), w);
    }

    #[test]
    fn threshold_and_binary() {
        let v = GrayVolume::new([3, 1, 1], vec![0, 10, 200], 1.0).unwrap();
        assert_eq!(v.threshold(0).data(), &[false, true, true]);
        assert_eq!(v.threshold(10).data(), &[false, false, true]);
        assert_eq!(v.threshold(255).count(), 0);
        let b = crate::BinaryVolume::from_fn([4, 3, 2], |x, y, z| (x + y + z) % 3 == 0).unwrap();
        let g = GrayVolume::from_binary(&b);
        assert!(g.data.iter().all(|&v| v == 0 || v == 255));
        assert_eq!(g.threshold(127), b);
        assert_eq!(read(&written(&g)).unwrap().threshold(127), b);
    }

    #[test]
    fn reads_dgtal_headers() {
        let mut f = b"Center-X: 1\r\nCenter-Y: 1\r\nCenter-Z: 0\r\nx: 2\r\nY:2\r\nZ :  1 \r\nVoxel-Size: 2 2 2\r\n\
            Alpha-Color: 0\r\nVoxel-Endian: 0\r\nInt-Endian: 0123\r\nLvoxel-Endian: 0\r\nSomething-New: yes\r\nVersion: 2\r\n.\r\n"
            .to_vec();
        f.extend_from_slice(&[1, 2, 3, b'\n']);
        let v = read(&f).unwrap();
        assert_eq!(v.size, [2, 2, 1]);
        assert_eq!(v.data, vec![1, 2, 3, b'\n']);
        assert_eq!(v.spacing, 2.0);
    }

    #[test]
    fn rejects_malformed_input() {
        let line = |b: &[u8]| match read(b) {
            Err(IoError::Parse { line, .. }) => line,
            other => panic!("expected a parse error, got {other:?}"),
        };
        assert_eq!(line(b"X: 1\nY: 1\nZ 1\n.\n\x05"), 3);
        assert_eq!(line(b"X: 1\nY: 0\nZ: 1\n.\n\x05"), 2);
        assert_eq!(line(b"X: 1\nY: -1\nZ: 1\n.\n\x05"), 2);
        assert_eq!(line(b"X: 1\nY: two\nZ: 1\n.\n\x05"), 2);
        assert_eq!(line(b"X: 1\nY: 1\n.\n\x05"), 3);
        assert_eq!(line(b"X: 1\nY: 1\nZ: 1\nVoxel-Size: 0\n.\n\x05"), 4);
        assert_eq!(line(b"X: 1\nY: 1\nZ: 1\nVoxel-Size: nan\n.\n\x05"), 4);
        assert_eq!(line(b"X: 1\nY: 1\nZ: 1\n.\n\x05\x06"), 0);
        for u in [
            &b"X: 1\nY: 1\nZ: 1\nVersion: 3\n.\n\x05"[..],
            b"X: 1\nY: 1\nZ: 1\nVoxel-Size: 1 2 1\n.\n\x05",
        ] {
            assert!(matches!(read(u), Err(IoError::Unsupported { .. })));
        }
        for t in [
            &b""[..],
            b"X: 1\nY: 1\nZ: 1\n",
            b"X: 1\nY: 1\nZ: 2\n.\n\x05",
            b"X: 1\nY: 1\nZ: 1\n.",
            b"X: 100000\nY: 100000\nZ: 100000\n.\nabc",
            b"X: 18446744073709551615\nY: 18446744073709551615\nZ: 2\n.\nabc",
        ] {
            assert!(
                matches!(read(t), Err(IoError::Truncated { .. })),
                "{:?}",
                String::from_utf8_lossy(t)
            );
        }
        // writer checks
        let mut v = sample();
        v.data.pop();
        assert!(matches!(
            write(&mut Vec::new(), &v),
            Err(IoError::Complex(ComplexError::LengthMismatch { .. }))
        ));
        let mut v = sample();
        v.spacing = -1.0;
        assert!(matches!(
            write(&mut Vec::new(), &v),
            Err(IoError::Complex(ComplexError::InvalidGrid(_)))
        ));
        assert!(GrayVolume::new([0, 1, 1], vec![], 1.0).is_err());
        assert!(GrayVolume::new([usize::MAX, 2, 1], vec![], 1.0).is_err());
    }

    #[test]
    fn files() {
        let dir = temp_dir("vol");
        let p = dir.join("v.vol");
        write_volume(&p, &sample()).unwrap();
        assert_eq!(read_volume(&p).unwrap(), sample());
        let mut bad = sample();
        bad.data.clear();
        assert!(write_volume(&dir.join("bad.vol"), &bad).is_err());
        assert!(!dir.join("bad.vol").exists());
        match read_volume(&dir.join("missing.vol")) {
            Err(IoError::Io { path, .. }) => assert_eq!(path, dir.join("missing.vol")),
            other => panic!("{other:?}"),
        }
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    proptest! {
        #![proptest_config(fuzz_config(3000))]

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            let _ = read(&bytes);
        }

        #[test]
        fn random_headers_never_panic(
            keys in proptest::collection::vec((0..8usize, 0..8usize), 0..8),
            data in proptest::collection::vec(any::<u8>(), 0..64),
        ) {
            let k = ["X", "Y", "Z", "Voxel-Size", "Version", "Center-X", "", "."];
            let v = ["1", "2", "0", "-1", "3", "18446744073709551615", "1 1 1", "x"];
            let mut f = Vec::new();
            for (a, b) in keys {
                f.extend_from_slice(format!("{}: {}\n", k[a], v[b]).as_bytes());
            }
            f.extend_from_slice(b"X: 2\nY: 2\nZ: 2\n.\n");
            f.extend_from_slice(&data);
            let _ = read(&f);
        }

        #[test]
        fn mutated_files_never_panic(bytes in mutations(written(&sample()), 8)) {
            let _ = read(&bytes);
        }
    }
}
