//! Geomview OFF (Object File Format), ascii.
//!
//! **Read.** A header keyword `OFF` with optional prefixes `ST` (texture coordinates), `C`
//! (vertex colours) and `N` (normals), as in `COFF`, `NOFF`, `CNOFF`, `STCNOFF`; the counts
//! `nv nf [ne]` (the edge count, if present on the same line, is ignored; counts glued to the
//! keyword as in `OFF8 6 0`, which some model collections contain, are accepted); `nv` vertex
//! lines `x y z [nx ny nz] [r g b [a]] [u v]`; `nf` face lines `n i0 … i(n-1) [colour]`, 0-based.
//! `#` starts a comment anywhere. Values after the coordinates and after a face's indices
//! are taken from the same line. A colour is 3 or 4 values: integers are 0..255, anything
//! else is read as floats in 0..1 and scaled by 255; alpha is ignored; a single value (a
//! colour-map index) is ignored. Vertex colours are kept when every vertex line has one (and
//! the header has `C`), face colours when every face has one. Normals and texture
//! coordinates are ignored. After the last face only whitespace and comments may follow.
//! `4OFF`, `nOFF` and `OFF BINARY` are [`IoError::Unsupported`].
//!
//! **Write.** `OFF` (`COFF` when the mesh has vertex colours, written as `r g b 255`), the
//! counts with `ne = 0`, vertices in shortest round-trip form, faces with their colour as three
//! integers when the mesh has face colours. Attributes and tetrahedra are not written.

use super::text::{Tokens, bounded, parse_f64, parse_i64, parse_u64, show};
use super::{IoError, MeshData, index_u32, write_err};
use std::io::{BufWriter, Write};

const FORMAT: &str = "OFF";

fn parse_error(line: usize, message: String) -> IoError {
    IoError::Parse {
        format: FORMAT,
        line,
        message,
    }
}

#[derive(Default)]
struct Flags {
    texture: bool,
    color: bool,
    normal: bool,
}

/// Splits the header keyword into its prefix flags and whatever is glued after `OFF`.
fn keyword(tok: &[u8]) -> Result<(Flags, &[u8]), String> {
    let Some(at) = tok.windows(3).position(|w| w == b"OFF") else {
        return Err(format!("not an OFF file: the header is `{}`", show(tok)));
    };
    let (prefix, rest) = (&tok[..at], &tok[at + 3..]);
    let mut flags = Flags::default();
    let mut p = prefix;
    if let Some(r) = p.strip_prefix(b"ST") {
        flags.texture = true;
        p = r;
    }
    if let Some(r) = p.strip_prefix(b"C") {
        flags.color = true;
        p = r;
    }
    if let Some(r) = p.strip_prefix(b"N") {
        flags.normal = true;
        p = r;
    }
    if p.ends_with(b"4") || p.ends_with(b"n") {
        return Err(String::new());
    }
    if !p.is_empty() {
        return Err(format!("unknown OFF header `{}`", show(tok)));
    }
    Ok((flags, rest))
}

/// A colour from 3 or 4 tokens: integers as 0..255, floats as 0..1.
fn color(toks: &[&[u8]], line: usize) -> Result<[u8; 3], IoError> {
    let rgb = &toks[..3];
    if let (Some(r), Some(g), Some(b)) = (parse_i64(rgb[0]), parse_i64(rgb[1]), parse_i64(rgb[2])) {
        return Ok([r, g, b].map(|c| c.clamp(0, 255) as u8));
    }
    let mut c = [0u8; 3];
    for (k, t) in rgb.iter().enumerate() {
        let x = parse_f64(t).ok_or_else(|| {
            parse_error(
                line,
                format!("expected a colour value, found `{}`", show(t)),
            )
        })?;
        c[k] = (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    }
    Ok(c)
}

/// The tokens left on `line` (at most `max`; more is an error).
fn rest_of_line<'a>(
    t: &mut Tokens<'a>,
    line: usize,
    buf: &mut Vec<&'a [u8]>,
    max: usize,
) -> Result<(), IoError> {
    buf.clear();
    while let Some(tok) = t.next_on_line(line) {
        if buf.len() == max {
            return Err(parse_error(
                line,
                format!("more than {max} values after the indices or coordinates"),
            ));
        }
        buf.push(tok);
    }
    Ok(())
}

/// Parses an OFF file (see the [module documentation](self)).
///
/// # Errors
/// [`IoError::Parse`] with the line for a bad header, a token that is not a number, a face
/// with fewer than 3 vertices, unexpected values or content; [`IoError::Truncated`] when
/// vertices or faces are missing; [`IoError::Unsupported`] for 4-D or binary OFF;
/// [`IoError::Complex`] from [`MeshData::validate`].
pub fn read(bytes: &[u8]) -> Result<MeshData, IoError> {
    let mut t = Tokens::new(bytes, 1, Some(b'#'), FORMAT);
    let (kw, kw_line) = t.expect("the OFF header")?;
    let (flags, glued) = keyword(kw).map_err(|m| {
        if m.is_empty() {
            IoError::Unsupported {
                format: FORMAT,
                message: format!("`{}` (vertices of other than 3 dimensions)", show(kw)),
            }
        } else {
            parse_error(kw_line, m)
        }
    })?;
    let count_error =
        |tok: &[u8], line| parse_error(line, format!("expected a count, found `{}`", show(tok)));
    let nv = if glued.is_empty() {
        let (tok, line) = t.expect("the vertex count")?;
        if line == kw_line && tok.eq_ignore_ascii_case(b"BINARY") {
            return Err(IoError::Unsupported {
                format: FORMAT,
                message: "binary OFF".into(),
            });
        }
        parse_u64(tok).ok_or_else(|| count_error(tok, line))?
    } else {
        parse_u64(glued).ok_or_else(|| count_error(glued, kw_line))?
    };
    let (nf_tok, nf_line) = t.expect("the face count")?;
    let nf = parse_u64(nf_tok).ok_or_else(|| count_error(nf_tok, nf_line))?;
    if let Some(ne) = t.next_on_line(nf_line) {
        parse_u64(ne).ok_or_else(|| count_error(ne, nf_line))?;
    }
    let mut mesh = MeshData::empty();
    mesh.positions.reserve(bounded(nv, t.remaining(), 6));
    let mut colors = Vec::new();
    let mut extras = Vec::new();
    for _ in 0..nv {
        let x = t.f64("a vertex coordinate")?;
        let y = t.f64("a vertex coordinate")?;
        let (tok, line) = t.expect("a vertex coordinate")?;
        let z = parse_f64(tok).ok_or_else(|| {
            parse_error(line, format!("expected a number, found `{}`", show(tok)))
        })?;
        mesh.positions.push([x, y, z]);
        rest_of_line(&mut t, line, &mut extras, 12)?;
        for e in &extras {
            if parse_f64(e).is_none() {
                return Err(parse_error(
                    line,
                    format!("expected a number, found `{}`", show(e)),
                ));
            }
        }
        if flags.color {
            let mut e = &extras[..];
            if flags.normal && e.len() >= 3 {
                e = &e[3..];
            }
            if flags.texture && e.len() >= 2 {
                e = &e[..e.len() - 2];
            }
            if e.len() == 3 || e.len() == 4 {
                colors.push(color(e, line)?);
            }
        }
    }
    if flags.color && !colors.is_empty() && colors.len() == mesh.positions.len() {
        mesh.vertex_colors = Some(colors);
    }
    let nvd = mesh.positions.len();
    mesh.faces = crate::FaceList::with_capacity(
        bounded(nf, t.remaining(), 8),
        bounded(nf.saturating_mul(3), t.remaining(), 2),
    );
    let mut face_colors = Vec::new();
    let mut corners = Vec::new();
    for f in 0..nf {
        let f = f as usize;
        let (tok, line) = t.expect("a face")?;
        let n = parse_u64(tok).ok_or_else(|| {
            parse_error(
                line,
                format!("expected a vertex count, found `{}`", show(tok)),
            )
        })?;
        if n < 3 {
            return Err(parse_error(
                line,
                format!("face {f} has {n} vertices; at least 3 are needed"),
            ));
        }
        corners.clear();
        let mut last = line;
        for _ in 0..n {
            let (tok, l) = t.expect("a vertex index")?;
            let v = parse_u64(tok).ok_or_else(|| {
                parse_error(l, format!("expected a vertex index, found `{}`", show(tok)))
            })?;
            corners.push(index_u32(f, v, nvd)?);
            last = l;
        }
        mesh.faces.push(&corners);
        rest_of_line(&mut t, last, &mut extras, 4)?;
        match extras.len() {
            0 => {}
            1 => {
                parse_f64(extras[0]).ok_or_else(|| {
                    parse_error(
                        last,
                        format!("expected a colour index, found `{}`", show(extras[0])),
                    )
                })?;
            }
            3 | 4 => face_colors.push(color(&extras, last)?),
            k => {
                return Err(parse_error(
                    last,
                    format!("{k} values after the indices of face {f}; a colour has 3 or 4"),
                ));
            }
        }
    }
    if !face_colors.is_empty() && face_colors.len() == mesh.faces.len() {
        mesh.face_colors = Some(face_colors);
    }
    if !t.at_end() {
        let line = t.peek_line();
        return Err(parse_error(line, "content after the last face".into()));
    }
    mesh.validate()?;
    Ok(mesh)
}

/// Writes `mesh` as OFF (see the [module documentation](self)).
///
/// # Errors
/// [`MeshData::validate`]'s errors; [`IoError::Io`] (with an empty path) when writing fails.
pub fn write(w: &mut dyn Write, mesh: &MeshData) -> Result<(), IoError> {
    mesh.validate()?;
    write_inner(w, mesh).map_err(write_err)
}

fn write_inner(w: &mut dyn Write, mesh: &MeshData) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    let vc = mesh.vertex_colors.as_deref();
    writeln!(w, "{}", if vc.is_some() { "COFF" } else { "OFF" })?;
    writeln!(w, "# written by stokes-complex")?;
    writeln!(w, "{} {} 0", mesh.positions.len(), mesh.faces.len())?;
    for (i, p) in mesh.positions.iter().enumerate() {
        write!(w, "{:?} {:?} {:?}", p[0], p[1], p[2])?;
        if let Some(c) = vc {
            write!(w, " {} {} {} 255", c[i][0], c[i][1], c[i][2])?;
        }
        writeln!(w)?;
    }
    for (f, face) in mesh.faces.iter().enumerate() {
        let color = mesh.face_colors.as_ref().map(|c| c[f]);
        super::text::write_face_record(&mut w, face, color)?;
        writeln!(w)?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;
    use crate::ComplexError;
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
        let mut c = sample_decorated();
        c.vertex_attributes.clear();
        c.face_attributes.clear();
        let bytes = written(&c);
        assert!(bytes.starts_with(b"COFF\n"));
        assert_same(&read(&bytes).unwrap(), &c);
        c.vertex_colors = None;
        assert_same(&read(&written(&c)).unwrap(), &c);
    }

    const HAND: &str = "# a comment before the header\n\
        OFF\n\
        # counts\n\
        4 2 5\n\
        0 0 0\n\
        1.0 0 0 # trailing comment\n\
        1 1e0 0\n\
        \n\
        0 1 0\r\n\
        3 0 1 2\n\
        4 0 1\n\
        2 3";

    #[test]
    fn reads_variants() {
        let m = read(HAND.as_bytes()).unwrap();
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
        assert_eq!(f, vec![&[0u32, 1, 2][..], &[0, 1, 2, 3]]);
        check_cuts(read, HAND.as_bytes(), true);
        check_cuts(read, &written(&sample()), true);

        let coff = "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 1 0 1\n0 1 0 0.0 0.5 1.0 1.0\n3 0 1 2 10 20 30\n";
        let m = read(coff.as_bytes()).unwrap();
        // integers are bytes, floats are 0..1
        assert_eq!(
            m.vertex_colors,
            Some(vec![[255, 0, 0], [0, 1, 0], [0, 128, 255]])
        );
        assert_eq!(m.face_colors, Some(vec![[10, 20, 30]]));

        let noff = "NOFF 3 1\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2 7\n";
        let m = read(noff.as_bytes()).unwrap();
        assert_eq!(m.positions.len(), 3);
        assert_eq!(m.vertex_colors, None);
        assert_eq!(m.face_colors, None);

        let stcnoff = "STCNOFF\n3 1 0\n0 0 0 0 0 1 1.0 0 0 1 0.5 0.5\n1 0 0 0 0 1 0 1.0 0 1 0 0\n0 1 0 0 0 1 0 0 1.0 1 1 1\n3 0 1 2\n";
        let m = read(stcnoff.as_bytes()).unwrap();
        assert_eq!(
            m.vertex_colors,
            Some(vec![[255, 0, 0], [0, 255, 0], [0, 0, 255]])
        );

        let glued = read(b"OFF3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
        assert_eq!(glued.faces.len(), 1);
    }

    #[test]
    fn rejects_malformed_input() {
        let line = |r: Result<MeshData, IoError>| match r {
            Err(IoError::Parse { line, .. }) => line,
            other => panic!("expected a parse error, got {other:?}"),
        };
        assert_eq!(line(read(b"OFX\n3 1 0\n")), 1);
        assert_eq!(line(read(b"OFF\n3 x 0\n")), 2);
        assert_eq!(line(read(b"OFF\n3 1 0\n0 0 0\n1 0 a\n0 1 0\n3 0 1 2\n")), 4);
        assert_eq!(
            line(read(b"OFF\n3 1 0\n0 0 0\n1 0 0 zz\n0 1 0\n3 0 1 2\n")),
            4
        );
        assert_eq!(line(read(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n")), 6);
        assert_eq!(
            line(read(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n")),
            6
        );
        assert_eq!(
            line(read(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1 1\n")),
            6
        );
        assert_eq!(
            line(read(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n")),
            7
        );
        assert!(matches!(read(b""), Err(IoError::Truncated { .. })));
        assert!(matches!(
            read(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n"),
            Err(IoError::Truncated { .. })
        ));
        assert!(matches!(
            read(b"OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
            Err(IoError::Truncated { .. })
        ));
        for u in ["4OFF\n1 0 0\n0 0 0 0\n", "nOFF\n4\n1 0 0\n", "OFF BINARY\n"] {
            assert!(
                matches!(read(u.as_bytes()), Err(IoError::Unsupported { .. })),
                "{u}"
            );
        }
        assert!(matches!(
            read(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
            Err(IoError::Complex(ComplexError::IndexOutOfRange {
                cell: 0,
                vertex: 3,
                n_vertices: 3
            }))
        ));
        assert!(matches!(
            read(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n"),
            Err(IoError::Complex(ComplexError::NonFiniteCoordinate {
                vertex: 2
            }))
        ));
        assert!(matches!(
            read(b"OFF\n0 0 0\n"),
            Err(IoError::Complex(ComplexError::Empty))
        ));
        // huge counts fail fast
        for h in [
            "OFF\n1000000000000 1 0\n0 0 0\n",
            "OFF\n1 1000000000000 0\n0 0 0\n",
            "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000000 0 1 2\n",
        ] {
            assert!(
                matches!(read(h.as_bytes()), Err(IoError::Truncated { .. })),
                "{h}"
            );
        }
    }

    const VOCAB: &[&str] = &[
        "OFF",
        "COFF",
        "0",
        "1",
        "2",
        "3",
        "-1",
        "255",
        "0.5",
        "nan",
        "#",
        "x",
        "99999999999999999999",
        "\n",
    ];

    proptest! {
        #![proptest_config(fuzz_config(3000))]

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            let _ = read(&bytes);
        }

        #[test]
        fn random_tokens_never_panic(body in token_soup(VOCAB, 60)) {
            let mut f = b"COFF\n".to_vec();
            f.extend_from_slice(&body);
            let _ = read(&f);
        }

        #[test]
        fn mutated_files_never_panic(bytes in mutations(written(&sample_decorated()), 8)) {
            let _ = read(&bytes);
        }
    }
}
