//! OBJ: `io::obj::read` never panics; on `Ok` the mesh validates, and writing it as OBJ and
//! reading it back gives the same positions (bit for bit), faces and vertex colours.
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::obj;
use stokes_fuzz::{check_mesh, faces, round_trip, same_positions};

fuzz_target!(|data: &[u8]| {
    let Ok(m) = obj::read(data) else { return };
    check_mesh(&m);
    let back = round_trip(&m, obj::read, obj::write).expect("a valid mesh must write as OBJ");
    assert!(same_positions(&back, &m));
    assert_eq!(faces(&back), faces(&m));
    assert_eq!(back.vertex_colors, m.vertex_colors);
});
