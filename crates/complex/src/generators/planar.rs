//! Planar patches in z = 0: rectangle, disk, annulus.

use super::{at_least, fits, larger, positive, product, triangle_mesh};
use crate::{ComplexError, Embedded, SurfaceMesh};
use std::f64::consts::TAU;

/// A triangulated rectangle `[0, width] × [0, height]` in the plane z = 0.
///
/// **Construction.** An `nx × ny` grid of equal squares, each cut along its diagonal from its
/// lower-left to its upper-right corner.
///
/// **Numbering.** Vertex (i, j), for 0 ≤ i ≤ nx, 0 ≤ j ≤ ny, is `i + (nx+1)·j`, at
/// (width·i/nx, height·j/ny, 0). The square (i, j) with corners a = (i, j), b = (i+1, j),
/// c = (i+1, j+1), d = (i, j+1) gives faces `2(i + nx·j)` = [a, b, c] and `2(i + nx·j) + 1` =
/// [a, c, d].
///
/// **Orientation.** Every face is counter-clockwise seen from +z (normal +z); the boundary
/// loop runs counter-clockwise.
///
/// **Counts.** n₀ = (nx+1)(ny+1), n₁ = 3·nx·ny + nx + ny, n₂ = 2·nx·ny; χ = 1, one boundary
/// loop of 2(nx+ny) edges. An interior vertex has the 6 neighbours (i+1, j), (i+1, j+1),
/// (i, j+1), (i−1, j), (i−1, j−1), (i, j−1).
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for nx or ny = 0, a width or height that is not
/// positive and finite, or a grid too large for 32-bit indices.
///
/// ```
/// use stokes_complex::{generators, CellComplex};
/// let g = generators::grid(4, 3, 2.0, 1.5).unwrap();
/// assert_eq!(g.cell_counts(), vec![20, 43, 24]);
/// assert_eq!(g.boundary_loops().len(), 1);
/// ```
pub fn grid(
    nx: usize,
    ny: usize,
    width: f64,
    height: f64,
) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    at_least("nx", nx, 1, "a grid needs at least one square per row")?;
    at_least("ny", ny, 1, "a grid needs at least one square per column")?;
    positive("width", width)?;
    positive("height", height)?;
    let (name, value) = larger(("nx", nx), ("ny", ny));
    // (nx+1)(ny+1) ≤ 4·nx·ny: the corners bound everything
    fits(name, value, product(nx, ny, 6))?;
    let v = |i: usize, j: usize| (i + (nx + 1) * j) as u32;
    let mut positions = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            positions.push([
                width * i as f64 / nx as f64,
                height * j as f64 / ny as f64,
                0.0,
            ]);
        }
    }
    let mut tris = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    triangle_mesh(&tris, positions)
}

/// The unit disk in the plane z = 0, triangulated by rings.
///
/// **Construction.** A centre vertex and `n_rings` concentric rings of `n_sectors` vertices
/// each (ring r at radius r/n_rings, vertex k of a ring at angle 2πk/n_sectors). The centre
/// is joined to the first ring by a fan of triangles; consecutive rings are joined by quads
/// cut along the diagonal from (r, k) to (r+1, k+1).
///
/// **Numbering.** The centre is vertex 0; vertex k of ring r (1 ≤ r ≤ n_rings,
/// 0 ≤ k < n_sectors) is `1 + (r−1)·n_sectors + k`. Faces: first the fan, face k =
/// [0, (1, k), (1, k+1)]; then for each ring r = 1..n_rings−1 and sector k, the two faces
/// [(r, k), (r+1, k), (r+1, k+1)] and [(r, k), (r+1, k+1), (r, k+1)] (sector indices mod
/// n_sectors).
///
/// **Orientation.** Counter-clockwise seen from +z; the boundary loop (the outer ring) runs
/// counter-clockwise.
///
/// **Counts.** With R = n_rings, S = n_sectors: n₀ = 1 + R·S, n₁ = (3R − 1)·S,
/// n₂ = (2R − 1)·S; χ = 1, one boundary loop of S edges.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for n_rings = 0, n_sectors < 3, or a disk too large for
/// 32-bit indices.
pub fn disk(n_rings: usize, n_sectors: usize) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    at_least("n_rings", n_rings, 1, "a disk needs at least one ring")?;
    at_least(
        "n_sectors",
        n_sectors,
        3,
        "a disk needs at least 3 sectors (fewer would repeat edges)",
    )?;
    let (name, value) = larger(("n_rings", n_rings), ("n_sectors", n_sectors));
    fits(name, value, product(n_rings, n_sectors, 6))?;
    let (rings, s) = (n_rings, n_sectors);
    let v = |r: usize, k: usize| (1 + (r - 1) * s + k % s) as u32;
    let mut positions = Vec::with_capacity(1 + rings * s);
    positions.push([0.0, 0.0, 0.0]);
    for r in 1..=rings {
        let rho = r as f64 / rings as f64;
        for k in 0..s {
            let t = TAU * k as f64 / s as f64;
            positions.push([rho * t.cos(), rho * t.sin(), 0.0]);
        }
    }
    let mut tris = Vec::with_capacity((2 * rings - 1) * s);
    for k in 0..s {
        tris.push([0, v(1, k), v(1, k + 1)]);
    }
    for r in 1..rings {
        for k in 0..s {
            let (a, b, c, d) = (v(r, k), v(r + 1, k), v(r + 1, k + 1), v(r, k + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    triangle_mesh(&tris, positions)
}

/// The annulus `inner ≤ |x| ≤ outer` in the plane z = 0.
///
/// **Construction.** `n_radial + 1` concentric rings of `n_angular` vertices (ring j at radius
/// inner + (outer − inner)·j/n_radial, vertex k at angle 2πk/n_angular), consecutive rings
/// joined by quads cut along the diagonal from (j, k) to (j+1, k+1).
///
/// **Numbering.** Vertex k of ring j (0 ≤ j ≤ n_radial, 0 ≤ k < n_angular) is
/// `j·n_angular + k`. The quad (j, k) gives faces `2(j·n_angular + k)` =
/// [(j, k), (j+1, k), (j+1, k+1)] and `2(j·n_angular + k) + 1` = [(j, k), (j+1, k+1), (j, k+1)]
/// (k + 1 taken mod n_angular).
///
/// **Orientation.** Counter-clockwise seen from +z: the outer boundary loop runs
/// counter-clockwise, the inner one clockwise.
///
/// **Counts.** With R = n_radial, A = n_angular: n₀ = (R + 1)·A, n₁ = (3R + 1)·A,
/// n₂ = 2R·A; χ = 0, two boundary loops of A edges each.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] unless 0 < inner < outer (finite), n_radial ≥ 1,
/// n_angular ≥ 3, and the annulus fits 32-bit indices.
pub fn annulus(
    inner: f64,
    outer: f64,
    n_radial: usize,
    n_angular: usize,
) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    positive("inner", inner)?;
    positive("outer", outer)?;
    if outer <= inner {
        return Err(super::invalid(
            "outer",
            outer,
            "the outer radius must exceed the inner radius",
        ));
    }
    at_least(
        "n_radial",
        n_radial,
        1,
        "an annulus needs at least one ring of quads",
    )?;
    at_least(
        "n_angular",
        n_angular,
        3,
        "an annulus needs at least 3 sectors (fewer would repeat edges)",
    )?;
    let (name, value) = larger(("n_radial", n_radial), ("n_angular", n_angular));
    fits(name, value, product(n_radial, n_angular, 6))?;
    let a = n_angular;
    let v = |j: usize, k: usize| (j * a + k % a) as u32;
    let mut positions = Vec::with_capacity((n_radial + 1) * a);
    for j in 0..=n_radial {
        let rho = inner + (outer - inner) * j as f64 / n_radial as f64;
        for k in 0..a {
            let t = TAU * k as f64 / a as f64;
            positions.push([rho * t.cos(), rho * t.sin(), 0.0]);
        }
    }
    let mut tris = Vec::with_capacity(2 * n_radial * a);
    for j in 0..n_radial {
        for k in 0..a {
            let (p, q, r, s) = (v(j, k), v(j + 1, k), v(j + 1, k + 1), v(j, k + 1));
            tris.push([p, q, r]);
            tris.push([p, r, s]);
        }
    }
    triangle_mesh(&tris, positions)
}
