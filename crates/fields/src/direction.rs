//! n-direction fields on faces and the smoothest one (Knöppel, Crane, Pinkall, Schröder
//! 2013, "Globally optimal direction fields", face-based variant).
//!
//! # The smoothest field
//!
//! An n-direction field on faces is stored by its `n`-th power `u_f = e^{i n θ_f} ∈ ℂ`, which
//! is the same for all `n` directions `θ_f + 2πj/n`. The connection Laplacian of the `n`-th
//! power representation is the Hermitian form
//!
//! ```text
//! E(u) = uᴴ A u = Σ_{interior edges e = f|g} w_e |u_g − e^{i n ρ_e} u_f|²
//! ```
//!
//! (`ρ_e` the transport angle from `f` into `g`, [`Connection::transport_across`]), with the
//! positive dual-edge weight `w_e = ℓ_e / d_e`, `ℓ_e` the edge length and `d_e` the distance
//! between the barycentres of `f` and `g` unfolded across `e` (the barycentric analogue of
//! the cotangent weight `|⋆e|/|e|` inverted, always positive). The mass is `M = diag(area_f)`.
//! The smoothest field is the eigenvector of the smallest eigenvalue of `A u = λ M u`. By
//! default it is found by shift-invert Krylov–Schur on the complex Hermitian pencil
//! ([`stokes_dec::spectrum::smallest_eigenpairs_complex`], one complex sparse Cholesky
//! factorisation; about 20 solves even where the smallest eigenvalues cluster, as on a torus
//! of revolution); [`EigenSolver::InversePower`] instead runs inverse power iteration
//! `u ← (A + εM)⁻¹ M u`, `ε = 10⁻¹⁰ tr A / tr M`, on the real `2F × 2F` representation (face
//! `f` owns unknowns `2f` = Re u_f, `2f+1` = Im u_f; the complex entry `a + ib` becomes the
//! block `[[a, −b], [b, a]]`), factored once by [`SpdSolver`] (Knöppel et al.'s choice; it
//! needs many more solves when the spectral gap is small). Singularities are wherever the
//! field needs them; their indices come from [`crate::index`].

use crate::FieldsError;
use crate::connection::Connection;
use crate::index::{self, Singularity};
use faer::sparse::{SparseColMat, Triplet};
use stokes_complex::NONE;
use stokes_dec::solve::SpdSolver;

/// An n-direction field on the faces of a mesh: face `f` carries the directions
/// `angles[f] + 2πj/n`, angles in the face frames of [`Connection`].
#[derive(Clone, Debug, PartialEq)]
pub struct DirectionField {
    /// The symmetry order (1 vectors, 2 line fields, 4 cross fields).
    pub n: u32,
    /// One representative angle per face.
    pub angles: Vec<f64>,
}

impl DirectionField {
    /// The index in `1/n` turns at every vertex ([`index::vertex_indices`]).
    ///
    /// # Errors
    /// As [`index::vertex_indices`].
    pub fn indices(&self, conn: &Connection<'_>) -> Result<Vec<i32>, FieldsError> {
        index::vertex_indices(conn, &self.angles, self.n)
    }

    /// The singular vertices with their indices ([`index::singularities`]).
    ///
    /// # Errors
    /// As [`index::vertex_indices`].
    pub fn singularities(&self, conn: &Connection<'_>) -> Result<Vec<Singularity>, FieldsError> {
        index::singularities(conn, &self.angles, self.n)
    }

    /// The 3-D unit vector of direction `j` (angle `angles[f] + 2πj/n`) of every face, for
    /// vertex `positions` matching the connection's metric ([`Connection::face_vector`]).
    ///
    /// # Errors
    /// [`FieldsError::FieldLengthMismatch`] unless there is one angle per face and one
    /// position per vertex.
    pub fn vectors(
        &self,
        conn: &Connection<'_>,
        positions: &[[f64; 3]],
        j: u32,
    ) -> Result<Vec<[f64; 3]>, FieldsError> {
        let nf = conn.mesh().num_faces();
        if self.angles.len() != nf {
            return Err(FieldsError::FieldLengthMismatch {
                what: "face field angles",
                expected: nf,
                got: self.angles.len(),
            });
        }
        let step = std::f64::consts::TAU * j as f64 / self.n.max(1) as f64;
        self.angles
            .iter()
            .enumerate()
            .map(|(f, a)| conn.face_vector(positions, f, a + step))
            .collect()
    }
}

/// How [`smoothest_field`] finds the smallest eigenvector.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EigenSolver {
    /// Shift-invert Krylov–Schur on the complex Hermitian pencil
    /// ([`stokes_dec::spectrum::smallest_eigenpairs_complex`], one complex sparse Cholesky
    /// factorisation); converges in far fewer solves than inverse iteration when the
    /// smallest eigenvalues cluster (symmetric surfaces). The default.
    #[default]
    Krylov,
    /// Inverse power iteration on the real `2F × 2F` representation with [`SpdSolver`].
    InversePower,
}

/// Options of [`smoothest_field`].
#[derive(Clone, Copy, Debug)]
pub struct SmoothestOptions {
    /// The symmetry order n (default 4: cross fields).
    pub n: u32,
    /// The eigensolver (default [`EigenSolver::Krylov`]).
    pub solver: EigenSolver,
    /// Inverse power iteration: the most iterations (default 60); Krylov: the most restarts.
    pub max_iterations: usize,
    /// Inverse power iteration: stop when the Rayleigh quotient changes by less than this,
    /// relative (default 10⁻¹⁰). Krylov: the residual tolerance
    /// `‖Au − λMu‖ ≤ tol · ‖A‖∞ ‖u‖` is `10⁴ ·` this (default 10⁻⁶).
    pub tolerance: f64,
}

impl Default for SmoothestOptions {
    fn default() -> Self {
        SmoothestOptions {
            n: 4,
            solver: EigenSolver::Krylov,
            max_iterations: 60,
            tolerance: 1e-10,
        }
    }
}

/// The result of [`smoothest_field`].
#[derive(Clone, Debug)]
pub struct SmoothestField {
    /// The field.
    pub field: DirectionField,
    /// The eigenvalue λ = E(u) / uᴴMu (the smoothness energy per area).
    pub eigenvalue: f64,
    /// Linear solves done (inverse power iterations, or Krylov–Schur solves).
    pub iterations: usize,
    /// `‖Au − λMu‖₂ / (‖A‖∞ ‖u‖₂)`.
    pub residual: f64,
}

/// One interior dual edge of the connection Laplacian.
struct DualEdge {
    f: usize,
    g: usize,
    w: f64,
    /// e^{i n ρ}.
    r: (f64, f64),
}

fn dual_edges(conn: &Connection<'_>, n: u32) -> Vec<DualEdge> {
    let mesh = conn.mesh();
    let l = conn.lengths();
    let mut out = Vec::with_capacity(mesh.num_edges());
    for e in 0..mesh.num_edges() {
        let h = mesh.edge_halfedge(e);
        let t = mesh.twin(h);
        if t == NONE {
            continue;
        }
        let t = t as usize;
        let (f, g) = (mesh.face(h), mesh.face(t));
        let le = l[e];
        // third vertex of f in edge coordinates (origin(h) at 0, along h)
        let a = (le * le + l[mesh.edge(mesh.prev(h))].powi(2) - l[mesh.edge(mesh.next(h))].powi(2))
            / (2.0 * le);
        let hf = 2.0 * conn.face_area(f) / le;
        let ag = (le * le + l[mesh.edge(mesh.prev(t))].powi(2)
            - l[mesh.edge(mesh.next(t))].powi(2))
            / (2.0 * le);
        let hg = 2.0 * conn.face_area(g) / le;
        let dx = (a - (le - ag)) / 3.0;
        let dy = (hf + hg) / 3.0;
        let d = (dx * dx + dy * dy).sqrt();
        let rho = conn.transport_across(h).unwrap_or(0.0);
        let (s, c) = (n as f64 * rho).sin_cos();
        out.push(DualEdge {
            f,
            g,
            w: le / d,
            r: (c, s),
        });
    }
    out
}

/// `A u` for the complex field `u` (interleaved re, im).
fn apply(edges: &[DualEdge], u: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for e in edges {
        let (c, s) = e.r;
        let (uf, ug) = ((u[2 * e.f], u[2 * e.f + 1]), (u[2 * e.g], u[2 * e.g + 1]));
        // r u_f and conj(r) u_g
        let ruf = (c * uf.0 - s * uf.1, s * uf.0 + c * uf.1);
        let rug = (c * ug.0 + s * ug.1, -s * ug.0 + c * ug.1);
        out[2 * e.g] += e.w * (ug.0 - ruf.0);
        out[2 * e.g + 1] += e.w * (ug.1 - ruf.1);
        out[2 * e.f] += e.w * (uf.0 - rug.0);
        out[2 * e.f + 1] += e.w * (uf.1 - rug.1);
    }
}

/// The real `2F × 2F` representation of the connection Laplacian `A` of the `n`-th power
/// representation (see the [module documentation](self)), both triangles stored, and the
/// mass `diag(area_f)` repeated for the two real unknowns of each face.
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for `n = 0`; [`FieldsError::Dec`] if assembly fails.
pub fn connection_laplacian(
    conn: &Connection<'_>,
    n: u32,
) -> Result<(SparseColMat<usize, f64>, Vec<f64>), FieldsError> {
    check_n(n)?;
    let edges = dual_edges(conn, n);
    let (a, _) = assemble(conn, &edges, 0.0)?;
    let mass = conn.face_areas().iter().flat_map(|&a| [a, a]).collect();
    Ok((a, mass))
}

fn check_n(n: u32) -> Result<(), FieldsError> {
    if n == 0 {
        return Err(FieldsError::FieldInvalidParameter {
            name: "n",
            value: "0".into(),
            reason: "the symmetry order of a direction field is at least 1",
        });
    }
    Ok(())
}

/// `A + εM` with ε = `shift · tr A / tr M`; returns the matrix and ε.
fn assemble(
    conn: &Connection<'_>,
    edges: &[DualEdge],
    shift: f64,
) -> Result<(SparseColMat<usize, f64>, f64), FieldsError> {
    let nf = conn.mesh().num_faces();
    let mut diag = vec![0.0; nf];
    for e in edges {
        diag[e.f] += e.w;
        diag[e.g] += e.w;
    }
    let tr_a: f64 = diag.iter().sum();
    let tr_m: f64 = conn.face_areas().iter().sum();
    let eps = if tr_m > 0.0 { shift * tr_a / tr_m } else { 0.0 };
    let mut t = Vec::with_capacity(4 * nf + 8 * edges.len());
    for f in 0..nf {
        let d = diag[f] + eps * conn.face_area(f);
        t.push(Triplet::new(2 * f, 2 * f, d));
        t.push(Triplet::new(2 * f + 1, 2 * f + 1, d));
    }
    for e in edges {
        // A_gf = −w r = a + ib → block [[a, −b], [b, a]] at (g, f); A_fg its transpose
        let (a, b) = (-e.w * e.r.0, -e.w * e.r.1);
        let (g, f) = (2 * e.g, 2 * e.f);
        for (r, c, v) in [(0, 0, a), (0, 1, -b), (1, 0, b), (1, 1, a)] {
            t.push(Triplet::new(g + r, f + c, v));
            t.push(Triplet::new(f + c, g + r, v));
        }
    }
    let m = SparseColMat::try_new_from_triplets(2 * nf, 2 * nf, &t)
        .map_err(|e| FieldsError::Dec(stokes_dec::DecError::LinearAlgebra(format!("{e:?}"))))?;
    Ok((m, eps))
}

/// The smoothest n-direction face field (see the [module documentation](self)).
///
/// Cost: one sparse Cholesky factorisation of a `2F × 2F` matrix and one solve per
/// iteration.
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for `n = 0`, `max_iterations = 0` or a tolerance
/// that is not positive; [`FieldsError::Dec`] if the factorisation or a solve fails, and
/// [`stokes_dec::DecError::NoConvergence`] (inside [`FieldsError::Dec`], with the residual
/// reached and the tolerance) when the eigensolver stops at its cap — Krylov–Schur at its
/// restart limit, inverse power iteration after `max_iterations` iterations whose Rayleigh
/// quotient still changes by more than `tolerance`, relative. A returned field has converged.
///
/// ```
/// use stokes_complex::generators;
/// use stokes_fields::connection::Connection;
/// use stokes_fields::direction::{smoothest_field, SmoothestOptions};
/// let sphere = generators::icosphere(2).unwrap();
/// let conn = Connection::from_embedding(&sphere).unwrap();
/// let s = smoothest_field(&conn, &SmoothestOptions::default()).unwrap();
/// let sing = s.field.singularities(&conn).unwrap();
/// // Poincaré–Hopf for a cross field on a sphere: Σ k = 4χ = 8 quarter turns
/// assert_eq!(sing.iter().map(|s| s.index).sum::<i32>(), 8);
/// ```
pub fn smoothest_field(
    conn: &Connection<'_>,
    opts: &SmoothestOptions,
) -> Result<SmoothestField, FieldsError> {
    check_n(opts.n)?;
    if opts.max_iterations == 0 {
        return Err(FieldsError::FieldInvalidParameter {
            name: "max_iterations",
            value: "0".into(),
            reason: "at least one iteration is needed",
        });
    }
    if !(opts.tolerance > 0.0 && opts.tolerance.is_finite()) {
        return Err(FieldsError::FieldInvalidParameter {
            name: "tolerance",
            value: opts.tolerance.to_string(),
            reason: "the tolerance must be positive and finite",
        });
    }
    let nf = conn.mesh().num_faces();
    let edges = dual_edges(conn, opts.n);
    let u = match opts.solver {
        EigenSolver::Krylov => krylov(conn, &edges, opts)?,
        EigenSolver::InversePower => inverse_power(conn, &edges, opts)?,
    };
    let (u, iterations) = u;
    let mass: Vec<f64> = conn.face_areas().iter().flat_map(|&a| [a, a]).collect();
    let mut au = vec![0.0; 2 * nf];
    apply(&edges, &u, &mut au);
    let um: f64 = u.iter().zip(&mass).map(|(x, m)| m * x * x).sum();
    let lambda = u.iter().zip(&au).map(|(a, b)| a * b).sum::<f64>() / um;
    let mut norm_a = 0.0f64;
    {
        let mut rowsum = vec![0.0; nf];
        for e in &edges {
            rowsum[e.f] += 2.0 * e.w;
            rowsum[e.g] += 2.0 * e.w;
        }
        for r in rowsum {
            norm_a = norm_a.max(r);
        }
    }
    let res: f64 = au
        .iter()
        .zip(&u)
        .zip(&mass)
        .map(|((a, x), m)| (a - lambda * m * x).powi(2))
        .sum::<f64>()
        .sqrt();
    let un: f64 = u.iter().map(|x| x * x).sum::<f64>().sqrt();
    let residual = if norm_a > 0.0 && un > 0.0 {
        res / (norm_a * un)
    } else {
        0.0
    };
    let nfl = opts.n as f64;
    let angles = (0..nf)
        .map(|f| u[2 * f + 1].atan2(u[2 * f]) / nfl)
        .collect();
    Ok(SmoothestField {
        field: DirectionField { n: opts.n, angles },
        eigenvalue: lambda,
        iterations,
        residual,
    })
}

/// The smallest eigenvector by Krylov–Schur on the complex pencil; returns it interleaved
/// (re, im) and the number of solves.
fn krylov(
    conn: &Connection<'_>,
    edges: &[DualEdge],
    opts: &SmoothestOptions,
) -> Result<(Vec<f64>, usize), FieldsError> {
    krylov_pencil(conn.face_areas().to_vec(), edges, opts)
}

/// The smallest eigenvector of the pencil `(A, diag(mass))`, `A` the connection Laplacian of
/// `edges` (whose `f`, `g` index the entries of `mass`), by Krylov–Schur; returns it
/// interleaved (re, im) and the number of solves.
fn krylov_pencil(
    mass: Vec<f64>,
    edges: &[DualEdge],
    opts: &SmoothestOptions,
) -> Result<(Vec<f64>, usize), FieldsError> {
    use faer::c64;
    use stokes_dec::spectrum::{EigenOptions, MassMatrix, smallest_eigenpairs_complex};
    let nf = mass.len();
    let mut diag = vec![0.0; nf];
    for e in edges {
        diag[e.f] += e.w;
        diag[e.g] += e.w;
    }
    let mut t = Vec::with_capacity(nf + 2 * edges.len());
    for (f, &d) in diag.iter().enumerate() {
        t.push(Triplet::new(f, f, c64::new(d, 0.0)));
    }
    for e in edges {
        // A_gf = −w r, A_fg = −w r̄
        t.push(Triplet::new(e.g, e.f, c64::new(-e.w * e.r.0, -e.w * e.r.1)));
        t.push(Triplet::new(e.f, e.g, c64::new(-e.w * e.r.0, e.w * e.r.1)));
    }
    let a = SparseColMat::try_new_from_triplets(nf, nf, &t)
        .map_err(|e| FieldsError::Dec(stokes_dec::DecError::LinearAlgebra(format!("{e:?}"))))?;
    let m = MassMatrix::Diagonal(mass);
    let eo = EigenOptions::<c64> {
        tol: (opts.tolerance * 1e4).min(1e-2),
        block_size: Some(1),
        basis_size: Some(12.min(nf)),
        max_restarts: opts.max_iterations.max(1) * 4,
        ..Default::default()
    };
    let pairs = smallest_eigenpairs_complex(&a, &m, 1, &eo)?;
    let v = pairs.vector(0);
    Ok((v.iter().flat_map(|z| [z.re, z.im]).collect(), pairs.solves))
}

/// The smallest eigenvector by inverse power iteration on the real representation; returns
/// it interleaved (re, im) and the number of iterations. Converged when the Rayleigh quotient
/// `λₖ = uₖᵀAuₖ` (`uₖ` M-normalised) changes by at most `tolerance · |λₖ| + 100 ε_mach ·
/// tr A / tr M` (the second term its rounding level, which matters where `λ₁ = 0`) after at
/// least three iterations; otherwise [`stokes_dec::DecError::NoConvergence`] with the last
/// relative change `|λₖ − λₖ₋₁| / |λₖ|` as the residual.
fn inverse_power(
    conn: &Connection<'_>,
    edges: &[DualEdge],
    opts: &SmoothestOptions,
) -> Result<(Vec<f64>, usize), FieldsError> {
    let nf = conn.mesh().num_faces();
    let (s, _eps) = assemble(conn, edges, 1e-10)?;
    let mut solver = SpdSolver::new(&s)?;
    let mass: Vec<f64> = conn.face_areas().iter().flat_map(|&a| [a, a]).collect();
    // deterministic start (a simple LCG), far from any particular eigenvector
    let mut rng = stokes_complex::random::Lcg64::new(0x9E37_79B9_7F4A_7C15);
    let mut u: Vec<f64> = (0..2 * nf).map(|_| rng.uniform() - 0.5).collect();
    let m_norm = |u: &[f64]| -> f64 {
        u.iter()
            .zip(&mass)
            .map(|(x, m)| m * x * x)
            .sum::<f64>()
            .sqrt()
    };
    let nrm = m_norm(&u);
    u.iter_mut().for_each(|x| *x /= nrm);
    // the rounding level of the Rayleigh quotient: 100 ε_mach times the spectrum's scale
    // tr A / tr M (changes below it are noise, as where λ₁ = 0)
    let tr_a: f64 = 2.0 * edges.iter().map(|e| e.w).sum::<f64>();
    let tr_m: f64 = conn.face_areas().iter().sum();
    let floor = if tr_m > 0.0 {
        100.0 * f64::EPSILON * tr_a / tr_m
    } else {
        0.0
    };
    let mut au = vec![0.0; 2 * nf];
    let mut lambda = f64::INFINITY;
    // the relative change of the Rayleigh quotient in the last iteration
    let mut change = f64::INFINITY;
    for it in 0..opts.max_iterations {
        for (x, m) in u.iter_mut().zip(&mass) {
            *x *= m;
        }
        solver.solve_in_place(&mut u)?;
        let nrm = m_norm(&u);
        if !(nrm > 0.0 && nrm.is_finite()) {
            return Err(FieldsError::Dec(stokes_dec::DecError::LinearAlgebra(
                "inverse iteration produced a zero or non-finite vector".into(),
            )));
        }
        u.iter_mut().for_each(|x| *x /= nrm);
        apply(edges, &u, &mut au);
        let l: f64 = u.iter().zip(&au).map(|(a, b)| a * b).sum();
        let step = (l - lambda).abs();
        change = step / l.abs().max(f64::MIN_POSITIVE);
        lambda = l;
        if step <= opts.tolerance * l.abs() + floor && it >= 2 {
            return Ok((u, it + 1));
        }
    }
    Err(FieldsError::Dec(stokes_dec::DecError::NoConvergence {
        what: format!(
            "inverse power iteration of the smoothest field ({} iterations; the residual is \
             the relative change of the Rayleigh quotient in the last one)",
            opts.max_iterations
        ),
        residual: change,
        tolerance: opts.tolerance,
    }))
}

/// The smoothness energy per area of a unit n-direction field,
/// `E(u) / uᴴMu = Σ_e w_e |u_g − e^{i n ρ_e} u_f|² / Σ_f area_f` with `u_f = e^{i n θ_f}`
/// (the Rayleigh quotient of the connection Laplacian of the [module documentation](self)); the
/// smallest eigenvalue bounds it from below.
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for `n = 0`,
/// [`FieldsError::FieldLengthMismatch`] unless there is one angle per face.
pub fn field_energy(conn: &Connection<'_>, field: &DirectionField) -> Result<f64, FieldsError> {
    check_n(field.n)?;
    let nf = conn.mesh().num_faces();
    check_angles("face field angles", nf, &field.angles)?;
    let area: f64 = conn.face_areas().iter().sum();
    Ok(rayleigh_numerator(&dual_edges(conn, field.n), field.n, &field.angles) / area)
}

/// Errors unless there is one angle per element.
fn check_angles(what: &'static str, expected: usize, angles: &[f64]) -> Result<(), FieldsError> {
    if angles.len() != expected {
        return Err(FieldsError::FieldLengthMismatch {
            what,
            expected,
            got: angles.len(),
        });
    }
    Ok(())
}

/// uᵀ A u for the unit n-th powers u = e^{i n θ} of the angles, in the real 2 × 2 block
/// representation of the connection Laplacian `edges`.
fn rayleigh_numerator(edges: &[DualEdge], n: u32, angles: &[f64]) -> f64 {
    let n = n as f64;
    let u: Vec<f64> = angles
        .iter()
        .flat_map(|a| {
            let (s, c) = (n * a).sin_cos();
            [c, s]
        })
        .collect();
    let mut au = vec![0.0; u.len()];
    apply(edges, &u, &mut au);
    u.iter().zip(&au).map(|(a, b)| a * b).sum()
}

/// The curvature guidance of [`aligned_field`]: per face the `n`-th power representation
/// `q_f = |κ₁ − κ₂| e^{i n φ_f}` (interleaved re, im: `q[2f]`, `q[2f + 1]`) of the principal
/// curvature directions, `φ_f` the direction of the larger principal curvature in the face
/// frame of [`Connection`], `n` even.
///
/// The shape operator of face `f` comes from the dihedral angles (Cohen-Steiner and Morvan's
/// edge-based tensor): with `θ_e` the signed dihedral angle at edge `e` (the angle between the
/// normals of its two faces, positive where the surface is convex for the orientation's
/// normals, 0 on the boundary), `ℓ_e` its length and `ê_e` its unit direction,
/// `T_f = Σ_{e ∈ ∂f} ½ θ_e ℓ_e ê_e ⊗ ê_e / area_f`. `T_f` bends across its edges, so its
/// eigenvectors are the principal directions swapped: the shape operator is
/// `S_f = tr(T_f) I − T_f`. Writing the edge at angle `α_e` in the face frame, the traceless
/// part of `T_f` is `z_f = Σ ½ θ_e ℓ_e e^{2iα_e} / area_f`, so `S_f` has the larger eigenvalue
/// `κ₁` at `φ_f = arg(−z_f)/2` and `κ₁ − κ₂ = |z_f|`; then
/// `q_f = |z_f| (−z_f/|z_f|)^{n/2}` (0 at an umbilic face, `z_f = 0`).
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for an odd or zero `n` (principal directions are a
/// line field), [`FieldsError::FieldLengthMismatch`] unless there is one position per vertex.
pub fn curvature_guidance(
    conn: &Connection<'_>,
    positions: &[[f64; 3]],
    n: u32,
) -> Result<Vec<f64>, FieldsError> {
    check_n(n)?;
    if n % 2 != 0 {
        return Err(FieldsError::FieldInvalidParameter {
            name: "n",
            value: n.to_string(),
            reason: "curvature alignment needs an even symmetry order (principal directions are lines)",
        });
    }
    let mesh = conn.mesh();
    if positions.len() != mesh.num_vertices() {
        return Err(FieldsError::FieldLengthMismatch {
            what: "vertex positions",
            expected: mesh.num_vertices(),
            got: positions.len(),
        });
    }
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let normal = |f: usize| {
        let vs = mesh.face_vertices(f);
        let p = |i: usize| positions[vs[i] as usize];
        let c = cross(sub(p(1), p(0)), sub(p(2), p(0)));
        let l = dot(c, c).sqrt();
        if l > 0.0 { c.map(|x| x / l) } else { c }
    };
    let normals: Vec<[f64; 3]> = (0..mesh.num_faces()).map(normal).collect();
    let mut q = vec![0.0; 2 * mesh.num_faces()];
    for f in 0..mesh.num_faces() {
        let (mut zr, mut zi) = (0.0, 0.0);
        for h in mesh.face_halfedges(f) {
            let t = mesh.twin(h);
            if t == NONE {
                continue;
            }
            let g = mesh.face(t as usize);
            let a = positions[mesh.origin(h) as usize];
            let b = positions[mesh.origin(mesh.next(h)) as usize];
            let e = sub(b, a);
            let le = dot(e, e).sqrt();
            if !(le > 0.0) {
                continue;
            }
            let e = e.map(|x| x / le);
            let theta = dot(cross(normals[f], normals[g]), e).atan2(dot(normals[f], normals[g]));
            let (s, c) = (2.0 * conn.halfedge_angle(h)).sin_cos();
            let w = 0.5 * theta * conn.lengths()[mesh.edge(h)];
            zr += w * c;
            zi += w * s;
        }
        let area = conn.face_area(f);
        let (zr, zi) = (-zr / area, -zi / area);
        let r = (zr * zr + zi * zi).sqrt();
        if r > 0.0 {
            let phi2 = zi.atan2(zr); // 2φ
            let (s, c) = (0.5 * n as f64 * phi2).sin_cos();
            q[2 * f] = r * c;
            q[2 * f + 1] = r * s;
        }
    }
    Ok(q)
}

/// Options of [`aligned_field`].
#[derive(Clone, Copy, Debug)]
pub struct AlignedOptions {
    /// The symmetry order n (default 4; even for [`curvature_aligned_field`]).
    pub n: u32,
    /// The parameter `t < 1` of `λ = t λ₁` (default 0): `t → 1` approaches the smoothest field,
    /// `t → −∞` the guidance itself.
    pub t: f64,
}

impl Default for AlignedOptions {
    fn default() -> Self {
        AlignedOptions { n: 4, t: 0.0 }
    }
}

/// The result of [`aligned_field`].
#[derive(Clone, Debug)]
pub struct AlignedField {
    /// The field, `θ_f = arg(u_f)/n`.
    pub field: DirectionField,
    /// The solution `u` (interleaved re, im), not normalised.
    pub u: Vec<f64>,
    /// The shift `λ = t λ₁` used.
    pub lambda: f64,
    /// The smallest eigenvalue `λ₁` of `A u = λ M u` ([`smoothest_field`]); `None` when
    /// `t = 0` (not needed).
    pub smallest_eigenvalue: Option<f64>,
}

/// The smoothest n-direction face field aligned with a guidance field (Knöppel et al. 2013,
/// §6): the solution of the single linear system
///
/// ```text
/// (A − λ M) u = M q,      λ = t λ₁,  t < 1,
/// ```
///
/// with `A` and `M = diag(area_f)` the connection Laplacian and mass of the
/// [module documentation](self), `λ₁` its smallest eigenvalue and `q` the guidance in the
/// `n`-th power representation (interleaved re, im per face, e.g. [`curvature_guidance`]).
/// It is the stationary point of `uᴴAu − λ uᴴMu − 2 Re(uᴴMq)`, which for `λ < λ₁` is strictly
/// convex: `u` trades smoothness `uᴴAu` against agreement with `q`, faces with a larger `|q_f|`
/// pulling harder. The field is `θ_f = arg(u_f)/n`. With `t = 0` no eigenvalue is needed; the
/// system is solved in its real `2F × 2F` form with [`SpdSolver`], regularised by `εM`,
/// `ε = 10⁻¹⁰ tr A / tr M` (as the inverse iteration of [`smoothest_field`]), so that on a
/// surface that carries a parallel n-direction field (`λ₁ = 0`, `A` singular: e.g. a polycube
/// whose angle defects are multiples of 2π/n) the result is the parallel field nearest to `q`
/// rather than a failed factorisation.
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for `n = 0`, a `t` that is not finite or not below
/// 1, or a non-finite guidance value; [`FieldsError::FieldLengthMismatch`] unless `q` has
/// `2F` values; [`FieldsError::Dec`] if the eigensolve or the factorisation fails.
pub fn aligned_field(
    conn: &Connection<'_>,
    q: &[f64],
    opts: &AlignedOptions,
) -> Result<AlignedField, FieldsError> {
    check_n(opts.n)?;
    if !(opts.t.is_finite() && opts.t < 1.0) {
        return Err(FieldsError::FieldInvalidParameter {
            name: "t",
            value: opts.t.to_string(),
            reason: "λ = t λ₁ needs a finite t < 1 (A − λM positive definite)",
        });
    }
    let nf = conn.mesh().num_faces();
    if q.len() != 2 * nf {
        return Err(FieldsError::FieldLengthMismatch {
            what: "guidance (re, im per face)",
            expected: 2 * nf,
            got: q.len(),
        });
    }
    if let Some(i) = q.iter().position(|x| !x.is_finite()) {
        return Err(FieldsError::FieldInvalidParameter {
            name: "guidance",
            value: format!("{} (face {})", q[i], i / 2),
            reason: "guidance values must be finite",
        });
    }
    let smallest = if opts.t == 0.0 {
        None
    } else {
        let s = smoothest_field(
            conn,
            &SmoothestOptions {
                n: opts.n,
                ..Default::default()
            },
        )?;
        Some(s.eigenvalue.max(0.0))
    };
    let lambda = opts.t * smallest.unwrap_or(0.0);
    let edges = dual_edges(conn, opts.n);
    let tr_a: f64 = 2.0 * edges.iter().map(|e| e.w).sum::<f64>();
    let tr_m: f64 = conn.face_areas().iter().sum();
    // A − λM + εM, ε = 10⁻¹⁰ tr A / tr M (see the doc)
    let shift = if tr_a > 0.0 {
        -lambda * tr_m / tr_a
    } else {
        0.0
    } + 1e-10;
    let (s, _) = assemble(conn, &edges, shift)?;
    let solver = SpdSolver::new(&s)?;
    let rhs: Vec<f64> = (0..2 * nf).map(|i| conn.face_area(i / 2) * q[i]).collect();
    let u = solver.solve(&rhs)?;
    let nfl = opts.n as f64;
    let angles = (0..nf)
        .map(|f| u[2 * f + 1].atan2(u[2 * f]) / nfl)
        .collect();
    Ok(AlignedField {
        field: DirectionField { n: opts.n, angles },
        u,
        lambda,
        smallest_eigenvalue: smallest,
    })
}

/// [`aligned_field`] with the curvature guidance of [`curvature_guidance`] of the embedding
/// `positions` (which must match the connection's metric).
///
/// # Errors
/// As [`curvature_guidance`] and [`aligned_field`].
///
/// ```
/// use stokes_complex::generators;
/// use stokes_fields::connection::Connection;
/// use stokes_fields::direction::{curvature_aligned_field, AlignedOptions};
/// let torus = generators::torus(4.0, 1.0, 48, 12).unwrap();
/// let conn = Connection::from_embedding(&torus).unwrap();
/// let a = curvature_aligned_field(&conn, torus.positions(), &AlignedOptions::default()).unwrap();
/// // Poincaré–Hopf: 4χ = 0 on a torus
/// assert_eq!(a.field.indices(&conn).unwrap().iter().sum::<i32>(), 0);
/// ```
pub fn curvature_aligned_field(
    conn: &Connection<'_>,
    positions: &[[f64; 3]],
    opts: &AlignedOptions,
) -> Result<AlignedField, FieldsError> {
    let q = curvature_guidance(conn, positions, opts.n)?;
    aligned_field(conn, &q, opts)
}

/// An n-direction field on the vertices of a mesh: vertex `v` carries the directions
/// `angles[v] + 2πj/n`, angles in the vertex frames of [`Connection`]
/// ([`Connection::halfedge_vertex_angle`]; neighbouring frames are related by
/// [`Connection::transport_along`]). Its singularities sit in faces
/// ([`index::face_indices`]).
#[derive(Clone, Debug, PartialEq)]
pub struct VertexDirectionField {
    /// The symmetry order.
    pub n: u32,
    /// One representative angle per vertex.
    pub angles: Vec<f64>,
}

impl VertexDirectionField {
    /// The index in `1/n` turns at every face ([`index::face_indices`]).
    ///
    /// # Errors
    /// As [`index::face_indices`].
    pub fn indices(&self, conn: &Connection<'_>) -> Result<Vec<i32>, FieldsError> {
        index::face_indices(conn, &self.angles, self.n)
    }

    /// The singular faces with their indices ([`index::face_singularities`]).
    ///
    /// # Errors
    /// As [`index::face_indices`].
    pub fn singularities(
        &self,
        conn: &Connection<'_>,
    ) -> Result<Vec<index::FaceSingularity>, FieldsError> {
        index::face_singularities(conn, &self.angles, self.n)
    }
}

/// The result of [`smoothest_vertex_field`].
#[derive(Clone, Debug)]
pub struct SmoothestVertexField {
    /// The field.
    pub field: VertexDirectionField,
    /// The eigenvalue λ = E(u) / uᴴMu.
    pub eigenvalue: f64,
    /// Krylov–Schur solves done.
    pub iterations: usize,
}

/// The primal edges of the vertex connection Laplacian: cotangent weight and `e^{i n ρ}`,
/// `ρ` the transport along the edge from `origin(edge_halfedge(e))` to its other end.
fn primal_edges(conn: &Connection<'_>, n: u32) -> Vec<DualEdge> {
    let mesh = conn.mesh();
    let c = crate::trivial::cotan_edge_weights(conn);
    (0..mesh.num_edges())
        .map(|e| {
            let h = mesh.edge_halfedge(e);
            let rho = conn.transport_along(h);
            let (s, co) = (n as f64 * rho).sin_cos();
            DualEdge {
                f: mesh.origin(h) as usize,
                g: mesh.origin(mesh.next(h)) as usize,
                w: c[e],
                r: (co, s),
            }
        })
        .collect()
}

/// The barycentric vertex areas `⋆₀ = Σ_{f ∋ v} area_f / 3` (the lumped mass of Knöppel et
/// al.'s vertex formulation).
fn vertex_areas(conn: &Connection<'_>) -> Vec<f64> {
    let mesh = conn.mesh();
    let mut m = vec![0.0; mesh.num_vertices()];
    for f in 0..mesh.num_faces() {
        for &v in mesh.face_vertices(f) {
            m[v as usize] += conn.face_area(f) / 3.0;
        }
    }
    m
}

/// The smoothest n-direction **vertex** field: Knöppel, Crane, Pinkall, Schröder 2013, §5
/// (the original, vertex-based formulation). With `u_v = e^{i n ψ_v}` in the vertex frames,
///
/// ```text
/// E(u) = uᴴ A u = Σ_{edges e = ij} c_e |u_j − e^{i n ρ_ij} u_i|²,   M = diag(⋆₀)
/// ```
///
/// with the cotangent weights `c_e = ½ (cot α_e + cot β_e)`
/// ([`crate::trivial::cotan_edge_weights`]), `ρ_ij` = [`Connection::transport_along`] and
/// `⋆₀` the barycentric vertex areas (one third of the areas of the faces around `v`); the
/// field is the eigenvector of the smallest eigenvalue of `A u = λ M u`, by shift-invert
/// Krylov–Schur ([`stokes_dec::spectrum::smallest_eigenpairs_complex`]), `ψ_v = arg(u_v)/n`.
/// Its singularities lie in faces ([`index::face_indices`]). Only
/// [`EigenSolver::Krylov`] is supported here.
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for `n = 0` or `max_iterations = 0`,
/// [`FieldsError::FieldUnsupported`] for [`EigenSolver::InversePower`] or an unreferenced
/// vertex (no mass), [`FieldsError::Dec`] if the eigensolve fails (e.g. `A − σM` not positive
/// definite on a mesh with strongly negative cotangent weights).
///
/// ```
/// use stokes_complex::generators;
/// use stokes_fields::connection::Connection;
/// use stokes_fields::direction::{smoothest_vertex_field, SmoothestOptions};
/// let sphere = generators::icosphere(2).unwrap();
/// let conn = Connection::from_embedding(&sphere).unwrap();
/// let s = smoothest_vertex_field(&conn, &SmoothestOptions::default()).unwrap();
/// // Poincaré–Hopf at the faces: Σ k = 4χ = 8 quarter turns
/// assert_eq!(s.field.indices(&conn).unwrap().iter().sum::<i32>(), 8);
/// ```
pub fn smoothest_vertex_field(
    conn: &Connection<'_>,
    opts: &SmoothestOptions,
) -> Result<SmoothestVertexField, FieldsError> {
    check_n(opts.n)?;
    if opts.max_iterations == 0 {
        return Err(FieldsError::FieldInvalidParameter {
            name: "max_iterations",
            value: "0".into(),
            reason: "at least one iteration is needed",
        });
    }
    if opts.solver != EigenSolver::Krylov {
        return Err(FieldsError::FieldUnsupported {
            what: "the smoothest vertex field",
            reason: "only the Krylov–Schur eigensolver is implemented for vertex fields".into(),
        });
    }
    let mass = vertex_areas(conn);
    if let Some(v) = mass.iter().position(|&m| !(m > 0.0)) {
        return Err(FieldsError::FieldUnsupported {
            what: "the smoothest vertex field",
            reason: format!("vertex {v} is used by no face (zero mass)"),
        });
    }
    let edges = primal_edges(conn, opts.n);
    let (u, iterations) = krylov_pencil(mass.clone(), &edges, opts)?;
    let nv = mass.len();
    let mut au = vec![0.0; 2 * nv];
    apply(&edges, &u, &mut au);
    let um: f64 = (0..2 * nv).map(|i| mass[i / 2] * u[i] * u[i]).sum();
    let eigenvalue = u.iter().zip(&au).map(|(a, b)| a * b).sum::<f64>() / um;
    let nfl = opts.n as f64;
    let angles = (0..nv)
        .map(|v| u[2 * v + 1].atan2(u[2 * v]) / nfl)
        .collect();
    Ok(SmoothestVertexField {
        field: VertexDirectionField { n: opts.n, angles },
        eigenvalue,
        iterations,
    })
}

/// The smoothness energy per area of a unit n-direction vertex field,
/// `Σ_e c_e |u_j − e^{i n ρ_ij} u_i|² / Σ_v ⋆₀(v)` with `u_v = e^{i n ψ_v}` (the Rayleigh
/// quotient of [`smoothest_vertex_field`]'s pencil).
///
/// # Errors
/// [`FieldsError::FieldInvalidParameter`] for `n = 0`,
/// [`FieldsError::FieldLengthMismatch`] unless there is one angle per vertex.
pub fn vertex_field_energy(
    conn: &Connection<'_>,
    field: &VertexDirectionField,
) -> Result<f64, FieldsError> {
    check_n(field.n)?;
    let nv = conn.mesh().num_vertices();
    check_angles("vertex field angles", nv, &field.angles)?;
    let e = rayleigh_numerator(&primal_edges(conn, field.n), field.n, &field.angles);
    Ok(e / vertex_areas(conn).iter().sum::<f64>())
}

#[cfg(test)]
mod tests {
    use super::*;
    use stokes_complex::generators;
    use stokes_dec::DecError;

    #[test]
    fn inverse_power_iteration_reports_its_cap_with_the_residual() {
        let sphere = generators::icosphere(2).unwrap();
        let conn = Connection::from_embedding(&sphere).unwrap();
        let opts = |max_iterations, tolerance| SmoothestOptions {
            n: 4,
            solver: EigenSolver::InversePower,
            max_iterations,
            tolerance,
        };
        // one iteration cannot meet the criterion (it compares two Rayleigh quotients)
        for (max_iterations, tolerance) in [(1, 1e-10), (3, 1e-300)] {
            match smoothest_field(&conn, &opts(max_iterations, tolerance)) {
                Err(FieldsError::Dec(DecError::NoConvergence {
                    what,
                    residual,
                    tolerance: t,
                })) => {
                    assert!(what.contains("inverse power"), "{what}");
                    assert_eq!(t, tolerance);
                    assert!(residual > tolerance, "{residual} vs {tolerance}");
                }
                other => panic!("cap {max_iterations}: expected NoConvergence, got {other:?}"),
            }
        }
        // a looser tolerance is met within the cap (the smallest eigenvalues of the sphere
        // cluster, so inverse iteration is slow), near the eigenvalue Krylov–Schur finds
        let s = smoothest_field(&conn, &opts(200, 1e-6)).unwrap();
        assert!(s.iterations >= 3 && s.iterations < 200, "{}", s.iterations);
        let k = smoothest_field(&conn, &SmoothestOptions::default()).unwrap();
        assert!(
            (s.eigenvalue - k.eigenvalue).abs() <= 1e-3 * k.eigenvalue,
            "{} vs {}",
            s.eigenvalue,
            k.eigenvalue
        );
        assert_eq!(
            s.field.indices(&conn).unwrap().iter().sum::<i32>(),
            8,
            "Poincaré–Hopf: 4χ"
        );
    }
}
