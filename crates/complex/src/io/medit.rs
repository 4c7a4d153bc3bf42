//! MEDIT / INRIA `.mesh`, ascii, as TetGen, CGAL, Gmsh and MMG write it.
//!
//! **Read.** A stream of whitespace-separated tokens; keywords are case-insensitive and `#`
//! starts a comment to the end of the line, so `Dimension 3` and `Dimension` followed by `3`
//! on the next line are the same. Sections:
//!
//! - `MeshVersionFormatted v` (1 to 4; the ascii layout is the same) and `Dimension d` (3, or 2
//!   for planar meshes, read with z = 0);
//! - `Vertices n` then `n` lines `x y [z] ref`;
//! - `Triangles n` then `a b c ref`, `Quadrilaterals n` then `a b c d ref`: the faces, in file
//!   order (all triangle sections and quadrilateral sections in the order they appear);
//! - `Tetrahedra n` then `a b c d ref`: the tetrahedra;
//! - skipped with their counts: `Edges` (3 values per item), `Corners`, `Ridges`,
//!   `RequiredVertices`, `RequiredEdges`, `RequiredTriangles`, `RequiredQuadrilaterals`,
//!   `RequiredTetrahedra` (1), `Normals`, `Tangents` (d), `NormalAtVertices`,
//!   `TangentAtVertices` (2), `NormalAtTriangleVertices`, `NormalAtQuadrilateralVertices`,
//!   `TangentAtEdgeVertices` (3), `Hexahedra` (9), `Prisms` (7), `Pyramids` (6), `EdgesP2`
//!   (4), `TrianglesP2` (7), `QuadrilateralsQ2` (10), `TetrahedraP2` (11), `HexahedraQ2`
//!   (28); `Identifier` and `Geometry` with a (quoted) string;
//! - `End`, which is required: a file without it is [`IoError::Truncated`]. Anything after
//!   `End` is ignored.
//!
//! Indices are 1-based. The reference numbers become attributes called `ref`: per vertex
//! ([`MeshData::vertex_attributes`], always), per face ([`MeshData::face_attributes`], when
//! there are faces) and per tetrahedron ([`MeshData::tet_attributes`], when there are
//! tetrahedra). An unknown keyword is an [`IoError::Parse`] error, since its count cannot be
//! interpreted.
//!
//! **Write.** `MeshVersionFormatted 2`, `Dimension 3`, `Vertices`, `Triangles`,
//! `Quadrilaterals`, `Tetrahedra` (sections without items are left out), `End`. The
//! reference numbers are the attributes called `ref` (0 where there is none) and must be
//! integers. Coordinates are written in shortest round-trip form (full precision). MEDIT
//! groups faces by kind, so a mesh mixing triangles and quadrilaterals reads back with its
//! triangles first (each group in its original order). Colours and other attributes are not
//! written.

use super::text::{Tokens, bounded, show};
use super::{Attribute, IoError, MeshData, index_u32, write_err};
use std::io::{BufWriter, Write};

const FORMAT: &str = "MEDIT";

fn parse_error(line: usize, message: String) -> IoError {
    IoError::Parse {
        format: FORMAT,
        line,
        message,
    }
}

/// The number of tokens per item of a section that is skipped.
fn skip_width(keyword: &[u8], dim: usize) -> Option<usize> {
    Some(match keyword {
        b"corners"
        | b"ridges"
        | b"requiredvertices"
        | b"requirededges"
        | b"requiredtriangles"
        | b"requiredquadrilaterals"
        | b"requiredtetrahedra" => 1,
        b"normalatvertices" | b"tangentatvertices" => 2,
        b"edges"
        | b"normalattrianglevertices"
        | b"normalatquadrilateralvertices"
        | b"tangentatedgevertices" => 3,
        b"normals" | b"tangents" => dim,
        b"edgesp2" => 4,
        b"pyramids" => 6,
        b"prisms" | b"trianglesp2" => 7,
        b"hexahedra" => 9,
        b"quadrilateralsq2" => 10,
        b"tetrahedrap2" => 11,
        b"hexahedraq2" => 28,
        _ => return None,
    })
}

/// Reads one 1-based index of cell `cell` and makes it 0-based.
fn index(t: &mut Tokens<'_>, cell: usize, nv: usize) -> Result<u32, IoError> {
    let (tok, line) = t.expect("a vertex index")?;
    let v = super::text::parse_i64(tok).ok_or_else(|| {
        parse_error(
            line,
            format!("expected a vertex index, found `{}`", show(tok)),
        )
    })?;
    if v < 1 {
        return Err(parse_error(
            line,
            format!("vertex index {v}: MEDIT indices start at 1"),
        ));
    }
    index_u32(cell, v as u64 - 1, nv)
}

/// Parses a MEDIT file (see the [module documentation](self)).
///
/// # Errors
/// [`IoError::Parse`] with the line for an unknown keyword, a token that is not a number, an
/// index below 1; [`IoError::Truncated`] when a section is short or `End` is missing;
/// [`IoError::Unsupported`] for another dimension or version; [`IoError::Complex`] from
/// [`MeshData::validate`].
pub fn read(bytes: &[u8]) -> Result<MeshData, IoError> {
    let mut t = Tokens::new(bytes, 1, Some(b'#'), FORMAT);
    let mut mesh = MeshData::empty();
    let mut dim = 3usize;
    let mut vref = Vec::new();
    let mut fref = Vec::new();
    let mut tref = Vec::new();
    let mut corners = Vec::new();
    loop {
        let Some((kw, line)) = t.next_token() else {
            return Err(IoError::Truncated {
                format: FORMAT,
                message: "the file ends without the End keyword".into(),
            });
        };
        let k = kw.to_ascii_lowercase();
        match k.as_slice() {
            b"meshversionformatted" => {
                let v = t.u64("the version")?;
                if !(1..=4).contains(&v) {
                    return Err(IoError::Unsupported {
                        format: FORMAT,
                        message: format!("MeshVersionFormatted {v}"),
                    });
                }
            }
            b"dimension" => {
                let d = t.u64("the dimension")?;
                if d != 2 && d != 3 {
                    return Err(IoError::Unsupported {
                        format: FORMAT,
                        message: format!("Dimension {d}"),
                    });
                }
                dim = d as usize;
            }
            b"vertices" => {
                let n = t.u64("the vertex count")?;
                let r = bounded(n, t.remaining(), 2 * (dim + 1));
                mesh.positions.reserve(r);
                vref.reserve(r);
                for _ in 0..n {
                    let mut p = [0.0; 3];
                    for x in p.iter_mut().take(dim) {
                        *x = t.f64("a vertex coordinate")?;
                    }
                    mesh.positions.push(p);
                    vref.push(t.f64("a vertex reference")?);
                }
            }
            b"triangles" | b"quadrilaterals" | b"tetrahedra" => {
                let nc = if k == b"triangles" { 3 } else { 4 };
                let tets = k == b"tetrahedra";
                let n = t.u64("the element count")?;
                let r = bounded(n, t.remaining(), 2 * (nc + 1));
                if tets {
                    mesh.tets.reserve(r);
                    tref.reserve(r);
                } else {
                    fref.reserve(r);
                }
                for _ in 0..n {
                    let cell = if tets {
                        mesh.tets.len()
                    } else {
                        mesh.faces.len()
                    };
                    let nv = mesh.positions.len();
                    corners.clear();
                    for _ in 0..nc {
                        corners.push(index(&mut t, cell, nv)?);
                    }
                    let rf = t.f64("a reference")?;
                    if tets {
                        mesh.tets
                            .push([corners[0], corners[1], corners[2], corners[3]]);
                        tref.push(rf);
                    } else {
                        mesh.faces.push(&corners);
                        fref.push(rf);
                    }
                }
            }
            b"identifier" | b"geometry" => {
                let (s, _) = t.expect("a string")?;
                if s.starts_with(b"\"") && (s.len() == 1 || !s.ends_with(b"\"")) {
                    loop {
                        let (s, _) = t.expect("the end of a quoted string")?;
                        if s.ends_with(b"\"") {
                            break;
                        }
                    }
                }
            }
            b"end" => break,
            other => match skip_width(other, dim) {
                Some(w) => {
                    let n = t.u64("the item count")?;
                    for _ in 0..n {
                        for _ in 0..w {
                            t.expect("an item of a skipped section")?;
                        }
                    }
                }
                None => {
                    return Err(parse_error(line, format!("unknown keyword `{}`", show(kw))));
                }
            },
        }
    }
    mesh.vertex_attributes.push(Attribute::new("ref", vref));
    if !mesh.faces.is_empty() {
        mesh.face_attributes.push(Attribute::new("ref", fref));
    }
    if !mesh.tets.is_empty() {
        mesh.tet_attributes.push(Attribute::new("ref", tref));
    }
    mesh.validate()?;
    Ok(mesh)
}

/// The integer reference numbers of an attribute called `ref`, or zeros.
fn refs(attrs: &[Attribute], n: usize, what: &str) -> Result<Vec<i64>, IoError> {
    let Some(a) = attrs.iter().find(|a| a.name == "ref") else {
        return Ok(vec![0; n]);
    };
    a.values
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if v.is_finite() && v.fract() == 0.0 && v.abs() < 9.0e18 {
                Ok(v as i64)
            } else {
                Err(IoError::Unsupported {
                    format: FORMAT,
                    message: format!("{what} {i} has the reference {v}, not an integer"),
                })
            }
        })
        .collect()
}

/// Writes `mesh` as MEDIT ascii (see the [module documentation](self)).
///
/// # Errors
/// [`MeshData::validate`]'s errors; [`IoError::Unsupported`] for a face with other than 3 or
/// 4 vertices or a `ref` value that is not an integer; [`IoError::Io`] (with an empty path)
/// when writing fails.
pub fn write(w: &mut dyn Write, mesh: &MeshData) -> Result<(), IoError> {
    mesh.validate()?;
    if let Some((f, face)) = mesh
        .faces
        .iter()
        .enumerate()
        .find(|(_, f)| f.len() != 3 && f.len() != 4)
    {
        return Err(IoError::Unsupported {
            format: FORMAT,
            message: format!(
                "face {f} has {} vertices; MEDIT has triangles and quadrilaterals only",
                face.len()
            ),
        });
    }
    let vref = refs(&mesh.vertex_attributes, mesh.positions.len(), "vertex")?;
    let fref = refs(&mesh.face_attributes, mesh.faces.len(), "face")?;
    let tref = refs(&mesh.tet_attributes, mesh.tets.len(), "tetrahedron")?;
    write_inner(w, mesh, &vref, &fref, &tref).map_err(write_err)
}

fn write_inner(
    w: &mut dyn Write,
    mesh: &MeshData,
    vref: &[i64],
    fref: &[i64],
    tref: &[i64],
) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    writeln!(w, "MeshVersionFormatted 2\nDimension 3\n")?;
    writeln!(w, "Vertices\n{}", mesh.positions.len())?;
    for (p, r) in mesh.positions.iter().zip(vref) {
        writeln!(w, "{:?} {:?} {:?} {r}", p[0], p[1], p[2])?;
    }
    for (name, len) in [("Triangles", 3), ("Quadrilaterals", 4)] {
        let n = mesh.faces.iter().filter(|f| f.len() == len).count();
        if n == 0 {
            continue;
        }
        writeln!(w, "\n{name}\n{n}")?;
        for (face, r) in mesh.faces.iter().zip(fref) {
            if face.len() == len {
                for v in face {
                    write!(w, "{} ", *v as u64 + 1)?;
                }
                writeln!(w, "{r}")?;
            }
        }
    }
    if !mesh.tets.is_empty() {
        writeln!(w, "\nTetrahedra\n{}", mesh.tets.len())?;
        for (t, r) in mesh.tets.iter().zip(tref) {
            let t = t.map(|v| v as u64 + 1);
            writeln!(w, "{} {} {} {} {r}", t[0], t[1], t[2], t[3])?;
        }
    }
    writeln!(w, "\nEnd")?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;
    use crate::{CellComplex, ComplexError, FaceList};
    use proptest::prelude::*;

    fn written(m: &MeshData) -> Vec<u8> {
        let mut out = Vec::new();
        write(&mut out, m).unwrap();
        out
    }

    /// A unit cube of 8 vertices and 5 tetrahedra with its 12 boundary triangles, refs set.
    fn cube() -> MeshData {
        let mut positions = Vec::new();
        for z in 0..2 {
            for y in 0..2 {
                for x in 0..2 {
                    positions.push([
                        x as f64,
                        y as f64 + AWKWARD[x + 2 * y],
                        z as f64 - AWKWARD[5 + x + 2 * z],
                    ]);
                }
            }
        }
        let tets = vec![
            [0, 1, 3, 5],
            [0, 3, 2, 6],
            [0, 5, 4, 6],
            [3, 6, 7, 5],
            [0, 3, 6, 5],
        ];
        let tris = [
            [0, 2, 3],
            [0, 3, 1],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 5],
            [0, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 6],
            [0, 6, 2],
            [1, 3, 5],
            [3, 7, 5],
        ];
        let mut m = MeshData::new(positions, FaceList::from_triangles(&tris));
        m.tets = tets;
        m.vertex_attributes
            .push(Attribute::new("ref", (0..8).map(|i| i as f64).collect()));
        m.face_attributes.push(Attribute::new(
            "ref",
            (0..12).map(|i| -1.0 - i as f64).collect(),
        ));
        m.tet_attributes
            .push(Attribute::new("ref", vec![1.0, 2.0, 3.0, 4.0, 5.0]));
        m
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let m = cube();
        let bytes = written(&m);
        let back = read(&bytes).unwrap();
        assert_same(&back, &m);
        check_cuts(read, &bytes, true);
        let s = back.to_simplicial().unwrap();
        assert_eq!(s.cell_counts(), vec![8, 18, 16, 5]);

        // an unreferenced vertex keeps its index; no refs given reads back as zeros
        let mut q = sample();
        q.faces = FaceList::from_polygons(&[
            vec![0u32, 1, 5],
            vec![1, 2, 5],
            vec![6, 2, 3],
            vec![1, 0, 3, 2],
        ]);
        let back = read(&written(&q)).unwrap();
        assert_positions(&back, &q);
        assert_faces(&back, &q);
        assert_eq!(back.unreferenced_vertices(), vec![4]);
        assert_eq!(back.vertex_attribute("ref"), Some(&[0.0; 7][..]));
        assert_eq!(back.face_attribute("ref"), Some(&[0.0; 4][..]));
        assert!(back.tet_attributes.is_empty());

        // mixed faces are grouped, triangles first, and their refs follow
        let mut s = sample();
        s.face_attributes
            .push(Attribute::new("ref", vec![10.0, 11.0, 12.0, 13.0]));
        let back = read(&written(&s)).unwrap();
        let f: Vec<&[u32]> = back.faces.iter().collect();
        assert_eq!(
            f,
            vec![&[0u32, 1, 5][..], &[1, 2, 5], &[6, 2, 3], &[1, 0, 3, 2]]
        );
        assert_eq!(
            back.face_attribute("ref"),
            Some(&[10.0, 11.0, 13.0, 12.0][..])
        );
    }

    #[test]
    fn writer_refusals() {
        let mut m = sample();
        m.faces.push(&[0, 1, 2, 3, 5]);
        assert!(matches!(
            write(&mut Vec::new(), &m),
            Err(IoError::Unsupported { .. })
        ));
        let mut m = cube();
        m.tet_attributes[0].values[2] = 0.5;
        assert!(matches!(
            write(&mut Vec::new(), &m),
            Err(IoError::Unsupported { .. })
        ));
    }

    const GMSH: &str = " MeshVersionFormatted 2\n Dimension\n 3\n Vertices\n 4\n\
        0 0 0 1\n 1 0 0 1\n 0 1 0 2\n 0 0 1 2\n Edges\n 2\n 1 2 0\n 2 3 0\n\
        Triangles\n 2\n 1 3 2 5\n 1 2 4 5\n Tetrahedra\n 1\n 1 2 3 4 7\n End\n";

    const TETGEN: &str = "MeshVersionFormatted 1\r\n\r\nDimension\r\n3\r\n\r\n\
        # Set of mesh vertices\r\nVertices\r\n4\r\n0  0  0  0\r\n1  0  0  0\r\n0  1  0  0\r\n\
        0  0  1  0\r\n\r\n# Set of Triangles\r\nTriangles\r\n1\r\n1  3  2  1\r\n\r\n\
        # Set of Tetrahedra\r\nTetrahedra\r\n1\r\n1  2  3  4  3\r\n\r\nEnd\r\n";

    const CGAL: &str = "MeshVersionFormatted 1\nDimension 3\nIdentifier \"a mesh name\"\n\
        vertices\n5\n0 0 0 0\n1 0 0 0\n0 1 0 0\n1 1 0 0\n7 7 7 0\n\
        RequiredVertices\n2\n1\n2\nCorners\n1\n3\nRidges\n1\n1\n\
        Normals\n1\n0 0 1\nNormalAtVertices\n1\n1 1\n\
        QUADRILATERALS\n1\n1 2 4 3 9\nTriangles\n1\n1 2 3 8\nHexahedra\n0\nEND";

    #[test]
    fn reads_gmsh_tetgen_cgal() {
        let m = read(GMSH.as_bytes()).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.vertex_attribute("ref"), Some(&[1.0, 1.0, 2.0, 2.0][..]));
        assert_eq!(m.faces.face(1), &[0, 1, 3]);
        assert_eq!(m.face_attribute("ref"), Some(&[5.0, 5.0][..]));
        assert_eq!(m.tets, vec![[0, 1, 2, 3]]);
        assert_eq!(m.tet_attribute("ref"), Some(&[7.0][..]));
        check_cuts(read, GMSH.as_bytes(), true);

        let m = read(TETGEN.as_bytes()).unwrap();
        assert_eq!(m.positions[3], [0.0, 0.0, 1.0]);
        assert_eq!(m.faces.face(0), &[0, 2, 1]);
        assert_eq!(m.tets, vec![[0, 1, 2, 3]]);
        check_cuts(read, TETGEN.as_bytes(), true);

        let m = read(CGAL.as_bytes()).unwrap();
        let f: Vec<&[u32]> = m.faces.iter().collect();
        assert_eq!(f, vec![&[0u32, 1, 3, 2][..], &[0, 1, 2]]);
        assert_eq!(m.face_attribute("ref"), Some(&[9.0, 8.0][..]));
        assert_eq!(m.unreferenced_vertices(), vec![4]);
        assert!(m.tets.is_empty() && m.tet_attributes.is_empty());
        check_cuts(read, CGAL.as_bytes(), true);

        let planar = read(b"MeshVersionFormatted 2 Dimension 2 Vertices 3 0 0 1 1 0 1 0 1 1 Triangles 1 1 2 3 0 End").unwrap();
        assert_eq!(
            planar.positions,
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
    }

    #[test]
    fn rejects_malformed_input() {
        let line = |r: Result<MeshData, IoError>| match r {
            Err(IoError::Parse { line, .. }) => line,
            other => panic!("expected a parse error, got {other:?}"),
        };
        let v = "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n";
        assert!(read(format!("{v}Triangles\n1\n1 2 3 0\nEnd\n").as_bytes()).is_ok());
        assert_eq!(
            line(read(format!("{v}Triangles\n1\n1 2 x 0\nEnd\n").as_bytes())),
            10
        );
        assert_eq!(
            line(read(format!("{v}Triangles\n1\n1 2 0 0\nEnd\n").as_bytes())),
            10
        );
        assert_eq!(
            line(read(format!("{v}Triangles\n1\n1 2 -3 0\nEnd\n").as_bytes())),
            10
        );
        assert_eq!(
            line(read(format!("{v}Triangle\n1\n1 2 3 0\nEnd\n").as_bytes())),
            8
        );
        assert_eq!(line(read(b"Vertices\n1\n0 0 zero 0\nEnd\n")), 3);
        assert_eq!(line(read(b"Vertices\n-1\nEnd\n")), 2);
        assert!(matches!(
            read(format!("{v}Triangles\n1\n1 2 3 0\n").as_bytes()),
            Err(IoError::Truncated { .. })
        ));
        assert!(matches!(
            read(format!("{v}Triangles\n2\n1 2 3 0\nEnd\n").as_bytes()),
            Err(IoError::Parse { .. })
        ));
        assert!(matches!(
            read(format!("{v}Triangles\n2\n1 2 3 0\n").as_bytes()),
            Err(IoError::Truncated { .. })
        ));
        assert!(matches!(
            read(b"Dimension 4\nEnd\n"),
            Err(IoError::Unsupported { .. })
        ));
        assert!(matches!(
            read(b"MeshVersionFormatted 9\nEnd\n"),
            Err(IoError::Unsupported { .. })
        ));
        assert!(matches!(read(b""), Err(IoError::Truncated { .. })));
        assert!(matches!(
            read(b"End"),
            Err(IoError::Complex(ComplexError::Empty))
        ));
        assert!(matches!(
            read(format!("{v}Tetrahedra\n1\n1 2 3 4 0\nEnd\n").as_bytes()),
            Err(IoError::Complex(ComplexError::IndexOutOfRange {
                cell: 0,
                vertex: 3,
                n_vertices: 3
            }))
        ));
        assert!(matches!(
            read(b"Vertices 2 0 0 0 0 nan 0 0 0 End"),
            Err(IoError::Complex(ComplexError::NonFiniteCoordinate {
                vertex: 1
            }))
        ));
        // huge counts fail fast, without reserving
        for h in [
            "Vertices 1000000000000000 0 0 0 0",
            "Corners 18446744073709551615 1 2",
            "Tetrahedra 1000000000000 1 1 1 1 0",
        ] {
            let start = std::time::Instant::now();
            assert!(
                matches!(read(h.as_bytes()), Err(IoError::Truncated { .. })),
                "{h}"
            );
            assert!(start.elapsed().as_secs() < 1);
        }
    }

    const VOCAB: &[&str] = &[
        "MeshVersionFormatted",
        "Dimension",
        "Vertices",
        "Triangles",
        "Quadrilaterals",
        "Tetrahedra",
        "Edges",
        "Corners",
        "Identifier",
        "\"",
        "\"a",
        "End",
        "0",
        "1",
        "2",
        "3",
        "-1",
        "nan",
        "#",
        "99999999999999999999",
        "0.5",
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
        fn mutated_files_never_panic(bytes in mutations(GMSH.as_bytes().to_vec(), 8)) {
            let _ = read(&bytes);
        }
    }
}
