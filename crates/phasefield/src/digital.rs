//! Feature delineation on digital surfaces (Coeurjolly, Foare, Gueth, Lachaud 2016): the boundary
//! of a voxel set, its normals estimated by integral invariants, and AT^{2,0} on them as 3-channel
//! data; v marks the sharp features.
//!
//! **Normals** ([`integral_invariant_normals`]): the integral-invariant covariance estimator
//! of Pottmann et al. (2007) as digitised by Coeurjolly, Lachaud and Levallois (2014,
//! "Multigrid convergent principal curvature estimators in digital geometry"): at surfel s
//! with centre c, the covariance matrix of the set voxels whose centres lie in the ball
//! B_r(c),
//!
//! ```text
//! V(c) = Σ_{p ∈ X ∩ B_r(c)} (p − p̄)(p − p̄)ᵀ,   p̄ the mean of those centres,
//! ```
//!
//! is, for a smooth boundary, that of a half ball: its eigenvector of the *smallest*
//! eigenvalue is the normal (the half ball is thinnest across the surface), oriented here
//! towards the surfel's outward normal. With the grid step h and r = k·h^{1/3} (physical
//! units) the estimate converges at O(h^{2/3}) (their Theorem); in voxel units r grows like
//! N^{2/3} for an object N voxels across. The default r = 3 voxels suits 16³–128³ objects;
//! larger r smooths more and blurs the feature band.
//!
//! **AT** ([`features`]): the surface is the [`DigitalSurface`] (surfels the 2-cells, unit
//! spacing so every star is 1), g the estimated normals, u the regularised (piecewise
//! smooth) normals, v per pointel low on the sharp edges; per surfel, v is the mean over its
//! four pointels. Parameters in voxel units.

use crate::model::{Event, Schedule};
use crate::surfaces::{face_mean, from_channels_unit, regularize_face_field, to_channels};
use crate::{PhaseFieldError, SolverStrategy};
use stokes_complex::{Adjacency, BinaryVolume, DigitalSurface};
use stokes_dec::{Calculus, Dim2};

/// The parameters of [`features`].
#[derive(Clone, Debug, PartialEq)]
pub struct FeatureOptions {
    /// The ball radius of the normal estimator, in voxels (≥ 1). Default 3.
    pub radius: f64,
    /// α. Default 0.05.
    pub alpha: f64,
    /// λ. Default 0.08.
    pub lambda: f64,
    /// The ε schedule, in voxels. Default `[4, 2, 1]`: the final band of low v is about two
    /// surfels wide on each side of an edge.
    pub epsilons: Vec<f64>,
    /// Per ε, stop when v changes less than this (default 1e-3), or after `max_iter`
    /// alternations (default 10).
    pub tol: f64,
    /// See `tol`.
    pub max_iter: usize,
    /// The digital topology of the surface.
    pub adjacency: Adjacency,
    /// The linear solver.
    pub solver: SolverStrategy,
}

impl Default for FeatureOptions {
    fn default() -> Self {
        FeatureOptions {
            radius: 3.0,
            alpha: 0.05,
            lambda: 0.08,
            epsilons: vec![4.0, 2.0, 1.0],
            tol: 1e-3,
            max_iter: 10,
            adjacency: Adjacency::Object6,
            solver: SolverStrategy::default(),
        }
    }
}

/// The result of [`features`].
#[derive(Clone, Debug)]
pub struct Features {
    /// The digital surface (unit spacing: voxel (x, y, z) is the cube [x, x+1]×…).
    pub surface: DigitalSurface,
    /// The estimated unit normal per surfel.
    pub estimated: Vec<[f64; 3]>,
    /// The regularised unit normal u/|u| per surfel (the estimated one where u = 0, see
    /// [`zero_normals`](Self::zero_normals)).
    pub normals: Vec<[f64; 3]>,
    /// The surfels whose regularised u was (numerically) zero, so without a direction: they
    /// keep their estimated normal ([`crate::surfaces::from_channels_unit`]).
    pub zero_normals: Vec<usize>,
    /// v per pointel.
    pub v: Vec<f64>,
    /// v per surfel (the mean over its pointels).
    pub surfel_v: Vec<f64>,
    /// AT alternations done.
    pub iterations: usize,
    /// One record per ε stage, with whether it converged (the change of v fell below
    /// [`FeatureOptions::tol`]) or stopped at [`FeatureOptions::max_iter`].
    pub stages: Vec<crate::model::StageRecord>,
}

/// The centre of a surfel, in voxel units.
pub fn surfel_centre(s: &stokes_complex::Surfel) -> [f64; 3] {
    let mut c = [
        s.voxel[0] as f64 + 0.5,
        s.voxel[1] as f64 + 0.5,
        s.voxel[2] as f64 + 0.5,
    ];
    c[s.axis as usize] += 0.5 * s.direction as f64;
    c
}

/// The integral-invariant normal of every surfel of `surface`, the boundary of `volume`
/// (module documentation), with a ball of `radius` voxels.
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] for a radius below 1 or above 64.
pub fn integral_invariant_normals(
    volume: &BinaryVolume,
    surface: &DigitalSurface,
    radius: f64,
) -> Result<Vec<[f64; 3]>, PhaseFieldError> {
    if !(1.0..=64.0).contains(&radius) {
        return Err(PhaseFieldError::InvalidParameter {
            name: "radius",
            value: radius.to_string(),
            reason: "must be 1 to 64 voxels",
        });
    }
    // per normal axis: the offsets (integer in-plane, half-integer along the axis) from a
    // surfel centre to the voxel centres in the ball
    let ri = radius.ceil() as i64 + 1;
    let offsets: Vec<Vec<[f64; 3]>> = (0..3)
        .map(|a| {
            let mut o = Vec::new();
            for i in -ri..=ri {
                for j in -ri..=ri {
                    for k in -ri..ri {
                        let mut p = [i as f64, j as f64, 0.0];
                        p[2] = k as f64 + 0.5;
                        // p = (in-plane b, in-plane c, axis)
                        let mut q = [0.0; 3];
                        q[(a + 1) % 3] = p[0];
                        q[(a + 2) % 3] = p[1];
                        q[a] = p[2];
                        if q[0] * q[0] + q[1] * q[1] + q[2] * q[2] <= radius * radius {
                            o.push(q);
                        }
                    }
                }
            }
            o
        })
        .collect();
    Ok(surface
        .surfels()
        .iter()
        .map(|s| {
            let c = surfel_centre(s);
            let mut m0 = 0.0;
            let mut m1 = [0.0; 3];
            let mut m2 = [[0.0; 3]; 3];
            for o in &offsets[s.axis as usize] {
                let p = [c[0] + o[0], c[1] + o[1], c[2] + o[2]];
                if volume.get(
                    p[0].floor() as i64,
                    p[1].floor() as i64,
                    p[2].floor() as i64,
                ) {
                    m0 += 1.0;
                    for a in 0..3 {
                        m1[a] += o[a];
                        for b in 0..3 {
                            m2[a][b] += o[a] * o[b];
                        }
                    }
                }
            }
            let trivial = s.normal();
            if m0 == 0.0 {
                return trivial;
            }
            let mut cov = [[0.0; 3]; 3];
            for a in 0..3 {
                for b in 0..3 {
                    cov[a][b] = m2[a][b] / m0 - m1[a] * m1[b] / (m0 * m0);
                }
            }
            let mut n = smallest_eigenvector(cov);
            let d = n[0] * trivial[0] + n[1] * trivial[1] + n[2] * trivial[2];
            if d < 0.0 {
                n = [-n[0], -n[1], -n[2]];
            }
            n
        })
        .collect())
}

/// The unit eigenvector of the smallest eigenvalue of a symmetric 3×3 matrix (faer's
/// self-adjoint eigensolver; the lower triangle is read); its sign is arbitrary. NaN where
/// the eigensolver fails (a matrix with NaN entries), which the callers report as a
/// non-finite normal.
pub fn smallest_eigenvector(m: [[f64; 3]; 3]) -> [f64; 3] {
    let a = faer::Mat::from_fn(3, 3, |i, j| m[i][j]);
    match a.self_adjoint_eigen(faer::Side::Lower) {
        // eigenvalues ascending: column 0 belongs to the smallest
        Ok(evd) => {
            let u = evd.U();
            let e = [u[(0, 0)], u[(1, 0)], u[(2, 0)]];
            let n = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
            [e[0] / n, e[1] / n, e[2] / n]
        }
        Err(_) => [f64::NAN; 3],
    }
}

/// Feature delineation: the digital surface of `volume`, integral-invariant normals, AT on
/// them (module documentation). `observer` sees the model's events.
///
/// # Errors
/// [`PhaseFieldError::Complex`] for an empty volume; the estimator's, the schedule's and
/// the model's errors; [`PhaseFieldError::NonFiniteResult`] naming the surfel whose
/// regularised normal is not finite.
pub fn features(
    volume: &BinaryVolume,
    options: &FeatureOptions,
    observer: impl FnMut(Event<'_>),
) -> Result<Features, PhaseFieldError> {
    let schedule = Schedule {
        epsilons: options.epsilons.clone(),
        lambdas: vec![options.lambda],
        tol: options.tol,
        max_iter: options.max_iter,
    };
    schedule.validate()?;
    let surface = DigitalSurface::new(volume, 1.0, options.adjacency)?;
    let estimated = integral_invariant_normals(volume, &surface, options.radius)?;
    let calc = Calculus::<_, Dim2>::new(&surface)?;
    let r = regularize_face_field(
        &calc,
        &to_channels(&estimated),
        None,
        options.alpha,
        &schedule,
        options.solver,
        None,
        observer,
    )?;
    let unit = from_channels_unit(&r.u, &estimated)?;
    let surfel_v = face_mean(&surface, &r.v)?;
    Ok(Features {
        estimated,
        normals: unit.vectors,
        zero_normals: unit.zero,
        surfel_v,
        v: r.v,
        iterations: r.report.iterations,
        stages: r.report.stages,
        surface,
    })
}

/// A voxelised axis-aligned cube: the voxels of an `n³` volume at least `margin` voxels from
/// its border (so the cube has side n − 2·margin).
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] when no voxel would be set.
pub fn voxel_cube(n: usize, margin: usize) -> Result<BinaryVolume, PhaseFieldError> {
    if n == 0 || 2 * margin >= n {
        return Err(PhaseFieldError::InvalidParameter {
            name: "margin",
            value: margin.to_string(),
            reason: "the cube would be empty",
        });
    }
    let inside = |c: usize| c >= margin && c < n - margin;
    Ok(BinaryVolume::from_fn([n, n, n], |x, y, z| {
        inside(x) && inside(y) && inside(z)
    })?)
}

/// A voxelised cylinder along z in an `n³` volume: the voxels whose centre (x + ½, y + ½)
/// lies within `radius` of the axis (n/2, n/2) and whose z is at least `margin` voxels from
/// the bottom and top.
///
/// # Errors
/// [`PhaseFieldError::InvalidParameter`] when no voxel would be set.
pub fn voxel_cylinder(
    n: usize,
    radius: f64,
    margin: usize,
) -> Result<BinaryVolume, PhaseFieldError> {
    if n == 0 || 2 * margin >= n || !(radius.is_finite() && radius >= 0.5) {
        return Err(PhaseFieldError::InvalidParameter {
            name: "cylinder",
            value: format!("n {n}, radius {radius}, margin {margin}"),
            reason: "the cylinder would be empty",
        });
    }
    let c = n as f64 / 2.0;
    Ok(BinaryVolume::from_fn([n, n, n], |x, y, z| {
        let (dx, dy) = (x as f64 + 0.5 - c, y as f64 + 0.5 - c);
        dx * dx + dy * dy <= radius * radius && z >= margin && z < n - margin
    })?)
}
