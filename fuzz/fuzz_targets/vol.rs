//! DGtal `.vol`: `io::vol::read` never panics; on `Ok` the volume passes `GrayVolume::check`
//! (one byte per voxel, positive finite spacing), and writing it and reading it back gives
//! the same volume.
#![no_main]
use libfuzzer_sys::fuzz_target;
use stokes_complex::io::vol;

fuzz_target!(|data: &[u8]| {
    let Ok(v) = vol::read(data) else { return };
    v.check().expect("a read volume must pass check");
    assert_eq!(v.data.len(), v.size.iter().product::<usize>());
    let mut out = Vec::new();
    vol::write(&mut out, &v).expect("a valid volume must write");
    let back = vol::read(&out).expect("the written volume must read");
    assert_eq!(back, v);
});
