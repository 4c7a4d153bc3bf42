//! `crossfield --singularities` / `--cones` (`VERTEX:INDEX` lists):
//! `io::numbers::vertex_integers` never panics; on `Ok`, printing the pairs and parsing them
//! again gives the same list.
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::numbers::vertex_integers;
use stokes_fuzz::text;

fuzz_target!(|data: &[u8]| {
    let Some(s) = text(data) else { return };
    let Ok(v) = vertex_integers(s, "singularities") else {
        return;
    };
    let printed: Vec<String> = v.iter().map(|(i, k)| format!("{i}:{k}")).collect();
    let back =
        vertex_integers(&printed.join(","), "singularities").expect("printed pairs must parse");
    assert_eq!(back, v);
});
