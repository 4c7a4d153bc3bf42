//! Face masks (`mesh-inpaint --mask`): `io::numbers::read_face_ids` never panics; on `Ok` the
//! ids are distinct, below the face count and not empty; printing them one per line and
//! reading them back gives the same list. The first two bytes of the input are the face
//! count (little-endian), the rest is the file.
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::numbers::read_face_ids;

fuzz_target!(|data: &[u8]| {
    let (n, file) = match data {
        [a, b, rest @ ..] => (u16::from_le_bytes([*a, *b]) as usize, rest),
        _ => return,
    };
    let Ok(ids) = read_face_ids(file, n) else {
        return;
    };
    assert!(!ids.is_empty());
    assert!(ids.iter().all(|&f| f < n));
    let mut sorted = ids.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), ids.len(), "a repeated id");
    let text: String = ids.iter().map(|f| format!("{f}\n")).collect();
    assert_eq!(
        read_face_ids(text.as_bytes(), n).expect("printed ids must read"),
        ids
    );
});
