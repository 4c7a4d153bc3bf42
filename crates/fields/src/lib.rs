//! # stokes-fields
//!
//! Metrics that change and the fields that live on them: discrete surface Ricci flow to
//! prescribed cone curvature with its flat layout, the Levi-Civita connection, parallel
//! transport and holonomy, and direction and cross fields with prescribed or automatically
//! placed singularities.
//!
//! ## Ricci flow ([`ricci`])
//!
//! A flat metric with prescribed cones (K̄ = λπ/2 for λ quarter turns) in the conformal class
//! of the input, by Newton's method on the convex discrete Yamabe energy with Ptolemy flips,
//! and its layout in the plane:
//!
//! ```
//! use stokes_complex::{generators, EdgeLengths};
//! use stokes_fields::ricci::{ricci_flow, RicciOptions};
//! let torus = generators::torus(2.0, 0.7, 24, 12).unwrap();
//! let lengths = EdgeLengths::from_embedding(&torus).unwrap();
//! // χ = 0: the flat target needs no cones
//! let flat = ricci_flow(torus.complex(), &lengths, &[], &RicciOptions::default(), |e| {
//!     eprintln!("iteration {}: max |K − K̄| = {:e}", e.iteration, e.max_curvature_error)
//! })
//! .unwrap();
//! assert!(flat.max_curvature_error() < 1e-10 && flat.iterations() <= 15);
//! let layout = flat.layout().unwrap(); // per-corner (u, v), the torus cut open
//! assert_eq!(layout.uv().len(), 3 * flat.faces().len());
//! ```

pub mod connection;
pub mod crossfield;
pub mod direction;
pub mod error;
pub mod index;
pub mod ricci;
pub mod trivial;

pub use connection::Connection;
pub use direction::DirectionField;
pub use error::FieldsError;
pub use index::Singularity;
