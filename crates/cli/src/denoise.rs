//! `stokes denoise`: Ambrosio–Tortorelli restoration, denoising and inpainting of an image,
//! with its discontinuity map; the options shared with `stokes segment`.

use clap::{Args, ValueEnum};
use indicatif::ProgressBar;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use stokes_complex::Image;
use stokes_complex::io::numbers::{ListError, check_positive};
use stokes_complex::raster::{read_image, write_image};
use stokes_phasefield::images::{self, Restoration, RestoreOptions};
use stokes_phasefield::segment::{self, SegmentOptions};
use stokes_phasefield::{
    DEFAULT_ALPHA, DEFAULT_LAMBDA, Event, Preconditioner, Schedule, SolverStrategy, Variant,
    synthetic,
};

/// The layout of the unknowns.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum VariantArg {
    /// u on pixels (2-cells), v on their corners (Foare, Lachaud, Talbot 2016's AT^{2,0}).
    U2v0,
    /// u on pixels as vertices, v on the edges between them (AT^{0,1}).
    U0v1,
}

/// The linear solver of the alternation.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum SolverArg {
    /// Conjugate gradients with incomplete Cholesky (the fastest measured).
    Cg,
    /// Conjugate gradients with the Jacobi preconditioner.
    Jacobi,
    /// Conjugate gradients preconditioned by the last sparse Cholesky factor.
    Pcg,
    /// A sparse Cholesky refactorisation at every solve.
    Direct,
}

/// Parses one number of a comma-separated option list (clap `value_parser` of the AT
/// commands), naming the offending text on error
/// ([`stokes_complex::io::numbers::parse_real`]).
pub(crate) fn number(s: &str) -> Result<f64, stokes_complex::io::numbers::ListError> {
    stokes_complex::io::numbers::parse_real(s)
}

/// The built-in inputs.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum BuiltinArg {
    /// 192×192 RGB: four flat shapes plus Gaussian noise σ = 0.1 (seed 2024); the clean
    /// image is the reference.
    Shapes,
    /// 110×110 grey: the crack-tip function √r·sin(θ/2) with a disk of unknown pixels
    /// around the tip (an inpainting problem; the full image is the reference).
    CrackTip,
}

/// The Ambrosio–Tortorelli options shared by `denoise` and `segment`.
#[derive(Args, Debug, Clone)]
pub struct AtArgs {
    /// The input image (.png, .pgm, .ppm; grey or RGB, 8 or 16 bits). Without it (and
    /// without --builtin), the built-in noisy image `shapes`.
    #[arg(long, value_name = "FILE", conflicts_with = "builtin")]
    pub image: Option<PathBuf>,
    /// A built-in input instead of --image.
    #[arg(long, value_enum, value_name = "NAME")]
    pub builtin: Option<BuiltinArg>,
    /// Fidelity weight α (larger: closer to the input). Default 0.1; `stokes denoise
    /// --image` without --alpha and --lambda chooses α and λ from the image (--params).
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// Discontinuity cost λ (larger: fewer, longer edges), or a decreasing list for a scale
    /// space (each λ runs the whole ε schedule from the previous result). Default 0.01.
    #[arg(long, value_delimiter = ',', value_parser = number, value_name = "L[,L...]", allow_negative_numbers = true)]
    pub lambda: Vec<f64>,
    /// The ε schedule, in pixels.
    #[arg(long, value_delimiter = ',', value_parser = number, default_values_t = [2.0, 1.0, 0.5, 0.25], value_name = "E,E,...", allow_negative_numbers = true)]
    pub eps: Vec<f64>,
    /// Where u and v live.
    #[arg(long, value_enum, default_value_t = VariantArg::U2v0)]
    pub variant: VariantArg,
    /// Inpainting mask of the same size: black (0) marks unknown pixels, anything else known.
    #[arg(long, value_name = "FILE")]
    pub mask: Option<PathBuf>,
    /// At most this many alternations per ε.
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub max_iter: usize,
    /// Per ε, stop when the largest change of v falls below this.
    #[arg(
        long,
        default_value_t = 1e-4,
        value_name = "T",
        allow_negative_numbers = true
    )]
    pub tol: f64,
    /// The linear solver.
    #[arg(long, value_enum, default_value_t = SolverArg::Cg)]
    pub solver: SolverArg,
}

/// Arguments of `stokes denoise`.
#[derive(Args, Debug)]
pub struct DenoiseArgs {
    #[command(flatten)]
    pub at: AtArgs,
    /// Volumes, tetrahedral meshes and graphs instead of an image.
    #[command(flatten)]
    pub complexes: crate::at_complexes::EveryComplexArgs,
    /// Where to write the restored image u (.png, .pgm, .ppm).
    #[arg(long, value_name = "FILE", default_value = "denoised.png")]
    pub out: PathBuf,
    /// Also write the discontinuity map v (per pixel; black on edges).
    #[arg(long, value_name = "FILE")]
    pub edges: Option<PathBuf>,
    /// Also write the segmentation by v as a label image in distinct colours.
    #[arg(long, value_name = "FILE")]
    pub segments: Option<PathBuf>,
    /// A clean image to measure the input and the output against (PSNR, SNR).
    #[arg(long, value_name = "FILE")]
    pub reference: Option<PathBuf>,
    /// Bits per sample of the written images (8 or 16).
    #[arg(long, default_value_t = 8)]
    pub bits: u8,
    /// For --segments: edges with v below this separate regions.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub threshold: f64,
    /// For --segments: regions with fewer pixels are merged into a neighbour.
    #[arg(long, default_value_t = segment::DEFAULT_MIN_SIZE)]
    pub min_size: usize,
    /// Inpainting (--mask): solve on a grid coarsened N times by 2×2 blocks first, then
    /// prolong and refine level by level (for large holes; docs/phasefield.md). Without a
    /// value, N is chosen from the hole: halve while its farthest pixel is > 4 pixels from
    /// known data and the image stays ≥ 16 pixels.
    #[arg(long, value_name = "N", num_args = 0..=1, default_missing_value = "auto")]
    pub coarse_to_fine: Option<String>,
    /// How α and λ are chosen: `auto` estimates the noise level σ̂ from the image and picks
    /// λ ∝ σ̂² and α by the discrepancy principle (docs/phasefield.md, "Photographs");
    /// `classic` is α = 0.1, λ = 0.01. Default: auto for --image without --alpha and
    /// --lambda, classic otherwise (and for the built-in inputs).
    #[arg(long, value_enum, value_name = "RULE", conflicts_with_all = ["alpha", "lambda"])]
    pub params: Option<ParamsArg>,
    /// Print one JSON object on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// How `stokes denoise` chooses α and λ.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ParamsArg {
    /// σ̂ from the finest Haar wavelet coefficients, λ ∝ σ̂², α by the discrepancy principle.
    Auto,
    /// The fixed defaults α = 0.1, λ = 0.01.
    Classic,
}

/// A loaded problem: the image, its name, the built-in reference if any, the mask.
pub(crate) struct Problem {
    pub image: Image,
    pub name: String,
    pub builtin: bool,
    pub builtin_reference: Option<Image>,
    pub mask: Option<Image>,
}

impl AtArgs {
    /// Checks every parameter (before anything is read or computed).
    pub(crate) fn options(&self) -> crate::CliResult<RestoreOptions> {
        let positive = |name: &str, v: f64| -> crate::CliResult<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("--{name} must be positive, got {v}").into())
            }
        };
        let alpha = self.alpha.unwrap_or(DEFAULT_ALPHA);
        let lambdas = if self.lambda.is_empty() {
            vec![DEFAULT_LAMBDA]
        } else {
            self.lambda.clone()
        };
        positive("alpha", alpha)?;
        check_positive("lambda", &lambdas, true).map_err(|e| match e {
            ListError::NotDecreasing { values, .. } => {
                format!("--lambda {values:?}: a list of λ values must decrease (a scale space)")
            }
            e => e.to_string(),
        })?;
        check_positive("eps", &self.eps, false)?;
        positive("tol", self.tol)?;
        if self.max_iter == 0 {
            return Err("--max-iter must be at least 1".into());
        }
        let solver = match self.solver {
            SolverArg::Cg => SolverStrategy::default(),
            SolverArg::Jacobi => SolverStrategy::Cg {
                rtol: 1e-6,
                max_iterations: 20_000,
                preconditioner: Preconditioner::Jacobi,
            },
            SolverArg::Pcg => SolverStrategy::Pcg {
                rtol: 1e-6,
                refactor_after: 12,
                max_iterations: 40,
            },
            SolverArg::Direct => SolverStrategy::Direct,
        };
        Ok(RestoreOptions {
            variant: match self.variant {
                VariantArg::U2v0 => Variant::U2V0,
                VariantArg::U0v1 => Variant::U0V1,
            },
            alpha,
            schedule: Schedule {
                epsilons: self.eps.clone(),
                lambdas,
                tol: self.tol,
                max_iter: self.max_iter,
            },
            solver,
            seed: 1,
        })
    }

    /// Reads the image (or makes the built-in one) and the mask.
    pub(crate) fn load(&self, quiet: bool) -> crate::CliResult<Problem> {
        let mut builtin_mask = None;
        let (image, name, builtin, builtin_reference) = match (&self.image, self.builtin) {
            (Some(p), _) => (read_image(p)?, p.display().to_string(), false, None),
            (None, Some(BuiltinArg::CrackTip)) => {
                let (g, mask) = synthetic::crack_tip(110);
                if !quiet {
                    crate::note!(
                        "running on the built-in crack tip (110×110 grey, √r·sin(θ/2), a disk of \
                         radius 27.5 unknown around the tip), the full image as the reference"
                    );
                }
                // the unknown pixels black, as in an input file
                let shown: Vec<f64> = g
                    .data()
                    .iter()
                    .zip(mask.data())
                    .map(|(&v, &m)| if m > 0.0 { v } else { 0.0 })
                    .collect();
                let input = Image::new(g.width(), g.height(), 1, shown)?;
                builtin_mask = Some(mask);
                (input, "built-in crack-tip".to_string(), true, Some(g))
            }
            (None, _) => {
                let (clean, noisy) = synthetic::builtin();
                if !quiet {
                    crate::note!(
                        "{}running on the built-in noisy image ({1}×{1} RGB, four flat shapes \
                         plus Gaussian noise σ = 0.1, seed 2024), its clean version as the \
                         reference",
                        if self.builtin.is_none() {
                            "no --image: "
                        } else {
                            ""
                        },
                        synthetic::BUILTIN_SIZE
                    );
                }
                (noisy, "built-in shapes".to_string(), true, Some(clean))
            }
        };
        let mask = match &self.mask {
            Some(p) => {
                let m = read_image(p)?;
                if (m.width(), m.height()) != (image.width(), image.height()) {
                    return Err(format!(
                        "the mask {} is {}×{} but the image is {}×{}",
                        p.display(),
                        m.width(),
                        m.height(),
                        image.width(),
                        image.height()
                    )
                    .into());
                }
                Some(m)
            }
            None => builtin_mask,
        };
        Ok(Problem {
            image,
            name,
            builtin,
            builtin_reference,
            mask,
        })
    }
}

/// Checks that an image can be written at `path` (extension, channels, directory).
pub(crate) fn check_output(path: &Path, channels: usize) -> crate::CliResult<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or_default()
        .to_ascii_lowercase();
    if !matches!(ext.as_str(), "png" | "pgm" | "ppm" | "pnm") {
        return Err(format!(
            "{}: the image format follows the extension; use .png, .pgm or .ppm",
            path.display()
        )
        .into());
    }
    if ext == "pgm" && channels != 1 {
        return Err(format!(
            "{}: a colour image cannot be written as PGM; use .png or .ppm",
            path.display()
        )
        .into());
    }
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) if !dir.is_dir() => {
            Err(format!("{}: no directory {}", path.display(), dir.display()).into())
        }
        _ => Ok(()),
    }
}

/// The progress bar over (λ, ε, alternation), on stderr; hidden with `--json` or when stderr
/// is not a terminal.
pub(crate) fn progress(options: &RestoreOptions, hidden: bool) -> ProgressBar {
    let s = &options.schedule;
    let total = (s.lambdas.len() * s.epsilons.len() * s.max_iter) as u64;
    crate::progress::bar(total, hidden)
}

/// Runs the restoration with the progress bar.
pub(crate) fn run_at(
    problem: &Problem,
    options: &RestoreOptions,
    hidden: bool,
) -> crate::CliResult<Restoration> {
    let pb = progress(options, hidden);
    let max_iter = options.schedule.max_iter as u64;
    let n_eps = options.schedule.epsilons.len() as u64;
    let r = images::restore(
        &problem.image,
        problem.mask.as_ref(),
        options,
        |e| match e {
            Event::Alternation { record, .. } => {
                let stage = record.lambda_index as u64 * n_eps + record.epsilon_index as u64;
                pb.set_position(stage * max_iter + record.iteration as u64);
                pb.set_message(format!(
                    "λ={} ε={} Δv={:.1e}",
                    record.lambda,
                    record.epsilon,
                    record.max_dv.unwrap_or(0.0)
                ));
            }
            Event::Stage(_) => {
                let p = pb.position();
                pb.set_position(p.div_ceil(max_iter) * max_iter);
            }
            Event::LambdaDone { .. } => {}
        },
    );
    pb.finish_and_clear();
    Ok(r?)
}

fn round(x: f64) -> Value {
    if x.is_finite() {
        json!((x * 1e4).round() / 1e4)
    } else {
        Value::Null
    }
}

/// The run's summary as JSON fields.
pub(crate) fn summary(problem: &Problem, options: &RestoreOptions, r: &Restoration) -> Value {
    let rep = &r.report;
    json!({
        "input": problem.name,
        "builtin": problem.builtin,
        "width": problem.image.width(),
        "height": problem.image.height(),
        "channels": problem.image.channels(),
        "variant": options.variant.name(),
        "alpha": options.alpha,
        "lambda": options.schedule.lambdas,
        "eps": options.schedule.epsilons,
        "max_iter": options.schedule.max_iter,
        "tol": options.schedule.tol,
        "unknown_pixels": problem.mask.as_ref().map(|m| {
            m.data().chunks(m.channels()).filter(|px| px.iter().all(|&x| x <= 0.0)).count()
        }),
        "iterations": rep.iterations,
        "stages": rep.stages.iter().map(|s| json!({
            "lambda": s.lambda,
            "epsilon": s.epsilon,
            "iterations": s.iterations,
            "converged": s.converged,
            "max_dv": s.max_dv,
        })).collect::<Vec<_>>(),
        "energy": rep.final_energy().map(|e| e.total()),
        "solver": {
            "u_factorizations": rep.u_stats.factorizations,
            "v_factorizations": rep.v_stats.factorizations,
            "u_cg_iterations": rep.u_stats.cg_iterations,
            "v_cg_iterations": rep.v_stats.cg_iterations,
            "u_ic0_fallbacks": rep.u_stats.ic0_fallbacks,
            "v_ic0_fallbacks": rep.v_stats.ic0_fallbacks,
            "u_max_relative_residual": rep.u_stats.max_relative_residual,
            "v_max_relative_residual": rep.v_stats.max_relative_residual,
        },
        "seconds": (rep.seconds * 1e3).round() / 1e3,
    })
}

/// Runs the command.
pub fn run(a: &DenoiseArgs) -> crate::CliResult<()> {
    if let Some(r) = crate::at_complexes::dispatch(a) {
        return r;
    }
    let options = a.at.options()?;
    if a.bits != 8 && a.bits != 16 {
        return Err(format!("--bits must be 8 or 16, got {}", a.bits).into());
    }
    if !(a.threshold.is_finite()) {
        return Err(format!("--threshold must be a number, got {}", a.threshold).into());
    }
    let problem = a.at.load(a.json)?;
    let reference = match &a.reference {
        Some(p) => {
            let r = read_image(p)?;
            if (r.width(), r.height()) != (problem.image.width(), problem.image.height()) {
                return Err(format!(
                    "the reference {} is {}×{} but the image is {}×{}",
                    p.display(),
                    r.width(),
                    r.height(),
                    problem.image.width(),
                    problem.image.height()
                )
                .into());
            }
            if r.channels() != problem.image.channels() {
                return Err(format!(
                    "the reference {} has {} channels but the image has {}",
                    p.display(),
                    r.channels(),
                    problem.image.channels()
                )
                .into());
            }
            Some(r)
        }
        None => problem.builtin_reference.clone(),
    };
    // the built-in run also writes its input and its discontinuity map next to --out
    let sibling = |tag: &str| {
        let stem = a.out.file_stem().and_then(|s| s.to_str()).unwrap_or("out");
        a.out.with_file_name(format!("{stem}-{tag}.png"))
    };
    let input_copy = problem.builtin.then(|| sibling("input"));
    let edges = a
        .edges
        .clone()
        .or_else(|| problem.builtin.then(|| sibling("edges")));
    let c = problem.image.channels();
    check_output(&a.out, c)?;
    if let Some(p) = &edges {
        check_output(p, 1)?;
    }
    if let Some(p) = &input_copy {
        check_output(p, c)?;
    }
    if let Some(p) = &a.segments {
        check_output(p, 3)?;
    }

    let explicit = a.at.alpha.is_some() || !a.at.lambda.is_empty();
    let params = a.params.unwrap_or(if problem.builtin || explicit {
        ParamsArg::Classic
    } else {
        ParamsArg::Auto
    });
    let levels = crate::denoise_auto::coarse_levels(a.coarse_to_fine.as_deref(), &problem)?;
    let (r, options, auto) = match (params, levels) {
        (_, Some(n)) => {
            let c2f = stokes_phasefield::coarse_to_fine::inpaint_coarse_to_fine(
                &problem.image,
                problem
                    .mask
                    .as_ref()
                    .ok_or("--coarse-to-fine needs --mask")?,
                &options,
                n,
                |_| {},
            )?;
            (c2f.restoration, options, None)
        }
        (ParamsArg::Classic, None) => (run_at(&problem, &options, a.json)?, options, None),
        (ParamsArg::Auto, None) => {
            let (r, p) = crate::denoise_auto::run_auto(&problem, &options, a.json)?;
            let mut used = options;
            used.alpha = p.alpha;
            used.schedule.lambdas = vec![p.lambda];
            (r, used, Some(p))
        }
    };
    let written = images::quantize(&r.u, a.bits)?;
    let (w, h) = (problem.image.width(), problem.image.height());
    let seg = match &a.segments {
        Some(_) => Some(segment::segment_image(
            w,
            h,
            options.variant,
            &r.v,
            &SegmentOptions {
                threshold: a.threshold,
                min_size: a.min_size,
            },
        )?),
        None => None,
    };
    let quality = |f: fn(&Image, &Image) -> Result<f64, stokes_phasefield::PhaseFieldError>,
                   x: &Image| {
        reference.as_ref().map(|rf| f(x, rf)).transpose()
    };
    let psnr_in = quality(images::psnr, &problem.image)?;
    let psnr_out = quality(images::psnr, &written)?;
    let snr_in = quality(images::snr, &problem.image)?;
    let snr_out = quality(images::snr, &written)?;

    // all computed: write everything
    write_image(&a.out, &r.u, a.bits)?;
    let mut outputs = vec![a.out.display().to_string()];
    if let Some(p) = &input_copy {
        write_image(p, &problem.image, 8)?;
        outputs.push(p.display().to_string());
    }
    if let Some(p) = &edges {
        write_image(p, &r.edge_image(), a.bits)?;
        outputs.push(p.display().to_string());
    }
    if let (Some(p), Some(s)) = (&a.segments, &seg) {
        write_image(p, &segment::label_image(&s.labels, w, h)?, 8)?;
        outputs.push(p.display().to_string());
    }

    let num = |x: Option<f64>| x.map_or(Value::Null, round);
    let mut out = summary(&problem, &options, &r);
    let o = out.as_object_mut().expect("an object");
    o.insert("psnr_input".into(), num(psnr_in));
    o.insert("psnr_output".into(), num(psnr_out));
    o.insert("snr_input".into(), num(snr_in));
    o.insert("snr_output".into(), num(snr_out));
    o.insert("out".into(), json!(a.out.display().to_string()));
    o.insert(
        "edges".into(),
        json!(edges.as_ref().map(|p| p.display().to_string())),
    );
    o.insert(
        "segments".into(),
        json!(a.segments.as_ref().map(|p| p.display().to_string())),
    );
    o.insert("regions".into(), json!(seg.as_ref().map(|s| s.regions)));
    o.insert("written".into(), json!(outputs));
    o.insert(
        "params".into(),
        crate::denoise_auto::params_json(
            params == ParamsArg::Auto && levels.is_none(),
            explicit,
            auto.as_ref(),
        ),
    );
    o.insert("coarse_to_fine_levels".into(), json!(levels));
    if a.json {
        println!("{out}");
        return Ok(());
    }
    println!(
        "input: {} ({}×{}, {} channel{})",
        problem.name,
        w,
        h,
        c,
        if c == 1 { "" } else { "s" }
    );
    println!(
        "AT {}: alpha {}, lambda {:?}, eps {:?}",
        options.variant, options.alpha, options.schedule.lambdas, options.schedule.epsilons
    );
    if let Some(p) = &auto {
        println!("{}", crate::denoise_auto::params_line(p));
    }
    println!(
        "alternations: {} in {:.2} s",
        r.report.iterations, r.report.seconds
    );
    crate::at_complexes::print_stages(&r.report.stages, options.schedule.tol);
    if let (Some(pi), Some(po), Some(si), Some(so)) = (psnr_in, psnr_out, snr_in, snr_out) {
        println!("PSNR: input {pi:.2} dB, output {po:.2} dB");
        println!("SNR: input {si:.2} dB, output {so:.2} dB");
    }
    if let Some(s) = &seg {
        println!("regions: {}", s.regions);
    }
    for p in &outputs {
        crate::note!("wrote {p}");
    }
    Ok(())
}
