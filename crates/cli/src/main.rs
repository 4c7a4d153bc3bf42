//! The `stokes` command-line tool: one subcommand per capability of the workspace.
//!
//! Conventions shared by every subcommand: vertex, edge and face ids are 0-based in file
//! order; file formats are chosen by extension; `-` as `--mesh` reads standard input and as
//! `--out` writes standard output (see the `stdio` module); with `--json` stdout holds exactly
//! one JSON object, on failure `{"error": {"kind", "message"}}` (messages and progress go to
//! stderr; `--quiet` silences them); files are written whole or not at all; an error prints
//! one line on stderr and sets the exit status:
//!
//! | status | meaning |
//! |---|---|
//! | 0 | success |
//! | 1 | bad input: an unreadable or malformed file, an unsuitable mesh, a parameter out of range |
//! | 2 | usage: an unknown flag, a missing or malformed argument (clap) |
//! | 3 | numerical failure: a system not positive definite or singular, an iteration that did not converge |

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod at_complexes;
mod builtin;
mod convert;
mod crossfield;
mod denoise;
mod denoise_auto;
mod denoise_graph;
mod denoise_tets;
mod denoise_volume;
mod exit;
mod features;
mod gallery;
mod harmonic;
mod homology;
mod info;
mod input;
mod mesh_denoise;
mod mesh_inpaint;
mod operator;
mod progress;
mod repair;
mod ricci;
mod segment;
mod spectrum;
mod stdio;

/// Discrete exterior calculus on cell complexes.
#[derive(Parser)]
#[command(name = "stokes", version, about, long_about = None)]
#[command(after_help = "Exit status: 0 success, 1 bad input, 2 usage, 3 numerical failure.")]
struct Cli {
    /// Silence progress bars and messages on stderr (errors are still printed).
    #[arg(long, short, global = true)]
    quiet: bool,
    /// Worker threads for assembly, solvers and independent inputs (before the subcommand:
    /// `stokes --threads 2 denoise …`). Default: RAYON_NUM_THREADS, else every core; 1 runs
    /// the sequential code. Without the `parallel` feature everything runs on one thread.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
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
    /// Convert a mesh between OBJ, PLY, OFF and MEDIT .mesh (by extension, or --format and
    /// --out-format); `-` reads standard input or writes standard output.
    #[command(
        after_help = "Example: stokes convert --mesh bunny.obj --out bunny.ply\n\
        Example: cat m.obj | stokes convert --mesh - --out - --out-format ply | stokes info --mesh - --json"
    )]
    Convert(convert::ConvertArgs),
    /// Repair a dirty mesh (a raw scan) into a manifold every surface command takes: weld
    /// duplicate vertices (with --weld), drop degenerate and duplicate faces, split
    /// non-manifold edges and vertices by duplicating them per fan of faces, remove small
    /// components (--min-component), fill small holes (--fill-holes), orient each orientable
    /// component consistently. Vertex positions never move.
    #[command(
        after_help = "Example: stokes repair --mesh scan.ply --out fixed.ply\n\
        Example: stokes repair --mesh scan.obj --out fixed.obj --weld 1e-6 --min-component 10 --fill-holes 8 --json\n\
        Example: stokes repair --mesh scan.off --out fixed.off --maps maps.json"
    )]
    Repair(repair::RepairArgs),
    /// Write a DEC operator (d, Hodge stars, codifferentials, Laplacians, mass, ...) as a
    /// Matrix Market or PETSc binary file; rows and columns are indexed by cells in file order.
    #[command(
        after_help = "Example: stokes operator --mesh bunny.obj --op laplacian --out L.mtx --cells L.cells\n\
        Example: stokes operator --builtin sphere --op mass --dual mixed --out M.mtx\n\
        Example: stokes operator --mesh bad.obj --op laplacian --dual intrinsic-delaunay --mollify 1e-5 --out L.mtx\n\
        Example: stokes operator --mesh m.obj --op star1 --dual weighted --weights w.txt --out S.mtx\n\
        Example: stokes operator --mesh m.obj --op star1 --dual hot --out S.mtx\n\
        Example: stokes operator --builtin sphere --op laplacian --format petsc --out L.petsc\n\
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
        Example: stokes segment --image noisy.png --lambda 0.08,0.04,0.02,0.01 --scale-space scale --out labels.png\n\
        Example: stokes segment --mesh part.obj --out labels.ply --json"
    )]
    Segment(segment::SegmentArgs),
    /// Integral homology in every degree: Betti numbers and torsion coefficients (exact Smith
    /// normal form), with χ, orientability, components, boundary loops and genus. Without an
    /// input, the built-in genus-2 surface.
    #[command(
        after_help = "Example: stokes homology --builtin klein-bottle --json\n\
        Example: stokes homology --mesh bunny.obj\n\
        Example: stokes homology --builtin torus --generators loops.obj --json\n\
        Example: stokes homology --builtin klein-bottle --chains chains.json\n\
        Example: stokes homology --builtin projective-plane --cohomology --prime 2 --json\n\
        Example: stokes homology --builtin torus --cup --fundamental-group --json\n\
        Example: stokes homology              (the built-in genus-2 surface)"
    )]
    Homology(homology::HomologyArgs),
    /// A basis of harmonic 1-forms (dh = 0, δh = 0) of a surface: by cohomology (slicing along
    /// tree-cotree loops, then the harmonic representative) on closed orientable surfaces, by
    /// harmonic parts of random forms otherwise; the Hodge decomposition of a given 1-form;
    /// the period matrix. Without an input, the built-in genus-2 surface.
    #[command(
        after_help = "Example: stokes harmonic --json              (the built-in genus-2 surface: 4 forms)\n\
        Example: stokes harmonic --mesh bunny.obj --out basis.ply --png h0.png\n\
        Example: stokes harmonic --builtin torus --holomorphic\n\
        Example: stokes harmonic --builtin annulus --hodge form.txt --json"
    )]
    Harmonic(harmonic::HarmonicArgs),
    /// Discrete Ricci flow to prescribed cone curvature (K̄ = λπ/2 at the cones, zero
    /// elsewhere): Newton on the convex conformal energy with Ptolemy flips, then the flat
    /// metric laid out in the plane, written as OBJ with texture coordinates. Without --mesh,
    /// a built-in cube sphere with its 8 corner cones.
    #[command(
        after_help = "Example: stokes ricci --out flat.obj              (built-in cube sphere, 8 cones λ = 1)\n\
        Example: stokes ricci --mesh bunny.obj --cones \"0:1,17:1,230:2,400:2,999:2\" --out flat.obj --png flat.png\n\
        Example: stokes ricci --mesh torus.obj --out flat.obj --json     (χ = 0: no cones needed)\n\
        Example: stokes ricci --mesh disk.obj --angles \"12:1.5708\" --out flat.obj   (fixed boundary lengths)"
    )]
    Ricci(ricci::RicciArgs),
    /// n-direction and cross fields on a closed triangle mesh: the smoothest field
    /// (singularities placed automatically), or prescribed singularities (indices in 1/n
    /// turns summing to nχ) by the flat-metric method (Ricci flow, Gu 2024) or a trivial
    /// connection. Writes the field as PLY face properties, OBJ line segments and a picture.
    #[command(
        after_help = "Example: stokes crossfield --png cross.png              (smoothest cross field on the built-in cube sphere)\n\
        Example: stokes crossfield --mesh bunny.obj --smoothest --n 4 --out field.ply --json\n\
        Example: stokes crossfield --mesh sphere.obj --singularities \"0:2,17:2,230:2,400:2\" --out field.ply --lines arms.obj\n\
        Example: stokes crossfield --mesh torus.obj --cones \"5:1,99:-1\" --method trivial-connection --png torus.png"
    )]
    Crossfield(crossfield::CrossfieldArgs),
    /// Sharp features of a digital surface (the boundary of a voxel set): integral-invariant
    /// normals regularised by Ambrosio–Tortorelli, v low on the features; a PLY coloured by
    /// v. Without an input, a built-in voxel cube.
    #[command(
        after_help = "Example: stokes features --out features.ply              (built-in 32³ cube)\n\
        Example: stokes features --implicit cylinder --size 48 --out cyl.ply --normals cyl-n.ply --png cyl.png\n\
        Example: stokes features --volume shape.vol --radius 4 --json"
    )]
    Features(features::FeaturesArgs),
    /// Denoise a triangle mesh: AT on the face normals, positions aligned with them, repeated
    /// until stable; sharp edges are kept; only positions move. Without --mesh, the built-in
    /// noisy cube.
    #[command(
        after_help = "Example: stokes mesh-denoise --out clean.obj --json              (built-in noisy cube)\n\
        Example: stokes mesh-denoise --mesh scan.obj --out clean.obj --edges v.ply --png clean.png\n\
        Example: stokes mesh-denoise --mesh scan.ply --lambda 0.1 --iterations 12 --out clean.ply"
    )]
    MeshDenoise(mesh_denoise::MeshDenoiseArgs),
    /// Inpaint a triangle mesh over a face mask (one 0-based face id per line): AT fills in
    /// the normals with the data term off on the mask, positions follow; sharp edges are
    /// continued across the hole. Without --mesh, a built-in cube with a hole across an edge.
    #[command(
        after_help = "Example: stokes mesh-inpaint --json              (built-in cube with a hole)\n\
        Example: stokes mesh-inpaint --mesh part.obj --mask faces.txt --out filled.obj --plain membrane.obj"
    )]
    MeshInpaint(mesh_inpaint::MeshInpaintArgs),
    /// Regenerate every picture of docs/ from the built-in inputs (AT denoising, homology
    /// generators, harmonic forms, cross fields, Ricci flow, the README surfaces) and the
    /// convergence plots (SVG); each written path is printed.
    #[command(
        after_help = "Example: stokes gallery              (writes docs/img/*.png and *.svg)\n\
        Example: stokes gallery --out /tmp/gallery --small"
    )]
    Gallery(gallery::GalleryArgs),
}

fn main() -> ExitCode {
    let (cli, json) = match exit::parse::<Cli>() {
        Ok(parsed) => parsed,
        Err(code) => return code,
    };
    progress::set_quiet(cli.quiet);
    set_threads(cli.threads);
    let result = match cli.command {
        Command::Info(a) => info::run(&a),
        Command::Convert(a) => convert::run(&a),
        Command::Repair(a) => repair::run(&a),
        Command::Operator(a) => operator::run(&a),
        Command::Spectrum(a) => spectrum::run(&a),
        Command::Denoise(a) => denoise::run(&a),
        Command::Segment(a) => segment::run(&a),
        Command::Homology(a) => homology::run(&a),
        Command::Harmonic(a) => harmonic::run(&a),
        Command::Ricci(a) => ricci::run(&a),
        Command::Crossfield(a) => crossfield::run(&a),
        Command::Features(a) => features::run(&a),
        Command::MeshDenoise(a) => mesh_denoise::run(&a),
        Command::MeshInpaint(a) => mesh_inpaint::run(&a),
        Command::Gallery(a) => gallery::run(&a),
    };
    exit::finish(result, json)
}

/// Sizes the global thread pool: `--threads N`, else RAYON_NUM_THREADS, else every core (the
/// pool reads the variable itself).
fn set_threads(threads: Option<u16>) {
    #[cfg(feature = "parallel")]
    if let Some(n) = threads {
        // fails only when the pool exists already, which it cannot before the first use
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global();
    }
    #[cfg(not(feature = "parallel"))]
    let _ = threads;
}

/// The error type of the commands: a message for the one-line report.
pub type CliResult<T> = Result<T, Box<dyn std::error::Error>>;
