//! Whether the union of the closed voxels of a binary volume is a 3-manifold with boundary.
//!
//! Let X be the union of the closed unit cubes of the set voxels. A point inside a voxel or
//! inside a lattice square is a manifold point of X whatever the voxels around it. At a point
//! inside a lattice edge, X is (the 2×2 voxels around the edge) × an interval: a manifold point
//! unless exactly two voxels are set and they are diagonally opposite (two wedges meeting
//! along a line). At a lattice vertex v, X is the cone over the link L(v): the part of the
//! octahedral sphere around v covered by the spherical triangles of the set voxels among the
//! 2×2×2 around v. When no edge at v is diagonal, L(v) is a surface in S², so it is a sphere
//! (all 8 set) or a disk exactly when the set octants are connected and so are the empty ones
//! (a connected planar surface with k boundary circles has k complementary pieces), two
//! octants being adjacent when they share a square (their voxels differ along one axis).

use crate::BinaryVolume;
use std::fmt;

/// A place where the union of the closed set voxels of a [`BinaryVolume`] is not a
/// 3-manifold with boundary.
///
/// Lattice vertex `(x, y, z)` (0 ≤ x ≤ nx, …) is the corner shared by the voxels
/// `x−1..=x` × `y−1..=y` × `z−1..=z`, at position `(x, y, z)·spacing`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum VoxelDefect {
    /// The lattice edge from `start` to `start + e_axis`: of the four voxels around it exactly
    /// two are set, diagonally opposite (they touch only along this edge).
    Edge {
        /// The lower endpoint (lattice coordinates).
        start: [usize; 3],
        /// The axis the edge runs along (0, 1, 2).
        axis: u8,
    },
    /// A lattice vertex none of whose six edges is an [`Edge`](Self::Edge) defect, whose link
    /// is nevertheless not a sphere or a disk: the set voxels around it form `voxel_pieces`
    /// pieces that touch only there, or the empty octants form `empty_pieces` pieces (then X is
    /// locally a solid with several sheets of surface through the vertex).
    Vertex {
        /// The vertex (lattice coordinates).
        vertex: [usize; 3],
        /// The number of pieces of the set voxels among the 8 around it (face adjacency).
        voxel_pieces: u8,
        /// The number of pieces of the unset ones.
        empty_pieces: u8,
    },
}

struct Point([usize; 3]);

impl fmt::Display for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {}, {})", self.0[0], self.0[1], self.0[2])
    }
}

impl fmt::Display for VoxelDefect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            VoxelDefect::Edge { start, axis } => {
                let mut end = start;
                end[axis as usize] += 1;
                write!(
                    f,
                    "non-manifold edge {}–{} of the voxel lattice: two voxels touch only along \
                     it (the other two around it are empty)",
                    Point(start),
                    Point(end)
                )
            }
            VoxelDefect::Vertex {
                vertex,
                voxel_pieces,
                empty_pieces,
            } => {
                if voxel_pieces > 1 {
                    write!(
                        f,
                        "non-manifold vertex {} of the voxel lattice: the voxels at it form \
                         {voxel_pieces} pieces that touch only there",
                        Point(vertex)
                    )
                } else {
                    write!(
                        f,
                        "non-manifold vertex {} of the voxel lattice: the empty voxels around it \
                         form {empty_pieces} pieces that touch only there",
                        Point(vertex)
                    )
                }
            }
        }
    }
}

/// The 2×2×2 voxels around lattice vertex `p` as a mask: bit `o` is the voxel
/// `p − (1, 1, 1) + (o & 1, o >> 1 & 1, o >> 2 & 1)`, so bit a of `o` set means the voxel lies
/// on the + side of `p` along axis a.
fn octants(vol: &BinaryVolume, p: [usize; 3]) -> u8 {
    let mut m = 0u8;
    for o in 0..8 {
        let q: [i64; 3] = std::array::from_fn(|a| p[a] as i64 - 1 + (o >> a & 1) as i64);
        if vol.get(q[0], q[1], q[2]) {
            m |= 1 << o;
        }
    }
    m
}

/// Whether the lattice edge from the vertex along `+axis` (`plus`) or `−axis` is diagonal in
/// the configuration `c`: of its four voxels (the octants with bit `axis` equal to `plus`)
/// exactly two, diagonally opposite, are set.
fn diagonal(c: u8, axis: usize, plus: bool) -> bool {
    let (b, d) = ((axis + 1) % 3, (axis + 2) % 3);
    let bit = |ub: usize, ud: usize| c >> ((plus as usize) << axis | ub << b | ud << d) & 1;
    // the four in cyclic order around the edge
    let q = [bit(0, 0), bit(1, 0), bit(1, 1), bit(0, 1)];
    q == [1, 0, 1, 0] || q == [0, 1, 0, 1]
}

/// The number of pieces of the octants in `set` (a mask), two octants being adjacent when
/// their voxels share a square (their indices differ in one bit).
fn pieces(set: u8) -> u8 {
    let mut seen = 0u8;
    let mut count = 0;
    for o in 0..8 {
        if set >> o & 1 == 0 || seen >> o & 1 == 1 {
            continue;
        }
        count += 1;
        let mut stack = vec![o];
        seen |= 1 << o;
        while let Some(u) = stack.pop() {
            for a in 0..3 {
                let w = u ^ (1 << a);
                if set >> w & 1 == 1 && seen >> w & 1 == 0 {
                    seen |= 1 << w;
                    stack.push(w);
                }
            }
        }
    }
    count
}

/// What the configuration `c` around a vertex says: bit a (a < 3) for a diagonal edge along
/// +axis a, bit 3 for a diagonal edge in any of the six directions, bit 4 for a vertex whose
/// edges are fine but whose link is not a sphere or a disk.
fn classify(c: u8) -> u8 {
    let mut flags = 0u8;
    for a in 0..3 {
        if diagonal(c, a, true) {
            flags |= 1 << a | 1 << 3;
        }
        if diagonal(c, a, false) {
            flags |= 1 << 3;
        }
    }
    if flags == 0 && c != 0 && c != 0xff && (pieces(c) > 1 || pieces(!c) > 1) {
        flags |= 1 << 4;
    }
    flags
}

impl BinaryVolume {
    /// Where the union of the closed set voxels fails to be a 3-manifold with boundary, in
    /// lattice order (x fastest, then y, then z; at one vertex, its edges along +x, +y, +z,
    /// then the vertex).
    ///
    /// Empty exactly when the union is a 3-manifold with boundary (the empty set included).
    /// The test is local (see the module documentation): a lattice edge is a defect when only
    /// two diagonally opposite voxels around it are set; a lattice vertex with no such edge is
    /// one when its link is not a sphere or a disk. The endpoints of a defective edge are
    /// non-manifold points too, but are not listed again. Voxels outside the volume are unset.
    /// Runs in O((nx+1)(ny+1)(nz+1)).
    ///
    /// This is the topology of the closed union, not that of
    /// [`DigitalSurface`](crate::DigitalSurface), whose [`Adjacency`](crate::Adjacency)
    /// convention always makes a manifold surface.
    ///
    /// ```
    /// use stokes_complex::{BinaryVolume, VoxelDefect};
    /// // two voxels sharing only the edge from (1, 1, 0) to (1, 1, 1)
    /// let v = BinaryVolume::from_fn([2, 2, 1], |x, y, _| x == y).unwrap();
    /// assert_eq!(v.manifold_defects(), vec![VoxelDefect::Edge { start: [1, 1, 0], axis: 2 }]);
    /// ```
    pub fn manifold_defects(&self) -> Vec<VoxelDefect> {
        let table: [u8; 256] = std::array::from_fn(|c| classify(c as u8));
        let s = self.size();
        let mut out = Vec::new();
        for z in 0..=s[2] {
            for y in 0..=s[1] {
                for x in 0..=s[0] {
                    let p = [x, y, z];
                    let c = octants(self, p);
                    let flags = table[c as usize];
                    if flags == 0 {
                        continue;
                    }
                    for axis in 0..3u8 {
                        if flags >> axis & 1 == 1 {
                            out.push(VoxelDefect::Edge { start: p, axis });
                        }
                    }
                    if flags >> 4 & 1 == 1 {
                        out.push(VoxelDefect::Vertex {
                            vertex: p,
                            voxel_pieces: pieces(c),
                            empty_pieces: pieces(!c),
                        });
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CellComplex, generators};
    use petgraph::unionfind::UnionFind;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    /// The non-manifold lattice edges and vertices of the closed union, by the definition: in
    /// the cubical complex of the closed voxels, the link of an edge (squares at it, joined by
    /// the cubes at it) must be an arc or a circle, and the link of a vertex (edges at it,
    /// joined by the squares at it, filled by the cubes at it) a 2-sphere or a 2-disk.
    fn oracle(vol: &BinaryVolume) -> (BTreeSet<([usize; 3], u8)>, BTreeSet<[usize; 3]>) {
        let mut bad_edges = BTreeSet::new();
        let mut bad_vertices = BTreeSet::new();
        let Ok(cx) = vol.to_cubical(1.0) else {
            return (bad_edges, bad_vertices);
        };
        let cob1 = cx.boundary(1).unwrap().transpose(); // vertex → edges
        let cob2 = cx.boundary(2).unwrap().transpose(); // edge → squares
        let cob3 = cx.boundary(3).unwrap().transpose(); // square → cubes
        let d2 = cx.boundary(2).unwrap();
        let d3 = cx.boundary(3).unwrap();
        let lattice = |k: usize, i: usize| cx.khalimsky(k, i).map(|c| c / 2);
        // edge links: a graph on the squares at the edge, one link edge per cube at it
        let mut edge_ok = vec![true; cx.num_cells(1)];
        for e in 0..cx.num_cells(1) {
            let squares: Vec<usize> = cob2.column(e).map(|(s, _)| s).collect();
            let mut cubes: BTreeSet<usize> = BTreeSet::new();
            for &s in &squares {
                cubes.extend(cob3.column(s).map(|(c, _)| c));
            }
            let mut uf = UnionFind::<usize>::new(squares.len());
            let mut degree = vec![0; squares.len()];
            for &c in &cubes {
                let at: Vec<usize> = d3
                    .column(c)
                    .filter_map(|(s, _)| squares.iter().position(|&t| t == s))
                    .collect();
                assert_eq!(at.len(), 2, "a cube at an edge has two squares at it");
                uf.union(at[0], at[1]);
                degree[at[0]] += 1;
                degree[at[1]] += 1;
            }
            let components = (0..squares.len()).filter(|&i| uf.find(i) == i).count();
            let ok = !cubes.is_empty() && components == 1 && degree.iter().all(|&d| d <= 2);
            edge_ok[e] = ok;
            if !ok {
                let c = cx.khalimsky(1, e);
                let axis = (0..3).find(|&a| c[a] % 2 == 1).unwrap() as u8;
                bad_edges.insert((lattice(1, e), axis));
            }
        }
        // vertex links: a 2-complex on the edges at the vertex
        for v in 0..cx.num_cells(0) {
            let edges: Vec<usize> = cob1.column(v).map(|(e, _)| e).collect();
            let mut squares: BTreeSet<usize> = BTreeSet::new();
            for &e in &edges {
                squares.extend(cob2.column(e).map(|(s, _)| s));
            }
            let mut cubes: BTreeSet<usize> = BTreeSet::new();
            for &s in &squares {
                cubes.extend(cob3.column(s).map(|(c, _)| c));
            }
            let mut uf = UnionFind::<usize>::new(edges.len());
            for &s in &squares {
                let at: Vec<usize> = d2
                    .column(s)
                    .filter_map(|(e, _)| edges.iter().position(|&f| f == e))
                    .collect();
                assert_eq!(at.len(), 2, "a square at a vertex has two edges at it");
                uf.union(at[0], at[1]);
            }
            let connected = (0..edges.len()).filter(|&i| uf.find(i) == i).count() == 1;
            let chi = edges.len() as i64 - squares.len() as i64 + cubes.len() as i64;
            let boundary = squares.iter().any(|&s| cob3.column(s).len() == 1);
            let surface = edges.iter().all(|&e| edge_ok[e]);
            let sphere_or_disk = connected && chi == if boundary { 1 } else { 2 };
            if !(surface && sphere_or_disk) {
                bad_vertices.insert(lattice(0, v));
            }
        }
        (bad_edges, bad_vertices)
    }

    /// The fast test's answer in the oracle's terms: the defective edges, and the non-manifold
    /// vertices (the listed ones and the endpoints of the defective edges).
    fn fast(vol: &BinaryVolume) -> (BTreeSet<([usize; 3], u8)>, BTreeSet<[usize; 3]>) {
        let mut edges = BTreeSet::new();
        let mut vertices = BTreeSet::new();
        for d in vol.manifold_defects() {
            match d {
                VoxelDefect::Edge { start, axis } => {
                    let mut end = start;
                    end[axis as usize] += 1;
                    edges.insert((start, axis));
                    vertices.insert(start);
                    vertices.insert(end);
                }
                VoxelDefect::Vertex { vertex, .. } => {
                    vertices.insert(vertex);
                }
            }
        }
        (edges, vertices)
    }

    #[test]
    fn every_configuration_around_a_vertex_agrees_with_the_links() {
        let mut manifold_at_centre = 0;
        for c in 0..256usize {
            let vol = BinaryVolume::from_fn([2, 2, 2], |x, y, z| c >> (x + 2 * y + 4 * z) & 1 == 1)
                .unwrap();
            let (e, v) = fast(&vol);
            assert_eq!(
                (e.clone(), v.clone()),
                oracle(&vol),
                "configuration {c:#010b}"
            );
            if c != 0 && !v.contains(&[1, 1, 1]) {
                manifold_at_centre += 1;
            }
        }
        // of the 255 non-empty configurations: no diagonal edge at the centre and both the set
        // and the empty octants connected; counted by the oracle's independent route above
        assert!(manifold_at_centre > 0 && manifold_at_centre < 255);
    }

    #[test]
    fn contacts_along_an_edge_or_at_a_corner() {
        let edge = BinaryVolume::from_fn([2, 2, 1], |x, y, _| x == y).unwrap();
        assert_eq!(
            edge.manifold_defects(),
            vec![VoxelDefect::Edge {
                start: [1, 1, 0],
                axis: 2
            }]
        );
        let corner = BinaryVolume::from_fn([2, 2, 2], |x, y, z| x == y && y == z).unwrap();
        assert_eq!(
            corner.manifold_defects(),
            vec![VoxelDefect::Vertex {
                vertex: [1, 1, 1],
                voxel_pieces: 2,
                empty_pieces: 1
            }]
        );
        // the complement within the 2×2×2 block: one solid, two empty corners touching
        let hollow = BinaryVolume::from_fn([2, 2, 2], |x, y, z| !(x == y && y == z)).unwrap();
        assert_eq!(
            hollow.manifold_defects(),
            vec![VoxelDefect::Vertex {
                vertex: [1, 1, 1],
                voxel_pieces: 1,
                empty_pieces: 2
            }]
        );
        let d = corner.manifold_defects()[0].to_string();
        assert!(
            d.contains("vertex (1, 1, 1)") && d.contains("2 pieces"),
            "{d}"
        );
        let d = edge.manifold_defects()[0].to_string();
        assert!(d.contains("(1, 1, 0)–(1, 1, 1)"), "{d}");
    }

    #[test]
    fn solids_are_manifolds() {
        let block = BinaryVolume::from_fn([3, 2, 2], |x, _, _| x < 2).unwrap();
        assert!(block.manifold_defects().is_empty());
        let ball = generators::voxel_ball(12, 0.8).unwrap();
        assert!(ball.manifold_defects().is_empty());
        let (e, v) = oracle(&ball);
        assert!(e.is_empty() && v.is_empty());
        // an L of three voxels and a 2×2×2 block with one voxel removed
        let l = BinaryVolume::from_fn([2, 2, 1], |x, y, _| x + y < 2).unwrap();
        assert!(l.manifold_defects().is_empty());
        let notch = BinaryVolume::from_fn([2, 2, 2], |x, y, z| x + y + z > 0).unwrap();
        assert!(notch.manifold_defects().is_empty());
        assert!(
            BinaryVolume::from_fn([2, 2, 2], |_, _, _| false)
                .unwrap()
                .manifold_defects()
                .is_empty()
        );
    }

    #[test]
    fn the_oracle_sees_the_contacts() {
        // guards the oracle itself against answering "manifold" everywhere
        let edge = BinaryVolume::from_fn([2, 2, 1], |x, y, _| x == y).unwrap();
        let (e, v) = oracle(&edge);
        assert_eq!(e.into_iter().collect::<Vec<_>>(), vec![([1, 1, 0], 2)]);
        assert_eq!(
            v.into_iter().collect::<Vec<_>>(),
            vec![[1, 1, 0], [1, 1, 1]]
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn random_voxel_sets_agree_with_the_links(
            size in (1..5usize, 1..5usize, 1..4usize),
            density in 0.2..0.8f64,
            seed in any::<u64>(),
        ) {
            let size = [size.0, size.1, size.2];
            // a small linear congruential stream: voxel i set with probability `density`
            let mut rng = crate::random::Lcg64::new(seed | 1);
            let vol = BinaryVolume::from_fn(size, |_, _, _| rng.uniform() < density)
            .unwrap();
            prop_assert_eq!(fast(&vol), oracle(&vol));
        }
    }
}
