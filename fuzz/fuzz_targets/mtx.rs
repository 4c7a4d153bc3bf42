//! Matrix Market: `io::mtx::read_coordinate` never panics; on `Ok` every entry is inside the
//! matrix, and writing the entries as `coordinate real general` and reading them back gives
//! the same size and entries (values bit for bit, NaN payloads aside).
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::mtx::{self, Symmetry};
use stokes_fuzz::same_f64;

fuzz_target!(|data: &[u8]| {
    let Ok((nr, nc, entries)) = mtx::read_coordinate(data) else {
        return;
    };
    assert!(
        entries.iter().all(|&(i, j, _)| i < nr && j < nc),
        "an entry outside the matrix"
    );
    let mut out = Vec::new();
    mtx::write_coordinate(&mut out, nr, nc, entries.iter().copied(), Symmetry::General)
        .expect("entries inside the matrix must write");
    let (nr2, nc2, back) = mtx::read_coordinate(&out).expect("the written file must read");
    assert_eq!((nr2, nc2), (nr, nc));
    assert_eq!(back.len(), entries.len());
    for (a, b) in entries.iter().zip(&back) {
        assert_eq!((a.0, a.1), (b.0, b.1));
        assert!(same_f64(a.2, b.2), "{} became {}", a.2, b.2);
    }
});
