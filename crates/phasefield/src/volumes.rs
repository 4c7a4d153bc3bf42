//! Ambrosio–Tortorelli on voxel volumes: AT^{3,0} on the voxel grid, u per voxel, v per
//! voxel corner.
//!
//! A grey volume of `nx × ny × nz` voxels (values in [0, 1], x fastest, then y, then z, as
//! DGtal's `.vol`) becomes the data g on the 3-cells of the full [`CubicalComplex`] grid of
//! unit spacing; v lives on its `(nx+1)(ny+1)(nz+1)` vertices (corner (i, j, k) is vertex
//! `i + (nx+1)(j + (ny+1)k)`). The model is the crate's AT^{n,0} with n = 3: the cross term
//! lives on the faces, δ₃u there weighted by M₀₂v, the mean of v over the face's four
//! corners; boundary faces carry no cross term (natural boundary condition). Every star is
//! 1 inside and ½, ¼, ⅛ on the border (dual cells clipped to the volume).
//!
//! Parameters are those of images ([`RestoreOptions`](crate::images::RestoreOptions)), in
//! voxel units, except λ: [`VOLUME_LAMBDA`] = 0.005 is the volume default of the CLI. On two
//! boxes (intensities 0.4, 0.8 on 0.1) in a 48³ volume with σ = 0.1 (tests/every_dimension.rs)
//! the image default λ = 0.01 gains 9 dB (20.7 → 29.8) but leaves v ≥ 0.5 on 14 % of the
//! interface corners (the rims of the boxes, where a corner sees fewer cut faces); λ = 0.005
//! gains 18.5 dB (→ 39.3) with v < 0.5 on 99.9 % of them and > 0.5 on every corner more
//! than 3 voxels away. A mask makes α = 0 on the unknown voxels, where u starts from uniform
//! random values (inpainting, as for images).

use crate::PhaseFieldError;
use crate::images::RestoreOptions;
use crate::model::{Alpha, AtModel, Event, Report, Variant};
use crate::segment::{SegmentOptions, Segmentation, segment};
use crate::synthetic::Rng;
use stokes_complex::{CellComplex, CubicalComplex};
use stokes_dec::{Calculus, Dim3};

/// The default λ on volumes (module documentation).
pub const VOLUME_LAMBDA: f64 = 0.005;

/// The result of [`restore_volume`].
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeRestoration {
    /// u per voxel (x fastest).
    pub u: Vec<f64>,
    /// v per voxel corner.
    pub v: Vec<f64>,
    /// v per voxel: the mean over its 8 corners.
    pub voxel_v: Vec<f64>,
    /// The run.
    pub report: Report,
}

/// The voxel grid of a volume of `size` voxels (unit spacing).
///
/// # Errors
/// The grid's size limits ([`PhaseFieldError::Complex`]).
pub fn volume_complex(size: [usize; 3]) -> Result<CubicalComplex, PhaseFieldError> {
    Ok(CubicalComplex::grid(&size, 1.0)?)
}

/// Restores a grey volume (module documentation). `known`, when given, marks the voxels
/// whose value is known (α = 0 elsewhere). Only [`Variant::U2V0`] (here AT^{3,0}) is
/// accepted in `options.variant`.
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] for data or a mask without one value per voxel;
/// [`PhaseFieldError::Unsupported`] for the u0v1 layout; the schedule's and the model's
/// errors.
pub fn restore_volume(
    size: [usize; 3],
    data: &[f64],
    known: Option<&[bool]>,
    options: &RestoreOptions,
    observer: impl FnMut(Event<'_>),
) -> Result<VolumeRestoration, PhaseFieldError> {
    options.schedule.validate()?;
    if options.variant != Variant::U2V0 {
        return Err(PhaseFieldError::Unsupported {
            variant: "u0v1",
            reason: "volumes are restored with u per voxel and v per corner (u3v0)".into(),
        });
    }
    let grid = volume_complex(size)?;
    let n = grid.num_cells(3);
    if data.len() != n {
        return Err(PhaseFieldError::LengthMismatch {
            what: "volume values (one per voxel)",
            expected: n,
            got: data.len(),
        });
    }
    let calc = Calculus::<_, Dim3>::new(&grid)?;
    let alpha = match known {
        None => Alpha::Uniform(options.alpha),
        Some(k) => {
            if k.len() != n {
                return Err(PhaseFieldError::LengthMismatch {
                    what: "mask values (one per voxel)",
                    expected: n,
                    got: k.len(),
                });
            }
            Alpha::PerCell(
                k.iter()
                    .map(|&b| if b { options.alpha } else { 0.0 })
                    .collect(),
            )
        }
    };
    let mut model = AtModel::with_solver(
        &calc,
        Variant::U2V0,
        &[data.to_vec()],
        alpha,
        options.solver,
    )?;
    if let Some(k) = known {
        let mut rng = Rng::new(options.seed);
        let u0 = data
            .iter()
            .zip(k)
            .map(|(&g, &b)| if b { g } else { rng.uniform() })
            .collect();
        model.set_u(vec![u0])?;
    }
    let report = model.solve(&options.schedule, observer)?;
    let v = model.v().to_vec();
    let voxel_v = voxel_mean(&grid, &v);
    Ok(VolumeRestoration {
        u: model.u()[0].clone(),
        v,
        voxel_v,
        report,
    })
}

/// The mean of a corner field over the 8 corners of every voxel.
fn voxel_mean(grid: &CubicalComplex, v: &[f64]) -> Vec<f64> {
    (0..grid.num_cells(3))
        .map(|p| {
            let vs = grid.cell_vertices(3, p);
            vs.iter().map(|&q| v[q as usize]).sum::<f64>() / vs.len() as f64
        })
        .collect()
}

/// Labels the voxels into the regions that low v separates: two voxels sharing a face are
/// joined when the mean of v over the face's corners is at least the threshold; regions
/// under the minimum size are merged ([`crate::segment::segment`]).
///
/// # Errors
/// As [`crate::segment::segment`].
pub fn segment_volume(
    size: [usize; 3],
    v: &[f64],
    options: &SegmentOptions,
) -> Result<Segmentation, PhaseFieldError> {
    segment(&volume_complex(size)?, Variant::U2V0, v, options)
}

/// PSNR in dB of a volume against a reference (values in [0, 1]): 10 log₁₀(1 / MSE).
///
/// # Errors
/// [`PhaseFieldError::LengthMismatch`] for volumes of different sizes.
pub fn psnr(a: &[f64], reference: &[f64]) -> Result<f64, PhaseFieldError> {
    if a.len() != reference.len() || a.is_empty() {
        return Err(PhaseFieldError::LengthMismatch {
            what: "reference voxels",
            expected: a.len(),
            got: reference.len(),
        });
    }
    let mse = a
        .iter()
        .zip(reference)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        / a.len() as f64;
    Ok(10.0 * (1.0 / mse).log10())
}
