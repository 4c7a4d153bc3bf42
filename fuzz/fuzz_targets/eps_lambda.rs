//! `--eps` and `--lambda` of `denoise` and `segment` (comma-separated numbers, parsed item by
//! item as clap does, then checked): `io::numbers::parse_reals` and `check_positive` never
//! panic; on `Ok` every value is finite and positive and, for `--lambda`, the list decreases
//! strictly; printing the list and parsing it again gives the same bits. The first byte picks
//! the option (`--eps`: any order; `--lambda`: decreasing), the rest is its value.
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::numbers::{check_positive, parse_reals};
use stokes_fuzz::text;

fuzz_target!(|data: &[u8]| {
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let Some(s) = text(rest) else { return };
    let (option, decreasing) = if first & 1 == 0 {
        ("eps", false)
    } else {
        ("lambda", true)
    };
    let Ok(v) = parse_reals(s) else { return };
    if check_positive(option, &v, decreasing).is_err() {
        return;
    }
    assert!(!v.is_empty());
    assert!(v.iter().all(|x| x.is_finite() && *x > 0.0));
    if decreasing {
        assert!(v.windows(2).all(|w| w[1] < w[0]));
    }
    let printed: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    let back = parse_reals(&printed.join(",")).expect("printed values must parse");
    assert_eq!(
        back.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
});
