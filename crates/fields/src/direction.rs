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
/// that is not positive; [`FieldsError::Dec`] if the factorisation or a solve fails.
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
    use faer::c64;
    use stokes_dec::spectrum::{EigenOptions, MassMatrix, smallest_eigenpairs_complex};
    let nf = conn.mesh().num_faces();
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
    let m = MassMatrix::Diagonal(conn.face_areas().to_vec());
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
/// it interleaved (re, im) and the number of iterations.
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
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut u: Vec<f64> = (0..2 * nf)
        .map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
        .collect();
    let m_norm = |u: &[f64]| -> f64 {
        u.iter()
            .zip(&mass)
            .map(|(x, m)| m * x * x)
            .sum::<f64>()
            .sqrt()
    };
    let nrm = m_norm(&u);
    u.iter_mut().for_each(|x| *x /= nrm);
    let mut au = vec![0.0; 2 * nf];
    let mut lambda = f64::INFINITY;
    let mut iterations = 0;
    for it in 0..opts.max_iterations {
        iterations = it + 1;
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
        let done = (l - lambda).abs() <= opts.tolerance * l.abs().max(f64::MIN_POSITIVE);
        lambda = l;
        if done && it >= 2 {
            break;
        }
    }
    Ok((u, iterations))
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
    if field.angles.len() != nf {
        return Err(FieldsError::FieldLengthMismatch {
            what: "face field angles",
            expected: nf,
            got: field.angles.len(),
        });
    }
    let edges = dual_edges(conn, field.n);
    let n = field.n as f64;
    let u: Vec<f64> = field
        .angles
        .iter()
        .flat_map(|a| {
            let (s, c) = (n * a).sin_cos();
            [c, s]
        })
        .collect();
    let mut au = vec![0.0; 2 * nf];
    apply(&edges, &u, &mut au);
    let e: f64 = u.iter().zip(&au).map(|(a, b)| a * b).sum();
    let area: f64 = conn.face_areas().iter().sum();
    Ok(e / area)
}
