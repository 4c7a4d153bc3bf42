//! Solids: a tetrahedral cube and digital (voxel) balls and tori.

use super::{at_least, fits, invalid, positive};
use crate::{BinaryVolume, ComplexError, Embedded, SimplicialComplex};

/// The permutations of the three axes, with their signs.
const PERMUTATIONS: [([usize; 3], i8); 6] = [
    ([0, 1, 2], 1),
    ([0, 2, 1], -1),
    ([1, 0, 2], -1),
    ([1, 2, 0], 1),
    ([2, 0, 1], 1),
    ([2, 1, 0], -1),
];

/// The cube [0, size]³ cut into n³ small cubes and each of them into 6 tetrahedra around its
/// main diagonal (the Freudenthal–Kuhn triangulation).
///
/// **Construction.** The small cube with lowest corner (i, j, k) (0 ≤ i, j, k < n) is cut into
/// the 6 tetrahedra v₀, v₀ + e_σ₀, v₀ + e_σ₀ + e_σ₁, v₀ + e₀ + e₁ + e₂ for the 6 permutations
/// σ of the axes, in the order (0,1,2), (0,2,1), (1,0,2), (1,2,0), (2,0,1), (2,1,0); for the odd
/// permutations the two middle vertices are swapped. Every square of the grid gets the diagonal
/// from its lowest to its highest corner on both sides, so the tetrahedra fit together.
///
/// **Numbering.** Vertex (i, j, k), 0 ≤ i, j, k ≤ n, is `i + (n+1)(j + (n+1)k)`, at
/// size·(i, j, k)/n. Tetrahedron `6(i + n(j + n·k)) + p` is the one of permutation p in the
/// small cube (i, j, k). Edges and triangles as [`SimplicialComplex`] numbers them.
///
/// **Orientation.** Every tetrahedron is positively oriented: its vertex tuple in order has
/// positive signed volume det(p₁ − p₀, p₂ − p₀, p₃ − p₀)/6 = size³/(6n³).
///
/// **Counts.** n₀ = (n+1)³, n₁ = 7n³ + 9n² + 3n (grid edges 3n(n+1)², square diagonals
/// 3n²(n+1), cube diagonals n³), n₂ = 12n³ + 6n² (2 per grid square, 6 inside each cube),
/// n₃ = 6n³; χ = 1; 12n² boundary triangles.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for n = 0, a size that is not positive and finite, or
/// a complex too large for 32-bit indices.
///
/// ```
/// use stokes_complex::{generators, CellComplex};
/// let c = generators::cube_tetrahedra(2, 1.0).unwrap();
/// assert_eq!(c.cell_counts(), vec![27, 98, 120, 48]);
/// assert_eq!(c.euler_characteristic(), 1);
/// ```
pub fn cube_tetrahedra(n: usize, size: f64) -> Result<Embedded<SimplicialComplex>, ComplexError> {
    at_least("n", n, 1, "at least one cube is needed")?;
    positive("size", size)?;
    // 4 corners per tetrahedron, 24n³ in all, bounds every cell count
    let corners = (n as u64)
        .checked_mul(n as u64)
        .and_then(|x| x.checked_mul(n as u64))
        .and_then(|x| x.checked_mul(24));
    fits("n", n, corners)?;
    let m = n + 1;
    let v = |p: [usize; 3]| (p[0] + m * (p[1] + m * p[2])) as u32;
    let mut positions = Vec::with_capacity(m * m * m);
    for k in 0..m {
        for j in 0..m {
            for i in 0..m {
                positions.push([i, j, k].map(|x| size * x as f64 / n as f64));
            }
        }
    }
    let mut tets = Vec::with_capacity(6 * n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let p0 = [i, j, k];
                for &(s, sign) in &PERMUTATIONS {
                    let mut p1 = p0;
                    p1[s[0]] += 1;
                    let mut p2 = p1;
                    p2[s[1]] += 1;
                    let p3 = [i + 1, j + 1, k + 1];
                    if sign > 0 {
                        tets.push([v(p0), v(p1), v(p2), v(p3)]);
                    } else {
                        tets.push([v(p0), v(p2), v(p1), v(p3)]);
                    }
                }
            }
        }
    }
    let complex = SimplicialComplex::new(positions.len(), &tets)?;
    Embedded::new(complex, positions)
}

/// The largest accepted side of a voxel volume.
const MAX_SIDE: usize = 1024;

fn check_side(n: usize) -> Result<(), ComplexError> {
    at_least("n", n, 1, "the volume needs at least one voxel")?;
    if n > MAX_SIDE {
        return Err(invalid(
            "n",
            n,
            "at most 1024 voxels per side are supported",
        ));
    }
    Ok(())
}

/// The centre of voxel (x, y, z) relative to the centre of an n³ volume, in voxel units.
fn offset(n: usize, x: usize, y: usize, z: usize) -> [f64; 3] {
    let c = n as f64 / 2.0;
    [x, y, z].map(|t| t as f64 + 0.5 - c)
}

/// A digital ball: the voxels of an n × n × n volume whose centre lies within radius·n/2 of
/// the centre of the volume (Gauss digitisation; radius 1 touches the faces of the volume).
///
/// Voxel (x, y, z) is the unit cube [x, x+1] × [y, y+1] × [z, z+1]; the volume's centre is
/// (n/2, n/2, n/2). The set is symmetric under the 48 symmetries of the cube. Its
/// [`DigitalSurface`](crate::DigitalSurface) is a sphere (χ = 2, connected) under both
/// adjacencies and its solid [`CubicalComplex`](crate::CubicalComplex)
/// ([`BinaryVolume::to_cubical`]) has χ = 1. This is checked, not proved: the tests cover all
/// n ≤ 24 with radii in steps of 1/10, and a sweep of all n ≤ 40 with radii in steps of 1/40
/// found no exception.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for n = 0 or n > 1024, a radius outside (0, 1], or a
/// radius so small that no voxel centre is inside (for even n, radius·n/2 < √3/2).
///
/// ```
/// use stokes_complex::{generators, Adjacency, CellComplex, DigitalSurface};
/// let ball = generators::voxel_ball(8, 0.9).unwrap();
/// let s = DigitalSurface::new(&ball, 1.0, Adjacency::Object6).unwrap();
/// assert_eq!(s.euler_characteristic(), 2);
/// ```
pub fn voxel_ball(n: usize, radius: f64) -> Result<BinaryVolume, ComplexError> {
    check_side(n)?;
    if !(radius.is_finite() && radius > 0.0 && radius <= 1.0) {
        return Err(invalid(
            "radius",
            radius,
            "must be in (0, 1] (a fraction of half the volume side)",
        ));
    }
    let r = radius * n as f64 / 2.0;
    let vol = BinaryVolume::from_fn([n; 3], |x, y, z| {
        let p = offset(n, x, y, z);
        p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= r * r
    })?;
    if vol.count() == 0 {
        return Err(invalid(
            "radius",
            radius,
            "no voxel centre lies inside the ball",
        ));
    }
    Ok(vol)
}

/// A digital solid torus around the z axis through the centre of an n × n × n volume: the
/// voxels whose centre p satisfies (√(p_x² + p_y²) − R)² + p_z² ≤ r² (coordinates relative to
/// the volume's centre (n/2, n/2, n/2)), with R = major·n/2 and r = minor·n/2.
///
/// Voxel (x, y, z) is the unit cube [x, x+1] × [y, y+1] × [z, z+1]. The tube radius r and the
/// hole radius R − r must be at least one voxel; then its
/// [`DigitalSurface`](crate::DigitalSurface) is a torus (χ = 0, connected) under both
/// adjacencies and its solid [`CubicalComplex`](crate::CubicalComplex)
/// ([`BinaryVolume::to_cubical`]) has χ = 0. This is checked, not proved: the tests cover
/// n ≤ 40 with radii in steps of 1/10, and a sweep of all n ≤ 64 with radii in steps of 1/100
/// found other topologies only for tubes or holes thinner than 0.86 voxels (about √3/2, below
/// which a ball may contain no voxel centre).
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for n = 0 or n > 1024, radii that are not finite with
/// 0 < minor < major and major + minor ≤ 1, a tube radius minor·n/2 below one voxel, or a
/// hole radius (major − minor)·n/2 below one voxel.
///
/// ```
/// use stokes_complex::{generators, Adjacency, CellComplex, DigitalSurface};
/// let t = generators::voxel_torus(24, 0.6, 0.3).unwrap();
/// let s = DigitalSurface::new(&t, 1.0, Adjacency::Object6).unwrap();
/// assert_eq!(s.euler_characteristic(), 0);
/// ```
pub fn voxel_torus(n: usize, major: f64, minor: f64) -> Result<BinaryVolume, ComplexError> {
    check_side(n)?;
    positive("major", major)?;
    positive("minor", minor)?;
    if minor >= major {
        return Err(invalid(
            "minor",
            minor,
            "the tube radius must be smaller than the major radius",
        ));
    }
    if major + minor > 1.0 {
        return Err(invalid(
            "major",
            major,
            "major + minor must be at most 1 (the torus must fit in the volume)",
        ));
    }
    let half = n as f64 / 2.0;
    let (big, small) = (major * half, minor * half);
    if small < MIN_FEATURE {
        return Err(invalid(
            "minor",
            minor,
            "the tube radius minor·n/2 must be at least one voxel",
        ));
    }
    if big - small < MIN_FEATURE {
        return Err(invalid(
            "major",
            major,
            "the hole radius (major − minor)·n/2 must be at least one voxel",
        ));
    }
    BinaryVolume::from_fn([n; 3], |x, y, z| {
        let p = offset(n, x, y, z);
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt() - big;
        rho * rho + p[2] * p[2] <= small * small
    })
}

/// The smallest tube and hole radius (in voxels) of [`voxel_torus`].
const MIN_FEATURE: f64 = 1.0;
