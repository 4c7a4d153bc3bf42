//! Wavefront OBJ, the polygon subset: vertices and faces.
//!
//! **Read.** `v x y z`, `v x y z w` (the weight `w` is ignored) and `v x y z r g b` (vertex
//! colours, as MeshLab writes them: floats in 0..1, scaled by 255 and rounded; when a component
//! exceeds 1 the three are taken as 0..255 instead). Colours are kept only when every vertex
//! has one. `f` (and the old `fo`) with corners `i`, `i/t`, `i//n` or `i/t/n`: only the vertex
//! index `i` is used; it is 1-based, or negative for an index relative to the vertices defined
//! so far (`-1` is the last one). Faces may refer to vertices defined later. Everything else
//! is ignored: `vt`, `vn`, `vp`, `g`, `o`, `s`, `usemtl`, `mtllib`, `l`, `p`, free-form
//! geometry, unknown statements, `#` comments (to the end of the line), blank lines. Lines may
//! end in `\r\n` and continue on the next line after a trailing `\` (outside a comment).
//!
//! OBJ has no counts, so a file cut at a line boundary reads as a valid smaller mesh; a cut
//! inside a statement is an error only if it leaves an invalid statement.
//!
//! **Write.** A comment line, `v x y z` per vertex (with `r g b` as `c / 255` when the mesh
//! has vertex colours), `f` with 1-based indices per face. Coordinates are printed in Rust's
//! shortest round-trip form, so reading gives back the same bits. Tetrahedra, face colours and
//! attributes are not written.

use super::text::{is_space, lines, parse_f64, parse_i64, show, words};
use super::{IoError, MeshData, index_u32, write_err};
use std::borrow::Cow;
use std::io::{BufWriter, Write};

const FORMAT: &str = "OBJ";

/// Removes a `#` comment and trailing whitespace.
fn strip(line: &[u8]) -> &[u8] {
    let line = match line.iter().position(|&b| b == b'#') {
        Some(i) => &line[..i],
        None => line,
    };
    let end = line
        .iter()
        .rposition(|&b| !is_space(b))
        .map_or(0, |e| e + 1);
    &line[..end]
}

/// Logical lines: physical lines without their comments, joined after a trailing backslash
/// (in linear time), numbered by their first physical line.
fn logical_lines(bytes: &[u8]) -> impl Iterator<Item = (usize, Cow<'_, [u8]>)> {
    let mut phys = lines(bytes);
    std::iter::from_fn(move || {
        let (n, first) = phys.next()?;
        let first = strip(first);
        let Some(head) = first.strip_suffix(b"\\") else {
            return Some((n, Cow::Borrowed(first)));
        };
        let mut joined = head.to_vec();
        joined.push(b' ');
        for (_, next) in phys.by_ref() {
            let next = strip(next);
            match next.strip_suffix(b"\\") {
                Some(part) => {
                    joined.extend_from_slice(part);
                    joined.push(b' ');
                }
                None => {
                    joined.extend_from_slice(next);
                    break;
                }
            }
        }
        Some((n, Cow::Owned(joined)))
    })
}

fn parse_error(line: usize, message: String) -> IoError {
    IoError::Parse {
        format: FORMAT,
        line,
        message,
    }
}

/// Parses an OBJ file (see the [module documentation](self)).
///
/// # Errors
/// [`IoError::Parse`] with the line for a malformed `v` or `f` statement (a token that is not
/// a number, a vertex with other than 3, 4 or 6 numbers, a face with fewer than 3 corners, the
/// index 0, a relative index before the first vertex); [`IoError::Complex`] from
/// [`MeshData::validate`] for an index out of range, a non-finite coordinate or a file
/// without vertices.
pub fn read(bytes: &[u8]) -> Result<MeshData, IoError> {
    let mut mesh = MeshData::empty();
    let mut colors: Vec<[u8; 3]> = Vec::new();
    let mut n_colored = 0usize;
    let mut corners: Vec<u32> = Vec::new();
    for (line_no, line) in logical_lines(bytes) {
        let mut ws = words(&line);
        let Some(keyword) = ws.next() else { continue };
        match keyword {
            b"v" => {
                let mut vals = [0.0f64; 6];
                let mut n = 0;
                for w in ws {
                    if n == vals.len() {
                        return Err(parse_error(
                            line_no,
                            "a vertex has more than 6 numbers".into(),
                        ));
                    }
                    vals[n] = parse_f64(w).ok_or_else(|| {
                        parse_error(line_no, format!("expected a number, found `{}`", show(w)))
                    })?;
                    n += 1;
                }
                match n {
                    3 | 4 => colors.push([0; 3]),
                    6 => {
                        colors.push(color_u8([vals[3], vals[4], vals[5]]));
                        n_colored += 1;
                    }
                    _ => {
                        return Err(parse_error(
                            line_no,
                            format!(
                                "a vertex needs 3, 4 or 6 numbers (x y z [w | r g b]), found {n}"
                            ),
                        ));
                    }
                }
                mesh.positions.push([vals[0], vals[1], vals[2]]);
            }
            b"f" | b"fo" => {
                let f = mesh.faces.len();
                let nv = mesh.positions.len();
                corners.clear();
                for w in ws {
                    let tok = w.split(|&b| b == b'/').next().unwrap_or(w);
                    let i = parse_i64(tok).ok_or_else(|| {
                        parse_error(
                            line_no,
                            format!("expected a vertex index, found `{}`", show(w)),
                        )
                    })?;
                    let v = match i {
                        0 => {
                            return Err(parse_error(
                                line_no,
                                "vertex index 0 (OBJ indices start at 1)".into(),
                            ));
                        }
                        i if i > 0 => (i - 1) as u64,
                        i => {
                            let r = nv as i64 + i;
                            if r < 0 {
                                return Err(parse_error(
                                    line_no,
                                    format!(
                                        "relative index {i} refers before the first vertex ({nv} defined so far)"
                                    ),
                                ));
                            }
                            r as u64
                        }
                    };
                    corners.push(index_u32(f, v, nv)?);
                }
                if corners.len() < 3 {
                    return Err(parse_error(
                        line_no,
                        format!(
                            "face {f} has {} vertices; at least 3 are needed",
                            corners.len()
                        ),
                    ));
                }
                mesh.faces.push(&corners);
            }
            _ => {}
        }
    }
    if n_colored > 0 && n_colored == mesh.positions.len() {
        mesh.vertex_colors = Some(colors);
    }
    mesh.validate()?;
    Ok(mesh)
}

/// Float colour components to bytes: 0..1 scaled by 255, or 0..255 when one exceeds 1.
fn color_u8(c: [f64; 3]) -> [u8; 3] {
    let scale = if c.iter().any(|&x| x > 1.0) {
        1.0
    } else {
        255.0
    };
    c.map(|x| (x * scale).clamp(0.0, 255.0).round() as u8)
}

/// Writes `mesh` as OBJ (see the [module documentation](self)).
///
/// # Errors
/// [`MeshData::validate`]'s errors; [`IoError::Io`] (with an empty path) when writing fails.
pub fn write(w: &mut dyn Write, mesh: &MeshData) -> Result<(), IoError> {
    mesh.validate()?;
    write_inner(w, mesh).map_err(write_err)
}

fn write_inner(w: &mut dyn Write, mesh: &MeshData) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    writeln!(
        w,
        "# stokes-complex: {} vertices, {} faces",
        mesh.positions.len(),
        mesh.faces.len()
    )?;
    for (i, p) in mesh.positions.iter().enumerate() {
        write!(w, "v {:?} {:?} {:?}", p[0], p[1], p[2])?;
        if let Some(c) = &mesh.vertex_colors {
            let c = c[i].map(|x| x as f64 / 255.0);
            write!(w, " {:?} {:?} {:?}", c[0], c[1], c[2])?;
        }
        writeln!(w)?;
    }
    for face in mesh.faces.iter() {
        w.write_all(b"f")?;
        for &v in face {
            write!(w, " {}", v as u64 + 1)?;
        }
        writeln!(w)?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;
    use crate::{ComplexError, FaceList};
    use proptest::prelude::*;

    fn written(m: &MeshData) -> Vec<u8> {
        let mut out = Vec::new();
        write(&mut out, m).unwrap();
        out
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let m = sample();
        let back = read(&written(&m)).unwrap();
        assert_same(&back, &m);
        assert_eq!(back.unreferenced_vertices(), vec![4]);

        let mut c = sample();
        c.vertex_colors = sample_decorated().vertex_colors;
        let back = read(&written(&c)).unwrap();
        assert_same(&back, &c);
        // every byte value survives the 0..1 float scaling
        let mut all = MeshData::new(vec![[0.0; 3]; 256], FaceList::new());
        all.vertex_colors = Some((0..=255u8).map(|i| [i, 255 - i, i / 2]).collect());
        assert_eq!(
            read(&written(&all)).unwrap().vertex_colors,
            all.vertex_colors
        );
    }

    #[test]
    fn reads_the_usual_variants() {
        let src = b"# a comment\r\n\
            mtllib x.mtl\r\n\
            o thing\r\n\
            v 0 0 0\r\n\
            v 1.0 0 0 1.0\r\n\
            v 1 1 \\\r\n\
              0\r\n\
            v 0 1 0 # trailing comment\r\n\
            vt 0.5 0.5\r\n\
            vn 0 0 1\r\n\
            g group\r\n\
            usemtl m\r\n\
            s off\r\n\
            f 1/1 2/1/1 3//1\r\n\
            f -4 -2 -1\r\n\
            l 1 2\r\n\
            \r\n\
            f 2 3 4 \\\r\n\
            1\r\n\
            p 1\r\n";
        let m = read(src).unwrap();
        assert_eq!(
            m.positions,
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0]
            ]
        );
        let f: Vec<&[u32]> = m.faces.iter().collect();
        assert_eq!(f, vec![&[0u32, 1, 2][..], &[0, 2, 3], &[1, 2, 3, 0]]);
        assert_eq!(m.vertex_colors, None);

        // forward references and colours
        let m = read(b"f 1 2 3\nv 0 0 0 1 0.5 0\nv 1 0 0 0 0 1\nv 0 1 0 255 128 0\n").unwrap();
        assert_eq!(m.faces.face(0), &[0, 1, 2]);
        assert_eq!(
            m.vertex_colors,
            Some(vec![[255, 128, 0], [0, 0, 255], [255, 128, 0]])
        );
        // colours on only some vertices are dropped
        let m = read(b"v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        assert_eq!(m.vertex_colors, None);
        // vertices only, no faces
        assert_eq!(read(b"v 1 2 3").unwrap().positions, vec![[1.0, 2.0, 3.0]]);
        // a backslash inside a comment does not continue the line
        let m = read(b"v 0 0 0 # not continued \\\nv 1 0 0\nv 0 1 0 \\ # continued\n\n").unwrap();
        assert_eq!(m.positions.len(), 3);
        // many continuations are read in linear time
        let mut long = b"f 1 2 3".to_vec();
        long.extend(std::iter::repeat_n(&b" \\\n"[..], 200_000).flatten());
        let start = std::time::Instant::now();
        assert!(matches!(
            read(&long),
            Err(IoError::Complex(ComplexError::Empty))
        ));
        assert!(start.elapsed().as_secs() < 2);
    }

    fn parse_line(r: Result<MeshData, IoError>) -> usize {
        match r {
            Err(IoError::Parse { line, .. }) => line,
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn rejects_malformed_input() {
        assert_eq!(parse_line(read(b"v 0 0 0\nv 1 x 0\n")), 2);
        assert_eq!(parse_line(read(b"v 0 0\n")), 1);
        assert_eq!(parse_line(read(b"v 0 0 0 1 1\n")), 1);
        assert_eq!(parse_line(read(b"v 0 0 0 1 1 1 1\n")), 1);
        assert_eq!(parse_line(read(b"v 0 0 0\nv 1 0 0\n\nf 1 2\n")), 4);
        assert_eq!(parse_line(read(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")), 4);
        assert_eq!(
            parse_line(read(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n")),
            4
        );
        assert_eq!(
            parse_line(read(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a/1\n")),
            4
        );
        assert_eq!(
            parse_line(read(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 /1\n")),
            4
        );
        let complex = |r: Result<MeshData, IoError>| match r {
            Err(IoError::Complex(e)) => e,
            other => panic!("expected a complex error, got {other:?}"),
        };
        assert_eq!(
            complex(read(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n")),
            ComplexError::IndexOutOfRange {
                cell: 1,
                vertex: 3,
                n_vertices: 3
            }
        );
        assert!(matches!(
            complex(read(b"v 0 0 0\nf 1 2 99999999999\n")),
            ComplexError::IndexOutOfRange { cell: 0, .. }
        ));
        assert_eq!(
            complex(read(b"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n")),
            ComplexError::NonFiniteCoordinate { vertex: 1 }
        );
        assert_eq!(
            complex(read(b"v 0 0 0\nv 1 0 0\nv 0 1 inf\n")),
            ComplexError::NonFiniteCoordinate { vertex: 2 }
        );
        assert_eq!(complex(read(b"")), ComplexError::Empty);
        assert_eq!(complex(read(b"# nothing\nvt 0 0\n")), ComplexError::Empty);
        // a huge coordinate that overflows f64 is infinite, hence refused
        assert_eq!(
            complex(read(b"v 1e400 0 0\n")),
            ComplexError::NonFiniteCoordinate { vertex: 0 }
        );
        // non-UTF-8 bytes are fine in ignored statements, not in numbers
        assert!(read(b"v 0 0 0\ng \xff\xfe\n").is_ok());
        assert_eq!(parse_line(read(b"v 0 \xff 0\n")), 1);
    }

    #[test]
    fn cut_files_never_panic() {
        let bytes = written(&sample_decorated());
        check_cuts(read, &bytes, false);
        // a cut inside a face statement is refused or reads fewer faces
        let full = read(&bytes).unwrap();
        for k in 0..bytes.len() {
            if let Ok(m) = read(&bytes[..k]) {
                assert!(m.positions.len() <= full.positions.len());
                assert!(m.faces.len() <= full.faces.len());
            }
        }
    }

    const VOCAB: &[&str] = &[
        "v",
        "f",
        "vt",
        "vn",
        "#",
        "\\",
        "1",
        "-1",
        "0",
        "2/3",
        "1//2",
        "-9999999999",
        "1e400",
        "nan",
        "0.5",
        "x",
        "/",
        "//",
        "o",
        "g",
    ];

    proptest! {
        #![proptest_config(fuzz_config(3000))]

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            let _ = read(&bytes);
        }

        #[test]
        fn random_tokens_never_panic(bytes in token_soup(VOCAB, 60)) {
            let _ = read(&bytes);
        }

        #[test]
        fn mutated_files_never_panic(bytes in mutations(written(&sample_decorated()), 8)) {
            let _ = read(&bytes);
        }
    }
}
