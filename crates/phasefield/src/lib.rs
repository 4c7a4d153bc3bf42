//! # stokes-phasefield
//!
//! The Ambrosio–Tortorelli functional in discrete exterior calculus (Foare, Lachaud, Talbot 2016;
//! Coeurjolly, Foare, Gueth, Lachaud 2016; Bonneel, Coeurjolly, Gueth, Lachaud 2018): piecewise
//! smooth restoration with a discontinuity field v, on any complex of
//! [`stokes_dec::Calculus`] in dimension 1, 2 or 3 ([`AtDimension`]) — images ([`images`]),
//! digital surfaces and triangle meshes, graphs ([`graph`]), voxel volumes ([`volumes`]) and
//! tetrahedral meshes ([`tets`]) with the same [`AtModel`]. The formulas below are written for
//! n = 2; on an n-complex AT^{n,0} puts u on the n-cells and the cross term on the
//! (n−1)-cells through M₀,ₙ₋₁, the mean of v over their vertices ([`operators`]).
//!
//! ```
//! use stokes_phasefield::{images, synthetic};
//! let clean = synthetic::shapes(48, 48, 1);
//! let noisy = synthetic::gaussian_noise(&clean, 0.1, 7);
//! let r = images::restore(&noisy, None, &images::RestoreOptions::default(), |_| {}).unwrap();
//! let before = images::psnr(&noisy, &clean).unwrap();
//! let after = images::psnr(&images::quantize(&r.u, 8).unwrap(), &clean).unwrap();
//! assert!(after > before + 8.0);
//! ```
//!
//! # The model, exactly
//!
//! Inner products are ⟨a, b⟩ₖ = aᵀ ⋆ₖ b with the diagonal Hodge stars of the calculus
//! (circumcentric or cubical; on a pixel grid of unit spacing every star is 1 inside and ½
//! or ¼ on the border, where dual cells are clipped). M01 = ½|d₀| averages vertex values on
//! edges, δ₂ = ⋆₁⁻¹ d₁ᵀ ⋆₂, δ₁ = ⋆₀⁻¹ d₀ᵀ ⋆₁. The data g has channels g₁ … gₙ (n = 1 grey,
//! 3 colour, or any vector-valued field); α may vary per cell (0 on unknown data).
//!
//! **AT^{2,0}** ([`Variant::U2V0`], Foare, Lachaud, Talbot's formulation): uᵢ, gᵢ primal 2-forms, v
//! a primal 0-form,
//!
//! ```text
//! AT(u, v) = Σᵢ ⟨uᵢ − gᵢ, diag(α)(uᵢ − gᵢ)⟩₂ + Σᵢ ⟨diag(M01 v) δ₂uᵢ, diag(b)·diag(M01 v) δ₂uᵢ⟩₁
//!          + λε ⟨d₀v, d₀v⟩₁ + λ/(4ε) ⟨1 − v, 1 − v⟩₀
//! ```
//!
//! where b is 1 on interior edges and 0 on boundary edges: on a boundary edge δ₂u is not a
//! difference of two cells but the one adjacent value (times ⋆₁⁻¹), so keeping it would
//! impose u = 0 outside the image and pull v to 0 along the border; without it the boundary
//! condition is the natural (Neumann) one. On closed surfaces b = 1. The energy is quadratic
//! in u and in v; the alternation solves exactly (up to the solver tolerance) for each:
//!
//! ```text
//! (diag(α)⋆₂ + δ₂ᵀ diag(b ⋆₁ (M01 v)²) δ₂) uᵢ = diag(α)⋆₂ gᵢ        (every channel, one matrix)
//! (M01ᵀ diag(b ⋆₁ Σᵢ(δ₂uᵢ)²) M01 + λε d₀ᵀ⋆₁d₀ + λ/(4ε) ⋆₀) v = λ/(4ε) ⋆₀ 1
//! ```
//!
//! These are Foare, Lachaud, Talbot's systems with their Gₖ = ⋆ₖ, A = d₀, B′ = δ₂. They write the
//! cross term of the u-matrix with a minus sign (αG₂ − B′ᵀ diag(M01 v)² G₁B′), a sign that
//! belongs to their convention for B′ᵀ (DGtal's primal and dual derivatives differ by one);
//! with the plain matrix transpose, as here, the term is +δ₂ᵀ(…)δ₂, positive semidefinite,
//! and both systems are exactly the stationarity conditions of AT as written above (with
//! δ₂ᵀ⋆₁ = ⋆₂d₁, the u-matrix's cross term is ⋆₂ d₁ diag(b (M01v)² ⋆₁⁻¹) d₁ᵀ ⋆₂).
//!
//! **AT^{0,1}** ([`Variant::U0V1`], DGtal's second layout): uᵢ, gᵢ primal 0-forms, v a
//! primal 1-form (a value per edge, read as a function on edges),
//!
//! ```text
//! AT(u, v) = Σᵢ ⟨uᵢ − gᵢ, diag(α)(uᵢ − gᵢ)⟩₀ + Σᵢ ⟨diag(v) d₀uᵢ, diag(v) d₀uᵢ⟩₁
//!          + λε (⟨d₁v, d₁v⟩₂ + ⟨δ₁v, diag(c) δ₁v⟩₀) + λ/(4ε) ⟨1 − v, 1 − v⟩₁
//! (diag(α)⋆₀ + d₀ᵀ diag(⋆₁ v²) d₀) uᵢ = diag(α)⋆₀ gᵢ
//! (diag(⋆₁ Σᵢ(d₀uᵢ)²) + λε (d₁ᵀ⋆₂d₁ + δ₁ᵀ diag(c ⋆₀) δ₁) + λ/(4ε) ⋆₁) v = λ/(4ε) ⋆₁ 1
//! ```
//!
//! The gradient of v is measured by the Hodge energy |d₁v|² + |δ₁v|² (DGtal's edge
//! Laplacian); c is 1 at interior vertices and 0 on the boundary, where δ₁ misses the edges
//! outside and the constant v = 1 would otherwise cost energy. Reading v as a function needs
//! the constant 1-form to be closed and co-closed, true for the coherently oriented edges of
//! a cubical grid; on other complexes (graphs, meshes) the model uses instead the
//! orientation-free star variance of v, Σₚ cₚ Σ_{e∋p} ⋆₁(e)(vₑ − v̄ₚ)², which vanishes on
//! constants whatever the orientations (docs/phasefield.md, "Every dimension").
//!
//! **The alternation.** From u = g (random values where α = 0, as the seed does for
//! inpainting) and v = 1: for each λ of the schedule (one, or a decreasing sequence: a
//! scale space, each λ starting from the previous result), for each ε (default 2, 1, 0.5,
//! 0.25, in the length unit of the complex), repeat — solve for all uᵢ, solve for v — until
//! the largest change of v in one alternation is below the tolerance (default 1e-4) or 10
//! alternations are done. The energy after every step is in [`Report::records`]; at fixed ε
//! and λ it does not increase (each step minimises a convex quadratic in its unknown; the
//! iterative solves start from the current state, so even a stopped conjugate-gradient run
//! lowers it; tested).
//!
//! # Speed
//!
//! Both systems keep their sparsity pattern for the whole run: an internal assembler builds
//! `Σₖ Bₖᵀ diag(wₖ) Bₖ + diag(d)` for the fixed operators Bₖ through a slot map computed once
//! and refills the values in place. The default [`SolverStrategy::Cg`] solves each system by
//! conjugate gradients warm-started from the previous solution, preconditioned by an
//! incomplete Cholesky factorisation ([`stokes_dec::solve::Pcg`]: symbolic part once, no
//! product with the matrix per step when the factor has no fill, as on pixel grids); all
//! channels iterate in lockstep. [`SolverStrategy::Custom`] takes any
//! [`stokes_dec::solve::SystemSolver`] of the user's. [`SolverStrategy::Direct`]
//! refactorises a sparse Cholesky factor (symbolic analysis once) at every solve, and
//! [`SolverStrategy::Pcg`] preconditions conjugate gradients by the last Cholesky factor,
//! refactorising when the iterations grow — measured slower on images (docs/phasefield.md:
//! 512² grey in 3.4–4.2 s by default, 26.6 s direct, 35.9 s Cholesky-preconditioned).
//!
//! # Images, inpainting, segmentation
//!
//! [`images::restore`] runs the model on an [`stokes_complex::Image`] (α = 0 on the pixels a
//! mask marks unknown); [`segment`] labels the connected regions that low v separates.
//!
//! # Digital surfaces and triangle meshes
//!
//! [`surfaces::regularize_face_field`] runs the same AT^{2,0} on a field given per 2-cell of
//! any 2-complex (pixels, surfels, triangles); [`digital::features`] delineates the sharp
//! features of a voxel set from its integral-invariant normals; [`mesh::denoise_mesh`],
//! [`mesh::segment_mesh`] and [`mesh::inpaint_mesh`] denoise, segment and inpaint triangle
//! meshes through their face normals (Bonneel, Coeurjolly, Gueth, Lachaud 2018's loop).

#![warn(missing_docs)]

pub mod coarse_to_fine;
pub mod digital;
mod error;
use stokes_dec::solve::gram;
pub mod graph;
pub mod images;
mod linear;
pub mod merge;
pub mod mesh;
mod model;
pub mod noise;
pub mod operators;
pub mod params;
pub mod segment;
mod star_variance;
pub mod surfaces;
pub mod synthetic;
pub mod tets;
pub mod volumes;

pub use error::PhaseFieldError;
pub use linear::{CustomSolver, Preconditioner, SolverBuilder, SolverStrategy, SystemStats};
pub use model::{
    Alpha, AtModel, DEFAULT_ALPHA, DEFAULT_EPSILONS, DEFAULT_LAMBDA, Energy, EnergyRecord, Event,
    Report, Schedule, StageRecord, Step, Variant,
};
pub use operators::AtDimension;
