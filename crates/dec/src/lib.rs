//! # stokes-dec
//!
//! Discrete exterior calculus on any [`stokes_complex`] complex — triangle and tetrahedral
//! meshes, pixel and voxel grids, digital surfaces — with the degree and primality of every
//! form in its type.
//!
//! A [`Calculus`] holds a complex with a metric ([`Geometry`]: positions or intrinsic edge
//! lengths) and a [`DualStructure`] (circumcentric by default; [`Barycentric`],
//! [`MixedVoronoi`] or your own). It builds the exterior derivatives, Hodge stars,
//! codifferentials and Laplacians on request, caches them, and hands out typed
//! [`Operator`]s that compose with `*`. [`solve`] factors the resulting SPD systems with
//! faer's sparse Cholesky, reusing the symbolic analysis; [`cotan`] assembles the cotangent
//! Laplacian of a triangle mesh straight from an index list. [`Weighted`] is the power
//! (orthogonal) dual of vertex weights; [`intrinsic`] flips a surface to its intrinsic
//! Delaunay triangulation (optionally mollified) for robust Laplacians on bad meshes;
//! [`Hot`] optimises the weights of the power dual ([`hot`]: HOT's ⋆₂ star energy plus a
//! penalty on negative ⋆₁, Mullen et al. 2011).
//! The algebra: [`Calculus::wedge`] (Hirani's primal wedge, exact Leibniz rule),
//! [`whitney`] forms (♯, ♭, Galerkin mass matrices), and [`Calculus::lie_derivative1`]
//! with the interior products on embedded surfaces.
//!
//! ```
//! use stokes_complex::{generators, CellComplex};
//! use stokes_dec::{Calculus, Dim2, D0, D1, Primal, solve::PoissonSolver};
//!
//! // −Δu = f on the unit sphere with u = z (Δ_S z = −2z)
//! let sphere = generators::icosphere(3).unwrap();
//! let calc = Calculus::<_, Dim2>::new(&sphere).unwrap();
//! let l = calc.laplacian().unwrap();            // d₀ᵀ ⋆₁ d₀, positive semidefinite
//! let m = calc.mass().unwrap();                 // ⋆₀
//! let z: Vec<f64> = sphere.positions().iter().map(|p| p[2]).collect();
//! let f = calc.form::<D0, Primal>(z.iter().map(|z| 2.0 * z).collect()).unwrap();
//! let b = &m * &f;                              // integrate f over the dual cells
//! let weights = m.matrix().diagonal().unwrap().to_vec();
//! let poisson = PoissonSolver::new(&l.to_faer().unwrap(), &weights).unwrap();
//! let u = poisson.solve(b.values()).unwrap();
//! let err = u.iter().zip(&z).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
//! assert!(err < 0.01);
//! // the same calculus, one degree up: the Hodge Laplacian on 1-forms
//! let lap1 = calc.laplace_de_rham::<D1>().unwrap();
//! assert_eq!(lap1.matrix().nrows(), sphere.num_cells(1));
//! ```
//!
//! Types carry the mathematics: d on a 0-form gives a 1-form, and feeding it to d₀ again
//! does not compile,
//!
//! ```compile_fail,E0308
//! use stokes_dec::{Calculus, Dim2, D0, Primal};
//! let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
//! let f = calc.zero_form::<D0, Primal>();
//! let df = &calc.d::<D0>().unwrap() * &f;
//! let _ = &calc.d::<D0>().unwrap() * &df; // d₀ of a 1-form
//! ```
//!
//! ```
//! use stokes_dec::{Calculus, Dim2, D0, D1, Primal};
//! let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
//! let f = calc.zero_form::<D0, Primal>();
//! let df = &calc.d::<D0>().unwrap() * &f;
//! let _ddf = &calc.d::<D1>().unwrap() * &df; // d₁ of a 1-form: a 2-form
//! ```
//!
//! and there is no codifferential of a 0-form:
//!
//! ```compile_fail,E0277
//! use stokes_dec::{Calculus, Dim2, D0};
//! let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
//! let _ = calc.codifferential::<D0>();
//! ```
//!
//! ```
//! use stokes_dec::{Calculus, Dim2, D1};
//! let calc = Calculus::<_, Dim2>::new(stokes_complex::generators::icosphere(1).unwrap()).unwrap();
//! let _ = calc.codifferential::<D1>().unwrap();
//! ```
//!
//! # Conventions (compare with PyDEC, libigl, DGtal)
//!
//! | quantity | stokes | PyDEC | libigl | DGtal |
//! |---|---|---|---|---|
//! | dₖ | ∂ₖ₊₁ᵀ, edges oriented low → high vertex | same | — | same (Khalimsky orientation) |
//! | ⋆ₖ | diag(\|⋆σ\|/\|σ\|), circumcentric signed | same | — | same on grids |
//! | L = d₀ᵀ⋆₁d₀ | positive semidefinite | same | `cotmatrix` = −L | — |
//! | Δₖ = dδ + δd | positive semidefinite | same sign | — | DGtal's `laplace` is −Δ |
//! | mass | ⋆₀ (dual areas) | same | `massmatrix(VORONOI)` = [`MixedVoronoi`] | — |
//!
//! See [`Calculus`] for the signs of the dual derivative, the dual Hodge star and δ.

#![warn(missing_docs)]
#![cfg_attr(docsrs, feature(doc_cfg))]
mod calculus;
pub mod cotan;
mod deflation;
mod degree;
mod dual;
mod error;
mod form;
mod geometry;
mod graph_laplacian;
pub mod hot;
pub mod intrinsic;
pub mod intrinsic_dual;
pub mod lie;
mod matrix;
mod named;
mod operator;
pub mod ordering;
pub mod par;
mod per_degree;
pub mod solve;
pub mod spectrum;
pub mod triangle;
pub mod wedge;
mod weighted;
pub mod whitney;

pub use calculus::{Calculus, N0Complement};
pub use degree::{
    D0, D1, D2, D3, Degree, Dim1, Dim2, Dim3, Dimension, Dual, InDim, Pred, Primal, Primality, Succ,
};
pub use dual::{
    Barycentric, Circumcentric, DualStructure, MixedVoronoi, Volumes, circumcentric_reference,
};
pub use error::DecError;
pub use form::{Dual0, Dual1, Dual2, Dual3, Form, Primal0, Primal1, Primal2, Primal3};
pub use geometry::{Geometry, Intrinsic, LocalSimplex, local_simplex};
pub use hot::{Hot, HotOptions, HotReport};
pub use intrinsic::{IntrinsicLaplacian, IntrinsicTriangulation, intrinsic_delaunay_laplacian};
pub use intrinsic_dual::IntrinsicDelaunay;
pub use matrix::Matrix;
pub use named::{
    BUILTINS, Builtin, CellIndex, FORM_BUILTINS, FORM_OPERATOR_NAMES, FormBuiltin, NamedOperator,
    OPERATOR_NAMES, OperatorBuilder, VERTEX_OPERATOR_NAMES,
};
pub use operator::{Operator, Space};
pub use per_degree::PerDegree;
pub use wedge::WedgeDegree;
pub use weighted::{Weighted, weighted_circumcenter, weighted_reference};
pub use whitney::{TangentFrame, Triangles, WhitneyFace};
