//! The properties the fuzz targets assert, shared by the targets of `fuzz_targets/`.
//!
//! Every target feeds the fuzzer's bytes to one reader or parser of `stokes-complex` and
//! checks: no panic (libFuzzer reports one as a crash); on `Ok`, the result is valid (the
//! reader's own validation passes again, indices are in range, values finite); where a writer
//! exists, writing the result and reading it back gives the same data, and writing that
//! again gives the same bytes.

use stokes_complex::io::{Attribute, IoError, MeshData};

/// Bit-equality of two `f64`, any NaN equal to any NaN (a NaN payload need not survive a
/// text format).
pub fn same_f64(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Bit-equality of two slices of `f64` as [`same_f64`].
pub fn same_values(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(&x, &y)| same_f64(x, y))
}

/// Bit-equality of positions.
pub fn same_positions(a: &MeshData, b: &MeshData) -> bool {
    a.positions.len() == b.positions.len()
        && a.positions
            .iter()
            .zip(&b.positions)
            .all(|(p, q)| (0..3).all(|k| p[k].to_bits() == q[k].to_bits()))
}

/// Equality of attribute lists as [`same_values`].
pub fn same_attributes(a: &[Attribute], b: &[Attribute]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.name == y.name && same_values(&x.values, &y.values))
}

/// The faces as vertex lists.
pub fn faces(m: &MeshData) -> Vec<Vec<u32>> {
    m.faces.iter().map(<[u32]>::to_vec).collect()
}

/// What a reader's `Ok` must satisfy: [`MeshData::validate`] passes, and (checked again here,
/// independently) at least one vertex, finite coordinates, faces of at least 3 vertices and
/// every face and tetrahedron index in range.
pub fn check_mesh(m: &MeshData) {
    if let Err(e) = m.validate() {
        panic!("a reader returned a mesh that fails validation: {e}");
    }
    let n = m.positions.len();
    assert!(n > 0, "a mesh without vertices");
    assert!(
        m.positions.iter().flatten().all(|x| x.is_finite()),
        "a non-finite coordinate"
    );
    for f in m.faces.iter() {
        assert!(f.len() >= 3, "a face of {} vertices", f.len());
        assert!(
            f.iter().all(|&v| (v as usize) < n),
            "a face index out of range"
        );
    }
    for t in &m.tets {
        assert!(
            t.iter().all(|&v| (v as usize) < n),
            "a tet index out of range"
        );
    }
}

/// Writes `m` with `write` into a buffer; `Err` only as the writer returns it.
pub fn written(
    m: &MeshData,
    write: impl Fn(&mut dyn std::io::Write, &MeshData) -> Result<(), IoError>,
) -> Result<Vec<u8>, IoError> {
    let mut out = Vec::new();
    write(&mut out, m)?;
    Ok(out)
}

/// Reads what `write` made of `m` back with `read`, asserts that writing the result again
/// gives the same bytes, and returns it (or the writer's error for the caller to judge).
pub fn round_trip(
    m: &MeshData,
    read: impl Fn(&[u8]) -> Result<MeshData, IoError>,
    write: impl Fn(&mut dyn std::io::Write, &MeshData) -> Result<(), IoError>,
) -> Result<MeshData, IoError> {
    let bytes = written(m, &write)?;
    let back = match read(&bytes) {
        Ok(b) => b,
        Err(e) => panic!(
            "the writer's output does not read back: {e}\n{}",
            String::from_utf8_lossy(&bytes)
        ),
    };
    check_mesh(&back);
    let again = written(&back, &write).expect("the re-read mesh must write");
    assert!(again == bytes, "writing the re-read mesh gives other bytes");
    Ok(back)
}

/// Whether a PLY writer refusal is the documented one: an attribute name that PLY cannot
/// write back under the same meaning (empty, not printable ASCII, repeated, or reserved for
/// positions, colours or indices).
pub fn ply_unwritable_names(m: &MeshData) -> bool {
    let bad = |attrs: &[Attribute], reserved: &[&str]| {
        attrs.iter().enumerate().any(|(i, a)| {
            a.name.is_empty()
                || a.name.bytes().any(|b| !b.is_ascii_graphic())
                || reserved.contains(&a.name.as_str())
                || is_color_channel(&a.name)
                || attrs[..i].iter().any(|b| b.name == a.name)
        })
    };
    bad(&m.vertex_attributes, &["x", "y", "z"])
        || bad(&m.face_attributes, &["vertex_indices", "vertex_index"])
}

fn is_color_channel(name: &str) -> bool {
    let n = name.strip_prefix("diffuse_").unwrap_or(name);
    matches!(n, "red" | "green" | "blue")
}

/// A `&str` of the input if it is UTF-8 (option values reach the parsers as `String`s).
pub fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}
