//! Value files (`operator --form` and `--weights`, `harmonic --hodge`):
//! `io::numbers::read_values` never panics; on `Ok` every value is finite, and printing the
//! values in shortest round-trip form and reading them back gives the same bits.
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::numbers::read_values;

fuzz_target!(|data: &[u8]| {
    let Ok(v) = read_values(data) else { return };
    assert!(v.iter().all(|x| x.is_finite()));
    let text: String = v.iter().map(|x| format!("{x:?}\n")).collect();
    let back = read_values(text.as_bytes()).expect("printed values must read");
    assert_eq!(
        back.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
});
