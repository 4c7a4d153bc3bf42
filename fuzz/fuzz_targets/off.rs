//! OFF: `io::off::read` never panics; on `Ok` the mesh validates, and writing it as OFF and
//! reading it back gives the same positions (bit for bit), faces, vertex and face colours.
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::off;
use stokes_fuzz::{check_mesh, faces, round_trip, same_positions};

fuzz_target!(|data: &[u8]| {
    let Ok(m) = off::read(data) else { return };
    check_mesh(&m);
    let back = round_trip(&m, off::read, off::write).expect("a valid mesh must write as OFF");
    assert!(same_positions(&back, &m));
    assert_eq!(faces(&back), faces(&m));
    assert_eq!(back.vertex_colors, m.vertex_colors);
    assert_eq!(back.face_colors, m.face_colors);
});
