//! The `stokes` command-line tool: one subcommand per capability of the workspace.
//!
//! Conventions shared by every subcommand: vertex, edge and face ids are 0-based in file
//! order; file formats are chosen by extension; with `--json` stdout holds exactly one JSON
//! object (messages go to stderr); errors print one line and exit with status 1; files are
//! written whole or not at all.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod builtin;
mod convert;
mod denoise;
mod homology;
mod info;
mod input;
mod operator;
mod render;
mod segment;
mod spectrum;

/// Discrete exterior calculus on cell complexes.
#[derive(Parser)]
#[command(name = "stokes", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print cell counts, Euler characteristic, orientability, components and boundary loops.
    #[command(after_help = "Example: stokes info --mesh bunny.obj --json\n\
        Example: stokes info              (the built-in torus)\n\
        Example: stokes info --builtin klein-bottle --png klein.png")]
    Info(info::InfoArgs),
    /// Convert a mesh between OBJ, PLY, OFF and MEDIT .mesh (by extension).
    #[command(after_help = "Example: stokes convert --mesh bunny.obj --out bunny.ply")]
    Convert(convert::ConvertArgs),
    /// Write a DEC operator (d, Hodge stars, codifferentials, Laplacians, mass, ...) as a
    /// Matrix Market file; rows and columns are indexed by cells in file order.
    #[command(
        after_help = "Example: stokes operator --mesh bunny.obj --op laplacian --out L.mtx --cells L.cells\n\
        Example: stokes operator --builtin sphere --op mass --dual mixed --out M.mtx\n\
        Example: stokes operator --list"
    )]
    Operator(operator::OperatorArgs),
    /// The smallest eigenvalues of the Laplacian on functions (L φ = λ M φ) or on 1-forms
    /// (Δ₁ = dδ + δd), kernel included; optionally the eigenfunctions drawn.
    #[command(
        after_help = "Example: stokes spectrum --mesh bunny.obj --k 20 --json\n\
        Example: stokes spectrum --builtin sphere --k 9 --png sphere-modes.png\n\
        Example: stokes spectrum --builtin sphere --degree 1 --k 10"
    )]
    Spectrum(spectrum::SpectrumArgs),
    /// Restore, denoise or inpaint an image with the Ambrosio–Tortorelli model: a piecewise
    /// smooth u and a discontinuity map v (low on edges). Without --image, a built-in noisy
    /// image with its clean reference.
    #[command(
        after_help = "Example: stokes denoise              (the built-in noisy image; writes denoised.png)\n\
        Example: stokes denoise --image noisy.png --out u.png --edges v.png --reference clean.png\n\
        Example: stokes denoise --image crack.png --mask mask.png --eps 4,2,1,0.5,0.25 --out filled.png\n\
        Example: stokes denoise --image photo.ppm --alpha 0.5 --lambda 0.02 --variant u0v1 --json"
    )]
    Denoise(denoise::DenoiseArgs),
    /// Segment an image into the regions that the Ambrosio–Tortorelli discontinuity map
    /// separates (a label image in distinct colours); several --lambda values give a scale
    /// space.
    #[command(
        after_help = "Example: stokes segment --image noisy.png --out labels.png --json\n\
        Example: stokes segment --image noisy.png --lambda 0.08,0.04,0.02,0.01 --scale-space scale --out labels.png"
    )]
    Segment(segment::SegmentArgs),
    /// Integral homology in every degree: Betti numbers and torsion coefficients (exact Smith
    /// normal form), with χ, orientability, components, boundary loops and genus. Without an
    /// input, the built-in genus-2 surface.
    #[command(
        after_help = "Example: stokes homology --builtin klein-bottle --json\n\
        Example: stokes homology --mesh bunny.obj\n\
        Example: stokes homology              (the built-in genus-2 surface)"
    )]
    Homology(homology::HomologyArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Info(a) => info::run(&a),
        Command::Convert(a) => convert::run(&a),
        Command::Operator(a) => operator::run(&a),
        Command::Spectrum(a) => spectrum::run(&a),
        Command::Denoise(a) => denoise::run(&a),
        Command::Segment(a) => segment::run(&a),
        Command::Homology(a) => homology::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("stokes: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The error type of the commands: a message for the one-line report.
pub type CliResult<T> = Result<T, Box<dyn std::error::Error>>;
