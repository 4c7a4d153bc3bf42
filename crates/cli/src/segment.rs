//! `stokes segment`: regions of an image separated by the Ambrosio–Tortorelli discontinuity
//! field, and a scale space over decreasing λ.

use crate::denoise::{AtArgs, check_output, run_at, summary};
use clap::Args;
use serde_json::json;
use std::path::PathBuf;
use stokes_complex::raster::write_image;
use stokes_phasefield::segment::{self, SegmentOptions};

/// Arguments of `stokes segment`.
#[derive(Args, Debug)]
pub struct SegmentArgs {
    #[command(flatten)]
    pub at: AtArgs,
    /// Where to write the label image (one distinct colour per region; .png or .ppm).
    #[arg(long, value_name = "FILE", default_value = "segments.png")]
    pub out: PathBuf,
    /// Also write the restored image u.
    #[arg(long, value_name = "FILE")]
    pub denoised: Option<PathBuf>,
    /// Also write the discontinuity map v (per pixel; black on edges).
    #[arg(long, value_name = "FILE")]
    pub edges: Option<PathBuf>,
    /// Edges with v below this separate regions.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub threshold: f64,
    /// Regions with fewer pixels are merged into the neighbour they share the longest
    /// boundary with.
    #[arg(long, default_value_t = segment::DEFAULT_MIN_SIZE)]
    pub min_size: usize,
    /// With several --lambda values: write PREFIX-NN-u.png and PREFIX-NN-labels.png for the
    /// NN-th λ (a scale space).
    #[arg(long, value_name = "PREFIX")]
    pub scale_space: Option<PathBuf>,
    /// Print one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(a: &SegmentArgs) -> crate::CliResult<()> {
    let options = a.at.options()?;
    if !a.threshold.is_finite() {
        return Err(format!("--threshold must be a number, got {}", a.threshold).into());
    }
    let problem = a.at.load(a.json)?;
    let (w, h, c) = (
        problem.image.width(),
        problem.image.height(),
        problem.image.channels(),
    );
    check_output(&a.out, 3)?;
    if let Some(p) = &a.denoised {
        check_output(p, c)?;
    }
    if let Some(p) = &a.edges {
        check_output(p, 1)?;
    }
    let numbered = |k: usize, tag: &str| {
        a.scale_space.as_ref().map(|prefix| {
            let name = prefix
                .file_name()
                .and_then(|s| s.to_str())
                .unwrap_or("scale");
            prefix.with_file_name(format!("{name}-{k:02}-{tag}.png"))
        })
    };
    if let Some(p) = numbered(0, "u") {
        check_output(&p, c)?;
    }
    let seg_options = SegmentOptions {
        threshold: a.threshold,
        min_size: a.min_size,
    };

    let r = run_at(&problem, &options, a.json)?;
    let seg = segment::segment_image(w, h, options.variant, &r.v, &seg_options)?;
    let mut scale = Vec::new();
    if a.scale_space.is_some() {
        for s in &r.snapshots {
            let sg = segment::segment_image(w, h, options.variant, &s.v, &seg_options)?;
            scale.push((s, sg));
        }
    }

    // all computed: write everything
    let mut written = Vec::new();
    write_image(&a.out, &segment::label_image(&seg.labels, w, h)?, 8)?;
    written.push(a.out.display().to_string());
    if let Some(p) = &a.denoised {
        write_image(p, &r.u, 8)?;
        written.push(p.display().to_string());
    }
    if let Some(p) = &a.edges {
        write_image(p, &r.edge_image(), 8)?;
        written.push(p.display().to_string());
    }
    let mut series = Vec::new();
    for (k, (s, sg)) in scale.iter().enumerate() {
        let (pu, pl) = (
            numbered(k, "u").expect("a prefix"),
            numbered(k, "labels").expect("a prefix"),
        );
        write_image(&pu, &s.u, 8)?;
        write_image(&pl, &segment::label_image(&sg.labels, w, h)?, 8)?;
        written.push(pu.display().to_string());
        written.push(pl.display().to_string());
        series.push(json!({"lambda": s.lambda, "regions": sg.regions}));
    }

    let mut out = summary(&problem, &options, &r);
    let o = out.as_object_mut().expect("an object");
    o.insert("regions".into(), json!(seg.regions));
    o.insert("sizes".into(), json!(seg.sizes));
    o.insert("threshold".into(), json!(a.threshold));
    o.insert("min_size".into(), json!(a.min_size));
    o.insert("scale_space".into(), json!(series));
    o.insert("out".into(), json!(a.out.display().to_string()));
    o.insert("written".into(), json!(written));
    if a.json {
        println!("{out}");
        return Ok(());
    }
    println!(
        "input: {} ({w}×{h}, {c} channel{})",
        problem.name,
        if c == 1 { "" } else { "s" }
    );
    println!(
        "AT {}: alpha {}, lambda {:?}, eps {:?}; {} alternations in {:.2} s",
        options.variant,
        options.alpha,
        options.schedule.lambdas,
        options.schedule.epsilons,
        r.report.iterations,
        r.report.seconds
    );
    println!("regions: {}", seg.regions);
    for s in &series {
        println!("  lambda {}: {} regions", s["lambda"], s["regions"]);
    }
    for p in &written {
        eprintln!("wrote {p}");
    }
    Ok(())
}
