//! `stokes denoise --volume IN --out OUT [--reference CLEAN] [--mask M] [--edges V] [--json]`
//! and `stokes segment --volume IN --out labels.vol`: AT^{3,0} on grey voxel volumes.
//!
//! IN, OUT, CLEAN, M and V are DGtal `.vol` files (8-bit) or directories of PNG/PGM slices
//! (read in lexicographic file-name order). An output path that does not end in `.vol` is a
//! directory, created if missing, that receives only 8-bit grey PNGs, one per slice of the
//! input, of the same size and along the same axis (z), named `slice_000.png`,
//! `slice_001.png`, … (zero-padded, so lexicographic order is slice order). Everything is
//! computed and checked before the first file is written.

use crate::at_complexes::{print_stages, require_out, round4, stages_json};
use serde_json::json;
use std::path::{Path, PathBuf};
use stokes_complex::Image;
use stokes_complex::io::vol::{self, GrayVolume};
use stokes_phasefield::segment::SegmentOptions;
use stokes_phasefield::volumes;

/// Reads a `.vol` file or a slice directory.
pub(crate) fn read_volume(path: &Path) -> crate::CliResult<GrayVolume> {
    Ok(if path.is_dir() {
        stokes_complex::raster::read_png_slices(path)?
    } else {
        vol::read_volume(path)?
    })
}

/// The image options with the volume default λ where `--lambda` is not given.
fn volume_options(
    at: &crate::denoise::AtArgs,
) -> crate::CliResult<stokes_phasefield::images::RestoreOptions> {
    let mut options = at.options()?;
    if !crate::at_complexes::given("lambda") {
        options.schedule.lambdas = vec![volumes::VOLUME_LAMBDA];
    }
    Ok(options)
}

fn is_vol(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("vol"))
}

/// Quantises values in [0, 1] to 8 bits.
fn to_bytes(values: &[f64]) -> Vec<u8> {
    values
        .iter()
        .map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
        .collect()
}

fn to_unit(v: &GrayVolume) -> Vec<f64> {
    v.data.iter().map(|&b| f64::from(b) / 255.0).collect()
}

/// The slice images of a volume (8-bit grey, one per z).
fn slices(v: &GrayVolume) -> crate::CliResult<Vec<Image>> {
    let [nx, ny, nz] = v.size;
    (0..nz)
        .map(|z| {
            let data = v.data[z * nx * ny..(z + 1) * nx * ny]
                .iter()
                .map(|&b| f64::from(b) / 255.0)
                .collect();
            Ok(Image::new(nx, ny, 1, data)?)
        })
        .collect()
}

/// Writes a volume as `.vol` or as a directory of slices (module documentation); returns
/// the files written.
pub(crate) fn write_volume(path: &Path, v: &GrayVolume) -> crate::CliResult<Vec<PathBuf>> {
    if is_vol(path) {
        vol::write_volume(path, v)?;
        return Ok(vec![path.to_path_buf()]);
    }
    let images = slices(v)?;
    std::fs::create_dir_all(path).map_err(|source| stokes_complex::io::IoError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let digits = images.len().saturating_sub(1).to_string().len().max(3);
    let mut out = Vec::new();
    for (z, img) in images.iter().enumerate() {
        let f = path.join(format!("slice_{z:0digits$}.png"));
        stokes_complex::raster::write_image(&f, img, 8)?;
        out.push(f);
    }
    Ok(out)
}

fn same_size(what: &str, path: &Path, v: &GrayVolume, input: &GrayVolume) -> crate::CliResult<()> {
    if v.size != input.size {
        let [a, b, c] = v.size;
        let [x, y, z] = input.size;
        return Err(format!(
            "the {what} {} is {a}×{b}×{c} voxels but the volume is {x}×{y}×{z}",
            path.display()
        )
        .into());
    }
    Ok(())
}

/// Runs `stokes denoise --volume`.
pub(crate) fn run(a: &crate::denoise::DenoiseArgs, input: &Path) -> crate::CliResult<()> {
    require_out()?;
    let options = volume_options(&a.at)?;
    let vol_in = read_volume(input)?;
    let reference = match &a.reference {
        Some(p) => {
            let r = read_volume(p)?;
            same_size("reference", p, &r, &vol_in)?;
            Some(r)
        }
        None => None,
    };
    let known = match &a.at.mask {
        Some(p) => {
            let m = read_volume(p)?;
            same_size("mask", p, &m, &vol_in)?;
            Some(m.data.iter().map(|&b| b > 0).collect::<Vec<bool>>())
        }
        None => None,
    };
    let g = to_unit(&vol_in);
    let r = volumes::restore_volume(vol_in.size, &g, known.as_deref(), &options, |_| {})?;
    let u = GrayVolume::new(vol_in.size, to_bytes(&r.u), vol_in.spacing)?;
    let edges = GrayVolume::new(vol_in.size, to_bytes(&r.voxel_v), vol_in.spacing)?;
    let (psnr_in, psnr_out) = match &reference {
        Some(rf) => {
            let c = to_unit(rf);
            (
                Some(volumes::psnr(&g, &c)?),
                Some(volumes::psnr(&to_unit(&u), &c)?),
            )
        }
        None => (None, None),
    };
    // all computed: write
    let mut written = write_volume(&a.out, &u)?;
    if let Some(p) = &a.edges {
        written.extend(write_volume(p, &edges)?);
    }
    let rep = &r.report;
    let [nx, ny, nz] = vol_in.size;
    if a.json {
        println!(
            "{}",
            json!({
                "input": input.display().to_string(),
                "size": [nx, ny, nz],
                "variant": "u3v0",
                "alpha": options.alpha,
                "lambda": options.schedule.lambdas,
                "eps": options.schedule.epsilons,
                "max_iter": options.schedule.max_iter,
                "tol": options.schedule.tol,
                "unknown_voxels": known.as_ref().map(|k| k.iter().filter(|&&b| !b).count()),
                "psnr_input": psnr_in.map(round4),
                "psnr_output": psnr_out.map(round4),
                "iterations": rep.iterations,
                "stages": stages_json(&rep.stages),
                "energy": rep.final_energy().map(|e| e.total()),
                "seconds": (rep.seconds * 1e3).round() / 1e3,
                "out": a.out.display().to_string(),
                "edges": a.edges.as_ref().map(|p| p.display().to_string()),
                "written": written.len(),
            })
        );
        return Ok(());
    }
    println!("input: {} ({nx}×{ny}×{nz} voxels)", input.display());
    println!(
        "AT u3v0: alpha {}, lambda {:?}, eps {:?}",
        options.alpha, options.schedule.lambdas, options.schedule.epsilons
    );
    println!("alternations: {} in {:.2} s", rep.iterations, rep.seconds);
    print_stages(&rep.stages, options.schedule.tol);
    if let (Some(pi), Some(po)) = (psnr_in, psnr_out) {
        println!("PSNR: input {pi:.2} dB, output {po:.2} dB");
    }
    crate::note!("wrote {} file(s) to {}", written.len(), a.out.display());
    Ok(())
}

/// Runs `stokes segment --volume IN --out labels.vol`: the labels 1, 2, … of the regions
/// (0 is never used; more than 255 regions is refused), written as an 8-bit volume.
pub(crate) fn run_segment(a: &crate::segment::SegmentArgs, input: &Path) -> crate::CliResult<()> {
    let out = a
        .out
        .clone()
        .ok_or_else(|| crate::exit::Usage("--out is required with --volume".into()))?;
    let options = volume_options(&a.at)?;
    if !a.threshold.is_finite() {
        return Err(format!("--threshold must be a number, got {}", a.threshold).into());
    }
    let vol_in = read_volume(input)?;
    let g = to_unit(&vol_in);
    let r = volumes::restore_volume(vol_in.size, &g, None, &options, |_| {})?;
    let seg = volumes::segment_volume(
        vol_in.size,
        &r.v,
        &SegmentOptions {
            threshold: a.threshold,
            min_size: a.min_size,
        },
    )?;
    if seg.regions > 255 {
        return Err(format!(
            "{} regions do not fit an 8-bit label volume (raise --min-size or lower --threshold)",
            seg.regions
        )
        .into());
    }
    let labels: Vec<u8> = seg.labels.iter().map(|&l| (l + 1) as u8).collect();
    let lv = GrayVolume::new(vol_in.size, labels, vol_in.spacing)?;
    let written = write_volume(&out, &lv)?;
    if a.json {
        println!(
            "{}",
            json!({
                "input": input.display().to_string(),
                "regions": seg.regions,
                "sizes": seg.sizes,
                "iterations": r.report.iterations,
                "stages": stages_json(&r.report.stages),
                "seconds": (r.report.seconds * 1e3).round() / 1e3,
                "out": out.display().to_string(),
                "written": written.len(),
            })
        );
        return Ok(());
    }
    print_stages(&r.report.stages, options.schedule.tol);
    println!("regions: {}", seg.regions);
    crate::note!("wrote {}", out.display());
    Ok(())
}
