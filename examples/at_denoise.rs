//! Ambrosio–Tortorelli denoising of a synthetic colour image: a piecewise smooth u and a
//! discontinuity map v (low on the edges). Writes `at_denoise_u.png` and `at_denoise_v.png`
//! into the directory given as the first argument (default: the system's temporary
//! directory) and prints the PSNR before and after.
//!
//! Run: `cargo run --release --example at_denoise [OUT_DIR]`

use stokes::complex::raster::write_image;
use stokes::phasefield::{images, synthetic};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let clean = synthetic::shapes(96, 96, 3);
    let noisy = images::quantize(&synthetic::gaussian_noise(&clean, 0.1, 7), 8)?;
    let r = images::restore(&noisy, None, &images::RestoreOptions::default(), |_| {})?;
    let u = images::quantize(&r.u, 8)?;
    println!("PSNR noisy    {:6.2} dB", images::psnr(&noisy, &clean)?);
    println!("PSNR restored {:6.2} dB", images::psnr(&u, &clean)?);
    let (pu, pv) = (dir.join("at_denoise_u.png"), dir.join("at_denoise_v.png"));
    write_image(&pu, &u, 8)?;
    write_image(&pv, &r.edge_image(), 8)?;
    println!("wrote {} and {}", pu.display(), pv.display());
    Ok(())
}
