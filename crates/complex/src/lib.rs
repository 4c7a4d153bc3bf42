//! # stokes-complex
//!
//! Cell complexes with exact signed incidence, for discrete exterior calculus.
//!
//! Every complex type implements [`CellComplex`]: cell counts per degree and the boundary
//! operators ∂ₖ as sparse {−1, 0, +1} matrices ([`Incidence`]), from which the coboundary, the
//! Euler characteristic, connected components, orientability and boundary loops are derived.
//! Geometry is separate: [`Embedding`] (positions) and [`EdgeLengths`] (an intrinsic metric).
//!
//! | type | what |
//! |---|---|
//! | [`SimplicialComplex`] | any simplicial complex of dimension ≤ 3, manifold or not (graphs, triangle complexes, tetrahedral meshes) |
//! | [`PolygonComplex`] | any polygon 2-complex, manifold or not (for dirty meshes) |
//! | [`SurfaceMesh`] | a 2-manifold polygon surface with half-edges, one-rings and boundary loops in order |
//! | [`CubicalComplex`] | pixel and voxel grids and their subcomplexes, Khalimsky coordinates |
//! | [`DigitalSurface`] | the boundary of a voxel set as a closed quad surface |
//! | [`Embedded`] | any of them with vertex positions |
//!
//! Where a complex fails to be a manifold (with boundary), orientation aside, is found from
//! local links: [`BinaryVolume::manifold_defects`], [`SimplicialComplex::link_defects`],
//! [`PolygonComplex::manifold_defects`].
//!
//! Readers and writers for OBJ, PLY, OFF, MEDIT `.mesh`, Matrix Market and DGtal `.vol` are in
//! [`io`]; PNG/PGM/PPM images behind the `image` feature; Delaunay triangulations behind the
//! `delaunay` feature; the standard spaces in [`generators`]; mesh repair (welding, non-manifold
//! splitting, orientation, hole filling) in [`repair`](mod@repair).
//!
//! ```
//! use stokes_complex::{generators, CellComplex, check_boundary_of_boundary};
//!
//! let torus = generators::torus(2.0, 0.5, 24, 12).unwrap();
//! assert_eq!(torus.cell_counts(), vec![288, 864, 576]);
//! assert_eq!(torus.euler_characteristic(), 0);
//! check_boundary_of_boundary(&torus).unwrap(); // ∂∂ = 0, exactly
//!
//! let klein = generators::klein_bottle(8, 6).unwrap();
//! assert!(!klein.orientation().is_orientable());
//! ```

#![warn(missing_docs)]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod cell_complex;
mod cubical;
#[cfg(feature = "delaunay")]
#[cfg_attr(docsrs, doc(cfg(feature = "delaunay")))]
pub mod delaunay;
mod digital;
mod error;
mod faces;
pub mod generators;
mod geometry;
mod graph;
mod incidence;
pub mod input;
pub mod io;
mod manifold;
mod polygonal;
pub mod random;
pub mod raster;
pub mod repair;
pub mod report;
mod simplicial;
mod surface;

pub use cell_complex::{
    BoundaryLoop, CellComplex, CellShape, Components, Orientation, check_boundary_of_boundary,
};
pub use cubical::CubicalComplex;
pub use digital::{Adjacency, BinaryVolume, DigitalSurface, Surfel};
pub use error::ComplexError;
pub use faces::FaceList;
pub use geometry::{EdgeLengths, Embedded, Embedding, check_finite};
pub use graph::Graph;
pub use incidence::Incidence;
pub use input::InputError;
pub use manifold::{LinkDefect, SurfaceDefect, VoxelDefect};
pub use polygonal::PolygonComplex;
pub use raster::Image;
pub use repair::{RepairOptions, RepairReport, Repaired, repair};
pub use simplicial::SimplicialComplex;
pub use surface::{NONE, SurfaceMesh};
