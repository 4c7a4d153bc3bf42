//! Fast assembly of the cotangent Laplacian and the mass matrices of a triangle mesh, straight
//! from an index list (no connectivity structure is built).
//!
//! # Conventions
//!
//! * [`CotanMatrices::laplacian`] is the *positive semidefinite* stiffness matrix
//!   `L = d₀ᵀ ⋆₁ d₀`: for an edge `ij`, `L_ij = −½(cot α_ij + cot β_ij)` (one cotangent on a
//!   boundary edge, or as many as there are triangles on a non-manifold edge) and
//!   `L_ii = −Σ_j L_ij`. libigl's `cotmatrix` is `−L`.
//! * Negative cotangents (obtuse angles, non-Delaunay meshes) are **kept**: off-diagonal
//!   entries of `L` may then be positive and the circumcentric dual areas negative. Nothing is
//!   clamped or flipped; that is the honest DEC operator of the given mesh.
//! * The pattern of `L` is exactly the edge graph plus the diagonal: an edge whose cotangents
//!   cancel keeps an explicit zero (and an isolated vertex keeps a zero diagonal entry).
//!
//! # Algorithm
//!
//! Everything is `O(#triangles + #vertices)`; there is no global triplet sort, no hash map
//! and no per-column allocation.
//!
//! 1. Validate the indices and count, per vertex `c`, the triangle edges `{c, r}` with
//!    `c < r` (three per triangle, counted at their smaller end); prefix sums turn the counts
//!    into buckets.
//! 2. One pass over the triangles computes the cotangents (one cross product, one square root
//!    and one division per triangle) and the three masses, and scatters each edge's
//!    `(larger end, ½ cot)` into the bucket of its smaller end (a counting sort).
//! 3. Each bucket (about six entries on a regular mesh) is merged: duplicates (the two
//!    triangles of an interior edge) summed, the few distinct rows sorted. This compacts the
//!    strictly lower triangle of `L` to the front of the scratch, and counts the upper
//!    entries of every column and accumulates the diagonal on the way.
//! 4. One pass over the columns in decreasing order writes the final CSC arrays in place:
//!    the diagonal and lower part of each column, and each lower entry a second time as the
//!    upper entry of its row's column. Visiting the columns in order makes the upper parts
//!    come out sorted with no further sort.
//!
//! The scratch arrays of steps 2–3 *are* the output arrays (first-touch page faults of fresh
//! memory cost as much as the arithmetic), so apart from the output the assembly needs only
//! a few arrays of one entry per vertex.

use crate::DecError;
use crate::triangle::{self, is_degenerate};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use stokes_complex::ComplexError;

/// The cotangent stiffness matrix and mass matrices of a triangle mesh, assembled straight
/// from an index list.
#[derive(Clone, Debug)]
pub struct CotanMatrices {
    /// `L = d₀ᵀ ⋆₁ d₀`, the positive semidefinite cotangent Laplacian (stiffness matrix):
    /// `L_ij = −½(cot α_ij + cot β_ij)` for an edge `ij` (one cotangent on a boundary edge),
    /// `L_ii = −Σ_j L_ij`. libigl's `cotmatrix` is `−L`.
    ///
    /// Full symmetric CSC storage, columns sorted, one entry per vertex pair that shares an
    /// edge plus the diagonal (explicit zeros from cancelling cotangents are kept, so the
    /// pattern is the edge graph). The stored matrix is exactly symmetric: both copies of an
    /// off-diagonal entry are the same floating-point number.
    pub laplacian: SparseColMat<usize, f64>,
    /// Lumped barycentric mass: `M_ii = Σ_{t∋i} |t|/3`.
    pub mass_barycentric: Vec<f64>,
    /// Mixed Voronoi mass (Meyer, Desbrun, Schröder, Barr 2003; libigl
    /// `MASSMATRIX_TYPE_VORONOI`): per triangle, if it is non-obtuse, the Voronoi areas
    /// `(1/8)(|e_ij|² cot θ_k + |e_ik|² cot θ_j)`; if it is obtuse at a vertex, that vertex gets
    /// `|t|/2` and the other two `|t|/4`. Always positive.
    pub mass_voronoi: Vec<f64>,
    /// Circumcentric dual area `⋆₀`: the signed Voronoi areas
    /// `(1/8) Σ (|e_ij|² cot θ_k + |e_ik|² cot θ_j)` over the triangles at `i`, negative
    /// contributions of obtuse triangles kept. Sums to the total area like the other two.
    pub mass_circumcentric: Vec<f64>,
}

/// What one triangle contributes, computed from positions or from edge lengths. Index `i`
/// refers to corner `i` (`sq[i]`: squared length of the edge opposite corner `i`).
#[derive(Clone, Copy, Debug)]
struct TriangleGeometry {
    cot: [f64; 3],
    sq: [f64; 3],
    area: f64,
}

#[inline(always)]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The geometry of a triangle from its corner positions. `None` if it is degenerate or not
/// finite (the caller finds out which).
#[inline(always)]
fn extrinsic_geometry(p: [[f64; 3]; 3]) -> Option<TriangleGeometry> {
    // e[i] is the edge opposite corner i, oriented around the triangle.
    let e0 = sub(p[2], p[1]);
    let e1 = sub(p[0], p[2]);
    let e2 = sub(p[1], p[0]);
    let sq = [dot(e0, e0), dot(e1, e1), dot(e2, e2)];
    // |u × v| is twice the area whichever corner's pair of edges is used, so one cross product
    // serves all three corners: cot θ_i = (u·v)/|u×v| with u, v the edges leaving corner i.
    let twice_area = {
        let c = cross(e1, e2);
        dot(c, c).sqrt()
    };
    let area = 0.5 * twice_area;
    if is_degenerate(area, sq[0].max(sq[1]).max(sq[2])) {
        return None;
    }
    let inv = 1.0 / twice_area;
    // At corner 0 the edges leaving it are e2 and −e1, so u·v = −e1·e2; likewise cyclically.
    Some(TriangleGeometry {
        cot: [-dot(e1, e2) * inv, -dot(e2, e0) * inv, -dot(e0, e1) * inv],
        sq,
        area,
    })
}

/// Why an intrinsic triangle was rejected.
enum IntrinsicFailure {
    NonFinite,
    Invalid,
    Degenerate(f64),
}

/// The geometry of a triangle from the lengths of the edges opposite its corners (area and
/// cotangents by [`crate::triangle`]).
#[inline(always)]
fn intrinsic_geometry(l: [f64; 3]) -> Result<TriangleGeometry, IntrinsicFailure> {
    if !(l[0].is_finite() && l[1].is_finite() && l[2].is_finite()) {
        return Err(IntrinsicFailure::NonFinite);
    }
    let Some(area) = triangle::area(l) else {
        // a tight inequality is a degenerate triangle of area 0, a strict violation invalid
        let s = {
            let mut s = l;
            s.sort_by(|x, y| y.total_cmp(x));
            s
        };
        return Err(if s[2] > 0.0 && s[2] - (s[0] - s[1]) == 0.0 {
            IntrinsicFailure::Degenerate(0.0)
        } else {
            IntrinsicFailure::Invalid
        });
    };
    let sq = [l[0] * l[0], l[1] * l[1], l[2] * l[2]];
    if is_degenerate(area, sq[0].max(sq[1]).max(sq[2])) {
        return Err(IntrinsicFailure::Degenerate(area));
    }
    Ok(TriangleGeometry {
        cot: triangle::cotangents_with_area(l, area),
        sq,
        area,
    })
}

/// Assembles the cotangent Laplacian and the three lumped mass matrices of a triangle mesh
/// in `R³` given by its vertex positions and an index list.
///
/// The mesh need not be manifold, oriented or connected: every triangle contributes its
/// cotangents to its three edges wherever they are. Vertices used by no triangle get a zero
/// row and column (with an explicit zero diagonal entry) and zero masses. Cotangents are
/// `cot θ = (u·v)/|u×v|` with `u`, `v` the two edge vectors leaving the corner (`|u×v|`, twice
/// the area, is the same at all three corners and computed once); negative cotangents (obtuse
/// angles) are kept.
///
/// Runs in `O(#triangles + n_vertices)` time; apart from the output it allocates two arrays
/// of one entry per vertex. Measured times: `docs/performance.md`
/// (section "Cotangent assembly", printed by `cargo bench -p stokes-dec --bench cotan`).
///
/// # Errors
/// * [`DecError::LengthMismatch`] if `positions.len() != n_vertices`.
/// * [`DecError::Complex`] with [`ComplexError::IndexOutOfRange`] for an index
///   `≥ n_vertices`, or [`ComplexError::RepeatedVertex`] for a triangle that lists a vertex
///   twice (the first bad triangle in input order).
/// * [`DecError::NonFinite`] (`what: "positions"`, the vertex) for a NaN or infinite
///   coordinate of a vertex that a triangle uses.
/// * [`DecError::DegenerateCell`] (`k: 2`, the triangle, its area) for a triangle whose area
///   is at most `1e-14` times its largest squared edge length.
pub fn assemble(
    n_vertices: usize,
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
) -> Result<CotanMatrices, DecError> {
    if positions.len() != n_vertices {
        return Err(DecError::LengthMismatch {
            what: "positions",
            expected: n_vertices,
            got: positions.len(),
        });
    }
    assemble_with(n_vertices, triangles, Extrinsic { positions })
}

/// The same as [`assemble`] from edge lengths instead of positions (the intrinsic cotangent
/// Laplacian): `corner_opposite_lengths[t][i]` is the length of the edge of triangle `t`
/// opposite its corner `i`.
///
/// Each triangle's contributions use its own three lengths; that two triangles agree on the
/// length of a shared edge is not checked. Cotangents are
/// `cot θ_i = (l_j² + l_k² − l_i²)/(4·area)` with the area from Heron's formula in Kahan's
/// stable sorted form; negative cotangents are kept.
///
/// # Errors
/// * [`DecError::LengthMismatch`] if `corner_opposite_lengths.len() != triangles.len()`.
/// * [`DecError::Complex`] for a bad index or a repeated vertex, as in [`assemble`].
/// * [`DecError::NonFinite`] (`what: "corner_opposite_lengths"`, the triangle) for a NaN or
///   infinite length.
/// * [`DecError::InvalidMetric`] (`dim: 2`) for lengths that are not positive or that
///   violate the triangle inequality strictly.
/// * [`DecError::DegenerateCell`] (`k: 2`) for a triangle whose area is at most `1e-14` times
///   its largest squared edge length (equality in the triangle inequality included).
pub fn assemble_intrinsic(
    n_vertices: usize,
    triangles: &[[u32; 3]],
    corner_opposite_lengths: &[[f64; 3]],
) -> Result<CotanMatrices, DecError> {
    if corner_opposite_lengths.len() != triangles.len() {
        return Err(DecError::LengthMismatch {
            what: "corner_opposite_lengths",
            expected: triangles.len(),
            got: corner_opposite_lengths.len(),
        });
    }
    assemble_with(
        n_vertices,
        triangles,
        Intrinsic {
            lengths: corner_opposite_lengths,
        },
    )
}

pub use crate::graph_laplacian::laplacian_from_edge_weights;

/// Where the per-triangle geometry comes from.
trait TriangleSource {
    /// The geometry of triangle `t`, or `None` if it is unusable.
    fn geometry(&self, t: usize, tri: [u32; 3]) -> Option<TriangleGeometry>;
    /// Why triangle `t` is unusable (only called after `geometry` returned `None`).
    fn error(&self, t: usize, tri: [u32; 3]) -> DecError;
}

struct Extrinsic<'a> {
    positions: &'a [[f64; 3]],
}

impl TriangleSource for Extrinsic<'_> {
    #[inline(always)]
    fn geometry(&self, _: usize, tri: [u32; 3]) -> Option<TriangleGeometry> {
        let p = self.positions;
        extrinsic_geometry([p[tri[0] as usize], p[tri[1] as usize], p[tri[2] as usize]])
    }

    #[cold]
    #[inline(never)]
    fn error(&self, t: usize, tri: [u32; 3]) -> DecError {
        let p = tri.map(|v| self.positions[v as usize]);
        for (&v, x) in tri.iter().zip(&p) {
            if !(x[0].is_finite() && x[1].is_finite() && x[2].is_finite()) {
                return DecError::NonFinite {
                    what: "positions",
                    index: v as usize,
                };
            }
        }
        let c = cross(sub(p[0], p[2]), sub(p[1], p[0]));
        DecError::DegenerateCell {
            k: 2,
            cell: t,
            volume: 0.5 * dot(c, c).sqrt(),
        }
    }
}

struct Intrinsic<'a> {
    lengths: &'a [[f64; 3]],
}

impl TriangleSource for Intrinsic<'_> {
    #[inline(always)]
    fn geometry(&self, t: usize, _: [u32; 3]) -> Option<TriangleGeometry> {
        intrinsic_geometry(self.lengths[t]).ok()
    }

    #[cold]
    #[inline(never)]
    fn error(&self, t: usize, _: [u32; 3]) -> DecError {
        match intrinsic_geometry(self.lengths[t]) {
            Err(IntrinsicFailure::NonFinite) => DecError::NonFinite {
                what: "corner_opposite_lengths",
                index: t,
            },
            Err(IntrinsicFailure::Degenerate(area)) => DecError::DegenerateCell {
                k: 2,
                cell: t,
                volume: area,
            },
            _ => DecError::InvalidMetric { simplex: t, dim: 2 },
        }
    }
}

/// Checks every index and counts, per vertex, the triangle edges at which it is the smaller
/// end. Returns the counts.
fn validate_and_count(n_vertices: usize, triangles: &[[u32; 3]]) -> Result<Vec<usize>, DecError> {
    let mut count = vec![0usize; n_vertices + 1];
    for (t, tri) in triangles.iter().enumerate() {
        let [a, b, c] = *tri;
        // One combined test on the fast path; the slow path finds the culprit.
        let max = a.max(b).max(c) as usize;
        if max >= n_vertices || a == b || b == c || a == c {
            return Err(triangle_error(n_vertices, t, *tri));
        }
        // The smallest vertex is the smaller end of two edges, the middle one of one.
        let min = a.min(b).min(c);
        let mid = a ^ b ^ c ^ min ^ (max as u32);
        count[min as usize] += 2;
        count[mid as usize] += 1;
    }
    Ok(count)
}

#[cold]
fn triangle_error(n_vertices: usize, t: usize, tri: [u32; 3]) -> DecError {
    for &v in &tri {
        if v as usize >= n_vertices {
            return ComplexError::IndexOutOfRange {
                cell: t,
                vertex: u64::from(v),
                n_vertices,
            }
            .into();
        }
    }
    let vertex = if tri[0] == tri[1] || tri[0] == tri[2] {
        tri[0]
    } else {
        tri[1]
    };
    ComplexError::RepeatedVertex { cell: t, vertex }.into()
}

/// `if cond { a } else { b }` without a branch.
#[inline(always)]
fn select(cond: bool, a: f64, b: f64) -> f64 {
    let mask = 0u64.wrapping_sub(u64::from(cond));
    f64::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
}

/// The shared pipeline.
#[inline(always)]
fn assemble_with<S: TriangleSource>(
    n_vertices: usize,
    triangles: &[[u32; 3]],
    source: S,
) -> Result<CotanMatrices, DecError> {
    let n = n_vertices;
    let n_slots = 3 * triangles.len();

    // 1. Counts per smaller end, turned into bucket ends by an inclusive prefix sum. The
    //    scatter below decrements them, leaving bucket starts behind.
    let mut bucket = validate_and_count(n, triangles)?;
    let mut running = 0usize;
    for b in bucket.iter_mut() {
        running += *b;
        *b = running;
    }
    debug_assert_eq!(running, n_slots);

    // 2. Geometry, masses, and the scatter of the strictly lower triangle into
    //    `rows`/`vals`. These two buffers become the output arrays at the end (fresh memory
    //    is expensive: first-touch page faults cost as much as the arithmetic here), so the
    //    rows are stored as `usize` from the start. They are allocated zeroed at the largest
    //    size the output can have (n + 6·#triangles): the zeroed allocation hands out
    //    untouched pages, only the part that is written is ever mapped, and the final
    //    `shrink_to_fit` returns the rest without copying anything.
    let capacity = n + 2 * n_slots;
    let mut rows = vec![0usize; capacity];
    let mut vals = vec![0f64; capacity];
    let mut diagonal = vec![0f64; n];
    let mut mass_barycentric = vec![0f64; n];
    let mut mass_voronoi = vec![0f64; n];
    let mut mass_circumcentric = vec![0f64; n];
    {
        // Slices of one known length let the compiler check a vertex index once for all
        // three per-vertex arrays.
        let mass_barycentric = &mut mass_barycentric[..n];
        let mass_voronoi = &mut mass_voronoi[..n];
        let mass_circumcentric = &mut mass_circumcentric[..n];
        let rows = &mut rows[..n_slots];
        let vals = &mut vals[..n_slots];
        let bucket = &mut bucket[..n];
        for (t, &tri) in triangles.iter().enumerate() {
            let Some(g) = source.geometry(t, tri) else {
                return Err(source.error(t, tri));
            };
            let w = [0.5 * g.cot[0], 0.5 * g.cot[1], 0.5 * g.cot[2]];
            // |e_i|² cot θ_i, the edge opposite corner i times the cotangent there.
            let sc = [g.sq[0] * g.cot[0], g.sq[1] * g.cot[1], g.sq[2] * g.cot[2]];
            let third = g.area * (1.0 / 3.0);
            let quarter = 0.25 * g.area;
            let obtuse = (g.cot[0] < 0.0) | (g.cot[1] < 0.0) | (g.cot[2] < 0.0);
            for i in 0..3 {
                let j = (i + 1) % 3;
                let k = (i + 2) % 3;
                // Edge (tri[j], tri[k]) is opposite corner i.
                let (vj, vk) = (tri[j], tri[k]);
                let (lo, hi) = (vj.min(vk) as usize, vj.max(vk) as usize);
                let slot = bucket[lo] - 1;
                bucket[lo] = slot;
                rows[slot] = hi;
                vals[slot] = w[i];

                let circ = 0.125 * (sc[j] + sc[k]);
                // Whether a triangle is obtuse, and where, is irregular on real meshes: select
                // without branching.
                let voronoi = select(obtuse, select(g.cot[i] < 0.0, 2.0 * quarter, quarter), circ);
                let v = tri[i] as usize;
                mass_barycentric[v] += third;
                mass_voronoi[v] += voronoi;
                mass_circumcentric[v] += circ;
            }
        }
    }

    // 3. Merge each bucket (duplicates summed, rows sorted) and compact it to the front;
    //    count the upper entries of every column in `col_ptr` and accumulate the diagonal
    //    `L_cc = Σ_r ½ Σ cot` over the merged values. `bucket[c]` becomes the start of column
    //    c's compacted lower part.
    let mut col_ptr = vec![0usize; n + 1];
    let mut write = 0usize;
    let mut merged = MergedBucket::default();
    for c in 0..n {
        let (start, end) = (bucket[c], bucket[c + 1]);
        bucket[c] = write;
        let (merged_rows, merged_vals) = merged.merge(&rows[start..end], &vals[start..end]);
        let mut own = 0.0;
        for (&row, &v) in merged_rows.iter().zip(merged_vals) {
            rows[write] = row;
            vals[write] = v;
            write += 1;
            col_ptr[row] += 1;
            own += v;
            diagonal[row] += v;
        }
        diagonal[c] += own;
    }
    bucket[n] = write;
    let n_lower = write;

    // 4. `col_ptr[c]` becomes the position of column c's diagonal: its upper entries go
    //    below it, filled downwards, its lower entries above it.
    let nnz = n + 2 * n_lower;
    let mut running = 0usize;
    for c in 0..n {
        let n_upper = col_ptr[c];
        col_ptr[c] = running + n_upper;
        running += n_upper + 1 + (bucket[c + 1] - bucket[c]);
    }
    col_ptr[n] = running;
    debug_assert_eq!(running, nnz);

    // 5. The final arrays, in place over the compacted lower part, columns in decreasing
    //    order. Column c is written at or after `col_ptr[c] ≥ bucket[c] + c`, and the upper
    //    entries it sends to columns r > c land at or after the start of column c + 1 ≥
    //    `bucket[c + 1] + c + 1`, so nothing unread is overwritten as long as each column's
    //    lower entries are moved last to first and its diagonal is written after them.
    //    Column r receives its upper entries from columns c < r in decreasing c, so filling
    //    downwards from the diagonal leaves them sorted, and leaves `col_ptr[r]` at the start
    //    of column r.
    for c in (0..n).rev() {
        let (start, end) = (bucket[c], bucket[c + 1]);
        let d = col_ptr[c];
        for k in (start..end).rev() {
            let r = rows[k];
            let v = -vals[k];
            let out = d + 1 + (k - start);
            rows[out] = r;
            vals[out] = v;
            let p = col_ptr[r] - 1;
            col_ptr[r] = p;
            rows[p] = c;
            vals[p] = v;
        }
        rows[d] = c;
        vals[d] = diagonal[c];
    }
    rows.truncate(nnz);
    rows.shrink_to_fit();
    vals.truncate(nnz);
    vals.shrink_to_fit();

    let symbolic = finish_symbolic(n, col_ptr, rows);
    Ok(CotanMatrices {
        laplacian: SparseColMat::new(symbolic, vals),
        mass_barycentric,
        mass_voronoi,
        mass_circumcentric,
    })
}

/// Wraps the arrays built above. Debug builds (the tests) let faer check every invariant;
/// release builds skip faer's O(nnz) re-validation, which costs as much as a tenth of the
/// whole assembly.
fn finish_symbolic(
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
) -> SymbolicSparseColMat<usize> {
    if cfg!(debug_assertions) {
        SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx)
    } else {
        // SAFETY: by construction `col_ptr` has n + 1 non-decreasing entries from 0 to
        // `row_idx.len()`; every row index is a vertex (< n), and within each column the
        // rows are strictly increasing: the upper entries come from distinct columns c < r
        // in increasing order, then the diagonal r, then the merged (hence distinct) sorted
        // lower rows > r. The debug branch above checks exactly this in the tests.
        unsafe { SymbolicSparseColMat::new_unchecked(n, n, col_ptr, None, row_idx) }
    }
}

/// Buckets up to this long (all of them on reasonable meshes) are merged in fixed arrays.
const SHORT_BUCKET: usize = 32;

/// Merges one bucket: its distinct rows in increasing order, each with the sum of its values
/// (duplicates summed in input order, so the result does not depend on the path taken).
#[derive(Default)]
struct MergedBucket {
    short_rows: [usize; SHORT_BUCKET],
    short_vals: [f64; SHORT_BUCKET],
    long: Vec<(usize, f64)>,
    long_rows: Vec<usize>,
    long_vals: Vec<f64>,
}

impl MergedBucket {
    /// Short buckets (about six entries, three distinct rows on a regular mesh) are merged
    /// first, by a linear search among the distinct rows found so far, and the few distinct
    /// rows then insertion-sorted; long ones (vertices of huge valence) go through a stable
    /// sort so that they do not cost quadratic time.
    #[inline(always)]
    fn merge(&mut self, rows: &[usize], vals: &[f64]) -> (&[usize], &[f64]) {
        if rows.len() > SHORT_BUCKET {
            return self.merge_long(rows, vals);
        }
        let (ur, uv) = (&mut self.short_rows, &mut self.short_vals);
        let mut m = 0;
        for (&r, &v) in rows.iter().zip(vals) {
            let mut u = 0;
            while u < m && ur[u] != r {
                u += 1;
            }
            if u == m {
                ur[m] = r;
                uv[m] = v;
                m += 1;
            } else {
                uv[u] += v;
            }
        }
        for i in 1..m {
            let (r, v) = (ur[i], uv[i]);
            let mut j = i;
            while j > 0 && ur[j - 1] > r {
                ur[j] = ur[j - 1];
                uv[j] = uv[j - 1];
                j -= 1;
            }
            ur[j] = r;
            uv[j] = v;
        }
        (&ur[..m], &uv[..m])
    }

    #[cold]
    #[inline(never)]
    fn merge_long(&mut self, rows: &[usize], vals: &[f64]) -> (&[usize], &[f64]) {
        self.long.clear();
        self.long
            .extend(rows.iter().copied().zip(vals.iter().copied()));
        self.long.sort_by_key(|&(r, _)| r);
        self.long_rows.clear();
        self.long_vals.clear();
        for &(r, v) in &self.long {
            if self.long_rows.last() == Some(&r) {
                *self.long_vals.last_mut().expect("same length") += v;
            } else {
                self.long_rows.push(r);
                self.long_vals.push(v);
            }
        }
        (&self.long_rows, &self.long_vals)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    /// The slow definition: a dense matrix and per-triangle masses, each corner's cotangent
    /// from its own pair of edge vectors.
    struct Dense {
        l: Vec<Vec<f64>>,
        bary: Vec<f64>,
        voronoi: Vec<f64>,
        circ: Vec<f64>,
    }

    fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }

    fn reference(n: usize, p: &[[f64; 3]], tris: &[[u32; 3]]) -> Dense {
        let mut d = Dense {
            l: vec![vec![0.0; n]; n],
            bary: vec![0.0; n],
            voronoi: vec![0.0; n],
            circ: vec![0.0; n],
        };
        for tri in tris {
            let v = tri.map(|x| x as usize);
            let mut cot = [0.0; 3];
            let mut dots = [0.0; 3];
            let mut area = 0.0;
            for i in 0..3 {
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                let a = sub3(p[v[j]], p[v[i]]);
                let b = sub3(p[v[k]], p[v[i]]);
                let c = cross(a, b);
                dots[i] = dot(a, b);
                cot[i] = dots[i] / dot(c, c).sqrt();
                area = 0.5 * dot(c, c).sqrt();
            }
            let len2 = |x: usize, y: usize| {
                let e = sub3(p[x], p[y]);
                dot(e, e)
            };
            let obtuse_at = (0..3).find(|&i| dots[i] < 0.0);
            for i in 0..3 {
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                let (a, b) = (v[j], v[k]);
                let w = 0.5 * cot[i];
                d.l[a][b] -= w;
                d.l[b][a] -= w;
                d.l[a][a] += w;
                d.l[b][b] += w;
                let c = (len2(v[i], v[j]) * cot[k] + len2(v[i], v[k]) * cot[j]) / 8.0;
                d.circ[v[i]] += c;
                d.bary[v[i]] += area / 3.0;
                d.voronoi[v[i]] += match obtuse_at {
                    None => c,
                    Some(o) if o == i => area / 2.0,
                    Some(_) => area / 4.0,
                };
            }
        }
        d
    }

    fn max_abs(x: impl IntoIterator<Item = f64>) -> f64 {
        x.into_iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    fn assert_close_vec(what: &str, got: &[f64], want: &[f64], tol: f64) {
        assert_eq!(got.len(), want.len(), "{what}: length");
        let scale = max_abs(want.iter().copied()).max(f64::MIN_POSITIVE);
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                (g - w).abs() <= tol * scale,
                "{what}[{i}]: got {g}, want {w} (scale {scale})"
            );
        }
    }

    /// Checks the structure (sorted columns, pattern = edge graph + diagonal, exact symmetry,
    /// zero row sums) and compares with the dense definition.
    fn check_against_reference(n: usize, p: &[[f64; 3]], tris: &[[u32; 3]], m: &CotanMatrices) {
        check_structure(n, tris, m);
        let d = reference(n, p, tris);
        let l = m.laplacian.as_ref();
        let scale = max_abs(d.l.iter().flatten().copied()).max(f64::MIN_POSITIVE);
        let mut dense = vec![vec![0.0; n]; n];
        for c in 0..n {
            for (r, v) in l.row_idx_of_col(c).zip(l.val_of_col(c)) {
                dense[r][c] = *v;
            }
        }
        for r in 0..n {
            for c in 0..n {
                assert!(
                    (dense[r][c] - d.l[r][c]).abs() <= 1e-12 * scale,
                    "L[{r}][{c}]: got {}, want {}",
                    dense[r][c],
                    d.l[r][c]
                );
            }
        }
        assert_close_vec("barycentric", &m.mass_barycentric, &d.bary, 1e-12);
        assert_close_vec("voronoi", &m.mass_voronoi, &d.voronoi, 1e-12);
        assert_close_vec("circumcentric", &m.mass_circumcentric, &d.circ, 1e-12);
    }

    fn check_structure(n: usize, tris: &[[u32; 3]], m: &CotanMatrices) {
        let l = m.laplacian.as_ref();
        assert_eq!((l.nrows(), l.ncols()), (n, n));
        let mut want: BTreeSet<(usize, usize)> = (0..n).map(|i| (i, i)).collect();
        for t in tris {
            for i in 0..3 {
                let (a, b) = (t[i] as usize, t[(i + 1) % 3] as usize);
                want.insert((a, b));
                want.insert((b, a));
            }
        }
        let mut got = BTreeSet::new();
        let scale = max_abs(l.val().iter().copied()).max(f64::MIN_POSITIVE);
        for c in 0..n {
            let rows: Vec<usize> = l.row_idx_of_col(c).collect();
            assert!(rows.windows(2).all(|w| w[0] < w[1]), "column {c} unsorted");
            let mut sum = 0.0;
            for (r, v) in rows.iter().zip(l.val_of_col(c)) {
                got.insert((*r, c));
                sum += v;
                // Exact symmetry: the transposed entry is the same number.
                let t = l.get(c, *r).expect("symmetric pattern");
                assert_eq!(t.to_bits(), v.to_bits(), "L[{r}][{c}] vs L[{c}][{r}]");
            }
            assert!(sum.abs() <= 1e-13 * scale, "column {c} sums to {sum}");
        }
        assert_eq!(got, want, "pattern");
        assert_eq!(l.compute_nnz(), want.len());
    }

    fn entry(m: &CotanMatrices, r: usize, c: usize) -> f64 {
        *m.laplacian
            .as_ref()
            .get(r, c)
            .expect("entry in the pattern")
    }

    fn lengths_of(p: &[[f64; 3]], tris: &[[u32; 3]]) -> Vec<[f64; 3]> {
        tris.iter()
            .map(|t| {
                let q = t.map(|v| p[v as usize]);
                [0, 1, 2].map(|i| {
                    let e = sub3(q[(i + 2) % 3], q[(i + 1) % 3]);
                    dot(e, e).sqrt()
                })
            })
            .collect()
    }

    fn assert_same(a: &CotanMatrices, b: &CotanMatrices, tol: f64) {
        let (la, lb) = (a.laplacian.as_ref(), b.laplacian.as_ref());
        assert_eq!(la.symbolic().col_ptr(), lb.symbolic().col_ptr());
        assert_eq!(la.symbolic().row_idx(), lb.symbolic().row_idx());
        assert_close_vec("L values", la.val(), lb.val(), tol);
        assert_close_vec("barycentric", &a.mass_barycentric, &b.mass_barycentric, tol);
        assert_close_vec("voronoi", &a.mass_voronoi, &b.mass_voronoi, tol);
        assert_close_vec(
            "circumcentric",
            &a.mass_circumcentric,
            &b.mass_circumcentric,
            tol,
        );
    }

    /// The workspace's SplitMix64, for the randomised meshes (proptest supplies the seed).
    struct Rng(stokes_complex::random::SplitMix64);
    impl Rng {
        fn below(&mut self, n: usize) -> usize {
            self.0.below(n)
        }
        /// Uniform in [−1, 1).
        fn sym(&mut self) -> f64 {
            self.0.next_f64()
        }
        fn shuffle<T>(&mut self, x: &mut [T]) {
            self.0.shuffle(x);
        }
    }

    /// A perturbed `nx × ny` grid (random diagonals, random heights), with its vertices
    /// relabelled at random, `extra` isolated vertices mixed in, the triangles shuffled and
    /// each triangle's corners rotated or reflected at random.
    fn random_grid(
        nx: usize,
        ny: usize,
        extra: usize,
        seed: u64,
    ) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let mut rng = Rng(stokes_complex::random::SplitMix64::new(seed));
        let n = nx * ny + extra;
        let mut label: Vec<u32> = (0..n as u32).collect();
        rng.shuffle(&mut label);
        let mut p = vec![[0.0; 3]; n];
        for v in 0..n {
            let (i, j) = (v % nx, v / nx);
            p[label[v] as usize] = [
                i as f64 + 0.2 * rng.sym(),
                j as f64 + 0.2 * rng.sym(),
                0.5 * rng.sym(),
            ];
        }
        let id = |i: usize, j: usize| label[j * nx + i];
        let mut tris = Vec::new();
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if rng.below(2) == 0 {
                    tris.push([a, b, c]);
                    tris.push([a, c, d]);
                } else {
                    tris.push([a, b, d]);
                    tris.push([b, c, d]);
                }
            }
        }
        rng.shuffle(&mut tris);
        for t in &mut tris {
            t.rotate_left(rng.below(3));
            if rng.below(2) == 0 {
                t.swap(0, 1);
            }
        }
        (p, tris)
    }

    /// Random triangles on a few random points: non-manifold edges, repeated triangles,
    /// isolated vertices and all.
    fn random_soup(n: usize, n_tris: usize, seed: u64) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let mut rng = Rng(stokes_complex::random::SplitMix64::new(seed));
        let p = (0..n).map(|_| [rng.sym(), rng.sym(), rng.sym()]).collect();
        let tris = (0..n_tris)
            .map(|_| {
                let a = rng.below(n);
                let b = (a + 1 + rng.below(n - 1)) % n;
                let mut c = rng.below(n);
                while c == a || c == b {
                    c = rng.below(n);
                }
                [a as u32, b as u32, c as u32]
            })
            .collect();
        (p, tris)
    }

    proptest! {
        #[test]
        fn grid_meshes_match_the_definition(
            nx in 2usize..7, ny in 2usize..7, extra in 0usize..3, seed in any::<u64>()
        ) {
            let (p, tris) = random_grid(nx, ny, extra, seed);
            let n = p.len();
            let m = assemble(n, &p, &tris).unwrap();
            check_against_reference(n, &p, &tris, &m);
            let intrinsic = assemble_intrinsic(n, &tris, &lengths_of(&p, &tris)).unwrap();
            assert_same(&intrinsic, &m, 1e-12);
        }

        #[test]
        fn triangle_soups_match_the_definition(
            n in 3usize..10, n_tris in 0usize..25, seed in any::<u64>()
        ) {
            let (p, tris) = random_soup(n, n_tris, seed);
            let m = assemble(n, &p, &tris).unwrap();
            check_against_reference(n, &p, &tris, &m);
        }

        #[test]
        fn masses_sum_to_the_area(nx in 2usize..7, ny in 2usize..7, seed in any::<u64>()) {
            let (p, tris) = random_grid(nx, ny, 0, seed);
            let m = assemble(p.len(), &p, &tris).unwrap();
            let area: f64 = tris
                .iter()
                .map(|t| {
                    let c = cross(
                        sub3(p[t[1] as usize], p[t[0] as usize]),
                        sub3(p[t[2] as usize], p[t[0] as usize]),
                    );
                    0.5 * dot(c, c).sqrt()
                })
                .sum();
            for mass in [&m.mass_barycentric, &m.mass_voronoi, &m.mass_circumcentric] {
                let s: f64 = mass.iter().sum();
                prop_assert!((s - area).abs() <= 1e-12 * area);
            }
            prop_assert!(m.mass_voronoi.iter().all(|&x| x > 0.0));
        }
    }

    #[test]
    fn equilateral_triangle() {
        let a = 2.5;
        let h = a * 3f64.sqrt() / 2.0;
        let p = [[0.0, 0.0, 0.0], [a, 0.0, 0.0], [a / 2.0, h, 0.0]];
        let tris = [[0, 1, 2]];
        let m = assemble(3, &p, &tris).unwrap();
        check_against_reference(3, &p, &tris, &m);
        let cot60 = 1.0 / 3f64.sqrt();
        let area = 3f64.sqrt() / 4.0 * a * a;
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { cot60 } else { -0.5 * cot60 };
                assert!((entry(&m, i, j) - want).abs() < 1e-15, "L[{i}][{j}]");
            }
            for mass in [&m.mass_barycentric, &m.mass_voronoi, &m.mass_circumcentric] {
                assert!((mass[i] - area / 3.0).abs() < 1e-14);
            }
        }
        let intrinsic = assemble_intrinsic(3, &tris, &[[a, a, a]]).unwrap();
        assert_same(&intrinsic, &m, 1e-14);
    }

    #[test]
    fn unit_square_keeps_the_zero_on_its_diagonal_edge() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let tris = [[0, 1, 2], [0, 2, 3]];
        let m = assemble(4, &p, &tris).unwrap();
        check_against_reference(4, &p, &tris, &m);
        let l = m.laplacian.as_ref();
        assert_eq!(l.compute_nnz(), 14);
        assert_eq!(l.symbolic().col_ptr(), &[0, 4, 7, 11, 14]);
        // cot 90° = 0 on both sides of the diagonal edge 0–2: an explicit zero.
        assert!(entry(&m, 0, 2).abs() < 1e-15);
        assert!(entry(&m, 2, 0).abs() < 1e-15);
        // cot 45° = 1 opposite every side of the square.
        for (i, j) in [(0, 1), (1, 2), (2, 3), (3, 0)] {
            assert!((entry(&m, i, j) + 0.5).abs() < 1e-15);
        }
        for i in 0..4 {
            assert!((entry(&m, i, i) - 1.0).abs() < 1e-15);
            assert!((m.mass_voronoi[i] - 0.25).abs() < 1e-15);
            assert!((m.mass_circumcentric[i] - 0.25).abs() < 1e-15);
        }
        let third = 1.0 / 3.0;
        let want_bary = [third, third / 2.0, third, third / 2.0];
        assert_close_vec("barycentric", &m.mass_barycentric, &want_bary, 1e-15);
    }

    #[test]
    fn regular_tetrahedron() {
        let p = [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ];
        let tris = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]];
        let m = assemble(4, &p, &tris).unwrap();
        check_against_reference(4, &p, &tris, &m);
        let s3 = 3f64.sqrt();
        // Two 60° angles per edge: −½·2·cot 60° = −1/√3; three edges per vertex.
        for i in 0..4 {
            for j in 0..4 {
                let want = if i == j { s3 } else { -1.0 / s3 };
                assert!((entry(&m, i, j) - want).abs() < 1e-15, "L[{i}][{j}]");
            }
            // Edge 2√2, face area (√3/4)·8 = 2√3; each vertex is in three faces.
            for mass in [&m.mass_barycentric, &m.mass_voronoi, &m.mass_circumcentric] {
                assert!((mass[i] - 2.0 * s3).abs() < 1e-14);
            }
        }
        assert_eq!(m.laplacian.compute_nnz(), 16);
    }

    #[test]
    fn obtuse_triangle_masses_and_negative_cotangent() {
        // Obtuse at vertex 2: cot θ₀ = cot θ₁ = 4, cot θ₂ = −15/8; area 1.
        let p = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [2.0, 0.5, 0.0]];
        let tris = [[0, 1, 2]];
        let m = assemble(3, &p, &tris).unwrap();
        check_against_reference(3, &p, &tris, &m);
        assert_close_vec("voronoi", &m.mass_voronoi, &[0.25, 0.25, 0.5], 1e-15);
        assert_close_vec("bary", &m.mass_barycentric, &[1.0 / 3.0; 3], 1e-15);
        // Signed circumcentric areas: the circumcentre lies outside the triangle.
        assert_close_vec(
            "circumcentric",
            &m.mass_circumcentric,
            &[-13.0 / 8.0, -13.0 / 8.0, 4.25],
            1e-15,
        );
        // The negative cotangent is kept: a positive off-diagonal entry.
        assert!((entry(&m, 0, 1) - 15.0 / 16.0).abs() < 1e-15);
        assert!((entry(&m, 0, 2) + 2.0).abs() < 1e-15);
        assert!((entry(&m, 1, 2) + 2.0).abs() < 1e-15);
        let l = [16f64.sqrt(), 4.25f64.sqrt(), 4.25f64.sqrt()];
        let intrinsic = assemble_intrinsic(3, &tris, &[[l[1], l[2], l[0]]]).unwrap();
        assert_same(&intrinsic, &m, 1e-14);
    }

    #[test]
    fn high_valence_fan_takes_the_long_bucket_path() {
        // Vertex 0 is the centre of a 100-triangle fan: its bucket has 200 entries.
        let k = 100u32;
        let mut p = vec![[0.0, 0.0, 0.3]];
        for i in 0..k {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(k);
            p.push([a.cos(), a.sin(), 0.1 * (3.0 * a).sin()]);
        }
        let tris: Vec<[u32; 3]> = (0..k).map(|i| [0, 1 + i, 1 + (i + 1) % k]).collect();
        let m = assemble(p.len(), &p, &tris).unwrap();
        check_against_reference(p.len(), &p, &tris, &m);
    }

    #[test]
    fn empty_and_isolated() {
        let m = assemble(3, &[[0.0; 3]; 3], &[]).unwrap();
        let l = m.laplacian.as_ref();
        assert_eq!(l.symbolic().col_ptr(), &[0, 1, 2, 3]);
        assert_eq!(l.symbolic().row_idx(), &[0, 1, 2]);
        assert!(l.val().iter().all(|&v| v == 0.0));
        assert_eq!(m.mass_voronoi, vec![0.0; 3]);
        let m = assemble(0, &[], &[]).unwrap();
        assert_eq!(m.laplacian.as_ref().nrows(), 0);
    }

    #[test]
    fn errors_name_the_culprit() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ];
        assert_eq!(
            assemble(4, &p, &[[0, 1, 2], [1, 3, 4]]).unwrap_err(),
            DecError::Complex(ComplexError::IndexOutOfRange {
                cell: 1,
                vertex: 4,
                n_vertices: 4
            })
        );
        assert_eq!(
            assemble(4, &p, &[[0, 1, 2], [1, 3, 3]]).unwrap_err(),
            DecError::Complex(ComplexError::RepeatedVertex { cell: 1, vertex: 3 })
        );
        assert!(matches!(
            assemble(5, &p, &[[0, 1, 2]]).unwrap_err(),
            DecError::LengthMismatch {
                what: "positions",
                expected: 5,
                got: 4
            }
        ));
        let mut nan = p;
        nan[3][1] = f64::NAN;
        assert_eq!(
            assemble(4, &nan, &[[0, 1, 2], [1, 3, 2]]).unwrap_err(),
            DecError::NonFinite {
                what: "positions",
                index: 3
            }
        );
        // An unused vertex may hold anything.
        assert!(assemble(4, &nan, &[[0, 1, 2]]).is_ok());
        let mut inf = p;
        inf[0][2] = f64::INFINITY;
        assert_eq!(
            assemble(4, &inf, &[[0, 1, 2]]).unwrap_err(),
            DecError::NonFinite {
                what: "positions",
                index: 0
            }
        );
        // Collinear triangle 1, and a needle (area 5e-16 against squared length 1) as 2.
        let q = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.5, 1e-15, 0.0],
            [0.5, 1e-6, 0.0],
        ];
        match assemble(6, &q, &[[0, 1, 2], [0, 1, 3]]).unwrap_err() {
            DecError::DegenerateCell {
                k: 2,
                cell: 1,
                volume,
            } => assert_eq!(volume, 0.0),
            e => panic!("{e:?}"),
        }
        assert!(matches!(
            assemble(6, &q, &[[0, 1, 2], [1, 2, 5], [0, 1, 4]]).unwrap_err(),
            DecError::DegenerateCell { k: 2, cell: 2, .. }
        ));
        assert!(assemble(6, &q, &[[0, 1, 5]]).is_ok());
    }

    #[test]
    fn intrinsic_errors() {
        let tris = [[0, 1, 2], [0, 2, 3]];
        let ok = [1.0, 1.0, 1.0];
        assert_eq!(
            assemble_intrinsic(4, &tris, &[ok, [1.0, 3.0, 1.5]]).unwrap_err(),
            DecError::InvalidMetric { simplex: 1, dim: 2 }
        );
        assert_eq!(
            assemble_intrinsic(4, &tris, &[[-1.0, 1.0, 1.0], ok]).unwrap_err(),
            DecError::InvalidMetric { simplex: 0, dim: 2 }
        );
        assert!(matches!(
            assemble_intrinsic(4, &tris, &[ok, [1.0, 2.0, 1.0]]).unwrap_err(),
            DecError::DegenerateCell { k: 2, cell: 1, .. }
        ));
        assert_eq!(
            assemble_intrinsic(4, &tris, &[ok, [1.0, f64::NAN, 1.0]]).unwrap_err(),
            DecError::NonFinite {
                what: "corner_opposite_lengths",
                index: 1
            }
        );
        assert!(matches!(
            assemble_intrinsic(4, &tris, &[ok]).unwrap_err(),
            DecError::LengthMismatch {
                expected: 2,
                got: 1,
                ..
            }
        ));
        assert_eq!(
            assemble_intrinsic(3, &tris, &[ok, ok]).unwrap_err(),
            DecError::Complex(ComplexError::IndexOutOfRange {
                cell: 1,
                vertex: 3,
                n_vertices: 3
            })
        );
    }
}
