//! Closed orientable surfaces: spheres, the torus, surfaces of any genus.

use super::triangle_mesh;
use super::{Subdivision, at_least, fits, invalid, larger, normalize, positive, product};
use crate::{ComplexError, Embedded, SurfaceMesh};
use std::collections::HashMap;
use std::f64::consts::TAU;

/// The UV torus with radii `major` (centre of the tube to the z axis) and `minor` (the tube),
/// around the z axis.
///
/// **Construction.** The parametrisation
/// p(u, v) = ((R + r cos v) cos u, (R + r cos v) sin u, r sin v) sampled at
/// u = 2πi/n_major, v = 2πj/n_minor; each parameter square is cut along its diagonal from
/// (i, j) to (i+1, j+1).
///
/// **Numbering.** Vertex (i, j), 0 ≤ i < n_major, 0 ≤ j < n_minor, is `j + n_minor·i`. The
/// square (i, j) with corners a = (i, j), b = (i+1, j), c = (i+1, j+1), d = (i, j+1) (indices
/// mod n_major, n_minor) gives faces `2(j + n_minor·i)` = [a, b, c] and
/// `2(j + n_minor·i) + 1` = [a, c, d].
///
/// **Orientation.** ∂p/∂u × ∂p/∂v points away from the tube's core circle: every face normal
/// points outward.
///
/// **Counts.** n₀ = n_major·n_minor, n₁ = 3·n_major·n_minor, n₂ = 2·n_major·n_minor; χ = 0.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] unless 0 < minor < major (finite), n_major ≥ 3,
/// n_minor ≥ 3 and the torus fits 32-bit indices.
pub fn torus(
    major: f64,
    minor: f64,
    n_major: usize,
    n_minor: usize,
) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    positive("major", major)?;
    positive("minor", minor)?;
    if minor >= major {
        return Err(invalid(
            "minor",
            minor,
            "the tube radius must be smaller than the major radius (else the torus intersects itself)",
        ));
    }
    let few = "at least 3 subdivisions are needed (fewer would repeat edges)";
    at_least("n_major", n_major, 3, few)?;
    at_least("n_minor", n_minor, 3, few)?;
    let (name, value) = larger(("n_major", n_major), ("n_minor", n_minor));
    fits(name, value, product(n_major, n_minor, 6))?;
    let (m, n) = (n_major, n_minor);
    let v = |i: usize, j: usize| ((j % n) + n * (i % m)) as u32;
    let mut positions = Vec::with_capacity(m * n);
    for i in 0..m {
        let u = TAU * i as f64 / m as f64;
        for j in 0..n {
            let w = TAU * j as f64 / n as f64;
            let rho = major + minor * w.cos();
            positions.push([rho * u.cos(), rho * u.sin(), minor * w.sin()]);
        }
    }
    let mut tris = Vec::with_capacity(2 * m * n);
    for i in 0..m {
        for j in 0..n {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    triangle_mesh(&tris, positions)
}

/// Orients every triangle of a surface that is star-shaped around the origin outward.
fn orient_outward(tris: &mut [[u32; 3]], p: &[[f64; 3]]) {
    for t in tris {
        let [a, b, c] = t.map(|v| p[v as usize]);
        let n = crate::geometry::cross(crate::geometry::sub(b, a), crate::geometry::sub(c, a));
        let s: f64 = (0..3).map(|k| n[k] * (a[k] + b[k] + c[k])).sum();
        if s < 0.0 {
            t.swap(1, 2);
        }
    }
}

/// The regular icosahedron on the unit sphere: vertices, outward triangles, and the antipode
/// of every vertex.
///
/// Vertex `4c + 2s₁ + s₂` (c ∈ {0, 1, 2}, s₁, s₂ ∈ {0, 1}) is (0, ±1, ±φ)/|·| with the
/// coordinates shifted cyclically by c places (c = 1: (±φ, 0, ±1), c = 2: (±1, ±φ, 0)), the
/// first sign − when s₁ = 1, the second when s₂ = 1; its antipode is vertex `v XOR 3`. The
/// faces are the 20 triples at mutual distance 2 (before normalisation), in lexicographic
/// order of their sorted vertices, each oriented outward.
pub(super) fn icosahedron() -> (Vec<[f64; 3]>, Vec<[u32; 3]>, Vec<u32>) {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut raw = Vec::with_capacity(12);
    for c in 0..3 {
        for s1 in [1.0, -1.0] {
            for s2 in [1.0, -1.0] {
                let p = [0.0, s1, s2 * phi];
                let mut q = [0.0; 3];
                for k in 0..3 {
                    q[(k + c) % 3] = p[k];
                }
                raw.push(q);
            }
        }
    }
    let d2 = |a: [f64; 3], b: [f64; 3]| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>();
    let adjacent = |i: usize, j: usize| (d2(raw[i], raw[j]) - 4.0).abs() < 1e-9;
    let mut tris = Vec::with_capacity(20);
    for i in 0..12 {
        for j in i + 1..12 {
            if !adjacent(i, j) {
                continue;
            }
            for k in j + 1..12 {
                if adjacent(i, k) && adjacent(j, k) {
                    tris.push([i as u32, j as u32, k as u32]);
                }
            }
        }
    }
    let positions: Vec<[f64; 3]> = raw.into_iter().map(normalize).collect();
    orient_outward(&mut tris, &positions);
    let antipode = (0..12u32).map(|v| v ^ 3).collect();
    (positions, tris, antipode)
}

/// The icosphere after `subdivisions` 1→4 steps, with the antipode of every vertex.
pub(super) fn icosphere_parts(subdivisions: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>, Vec<u32>) {
    let (mut positions, mut tris, mut antipode) = icosahedron();
    for _ in 0..subdivisions {
        let n = positions.len();
        let s = Subdivision::new(n, &tris);
        for &[a, b] in &s.midpoints {
            let (p, q) = (positions[a as usize], positions[b as usize]);
            positions.push(normalize([p[0] + q[0], p[1] + q[1], p[2] + q[2]]));
        }
        let anti: Vec<u32> = s
            .midpoints
            .iter()
            .map(|&[a, b]| s.get(antipode[a as usize], antipode[b as usize]))
            .collect();
        antipode.extend(anti);
        tris = s.tris;
    }
    (positions, tris, antipode)
}

/// The largest accepted number of icosphere (and projective plane) subdivisions.
/// The torus of revolution p(u, v) = ((major + minor cos v) cos u, (major + minor cos v) sin
/// u, minor sin v) sampled on `n_u × n_v` rings with every other ring (odd j) shifted by half
/// a step in u, triangulated so that no edge is a grid diagonal.
///
/// **Use.** For a fine enough sampling every triangle is acute, so the circumcentric ⋆₁ is
/// positive (on the plain grid torus of [`torus`] ⋆₁ vanishes on the diagonals): the mesh to
/// use where ⋆₁⁻¹ is needed (coexact solves, the Hodge decomposition).
///
/// **Numbering.** Vertex `j·n_u + i` is p(2π(i + ½(j mod 2))/n_u, 2πj/n_v); row j has the
/// faces 2(j·n_u + i) and 2(j·n_u + i) + 1, oriented so that every normal points outward.
///
/// **Counts.** n₀ = n_u·n_v, n₁ = 3·n_u·n_v, n₂ = 2·n_u·n_v; χ = 0.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] unless 0 < minor < major (finite), n_u ≥ 3 and n_v ≥ 4
/// is even (the shift must close up around the tube).
pub fn staggered_torus(
    major: f64,
    minor: f64,
    n_u: usize,
    n_v: usize,
) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    positive("major", major)?;
    positive("minor", minor)?;
    if minor >= major {
        return Err(invalid(
            "minor",
            minor,
            "the tube radius must be smaller than the major radius (else the torus intersects itself)",
        ));
    }
    if n_u < 3 {
        return Err(invalid("n_u", n_u, "at least 3 subdivisions are needed"));
    }
    if n_v < 4 || n_v % 2 != 0 {
        return Err(invalid(
            "n_v",
            n_v,
            "an even number of at least 4 rings is needed",
        ));
    }
    let (nu, nv) = (n_u, n_v);
    let id = |i: usize, j: usize| ((j % nv) * nu + (i % nu)) as u32;
    let mut pos = Vec::with_capacity(nu * nv);
    for j in 0..nv {
        for i in 0..nu {
            let u = std::f64::consts::TAU * (i as f64 + 0.5 * (j % 2) as f64) / nu as f64;
            let v = std::f64::consts::TAU * j as f64 / nv as f64;
            let rho = major + minor * v.cos();
            pos.push([rho * u.cos(), rho * u.sin(), minor * v.sin()]);
        }
    }
    let mut tris = Vec::with_capacity(2 * nu * nv);
    for j in 0..nv {
        for i in 0..nu {
            if j % 2 == 0 {
                tris.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                tris.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    Embedded::new(SurfaceMesh::from_triangles(nu * nv, &tris)?, pos)
}

pub(super) const MAX_SUBDIVISIONS: u32 = 9;

/// The unit sphere as a subdivided icosahedron.
///
/// **Construction.** The regular icosahedron inscribed in the unit sphere, subdivided
/// `subdivisions` times 1→4 (every edge split at its midpoint, every triangle into four), the
/// new vertices projected radially onto the sphere after each step.
///
/// **Numbering.** The 12 icosahedron vertices come first: vertex `4c + 2s₁ + s₂`
/// (c ∈ {0, 1, 2}, s₁, s₂ ∈ {0, 1}) is (0, ±1, ±φ)/√(1+φ²) shifted cyclically by c coordinate
/// places, with the sign of the ±1 negative when s₁ = 1 and that of ±φ when s₂ = 1 (so
/// vertex v XOR 3 is the antipode of v); its 20 faces are in lexicographic order of their
/// sorted vertices. Each step keeps the old vertices, numbers the edge midpoints after them in
/// order of first appearance (faces in order, the edges of [a, b, c] in the order ab, bc, ca),
/// and replaces face f = [a, b, c] by faces 4f..4f+4 = [a, ab, ca], [ab, b, bc],
/// [ca, bc, c], [ab, bc, ca]. The vertex set is symmetric under x ↦ −x at every level.
///
/// **Orientation.** Every face normal points outward.
///
/// **Counts.** With s = subdivisions: n₀ = 10·4ˢ + 2, n₁ = 30·4ˢ, n₂ = 20·4ˢ; χ = 2.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for more than 9 subdivisions (5 242 880 faces).
pub fn icosphere(subdivisions: u32) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    if subdivisions > MAX_SUBDIVISIONS {
        return Err(invalid(
            "subdivisions",
            subdivisions,
            "at most 9 subdivisions are supported (20·4⁹ faces)",
        ));
    }
    let (positions, tris, _) = icosphere_parts(subdivisions);
    triangle_mesh(&tris, positions)
}

/// The unit sphere as the surface of a subdivided cube projected radially: the "cube
/// sphere", whose 8 cube corners are natural cone points (angle sum 3π/2 in the flat cube
/// metric, curvature π/2 each).
///
/// **Construction.** The cube [0, n]³ with every side cut into n × n unit squares, each
/// square split into two triangles along a diagonal; lattice point p ∈ {0..n}³ goes to
/// (p/n − ½)/‖p/n − ½‖ (see [`cube_sphere_with`] for other placements).
///
/// **Numbering.** Vertices in order of first appearance over the faces below. Sides in the
/// order axis a = 0, 1, 2, and for each the side p_a = 0 then p_a = n; with (b, c) =
/// (a+1, a+2) mod 3 on the side p_a = n and (a+2, a+1) mod 3 on p_a = 0, square (i, j)
/// (i slowest, 0 ≤ i, j < n) has corners q₀ = (i, j), q₁ = (i+1, j), q₂ = (i+1, j+1),
/// q₃ = (i, j+1) in the (p_b, p_c) coordinates and gives faces [q₀, q₁, q₂], [q₀, q₂, q₃].
/// The second value lists the ids of the 8 cube corners, entry x + 2y + 4z being the corner
/// (x, y, z)·n, (x, y, z) ∈ {0, 1}³.
///
/// **Orientation.** Every face normal points outward.
///
/// **Counts.** n₀ = 6n² + 2, n₁ = 18n², n₂ = 12n²; χ = 2.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for n = 0 or a mesh too large for 32-bit indices.
///
/// ```
/// use stokes_complex::{generators, CellComplex};
/// let (s, corners) = generators::cube_sphere(3).unwrap();
/// assert_eq!(s.cell_counts(), vec![56, 162, 108]);
/// assert_eq!(s.euler_characteristic(), 2);
/// assert_eq!(corners.len(), 8);
/// ```
pub fn cube_sphere(n: usize) -> Result<(Embedded<SurfaceMesh>, [usize; 8]), ComplexError> {
    cube_sphere_with(n, |p| p.map(|t| t as f64 / n as f64))
}

/// The cube sphere of [`cube_sphere`] with the lattice points placed by `place` before the
/// projection: lattice point p ∈ {0..n}³ on the cube's surface goes to
/// (place(p) − c)/‖place(p) − c‖ with c = (½, ½, ½), so `place(p) = p/n` is [`cube_sphere`]
/// and other maps perturb the mesh (same combinatorics, numbering and corner ids).
///
/// # Errors
/// As [`cube_sphere`]; [`ComplexError::NonFiniteCoordinate`] naming the first vertex that
/// `place` puts at the centre c or at a non-finite point.
pub fn cube_sphere_with(
    n: usize,
    place: impl Fn([usize; 3]) -> [f64; 3],
) -> Result<(Embedded<SurfaceMesh>, [usize; 8]), ComplexError> {
    at_least("n", n, 1, "the cube needs at least one square per side")?;
    // corners: 3·n₂ = 36n²
    fits("n", n, product(n, n, 36))?;
    let mut ids: HashMap<[usize; 3], u32> = HashMap::with_capacity(6 * n * n + 2);
    let mut positions: Vec<[f64; 3]> = Vec::with_capacity(6 * n * n + 2);
    let mut tris: Vec<[u32; 3]> = Vec::with_capacity(12 * n * n);
    for a in 0..3 {
        for side in [0, n] {
            // (b, c, a) right-handed on the + side, swapped on the − side: outward normals
            let (b, c) = if side == n {
                ((a + 1) % 3, (a + 2) % 3)
            } else {
                ((a + 2) % 3, (a + 1) % 3)
            };
            for i in 0..n {
                for j in 0..n {
                    let mut q = [0u32; 4];
                    for (k, (di, dj)) in [(0, 0), (1, 0), (1, 1), (0, 1)].into_iter().enumerate() {
                        let mut p = [0; 3];
                        p[a] = side;
                        p[b] = i + di;
                        p[c] = j + dj;
                        q[k] = *ids.entry(p).or_insert_with(|| {
                            let x = place(p).map(|t| t - 0.5);
                            let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                            positions.push([x[0] / r, x[1] / r, x[2] / r]);
                            (positions.len() - 1) as u32
                        });
                    }
                    tris.push([q[0], q[1], q[2]]);
                    tris.push([q[0], q[2], q[3]]);
                }
            }
        }
    }
    let mut corners = [0usize; 8];
    for (k, c) in corners.iter_mut().enumerate() {
        let p = [(k & 1) * n, ((k >> 1) & 1) * n, ((k >> 2) & 1) * n];
        *c = ids[&p] as usize;
    }
    Ok((triangle_mesh(&tris, positions)?, corners))
}

/// The boundary of the regular tetrahedron inscribed in the unit sphere: the smallest
/// triangulated sphere.
///
/// **Numbering.** Vertices 0..4 at (1, 1, 1), (1, −1, −1), (−1, 1, −1), (−1, −1, 1) divided
/// by √3; faces [0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2] (face i omits vertex 3 − i).
///
/// **Orientation.** Every face normal points outward.
///
/// **Counts.** (4, 6, 4); χ = 2.
pub fn sphere_tetrahedron() -> Embedded<SurfaceMesh> {
    let s = 1.0 / 3f64.sqrt();
    let positions = vec![[s, s, s], [s, -s, -s], [-s, s, -s], [-s, -s, s]];
    let tris = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]];
    triangle_mesh(&tris, positions).expect("the tetrahedron is a valid surface")
}

/// The boundary of the regular octahedron inscribed in the unit sphere.
///
/// **Numbering.** Vertices 0..6 at +x, −x, +y, −y, +z, −z (vertex 2a + s is the unit vector
/// along axis a with sign − when s = 1). Faces: the 8 triangles with one vertex on each axis,
/// face `4s_z + 2s_y + s_x` having the vertex of sign s_x on the x axis, s_y on y, s_z on z
/// (0 for +, 1 for −), listed as (x-vertex, y-vertex, z-vertex) or its reverse, whichever is
/// outward.
///
/// **Orientation.** Every face normal points outward.
///
/// **Counts.** (6, 12, 8); χ = 2.
pub fn octahedron() -> Embedded<SurfaceMesh> {
    let positions = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let mut tris = Vec::with_capacity(8);
    for sz in 0..2u32 {
        for sy in 0..2u32 {
            for sx in 0..2u32 {
                tris.push([sx, 2 + sy, 4 + sz]);
            }
        }
    }
    orient_outward(&mut tris, &positions);
    triangle_mesh(&tris, positions).expect("the octahedron is a valid surface")
}

/// A closed orientable surface of genus `genus`: the boundary of a thickened planar domain
/// with `genus` holes.
///
/// **Construction.** With r = resolution, the planar domain D is a (2g+1)r × 3r grid of
/// squares of side 1/r, centred at the origin ([−(2g+1)/2, (2g+1)/2] × [−3/2, 3/2]), with the
/// g square holes of r × r squares in the middle row of blocks, at the odd blocks of columns
/// (block b = columns br..(b+1)r, holes at b = 1, 3, …, 2g−1). The surface is the boundary of
/// D × [−1/2, 1/2]: a bottom sheet (D at z = −1/2), a top sheet (D at z = 1/2), and vertical
/// walls of r layers along the outer boundary and every hole boundary. Every square (of a
/// sheet or a wall) is cut into two triangles. genus = 0 gives a box (a sphere).
///
/// **Numbering.** The V_D grid points of D (grid point (i, j), 0 ≤ i ≤ (2g+1)r,
/// 0 ≤ j ≤ 3r, at ((i/r) − (2g+1)/2, (j/r) − 3/2), in row-major order, j slowest, skipping
/// the points strictly inside holes) are numbered 0..V_D: bottom vertex p is p, top vertex p is
/// V_D + p. The B boundary points of D (in the same order, boundary point b) get the wall
/// vertices of levels 1..r−1 (z = l/r − 1/2): `2V_D + b(r−1) + (l−1)`. Faces: first the
/// bottom sheet, square by square (row-major over D's squares, corners a = (i, j),
/// b = (i+1, j), c = (i+1, j+1), d = (i, j+1)): [a, c, b], [a, d, c]; then the top sheet in the
/// same order: [a, b, c], [a, c, d]; then the walls: for every boundary edge p → q of D
/// (square by square, the sides bottom, right, top, left of each square, oriented
/// counter-clockwise around the square) and level l = 0..r: [p_l, q_l, q_{l+1}],
/// [p_l, q_{l+1}, p_{l+1}].
///
/// **Orientation.** Every face normal points out of the solid D × [−1/2, 1/2], whose volume
/// is 5g + 3.
///
/// **Counts.** With r = resolution: n₀ = 2(9g + 7)r² + 2 − 2g, n₁ = 6(9g + 7)r²,
/// n₂ = 4(9g + 7)r²; χ = 2 − 2g.
///
/// # Errors
/// [`ComplexError::InvalidParameter`] for resolution = 0 or a surface too large for 32-bit
/// indices.
///
/// ```
/// use stokes_complex::{generators, CellComplex};
/// let s = generators::genus_surface(3, 2).unwrap();
/// assert_eq!(s.cell_counts(), vec![2 * 34 * 4 + 2 - 6, 6 * 34 * 4, 4 * 34 * 4]);
/// assert_eq!(s.euler_characteristic(), -4);
/// ```
pub fn genus_surface(
    genus: usize,
    resolution: usize,
) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    at_least(
        "resolution",
        resolution,
        1,
        "at least one square per unit is needed",
    )?;
    // corners: 3·n₂ = 12(9g + 7)r²
    let corners = (genus as u64)
        .checked_mul(9)
        .and_then(|x| x.checked_add(7))
        .and_then(|x| x.checked_mul(12))
        .and_then(|x| x.checked_mul(resolution as u64))
        .and_then(|x| x.checked_mul(resolution as u64));
    let (name, value) = if genus >= resolution {
        ("genus", genus)
    } else {
        ("resolution", resolution)
    };
    fits(name, value, corners)?;
    let (g, r) = (genus, resolution);
    let (w, h) = ((2 * g + 1) * r, 3 * r);
    let in_domain = |i: isize, j: isize| -> bool {
        if i < 0 || j < 0 || i as usize >= w || j as usize >= h {
            return false;
        }
        let (i, j) = (i as usize, j as usize);
        let hole = (r..2 * r).contains(&j) && (i / r) % 2 == 1;
        !hole
    };
    // grid points of D
    let np = (w + 1) * (h + 1);
    let gp = |i: usize, j: usize| i + (w + 1) * j;
    let mut id = vec![u32::MAX; np];
    let mut n_d = 0u32;
    let mut planar = Vec::new();
    let scale = 1.0 / r as f64;
    let (x0, y0) = ((2 * g + 1) as f64 / 2.0, 1.5);
    for j in 0..=h {
        for i in 0..=w {
            let (ii, jj) = (i as isize, j as isize);
            if in_domain(ii - 1, jj - 1)
                || in_domain(ii, jj - 1)
                || in_domain(ii - 1, jj)
                || in_domain(ii, jj)
            {
                id[gp(i, j)] = n_d;
                n_d += 1;
                planar.push([i as f64 * scale - x0, j as f64 * scale - y0]);
            }
        }
    }
    let n_d = n_d as usize;
    // boundary edges of D, counter-clockwise around their square
    let mut bedges: Vec<(usize, usize)> = Vec::new();
    let mut squares: Vec<[usize; 4]> = Vec::new();
    for j in 0..h {
        for i in 0..w {
            if !in_domain(i as isize, j as isize) {
                continue;
            }
            let corners = [gp(i, j), gp(i + 1, j), gp(i + 1, j + 1), gp(i, j + 1)];
            squares.push(corners.map(|c| id[c] as usize));
            let (ii, jj) = (i as isize, j as isize);
            let sides = [(ii, jj - 1), (ii + 1, jj), (ii, jj + 1), (ii - 1, jj)];
            for (s, &(ni, nj)) in sides.iter().enumerate() {
                if !in_domain(ni, nj) {
                    bedges.push((id[corners[s]] as usize, id[corners[(s + 1) % 4]] as usize));
                }
            }
        }
    }
    let mut on_boundary = vec![false; n_d];
    for &(p, q) in &bedges {
        on_boundary[p] = true;
        on_boundary[q] = true;
    }
    let mut bindex = vec![u32::MAX; n_d];
    let mut nb = 0u32;
    for (b, _) in bindex.iter_mut().zip(&on_boundary).filter(|(_, on)| **on) {
        *b = nb;
        nb += 1;
    }
    let vid = |p: usize, l: usize| -> u32 {
        if l == 0 {
            p as u32
        } else if l == r {
            (n_d + p) as u32
        } else {
            (2 * n_d + bindex[p] as usize * (r - 1) + (l - 1)) as u32
        }
    };
    let mut positions = Vec::with_capacity(2 * n_d + nb as usize * (r - 1));
    for z in [-0.5, 0.5] {
        positions.extend(planar.iter().map(|&[x, y]| [x, y, z]));
    }
    let mut wall_pos = vec![[0.0; 3]; nb as usize * (r - 1)];
    for (p, &b) in bindex.iter().enumerate() {
        if b == u32::MAX {
            continue;
        }
        for l in 1..r {
            let [x, y] = planar[p];
            wall_pos[b as usize * (r - 1) + (l - 1)] = [x, y, l as f64 / r as f64 - 0.5];
        }
    }
    positions.extend(wall_pos);
    let mut tris = Vec::with_capacity(4 * squares.len() + 2 * r * bedges.len());
    for &[a, b, c, d] in &squares {
        let [a, b, c, d] = [a, b, c, d].map(|p| vid(p, 0));
        tris.push([a, c, b]);
        tris.push([a, d, c]);
    }
    for &[a, b, c, d] in &squares {
        let [a, b, c, d] = [a, b, c, d].map(|p| vid(p, r));
        tris.push([a, b, c]);
        tris.push([a, c, d]);
    }
    for &(p, q) in &bedges {
        for l in 0..r {
            tris.push([vid(p, l), vid(q, l), vid(q, l + 1)]);
            tris.push([vid(p, l), vid(q, l + 1), vid(p, l + 1)]);
        }
    }
    triangle_mesh(&tris, positions)
}
