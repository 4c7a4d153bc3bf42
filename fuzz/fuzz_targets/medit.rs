//! MEDIT `.mesh`: `io::medit::read` never panics; on `Ok` the mesh validates, and writing it
//! as MEDIT and reading it back gives the same positions (bit for bit), tetrahedra, faces (as
//! a multiset: MEDIT groups triangles before quadrilaterals) and references. The writer may
//! refuse only a reference that is not an integer (documented in `io::medit::write`).
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::{IoError, MeshData, medit};
use stokes_fuzz::{check_mesh, faces, round_trip, same_positions};

fn integer_refs(m: &MeshData) -> bool {
    [&m.vertex_attributes, &m.face_attributes, &m.tet_attributes]
        .iter()
        .flat_map(|a| a.iter().filter(|a| a.name == "ref"))
        .flat_map(|a| &a.values)
        .all(|&v| v.is_finite() && v.fract() == 0.0 && v.abs() < 9.0e18)
}

fuzz_target!(|data: &[u8]| {
    let Ok(m) = medit::read(data) else { return };
    check_mesh(&m);
    let back = match round_trip(&m, medit::read, medit::write) {
        Ok(b) => b,
        Err(IoError::Unsupported { .. }) if !integer_refs(&m) => return,
        Err(e) => panic!("a valid mesh must write as MEDIT: {e}"),
    };
    assert!(same_positions(&back, &m));
    assert_eq!(back.tets, m.tets);
    let mut f0 = faces(&m);
    let mut f1 = faces(&back);
    f0.sort();
    f1.sort();
    assert_eq!(f0, f1);
    assert_eq!(back.vertex_attribute("ref"), m.vertex_attribute("ref"));
    assert_eq!(back.tet_attribute("ref"), m.tet_attribute("ref"));
});
