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
//!
//! ## Connections and cross fields ([`connection`], [`index`], [`direction`], [`trivial`], [`crossfield`])
//!
//! The Levi-Civita connection of any edge-length metric, transport and holonomy
//! (counter-clockwise; around a vertex it is the angle defect), signed singularity indices
//! in 1/n turns, the smoothest n-direction field (Knöppel et al. 2013), trivial connections
//! (Crane, Desbrun, Schröder 2010) and Gu's (2024) flat-metric cross fields with prescribed
//! singularities Σλ = 4χ:
//!
//! ```
//! use stokes_complex::generators;
//! use stokes_fields::{Connection, Singularity};
//! use stokes_fields::crossfield::flat_metric_cross_field;
//! use stokes_fields::ricci::RicciOptions;
//! let torus = generators::torus(2.0, 0.8, 32, 16).unwrap();
//! let conn = Connection::from_embedding(&torus).unwrap();
//! // a torus with two singularities of opposite index (Gu's showcase)
//! let cones = [Singularity { vertex: 0, index: 1 }, Singularity { vertex: 264, index: -1 }];
//! let cross = flat_metric_cross_field(&conn, &cones, &RicciOptions::default()).unwrap();
//! let found = cross.field.singularities(&conn).unwrap();
//! assert_eq!(found.len(), 2);
//! assert_eq!(found.iter().map(|s| s.index).sum::<i32>(), 0); // 4χ = 0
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
