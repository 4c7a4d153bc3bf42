//! The invalid-input catalogue of docs/reliability.md, for the classes that no other test
//! pins down: each test builds one bad input and asserts the exact error variant, with the
//! offending element it names.

use stokes::complex::io::{IoError, MeshFormat};
use stokes::complex::{ComplexError, FaceList, PolygonComplex, SimplicialComplex, SurfaceMesh};

fn read(format: MeshFormat, text: &str) -> Result<stokes::complex::io::MeshData, IoError> {
    format.read(text.as_bytes())
}

#[test]
fn repeated_vertex_in_a_face_names_the_face_and_vertex() {
    let faces = FaceList::from_triangles(&[[0, 1, 2], [2, 3, 3]]);
    for e in [
        SurfaceMesh::new(4, &faces).unwrap_err(),
        PolygonComplex::new(4, &faces).unwrap_err(),
        SimplicialComplex::new(4, [[0u32, 1, 2], [2, 3, 3]]).unwrap_err(),
    ] {
        assert_eq!(e, ComplexError::RepeatedVertex { cell: 1, vertex: 3 });
    }
}

#[test]
fn index_out_of_range_in_a_file_names_the_face() {
    let e = read(
        MeshFormat::Obj,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
    )
    .and_then(|m| m.validate().map(|()| m))
    .unwrap_err();
    let text = e.to_string();
    assert!(text.contains('9') || text.contains('8'), "{text}");
    assert!(
        matches!(
            e,
            IoError::Parse { .. } | IoError::Complex(ComplexError::IndexOutOfRange { .. })
        ),
        "{e:?}"
    );
}

#[test]
fn non_finite_coordinates_are_refused_by_every_text_reader() {
    let cases = [
        (
            MeshFormat::Obj,
            "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n".to_string(),
        ),
        (
            MeshFormat::Off,
            "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n".to_string(),
        ),
        (
            MeshFormat::Ply,
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
             property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
             end_header\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n"
                .to_string(),
        ),
    ];
    for (format, text) in cases {
        let e = read(format, &text)
            .and_then(|m| m.validate().map(|()| m))
            .unwrap_err();
        assert!(
            matches!(
                e,
                IoError::Complex(ComplexError::NonFiniteCoordinate { vertex: 1 })
                    | IoError::Parse { .. }
            ),
            "{format:?}: {e:?}"
        );
        assert!(e.to_string().contains('1'), "{format:?}: {e}");
    }
}

#[test]
fn truncated_files_are_truncated_errors() {
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
               property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
               end_header\n0 0 0\n1 0 0\n";
    let off = "OFF\n3 1 0\n0 0 0\n1 0 0\n";
    for (format, text) in [(MeshFormat::Ply, ply), (MeshFormat::Off, off)] {
        let e = read(format, text).unwrap_err();
        assert!(matches!(e, IoError::Truncated { .. }), "{format:?}: {e:?}");
    }
    // a binary PLY cut in the middle of its vertex block
    let mut bin = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
                    property float y\nproperty float z\nelement face 1\n\
                    property list uchar int vertex_indices\nend_header\n"
        .to_vec();
    bin.extend(std::iter::repeat_n(0u8, 4 * 3 * 2 + 5));
    let e = MeshFormat::Ply.read(&bin).unwrap_err();
    assert!(matches!(e, IoError::Truncated { .. }), "{e:?}");
}

#[test]
fn a_declared_count_larger_than_the_file_fails_fast_without_allocating_it() {
    // 2·10⁹ vertices declared, three given: the reader must stop at the end of the data
    // (a Truncated or Parse error) instead of reserving gigabytes up front.
    let ply = "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n\
               property double x\nproperty double y\nproperty double z\nelement face 1\n\
               property list uchar int vertex_indices\nend_header\n";
    let mut bytes = ply.as_bytes().to_vec();
    bytes.extend(std::iter::repeat_n(0u8, 3 * 24));
    let start = std::time::Instant::now();
    let e = MeshFormat::Ply.read(&bytes).unwrap_err();
    assert!(
        matches!(e, IoError::Truncated { .. } | IoError::Parse { .. }),
        "{e:?}"
    );
    let off = "OFF\n2000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let e = read(MeshFormat::Off, off).unwrap_err();
    assert!(
        matches!(e, IoError::Truncated { .. } | IoError::Parse { .. }),
        "{e:?}"
    );
    // generous: allocating and zeroing 48 GB would take far longer (or abort)
    assert!(start.elapsed().as_secs() < 5);
}

#[test]
fn a_zero_length_edge_is_an_invalid_length_naming_the_edge() {
    use stokes::complex::{EdgeLengths, Embedded, generators};
    // move vertex 1 of a disk onto vertex 0: the edge between them has length zero
    let disk = generators::disk(2, 6).unwrap();
    let (complex, mut positions) = disk.into_parts();
    positions[1] = positions[0];
    let moved = Embedded::new(complex, positions).unwrap();
    let e = EdgeLengths::from_embedding(&moved).unwrap_err();
    match e {
        ComplexError::InvalidLength { edge, length } => {
            assert_eq!(length, 0.0);
            let edges = stokes::complex::CellComplex::cell_vertices(&moved, 1, edge);
            assert!(edges.contains(&0) && edges.contains(&1), "{edges:?}");
        }
        other => panic!("{other:?}"),
    }
}
