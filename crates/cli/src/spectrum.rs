//! `stokes spectrum`: the smallest eigenvalues of the Laplacians Δ₀ (functions) and Δ₁
//! (1-forms), optionally drawn.

use crate::input::{Input, InputArgs};
use crate::operator::DualChoice;
use clap::Args;
use serde_json::{Value, json};
use std::path::PathBuf;
use std::time::Instant;
use stokes_complex::io::MeshData;
use stokes_complex::{Embedded, Image, PolygonComplex};
use stokes_dec::spectrum::{EigenOptions, EigenPairs, MassMatrix, smallest_eigenpairs};
use stokes_dec::{
    Barycentric, Calculus, Circumcentric, D0, D1, DecError, Dim2, Dim3, Dimension, Form, Geometry,
    Hot, InDim, IntrinsicDelaunay, MixedVoronoi, PerDegree, Primal,
};

/// Arguments of `stokes spectrum`.
#[derive(Args, Debug)]
pub struct SpectrumArgs {
    #[command(flatten)]
    input: InputArgs,
    /// How many of the smallest eigenvalues (the kernel's zeros included).
    #[arg(long, default_value_t = 20)]
    k: usize,
    /// 0: functions, L φ = λ M φ (Δ₀, positive semidefinite); 1: 1-forms, the Hodge
    /// Laplacian Δ₁ = dδ + δd as (⋆₁Δ₁) x = λ ⋆₁ x.
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u8).range(0..=1))]
    degree: u8,
    /// The dual structure. Degree 0: the mass M (default mixed, libigl's Voronoi mass, with
    /// the cotangent L; circumcentric where mixed is unavailable); degree 1: the Hodge stars
    /// (default circumcentric, which must be positive: a well-centred mesh).
    #[arg(long, value_enum)]
    dual: Option<DualChoice>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Draw the first (up to 8) non-constant eigenfunctions on the surface, in a 4 × 2 grid,
    /// each coloured from its minimum (dark blue) to its maximum (yellow); degree 0 only.
    #[arg(long, value_name = "FILE.png")]
    png: Option<PathBuf>,
}

/// What one run computed.
struct Computed {
    pairs: EigenPairs,
    dual: &'static str,
    problem: &'static str,
    /// For 1-forms: the kind of each eigenform.
    kinds: Option<Vec<&'static str>>,
    kernel: usize,
}

/// Runs the command.
pub fn run(a: &SpectrumArgs) -> crate::CliResult<()> {
    if a.k == 0 {
        return Err("--k must be at least 1".into());
    }
    if a.degree == 1 && a.dual == Some(DualChoice::Mixed) {
        return Err(
            "--dual mixed defines only vertex areas (⋆₀); --degree 1 needs ⋆₁ and ⋆₂: use \
             circumcentric or barycentric"
                .into(),
        );
    }
    if a.png.is_some() && a.degree != 0 {
        return Err("--png draws eigenfunctions: use it with --degree 0".into());
    }
    let input = a.input.load()?;
    let start = Instant::now();
    let (name, kind, computed, picture) = match &input {
        Input::Mesh(mesh, name) if !mesh.tets.is_empty() => {
            let c = mesh.to_simplicial()?;
            let picture = a
                .png
                .as_ref()
                .map(|_| boundary_picture(mesh, &c))
                .transpose()?;
            (name, "tetrahedral mesh", compute::<_, Dim3>(c, a)?, picture)
        }
        Input::Mesh(mesh, name) => {
            let c = PolygonComplex::new(mesh.positions.len(), &mesh.faces)?;
            let g = Embedded::new(c, mesh.positions.clone())?;
            (
                name,
                "surface mesh",
                compute::<_, Dim2>(g, a)?,
                Some(mesh.clone()),
            )
        }
        Input::Image(img, name) => {
            let g = img.grid(1.0)?;
            let picture = MeshData::from_surface(&g);
            (name, "pixel grid", compute::<_, Dim2>(g, a)?, Some(picture))
        }
        Input::Volume(vol, name) => {
            if a.png.is_some() {
                return Err("--png draws surfaces: meshes and images, not volumes".into());
            }
            let c = vol.threshold(a.input.threshold).to_cubical(vol.spacing)?;
            (name, "voxel set", compute::<_, Dim3>(c, a)?, None)
        }
    };
    let seconds = start.elapsed().as_secs_f64();
    let p = &computed.pairs;
    if let (Some(path), Some(mesh)) = (&a.png, &picture) {
        let img = draw(mesh, p, computed.kernel)?;
        stokes_complex::raster::write_image(path, &img, 8)?;
        crate::note!("wrote {}", path.display());
    }
    let worst = p.residuals.iter().copied().fold(0.0, f64::max);
    if a.json {
        let mut m = serde_json::Map::new();
        m.insert("input".into(), json!(name));
        m.insert("kind".into(), json!(kind));
        m.insert("degree".into(), json!(a.degree));
        m.insert("dual".into(), json!(computed.dual));
        m.insert("problem".into(), json!(computed.problem));
        m.insert("unknowns".into(), json!(p.vectors.nrows()));
        m.insert("k".into(), json!(p.len()));
        m.insert("eigenvalues".into(), json!(p.values));
        m.insert("kernel_dimension".into(), json!(computed.kernel));
        if let Some(kinds) = &computed.kinds {
            m.insert("kinds".into(), json!(kinds));
        }
        m.insert("max_residual".into(), json!(worst));
        m.insert("shift".into(), json!(p.shift));
        m.insert("solves".into(), json!(p.solves));
        m.insert("restarts".into(), json!(p.restarts));
        m.insert("seconds".into(), json!(seconds));
        if let Some(path) = &a.png {
            m.insert("png".into(), json!(path.display().to_string()));
        }
        println!("{}", Value::Object(m));
    } else {
        println!("input: {name}");
        println!("kind: {kind}");
        println!(
            "problem: {} ({} unknowns)",
            computed.problem,
            p.vectors.nrows()
        );
        println!("dual: {}", computed.dual);
        println!("kernel dimension: {}", computed.kernel);
        for (j, l) in p.values.iter().enumerate() {
            match &computed.kinds {
                Some(kinds) => println!("  λ{j:<3} = {l:.10e}  ({})", kinds[j]),
                None => println!("  λ{j:<3} = {l:.10e}"),
            }
        }
        println!(
            "max relative residual: {worst:.2e} ({} solves, {} restarts, {seconds:.3} s)",
            p.solves, p.restarts
        );
    }
    Ok(())
}

fn is_unsupported(e: &DecError) -> bool {
    matches!(e, DecError::Unsupported { .. })
}

fn compute<G: Geometry, N: Dimension>(g: G, a: &SpectrumArgs) -> crate::CliResult<Computed>
where
    D0: InDim<N>,
    D1: InDim<N>,
{
    let opts = EigenOptions::default();
    if a.degree == 0 {
        let n = g.num_cells(0);
        if a.k > n {
            return Err(format!("--k {} is more than the {n} vertices", a.k).into());
        }
        // the constants of the components span the kernel of L: deflate them
        let opts = opts.deflating_components(&g, a.k);
        let (l, m, dual) = match a.dual {
            Some(DualChoice::Circumcentric) => {
                let (l, m) =
                    Calculus::<_, N>::with_dual(&g, Circumcentric)?.hodge_pencil::<D0>()?;
                (l, m, "circumcentric")
            }
            Some(DualChoice::Barycentric) => {
                let (l, m) = Calculus::<_, N>::with_dual(&g, Barycentric)?.hodge_pencil::<D0>()?;
                (l, m, "barycentric")
            }
            Some(DualChoice::Hot) => {
                let (l, m) =
                    Calculus::<_, N>::with_dual(&g, Hot::default())?.hodge_pencil::<D0>()?;
                (l, m, "hot")
            }
            // the vertex Laplacian and mass of the intrinsic Delaunay triangulation itself
            // (the input's vertices)
            Some(DualChoice::IntrinsicDelaunay) => {
                let (t, _) = IntrinsicDelaunay::default().triangulation(&g)?;
                let (l, m) = Calculus::<_, Dim2>::new(&t)?.hodge_pencil::<D0>()?;
                (l, m, "intrinsic-delaunay")
            }
            Some(DualChoice::Weighted) => return Err(weighted_unsupported()),
            choice => {
                // the mixed vertex areas for ⋆₀ (the mass), the circumcentric ⋆₁ (so L)
                let mixed = PerDegree::new(Circumcentric).star(0, MixedVoronoi);
                match Calculus::<_, N>::with_dual(&g, mixed)?.hodge_pencil::<D0>() {
                    Ok((l, m)) => (l, m, "mixed"),
                    Err(e) if choice.is_none() && is_unsupported(&e) => {
                        let circ = Calculus::<_, N>::with_dual(&g, Circumcentric)?;
                        let (l, m) = circ.hodge_pencil::<D0>()?;
                        (l, m, "circumcentric")
                    }
                    Err(e) => return Err(e.into()),
                }
            }
        };
        let pairs = smallest_eigenpairs(&l, &m, a.k, &opts)?;
        let kernel = kernel_dimension(&pairs, &m);
        return Ok(Computed {
            pairs,
            dual,
            problem: "L φ = λ M φ (Δ₀, L = d₀ᵀ⋆₁d₀)",
            kinds: None,
            kernel,
        });
    }
    let n = g.num_cells(1);
    if a.k > n {
        return Err(format!("--k {} is more than the {n} edges", a.k).into());
    }
    let run = |calc: &Calculus<&G, N>, dual| -> crate::CliResult<Computed> {
        let (_, m) = calc.hodge_pencil::<D1>()?;
        let pairs = calc.hodge_spectrum::<D1>(a.k, &opts)?;
        let kernel = kernel_dimension(&pairs, &m);
        let mut kinds = Vec::with_capacity(pairs.len());
        for j in 0..pairs.len() {
            if j < kernel {
                kinds.push("harmonic");
                continue;
            }
            let f: Form<D1, Primal> = calc.form(pairs.vector(j).to_vec())?;
            let (exact, coexact) = calc.hodge_energies(&f)?;
            let lam = pairs.values[j];
            kinds.push(if exact > 0.99 * lam {
                "exact"
            } else if coexact > 0.99 * lam {
                "coexact"
            } else {
                "mixed"
            });
        }
        Ok(Computed {
            pairs,
            dual,
            problem: "(⋆₁Δ₁) x = λ ⋆₁ x (Δ₁ = dδ + δd on 1-forms)",
            kinds: Some(kinds),
            kernel,
        })
    };
    match a.dual {
        Some(DualChoice::Barycentric) => run(&Calculus::with_dual(&g, Barycentric)?, "barycentric"),
        Some(DualChoice::Hot) => run(&Calculus::with_dual(&g, Hot::default())?, "hot"),
        Some(DualChoice::IntrinsicDelaunay) => run(
            &Calculus::with_dual(&g, IntrinsicDelaunay::default())?,
            "intrinsic-delaunay",
        ),
        Some(DualChoice::Weighted) => Err(weighted_unsupported()),
        _ => run(&Calculus::with_dual(&g, Circumcentric)?, "circumcentric"),
    }
}

/// `spectrum` takes no vertex weights, so no weighted dual.
fn weighted_unsupported() -> Box<dyn std::error::Error> {
    "--dual weighted needs vertex weights, which spectrum does not take: use `stokes operator \
     --dual weighted --weights FILE`"
        .into()
}

/// How many eigenvalues are zero to round-off: below 10⁻¹⁰ of ‖A‖∞ / mean(M) (the scale of
/// the largest eigenvalue).
fn kernel_dimension(p: &EigenPairs, m: &MassMatrix) -> usize {
    let mean = match m {
        MassMatrix::Diagonal(d) => d.iter().sum::<f64>() / d.len().max(1) as f64,
        MassMatrix::Sparse(s) => s.val().iter().sum::<f64>() / s.nrows().max(1) as f64,
    };
    let scale = p.norm_a / mean;
    p.values.iter().filter(|l| l.abs() <= 1e-10 * scale).count()
}

/// The boundary surface of a tetrahedral mesh, with the mesh's vertex numbering.
fn boundary_picture(
    mesh: &MeshData,
    c: &stokes_complex::SimplicialComplex,
) -> crate::CliResult<MeshData> {
    use stokes_complex::CellComplex;
    let mut faces = stokes_complex::FaceList::new();
    let cob = c.boundary(3)?.transpose();
    for f in c.boundary_facets() {
        let mut vs = c.cell_vertices(2, f);
        if cob.column(f).next().is_some_and(|(_, s)| s < 0) {
            vs.swap(0, 1);
        }
        faces.push(&vs);
    }
    Ok(MeshData::new(mesh.positions.clone(), faces))
}

/// Up to 8 eigenfunctions after the kernel (or the first ones if that is all there is), each
/// as per-face colours (the mean of its vertex values, scaled to its range), in a 4 × 2 grid.
fn draw(mesh: &MeshData, p: &EigenPairs, kernel: usize) -> crate::CliResult<Image> {
    let first = if kernel < p.len() { kernel } else { 0 };
    let shown: Vec<usize> = (first..p.len()).take(8).collect();
    let cols = shown.len().clamp(1, 4);
    let rows = shown.len().div_ceil(4).max(1);
    let style = stokes_viz::Style {
        width: 400,
        height: 300,
        edges: mesh.faces.len() <= 1500,
    };
    let (w, h) = (style.width, style.height);
    let mut rgb = vec![1.0f64; cols * w * rows * h * 3];
    for (t, &j) in shown.iter().enumerate() {
        let phi = p.vector(j);
        let colors = stokes_viz::vertex_function_colors(mesh, phi)?;
        let tile = stokes_viz::render(mesh, Some(&colors), &style)?;
        let (ox, oy) = ((t % 4) * w, (t / 4) * h);
        let data = tile.data();
        for y in 0..h {
            for x in 0..w {
                let src = 3 * (x + w * y);
                let dst = 3 * (ox + x + cols * w * (oy + y));
                rgb[dst..dst + 3].copy_from_slice(&data[src..src + 3]);
            }
        }
    }
    Ok(Image::new(cols * w, rows * h, 3, rgb)?)
}
