//! `ricci --cones` / `--angles` (`VERTEX:VALUE` lists): `io::numbers::vertex_reals` never
//! panics; on `Ok` every scaled value is finite, and printing the pairs and parsing them with
//! scale 1 gives the same vertices and bits. The first byte picks the scale (π/2 for
//! `--cones`, 1 for `--angles`), the rest is the option's value.
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::numbers::vertex_reals;
use stokes_fuzz::text;

fuzz_target!(|data: &[u8]| {
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let Some(s) = text(rest) else { return };
    let (scale, option) = if first & 1 == 0 {
        (std::f64::consts::FRAC_PI_2, "cones")
    } else {
        (1.0, "angles")
    };
    let Ok(v) = vertex_reals(s, option, scale) else {
        return;
    };
    assert!(v.iter().all(|(_, x)| x.is_finite()));
    let printed: Vec<String> = v.iter().map(|(i, x)| format!("{i}:{x:?}")).collect();
    let back = vertex_reals(&printed.join(","), option, 1.0).expect("printed pairs must parse");
    assert_eq!(back.len(), v.len());
    for (a, b) in v.iter().zip(&back) {
        assert_eq!(a.0, b.0);
        assert_eq!(a.1.to_bits(), b.1.to_bits());
    }
});
