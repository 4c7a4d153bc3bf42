//! Tests of the readers and writers.

use super::testutil::*;
use super::*;
use crate::{Adjacency, BinaryVolume, CellComplex, CubicalComplex, DigitalSurface};

#[test]
fn sniffing_names_the_format_of_every_writer() {
    let m = sample();
    for f in [
        MeshFormat::Obj,
        MeshFormat::Ply,
        MeshFormat::Off,
        MeshFormat::Medit,
    ] {
        let mut bytes = Vec::new();
        f.write(&mut bytes, &m).unwrap();
        assert_eq!(MeshFormat::sniff(&bytes), f, "{f:?}");
    }
    let mut ascii = Vec::new();
    ply::write(&mut ascii, &m, PlyFormat::Ascii).unwrap();
    assert_eq!(MeshFormat::sniff(&ascii), MeshFormat::Ply);
    let cases: [(&str, MeshFormat); 12] = [
        ("ply\r\nformat ascii 1.0\n", MeshFormat::Ply),
        ("OFF\n3 1 0\n", MeshFormat::Off),
        ("  # a comment\n\nCOFF 3 1 0", MeshFormat::Off),
        ("NOFF\n", MeshFormat::Off),
        ("STCNOFF\n", MeshFormat::Off),
        ("OFF3 1 0\n", MeshFormat::Off),
        ("meshversionformatted 2\n", MeshFormat::Medit),
        ("# gmsh\n Dimension\n 3\n", MeshFormat::Medit),
        ("v 0 0 0\nf 1 2 3\n", MeshFormat::Obj),
        ("# ply\nv 0 0 0\n", MeshFormat::Obj),
        ("XOFF\n", MeshFormat::Obj),
        ("", MeshFormat::Obj),
    ];
    for (text, f) in cases {
        assert_eq!(MeshFormat::sniff(text.as_bytes()), f, "{text:?}");
    }
}

#[test]
fn validate_reports_each_problem() {
    assert!(sample_decorated().validate().is_ok());
    let err = |m: &MeshData| match m.validate() {
        Err(IoError::Complex(e)) => e,
        other => panic!("expected a complex error, got {other:?}"),
    };
    assert_eq!(err(&MeshData::default()), ComplexError::Empty);

    let mut m = sample();
    m.faces.push(&[0, 1, 7]);
    assert_eq!(
        err(&m),
        ComplexError::IndexOutOfRange {
            cell: 4,
            vertex: 7,
            n_vertices: 7
        }
    );

    let mut m = sample();
    m.tets.push([0, 1, 2, 70]);
    assert_eq!(
        err(&m),
        ComplexError::IndexOutOfRange {
            cell: 0,
            vertex: 70,
            n_vertices: 7
        }
    );

    let mut m = sample();
    m.positions[3][1] = f64::NAN;
    assert_eq!(err(&m), ComplexError::NonFiniteCoordinate { vertex: 3 });
    m.positions[3][1] = f64::NEG_INFINITY;
    assert_eq!(err(&m), ComplexError::NonFiniteCoordinate { vertex: 3 });

    let mut m = sample();
    m.faces.push(&[0, 1]);
    assert!(matches!(
        err(&m),
        ComplexError::BadCellSize {
            cell: 4,
            len: 2,
            ..
        }
    ));

    let mut m = sample_decorated();
    m.vertex_attributes[1].values.pop();
    assert!(matches!(
        err(&m),
        ComplexError::LengthMismatch {
            expected: 7,
            got: 6,
            ..
        }
    ));
    let mut m = sample_decorated();
    m.face_colors.as_mut().unwrap().push([0; 3]);
    assert!(matches!(
        err(&m),
        ComplexError::LengthMismatch {
            expected: 4,
            got: 5,
            ..
        }
    ));
    let mut m = sample();
    m.tet_attributes.push(Attribute::new("ref", vec![1.0]));
    assert!(matches!(
        err(&m),
        ComplexError::LengthMismatch {
            expected: 0,
            got: 1,
            ..
        }
    ));
}

#[test]
fn unreferenced_vertices_are_found_and_dropped() {
    let mut m = sample_decorated();
    m.positions.push([5.0, 5.0, 5.0]); // 7, also unreferenced
    m.vertex_colors.as_mut().unwrap().push([1, 2, 3]);
    for a in &mut m.vertex_attributes {
        a.values.push(77.0);
    }
    m.tets.push([0, 1, 2, 5]);
    m.tet_attributes.push(Attribute::new("ref", vec![3.0]));
    assert_eq!(m.unreferenced_vertices(), vec![4, 7]);
    let before = m.clone();
    let kept = m.drop_unreferenced_vertices();
    assert_eq!(kept, vec![0, 1, 2, 3, 5, 6]);
    m.validate().unwrap();
    assert!(m.unreferenced_vertices().is_empty());
    // every face, tet and per-vertex value now points at the same data as before
    for (f, face) in m.faces.iter().enumerate() {
        let old: Vec<u32> = face.iter().map(|&v| kept[v as usize]).collect();
        assert_eq!(old.as_slice(), before.faces.face(f));
    }
    assert_eq!(m.tets, vec![[0, 1, 2, 4]]);
    for (new, &old) in kept.iter().enumerate() {
        assert_eq!(m.positions[new], before.positions[old as usize]);
        assert_eq!(
            m.vertex_colors.as_ref().unwrap()[new],
            before.vertex_colors.as_ref().unwrap()[old as usize]
        );
        assert_eq!(
            m.vertex_attributes[0].values[new],
            before.vertex_attributes[0].values[old as usize]
        );
    }
    assert_eq!(m.face_attributes, before.face_attributes);
    // nothing to drop: identity
    let mut again = m.clone();
    assert_eq!(
        again.drop_unreferenced_vertices(),
        (0..6).collect::<Vec<u32>>()
    );
    assert_eq!(again, m);
}

#[test]
fn conversions_to_complexes() {
    let m = sample();
    let s = m.to_surface().unwrap();
    assert_eq!(s.cell_counts(), vec![7, 9, 4]);
    assert_eq!(s.unreferenced_vertices(), vec![4]);
    assert_eq!(s.positions(), m.positions.as_slice());
    // a quad cannot make a simplicial complex
    assert!(matches!(
        m.to_simplicial(),
        Err(IoError::Complex(ComplexError::BadCellSize {
            cell: 2,
            len: 4,
            ..
        }))
    ));
    let tri = MeshData::new(
        m.positions.clone(),
        FaceList::from_triangles(&[[0, 1, 5], [1, 2, 5]]),
    );
    assert_eq!(tri.to_simplicial().unwrap().cell_counts(), vec![7, 5, 2]);
    let mut tet = tri.clone();
    tet.tets = vec![[0, 1, 2, 5]];
    assert_eq!(tet.to_simplicial().unwrap().cell_counts(), vec![7, 6, 4, 1]);
    let mut bad = tri;
    bad.positions[0][0] = f64::INFINITY;
    assert!(matches!(
        bad.to_surface(),
        Err(IoError::Complex(ComplexError::NonFiniteCoordinate {
            vertex: 0
        }))
    ));
}

#[test]
fn from_complexes() {
    let s = sample().to_surface().unwrap();
    let back = MeshData::from_surface(&s);
    assert_same(&back, &sample());

    let g = CubicalComplex::grid(&[2, 3], 0.5).unwrap();
    let m = MeshData::from_surface(&g);
    assert_eq!(m.positions.len(), 12);
    assert_eq!(m.faces.len(), 6);
    assert!(m.faces.iter().all(|f| f.len() == 4));
    assert!(m.to_surface().unwrap().orientation().is_orientable());

    let vol = BinaryVolume::from_fn([2, 2, 2], |x, y, z| x + y + z < 2).unwrap();
    let d = DigitalSurface::new(&vol, 1.0, Adjacency::default()).unwrap();
    let m = MeshData::from_surface(&d);
    assert_eq!(m.faces.len(), d.num_cells(2));
    assert_eq!(m.to_surface().unwrap().euler_characteristic(), 2);

    let line = CubicalComplex::grid(&[3], 1.0).unwrap();
    let m = MeshData::from_surface(&line);
    assert_eq!((m.positions.len(), m.faces.len()), (4, 0));
}

#[test]
fn read_and_write_by_extension() {
    let dir = temp_dir("by-extension");
    let m = sample();
    for name in ["a.obj", "b.PLY", "c.off", "d.Mesh"] {
        let p = dir.join(name);
        write_mesh(&p, &m).unwrap();
        let back = read_mesh(&p).unwrap();
        if name != "d.Mesh" {
            assert_same(&back, &m);
        } else {
            // MEDIT writes triangles before quadrilaterals and adds refs
            assert_positions(&back, &m);
            assert_eq!(back.faces.len(), m.faces.len());
        }
    }
    // a binary PLY by default
    let bytes = std::fs::read(dir.join("b.PLY")).unwrap();
    assert!(bytes.starts_with(b"ply\nformat binary_little_endian 1.0\n"));
    // no temporary file left behind
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 4, "{names:?}");

    for bad in ["x.stl", "x", "x.obj.gz"] {
        match read_mesh(&dir.join(bad)) {
            Err(IoError::UnsupportedFormat(msg)) => {
                assert!(msg.contains(".obj") && msg.contains(".mesh"), "{msg}")
            }
            other => panic!("{bad}: {other:?}"),
        }
        assert!(matches!(
            write_mesh(&dir.join(bad), &m),
            Err(IoError::UnsupportedFormat(_))
        ));
    }
    let missing = dir.join("missing.obj");
    match read_mesh(&missing) {
        Err(e @ IoError::Io { .. }) => {
            let IoError::Io { path, .. } = &e else {
                unreachable!()
            };
            assert_eq!(path, &missing);
            assert!(e.to_string().contains("missing.obj"));
        }
        other => panic!("{other:?}"),
    }
    // an invalid mesh is refused before any file is created
    let mut bad = m.clone();
    bad.faces.push(&[0, 1, 99]);
    assert!(matches!(
        write_mesh(&dir.join("bad.obj"), &bad),
        Err(IoError::Complex(_))
    ));
    assert!(!dir.join("bad.obj").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn write_atomic_is_all_or_nothing() {
    let dir = temp_dir("atomic");
    let p = dir.join("out.txt");
    write_atomic(&p, |w| w.write_all(b"first").map_err(write_err)).unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), b"first");
    // a failing writer leaves the old file and no temporary file
    let r = write_atomic(&p, |w| {
        w.write_all(b"partial").map_err(write_err)?;
        Err(IoError::Unsupported {
            format: "test",
            message: "stop".into(),
        })
    });
    assert!(matches!(r, Err(IoError::Unsupported { .. })));
    assert_eq!(std::fs::read(&p).unwrap(), b"first");
    // an io error of the writer gets the path
    let r = write_atomic(&p, |_| Err(write_err(std::io::Error::other("disk full"))));
    match r {
        Err(IoError::Io { path, .. }) => assert_eq!(path, p),
        other => panic!("{other:?}"),
    }
    write_atomic(&p, |w| w.write_all(b"second").map_err(write_err)).unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), b"second");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    // a directory that does not exist
    let r = write_atomic(&dir.join("no/such/dir.txt"), |_| Ok(()));
    assert!(matches!(r, Err(IoError::Io { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Inputs found by scripts/fuzz-info.sh whose error messages carried a control byte of
/// the file (a `\r` or `\x1d` in the middle of a token) to the terminal.
#[test]
fn error_messages_of_corrupt_files_stay_on_one_line() {
    let cases: [(&str, &[u8]); 4] = [
        (
            "OFF",
            b"OFF\n8 6 12\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n\
                  4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3\x1d7 6\n4 3 0 4 7\n",
        ),
        (
            "VOL",
            b"x: 1\r \ny: 1\r\nz: 2\r6\nv5e.rsion: 1\r\n.2\r\x07\x08",
        ),
        (
            "PLY",
            b"ply\r\nformat ascii 1.0\r\nobj_\x1dnfo x\r\nelement vertex 3\r\n\
                  property int16 x\r\nend_header\r\n",
        ),
        ("OBJ", b"v 0 0 0\nv 1 0\x1c0\nv 0 1 0\nf 1 2 3\n"),
    ];
    for (format, bytes) in cases {
        let e = match format {
            "OFF" => off::read(bytes).err(),
            "PLY" => ply::read(bytes).err(),
            "OBJ" => obj::read(bytes).err(),
            _ => vol::read(bytes).err(),
        };
        let msg = e.map(|e| e.to_string()).unwrap_or_default();
        assert!(msg.starts_with(format), "{format}: {msg:?}");
        assert!(!msg.chars().any(char::is_control), "{format}: {msg:?}");
        assert!(
            msg.contains("\\u{1d}") || msg.contains("\\r") || msg.contains("\\u{1c}"),
            "{msg:?}"
        );
    }
}

#[test]
fn error_messages() {
    let e = IoError::Parse {
        format: "PLY",
        line: 0,
        message: "bad count at byte offset 12".into(),
    };
    assert_eq!(e.to_string(), "PLY: bad count at byte offset 12");
    let e = IoError::Parse {
        format: "OBJ",
        line: 3,
        message: "x".into(),
    };
    assert_eq!(e.to_string(), "OBJ: line 3: x");
}
