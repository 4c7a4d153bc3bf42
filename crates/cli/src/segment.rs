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
    /// Segment a grey voxel volume (.vol or a directory of PNG/PGM slices) instead of an
    /// image: AT^{3,0} (the image parameters, in voxels), then the voxels joined across
    /// faces of high v; --out is then an 8-bit label volume (labels 1, 2, …; .vol or a slice
    /// directory).
    #[arg(long, value_name = "IN", conflicts_with_all = ["image", "builtin", "mesh", "mask"])]
    pub volume: Option<PathBuf>,
    /// Segment a triangle mesh instead of an image (.obj, .ply, .off, .mesh): its faces,
    /// joined across edges of high v after AT denoising of the normals
    /// (`stokes mesh-denoise`'s loop and defaults; --alpha, --lambda, --eps are the
    /// image's, see --mesh-alpha, --mesh-lambda). --out is then a PLY coloured by region.
    /// `-` reads standard input.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["image", "builtin", "mask"])]
    pub mesh: Option<PathBuf>,
    /// The format of --mesh; without it, the extension, or for `-` the content.
    #[arg(long, value_enum, value_name = "FORMAT", requires = "mesh")]
    pub format: Option<crate::stdio::MeshFormatArg>,
    /// With --mesh: the fidelity weight α of the normals.
    #[arg(
        long,
        default_value_t = 0.02,
        value_name = "A",
        allow_negative_numbers = true
    )]
    pub mesh_alpha: f64,
    /// With --mesh: the discontinuity cost λ, in mean edge lengths.
    #[arg(
        long,
        default_value_t = 0.05,
        value_name = "L",
        allow_negative_numbers = true
    )]
    pub mesh_lambda: f64,
    /// With --mesh: the dual structure (Hodge stars) of the AT steps, as in `mesh-denoise`.
    #[arg(long = "dual", value_enum, default_value_t = crate::mesh_denoise::DualArg::Barycentric, requires = "mesh")]
    pub mesh_dual: crate::mesh_denoise::DualArg,
    /// With --mesh: regions with fewer faces than this fraction of all faces (and than 16)
    /// are merged into the neighbour they share most edges with.
    #[arg(
        long,
        default_value_t = 0.01,
        value_name = "F",
        allow_negative_numbers = true
    )]
    pub min_fraction: f64,
    /// Where to write the label image (one distinct colour per region; .png or .ppm), or
    /// with --mesh the labelled mesh (.ply: face colours and a face property `label`).
    /// Default segments.png, or segments.ply with --mesh. With --mesh, `-` writes the PLY to
    /// standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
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
    /// Images: join pixels by v as a merge probability (the co-association over N seeded
    /// random samples that open each edge with probability v⁴, joined at ≥ ½; docs/
    /// phasefield.md) instead of the --threshold rule. N = 64 when given without a value.
    #[arg(long, value_name = "N", num_args = 0..=1, default_missing_value = "64")]
    pub merge: Option<usize>,
    /// With several --lambda values: write PREFIX-NN-u.png and PREFIX-NN-labels.png for the
    /// NN-th λ (a scale space).
    #[arg(long, value_name = "PREFIX")]
    pub scale_space: Option<PathBuf>,
    /// Also draw the result as a PNG: the label image beside the input for images; with
    /// --mesh the surface with its faces coloured by region.
    #[arg(long, value_name = "FILE.png")]
    pub png: Option<PathBuf>,
    /// Print one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// Runs `segment --mesh`.
fn run_mesh(a: &SegmentArgs, path: &std::path::Path) -> crate::CliResult<()> {
    use crate::mesh_denoise::{bytes, check_ext, load_mesh, observer, progress};
    use stokes_complex::io::{self, Attribute, MeshData};
    use stokes_phasefield::mesh::{self, MeshOptions, MeshSegmentOptions};
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("segments.ply"));
    let mesh_out = crate::stdio::MeshOut::ply("--out", &out, a.json)?;
    if let Some(p) = &a.edges {
        check_ext(p, "ply")?;
    }
    if !a.threshold.is_finite() {
        return Err(format!("--threshold must be a number, got {}", a.threshold).into());
    }
    let input = load_mesh(Some(path), a.format, "")?;
    let options = MeshOptions {
        alpha: a.mesh_alpha,
        lambda: a.mesh_lambda,
        dual: a.mesh_dual.mesh_dual(),
        ..MeshOptions::default()
    };
    let seg = MeshSegmentOptions {
        threshold: a.threshold,
        min_fraction: a.min_fraction,
    };
    let pb = progress(options.outer_iterations, a.json);
    let r = mesh::segment_mesh(&input.surface, &options, &seg, observer(&pb));
    pb.finish_and_clear();
    let (r, s) = r?;
    let mut m = MeshData::new(r.positions.clone(), input.data.faces.clone());
    m.face_colors = Some(
        s.labels
            .iter()
            .map(|&l| bytes(segment::label_colour(l)))
            .collect(),
    );
    m.face_attributes = vec![Attribute::new(
        "label",
        s.labels.iter().map(|&l| l as f64).collect(),
    )];
    let mut written = Vec::new();
    mesh_out.write(&m)?;
    written.push(mesh_out.name());
    if let Some(p) = &a.edges {
        io::write_mesh(p, &crate::mesh_denoise::v_mesh(&input.data, &r))?;
        written.push(p.display().to_string());
    }
    if let Some(p) = &a.png {
        let colors: Vec<[f64; 3]> = s.labels.iter().map(|&l| segment::label_colour(l)).collect();
        let picture = MeshData::new(r.positions.clone(), input.data.faces.clone());
        let img = stokes_viz::render(&picture, Some(&colors), &stokes_viz::Style::default())?;
        stokes_complex::raster::write_image(p, &img, 8)?;
        written.push(p.display().to_string());
    }
    if a.json {
        let mut o = json!({
            "input": input.name,
            "vertices": input.data.positions.len(),
            "faces": input.data.faces.len(),
            "regions": s.regions,
            "sizes": s.sizes,
            "iterations": r.iterations,
            "threshold": a.threshold,
            "min_fraction": a.min_fraction,
            "alpha": a.mesh_alpha,
            "lambda": a.mesh_lambda,
            "dual": options.dual.name(),
            "out": mesh_out.name(),
            "written": written,
        });
        crate::mesh_denoise::add_convergence(&mut o, &r);
        println!("{o}");
        return Ok(());
    }
    crate::say!(
        "input: {} ({} vertices, {} faces)",
        input.name,
        input.data.positions.len(),
        input.data.faces.len()
    );
    crate::say!(
        "AT on normals: alpha {}, lambda {} (mean edge lengths), {} dual; {} rounds",
        a.mesh_alpha,
        a.mesh_lambda,
        options.dual.name(),
        r.iterations
    );
    crate::say!("regions: {} (sizes {:?})", s.regions, s.sizes);
    crate::mesh_denoise::print_convergence(&r, options.outer_iterations);
    for p in &written {
        crate::note!("wrote {p}");
    }
    Ok(())
}

/// Runs the command.
pub fn run(a: &SegmentArgs) -> crate::CliResult<()> {
    if let Some(p) = &a.volume {
        return crate::denoise_volume::run_segment(a, p);
    }
    if let Some(p) = &a.mesh {
        return run_mesh(a, p);
    }
    let out_path = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("segments.png"));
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
    check_output(&out_path, 3)?;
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

    if a.merge == Some(0) {
        return Err("--merge needs at least 1 sample".into());
    }
    let by_v = |v: &[f64]| match a.merge {
        None => segment::segment_image(w, h, options.variant, v, &seg_options),
        Some(samples) => stokes_phasefield::merge::segment_image_by_merge(
            w,
            h,
            options.variant,
            v,
            &stokes_phasefield::merge::MergeOptions {
                samples,
                min_size: a.min_size,
                ..Default::default()
            },
        ),
    };
    let r = run_at(&problem, &options, a.json)?;
    let seg = by_v(&r.v)?;
    let mut scale = Vec::new();
    if a.scale_space.is_some() {
        for s in &r.snapshots {
            let sg = by_v(&s.v)?;
            scale.push((s, sg));
        }
    }

    // all computed: write everything
    let mut written = Vec::new();
    let labels = segment::label_image(&seg.labels, w, h)?;
    write_image(&out_path, &labels, 8)?;
    written.push(out_path.display().to_string());
    if let Some(p) = &a.png {
        write_image(p, &side_by_side(&problem.image, &labels)?, 8)?;
        written.push(p.display().to_string());
    }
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
    o.insert(
        "rule".into(),
        json!(if a.merge.is_some() {
            "merge"
        } else {
            "threshold"
        }),
    );
    o.insert("merge_samples".into(), json!(a.merge));
    o.insert("min_size".into(), json!(a.min_size));
    o.insert("scale_space".into(), json!(series));
    o.insert("out".into(), json!(out_path.display().to_string()));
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
        crate::note!("wrote {p}");
    }
    Ok(())
}

/// Two images of the same height side by side (grey ones as RGB).
fn side_by_side(
    left: &stokes_complex::Image,
    right: &stokes_complex::Image,
) -> crate::CliResult<stokes_complex::Image> {
    let h = left.height().max(right.height());
    let w = left.width() + right.width();
    let mut rgb = vec![1.0; 3 * w * h];
    let mut ox = 0;
    for img in [left, right] {
        let c = img.channels();
        for y in 0..img.height() {
            for x in 0..img.width() {
                for k in 0..3 {
                    rgb[3 * (ox + x + w * y) + k] = img.get(x, y, k.min(c - 1));
                }
            }
        }
        ox += img.width();
    }
    Ok(stokes_complex::Image::new(w, h, 3, rgb)?)
}
