//! PLY (ascii seeds): `io::ply::read` never panics; on `Ok` the mesh validates, and writing it
//! as PLY ascii and reading it back gives the same mesh: positions (bit for bit), faces,
//! colours and attributes (NaN payloads aside). The writer may refuse only attribute names
//! it cannot write back with the same meaning (documented in `io::ply::write`).
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::{IoError, PlyFormat, ply};
use stokes_fuzz::{
    check_mesh, faces, ply_unwritable_names, round_trip, same_attributes, same_positions,
};

fuzz_target!(|data: &[u8]| {
    let Ok(m) = ply::read(data) else { return };
    check_mesh(&m);
    assert!(m.tets.is_empty());
    let write = |w: &mut dyn std::io::Write, m: &stokes_complex::io::MeshData| {
        ply::write(w, m, PlyFormat::Ascii)
    };
    let back = match round_trip(&m, ply::read, write) {
        Ok(b) => b,
        Err(IoError::Unsupported { .. }) if ply_unwritable_names(&m) => return,
        Err(e) => panic!("a valid mesh must write as PLY: {e}"),
    };
    assert!(same_positions(&back, &m));
    assert_eq!(faces(&back), faces(&m));
    assert_eq!(back.vertex_colors, m.vertex_colors);
    assert_eq!(back.face_colors, m.face_colors);
    assert!(same_attributes(
        &back.vertex_attributes,
        &m.vertex_attributes
    ));
    assert!(same_attributes(&back.face_attributes, &m.face_attributes));
});
