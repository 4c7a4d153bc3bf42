//! Ambrosio–Tortorelli inpainting of the crack-tip problem (Foare, Lachaud, Talbot 2017): the disk
//! around the tip of a crack is unknown; AT fills it, continuing the smooth part and the crack.
//! Prints the error inside the hole; writes `at_inpaint_u.png` and `at_inpaint_v.png` into
//! the directory given as the first argument (default: the temporary directory).
//!
//! Run: `cargo run --release --example at_inpaint [OUT_DIR]`

use stokes::complex::raster::write_image;
use stokes::phasefield::{images, synthetic};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let n = 64;
    let (g, mask) = synthetic::crack_tip(n);
    let r = images::restore(&g, Some(&mask), &images::RestoreOptions::default(), |_| {})?;
    let (mut sum, mut count) = (0.0, 0usize);
    for i in 0..n * n {
        if mask.data()[i] < 0.5 {
            sum += (r.u.data()[i] - g.data()[i]).abs();
            count += 1;
        }
    }
    println!(
        "{count} unknown pixels, mean |u − g| there: {:.4}",
        sum / count.max(1) as f64
    );
    let (pu, pv) = (dir.join("at_inpaint_u.png"), dir.join("at_inpaint_v.png"));
    write_image(&pu, &images::quantize(&r.u, 8)?, 8)?;
    write_image(&pv, &r.edge_image(), 8)?;
    println!("wrote {} and {}", pu.display(), pv.display());
    Ok(())
}
