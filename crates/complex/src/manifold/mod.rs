//! Local manifold tests: where a complex fails to be a manifold (with boundary), found from
//! the links of its vertices and edges, orientation aside.
//!
//! A polyhedron is an n-manifold with boundary exactly where the link of every vertex is an
//! (n−1)-sphere or an (n−1)-disk (Rourke and Sanderson, *Introduction to Piecewise-Linear
//! Topology*, 1972, ch. 2); for n ≤ 3 this is checked locally, from the cells around each
//! vertex and edge:
//!
//! | complex | test | defects |
//! |---|---|---|
//! | [`BinaryVolume`](crate::BinaryVolume), the union of its closed voxels | the 2×2 voxels around each lattice edge, the 2×2×2 around each lattice vertex | [`VoxelDefect`] |
//! | [`SimplicialComplex`](crate::SimplicialComplex) of dimension 3 | triangle links (≤ 2 points), edge links (a circle or an arc), vertex links (a 2-sphere or a disk) | [`LinkDefect`] |
//! | [`PolygonComplex`](crate::PolygonComplex) | every edge in ≤ 2 faces, the faces at every vertex one fan | [`SurfaceDefect`] |
//!
//! Orientation plays no part: a surface whose faces are inconsistently oriented is still a
//! manifold ([`CellComplex::orientation`](crate::CellComplex::orientation) reports the
//! orientation).

mod polygon;
mod tetrahedral;
mod voxel;

pub use polygon::SurfaceDefect;
pub use tetrahedral::LinkDefect;
pub use voxel::VoxelDefect;
