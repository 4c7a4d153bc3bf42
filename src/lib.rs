//! # stokes
//!
//! Discrete exterior calculus on cell complexes, in one dependency: this package re-exports
//! the crates of the workspace, each of which can also be used alone.
//!
//! - [`complex`] (`stokes-complex`): cell complexes with exact signed incidence, geometry,
//!   readers, writers, generators.
//! - [`dec`] (`stokes-dec`): typed forms and operators, Hodge stars, Laplacians, SPD solves.
//! - [`phasefield`] (`stokes-phasefield`): the Ambrosio–Tortorelli model.
//! - [`topology`] (`stokes-topology`): exact integer homology (Betti numbers, torsion).
//! - [`fields`] (`stokes-fields`): Ricci flow, connections, holonomy, cross fields.
//! - `viz` (`stokes-viz`, feature `viz`): a software mesh renderer, SVG plots, colour maps.
//!
//! ```
//! use stokes::complex::{generators, CellComplex};
//! use stokes::dec::{Calculus, Dim2, D0};
//! let torus = generators::torus(1.0, 0.3, 24, 12).unwrap();
//! let calc = Calculus::<_, Dim2>::new(&torus).unwrap();
//! assert_eq!(calc.d::<D0>().unwrap().matrix().nrows(), torus.num_cells(1));
//! ```

#![cfg_attr(docsrs, feature(doc_cfg))]

pub use stokes_complex as complex;
pub use stokes_dec as dec;
pub use stokes_fields as fields;
pub use stokes_phasefield as phasefield;
pub use stokes_topology as topology;
/// Pictures of fields (the `stokes-viz` crate).
#[cfg(feature = "viz")]
#[cfg_attr(docsrs, doc(cfg(feature = "viz")))]
pub use stokes_viz as viz;

/// The code blocks of README.md, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
