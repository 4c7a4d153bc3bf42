//! PNG images: `raster::decode_image` never panics and stays within
//! `MAX_IMAGE_SAMPLES`; on `Ok` the image has 1 or 3 channels, `width·height·channels`
//! values, all in [0, 1]; encoding it with 16 bits per sample and decoding that gives the
//! same values exactly.
#![no_main]
use image::ImageFormat;
use libfuzzer_sys::fuzz_target;
use stokes_complex::raster::{MAX_IMAGE_SAMPLES, decode_image, encode_image};

fuzz_target!(|data: &[u8]| {
    let Ok(img) = decode_image(data, ImageFormat::Png) else {
        return;
    };
    let n = img.width() * img.height() * img.channels();
    assert!(img.channels() == 1 || img.channels() == 3);
    assert_eq!(img.data().len(), n);
    assert!(n > 0 && n <= MAX_IMAGE_SAMPLES);
    assert!(img.data().iter().all(|v| (0.0..=1.0).contains(v)));
    let bytes = encode_image(&img, ImageFormat::Png, 16).expect("a decoded image must encode");
    let back = decode_image(&bytes, ImageFormat::Png).expect("the encoded image must decode");
    assert_eq!(back, img);
});
