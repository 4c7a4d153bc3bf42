//! Ambrosio–Tortorelli on tetrahedral meshes: a field per tetrahedron (one or several
//! channels) restored by AT^{3,0}, u per tetrahedron, v per vertex.
//!
//! The model is the crate's AT^{n,0} with n = 3 on the simplicial 3-complex: the cross term
//! lives on the triangles, δ₃u there weighted by M₀₂v, the mean of v over the triangle's
//! three corners; boundary triangles carry no cross term. The Hodge stars are those of the
//! **barycentric** dual, positive on every mesh (the circumcentric ⋆₂ turns negative on
//! obtuse tetrahedra, which would make the cross term non-convex, as on triangle meshes,
//! see [`crate::mesh`]). A value per tetrahedron is read as a density ρ: the 3-form u is
//! its integral ρ|t| (so ⟨u − g, u − g⟩₃ = Σ (ρ − ρ_g)²|t| and ⟨δ₃u, δ₃u⟩₂ the Dirichlet
//! energy of ρ, as for unit pixels, where the two coincide). As for meshes, the AT steps run on the mesh scaled by 1/h, h the
//! mean edge length, so ε and the parameters are in units of h.

use crate::model::{Alpha, AtModel, DEFAULT_ALPHA, Event, Report, Schedule, Variant};
use crate::{PhaseFieldError, SolverStrategy};
use stokes_complex::{CellComplex, Embedded, Embedding, SimplicialComplex};
use stokes_dec::{Barycentric, Calculus, Dim3};

/// The parameters of [`restore_tets`]; lengths in units of the mean edge length.
#[derive(Clone, Debug, PartialEq)]
pub struct TetOptions {
    /// The fidelity weight α. Default [`DEFAULT_ALPHA`].
    pub alpha: f64,
    /// The schedule (the image defaults).
    pub schedule: Schedule,
    /// The linear solver.
    pub solver: SolverStrategy,
}

impl Default for TetOptions {
    fn default() -> Self {
        TetOptions {
            alpha: DEFAULT_ALPHA,
            schedule: Schedule::default(),
            solver: SolverStrategy::default(),
        }
    }
}

/// The result of [`restore_tets`].
#[derive(Clone, Debug, PartialEq)]
pub struct TetRestoration {
    /// u per channel, one value per tetrahedron.
    pub u: Vec<Vec<f64>>,
    /// v per vertex.
    pub v: Vec<f64>,
    /// The run.
    pub report: Report,
    /// The mean edge length, the length unit of the parameters.
    pub mean_edge_length: f64,
}

/// Restores `signal` (one vector per channel, one value per tetrahedron in the complex's
/// order) on a tetrahedral mesh (module documentation).
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] for a complex that is not 3-dimensional;
/// [`PhaseFieldError::Dec`] for a degenerate tetrahedron; the model's errors (data of the
/// wrong length, a bad schedule).
pub fn restore_tets(
    mesh: &Embedded<SimplicialComplex>,
    signal: &[Vec<f64>],
    options: &TetOptions,
    observer: impl FnMut(Event<'_>),
) -> Result<TetRestoration, PhaseFieldError> {
    if mesh.dim() != 3 {
        return Err(PhaseFieldError::InvalidParameter {
            name: "mesh",
            value: format!("dimension {}", mesh.dim()),
            reason: "AT on tetrahedra needs a 3-dimensional simplicial complex",
        });
    }
    let ne = mesh.num_cells(1);
    let h = (0..ne).map(|e| mesh.edge_length(e)).sum::<f64>() / ne.max(1) as f64;
    if !(h.is_finite() && h > 0.0) {
        return Err(PhaseFieldError::NonPositive {
            name: "mean edge length",
            value: h,
        });
    }
    let scaled = Embedded::new(
        mesh.complex().clone(),
        mesh.positions()
            .iter()
            .map(|p| [p[0] / h, p[1] / h, p[2] / h])
            .collect(),
    )?;
    let calc = Calculus::<_, Dim3>::with_dual(&scaled, Barycentric)?;
    // a value per tetrahedron is a density; the 3-form is its integral over the cell
    let vol = calc.volumes()?.primal[3].clone();
    let data: Vec<Vec<f64>> = signal
        .iter()
        .map(|c| c.iter().zip(&vol).map(|(x, t)| x * t).collect())
        .collect();
    let mut model = AtModel::with_solver(
        &calc,
        Variant::U2V0,
        &data,
        Alpha::Uniform(options.alpha),
        options.solver,
    )?;
    let report = model.solve(&options.schedule, observer)?;
    let u = model
        .u()
        .iter()
        .map(|c| c.iter().zip(&vol).map(|(x, t)| x / t).collect())
        .collect();
    Ok(TetRestoration {
        u,
        v: model.v().to_vec(),
        report,
        mean_edge_length: h,
    })
}
