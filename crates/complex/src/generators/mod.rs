//! The standard spaces as complexes: planar patches, closed surfaces of every genus, the
//! non-orientable surfaces, a triangulated cube and digital (voxel) solids.
//!
//! Every generator documents its vertex and face numbering, its orientation and its exact cell
//! counts (n₀, n₁, n₂[, n₃]) as formulas in its parameters, and validates every parameter
//! with [`ComplexError::InvalidParameter`] instead of panicking.
//!
//! | generator | space | χ | orientable | boundary loops |
//! |---|---|---|---|---|
//! | [`grid`] | rectangle | 1 | yes | 1 |
//! | [`disk`] | unit disk | 1 | yes | 1 |
//! | [`annulus`] | annulus | 0 | yes | 2 |
//! | [`sphere_tetrahedron`], [`octahedron`], [`icosphere`], [`cube_sphere`] | sphere | 2 | yes | 0 |
//! | [`torus`] | torus | 0 | yes | 0 |
//! | [`genus_surface`] | closed surface of genus g | 2 − 2g | yes | 0 |
//! | [`mobius_strip`] | Möbius strip | 0 | no | 1 |
//! | [`klein_bottle`] | Klein bottle | 0 | no | 0 |
//! | [`projective_plane`] | real projective plane | 1 | no | 0 |
//! | [`cube_tetrahedra`] | solid cube (tetrahedra) | 1 | yes | — |
//! | [`voxel_ball`], [`voxel_torus`] | solid ball / solid torus (voxels) | 1 / 0 | — | — |
//!
//! ```
//! use stokes_complex::{generators, CellComplex};
//! let g2 = generators::genus_surface(2, 1).unwrap();
//! assert_eq!(g2.euler_characteristic(), -2);
//! let rp2 = generators::projective_plane(0).unwrap();
//! assert_eq!(rp2.cell_counts(), vec![6, 15, 10]);
//! ```

mod closed;
mod nonorientable;
mod planar;
mod solid;
#[cfg(test)]
mod tests;

pub use closed::{
    cube_sphere, cube_sphere_with, genus_surface, icosphere, octahedron, sphere_tetrahedron,
    staggered_torus, torus,
};
pub use nonorientable::{klein_bottle, mobius_strip, projective_plane};
pub use planar::{annulus, disk, grid};
pub use solid::{cube_tetrahedra, voxel_ball, voxel_torus};

use crate::{ComplexError, Embedded, SurfaceMesh};
use std::collections::HashMap;
use std::fmt::Display;

/// The largest number of corners (half-edges, simplex vertex slots) a generator may produce:
/// indices of every kind must fit in 32 bits.
const MAX_CORNERS: u64 = u32::MAX as u64 - 1;

/// The error for parameter `name` with value `value`.
fn invalid(name: &'static str, value: impl Display, reason: &'static str) -> ComplexError {
    ComplexError::InvalidParameter {
        name,
        value: value.to_string(),
        reason,
    }
}

/// Requires `value ≥ min`.
fn at_least(
    name: &'static str,
    value: usize,
    min: usize,
    reason: &'static str,
) -> Result<(), ComplexError> {
    if value < min {
        return Err(invalid(name, value, reason));
    }
    Ok(())
}

/// Requires a positive finite number.
fn positive(name: &'static str, value: f64) -> Result<(), ComplexError> {
    if !(value.is_finite() && value > 0.0) {
        return Err(invalid(name, value, "must be positive and finite"));
    }
    Ok(())
}

/// Requires that `corners` (computed with checked arithmetic) fits the 32-bit index range;
/// blames parameter `name`.
fn fits(name: &'static str, value: usize, corners: Option<u64>) -> Result<(), ComplexError> {
    match corners {
        Some(c) if c <= MAX_CORNERS => Ok(()),
        _ => Err(invalid(
            name,
            value,
            "too large: the complex would exceed 32-bit cell indices",
        )),
    }
}

/// `a · b · k` in u64, `None` on overflow.
fn product(a: usize, b: usize, k: u64) -> Option<u64> {
    (a as u64).checked_mul(b as u64)?.checked_mul(k)
}

/// The larger of two named parameters (the one to blame for a size overflow).
fn larger(a: (&'static str, usize), b: (&'static str, usize)) -> (&'static str, usize) {
    if a.1 >= b.1 { a } else { b }
}

/// A triangle surface with positions.
fn triangle_mesh(
    tris: &[[u32; 3]],
    positions: Vec<[f64; 3]>,
) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    let mesh = SurfaceMesh::from_triangles(positions.len(), tris)?;
    Embedded::new(mesh, positions)
}

/// The 1→4 subdivision of a triangle list over `n_vertices` vertices.
///
/// Every edge gets a midpoint vertex, numbered from `n_vertices` on in order of first
/// appearance (faces in order, the edges of face [a, b, c] in the order ab, bc, ca). Face
/// f = [a, b, c] becomes faces 4f..4f+4 = [a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca],
/// all with the orientation of f.
struct Subdivision {
    tris: Vec<[u32; 3]>,
    /// The endpoints of the edge each new vertex is the midpoint of.
    midpoints: Vec<[u32; 2]>,
    /// (lower, higher) endpoint → midpoint vertex.
    index: HashMap<(u32, u32), u32>,
}

impl Subdivision {
    fn new(n_vertices: usize, tris: &[[u32; 3]]) -> Self {
        let mut s = Subdivision {
            tris: Vec::with_capacity(4 * tris.len()),
            midpoints: Vec::with_capacity(3 * tris.len() / 2 + 1),
            index: HashMap::with_capacity(3 * tris.len() / 2 + 1),
        };
        for &[a, b, c] in tris {
            let ab = s.midpoint(n_vertices, a, b);
            let bc = s.midpoint(n_vertices, b, c);
            let ca = s.midpoint(n_vertices, c, a);
            s.tris
                .extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
        s
    }

    fn midpoint(&mut self, n_vertices: usize, a: u32, b: u32) -> u32 {
        let key = (a.min(b), a.max(b));
        let next = (n_vertices + self.midpoints.len()) as u32;
        let m = *self.index.entry(key).or_insert(next);
        if m == next {
            self.midpoints.push([a, b]);
        }
        m
    }

    /// The midpoint vertex of edge (a, b).
    fn get(&self, a: u32, b: u32) -> u32 {
        self.index[&(a.min(b), a.max(b))]
    }
}

/// The unit vector along `p`.
fn normalize(p: [f64; 3]) -> [f64; 3] {
    let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    [p[0] / n, p[1] / n, p[2] / n]
}
