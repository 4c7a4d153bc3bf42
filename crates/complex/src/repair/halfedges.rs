//! Corners (half-edges) of a face list grouped by undirected edge: the bucketing every repair
//! step starts from, with [`SurfaceMesh`](crate::SurfaceMesh)'s conventions (half-edge `h` is
//! the corner at its origin and runs to the origin of the next corner of its face).

use crate::FaceList;

/// The half-edges of a face list.
pub(super) struct HalfEdges<'a> {
    faces: &'a FaceList,
    /// The face of every half-edge.
    pub(super) face: Vec<u32>,
}

impl<'a> HalfEdges<'a> {
    pub(super) fn new(faces: &'a FaceList) -> Self {
        let mut face = Vec::with_capacity(faces.indices().len());
        for (f, w) in faces.offsets().windows(2).enumerate() {
            face.extend(std::iter::repeat_n(f as u32, w[1] - w[0]));
        }
        HalfEdges { faces, face }
    }

    /// The number of half-edges.
    pub(super) fn len(&self) -> usize {
        self.face.len()
    }

    /// The half-edge after `h` in its face.
    pub(super) fn next(&self, h: usize) -> usize {
        let f = self.face[h] as usize;
        if h + 1 < self.faces.offsets()[f + 1] {
            h + 1
        } else {
            self.faces.offsets()[f]
        }
    }

    /// The origin of `h`.
    pub(super) fn origin(&self, h: usize) -> u32 {
        self.faces.indices()[h]
    }

    /// The undirected edge of `h` as a sortable key (lower vertex in the high 32 bits).
    pub(super) fn key(&self, h: usize) -> u64 {
        let (a, b) = (self.origin(h), self.origin(self.next(h)));
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        (u64::from(lo) << 32) | u64::from(hi)
    }

    /// The half-edges grouped by undirected edge, groups in increasing order of
    /// (lower, higher) vertex, half-edges in increasing order inside a group. O(n log n).
    pub(super) fn edges(&self) -> EdgeGroups {
        let mut keyed: Vec<(u64, u32)> = (0..self.len()).map(|h| (self.key(h), h as u32)).collect();
        keyed.sort_unstable();
        let mut starts = Vec::with_capacity(keyed.len() / 2 + 2);
        let mut keys = Vec::with_capacity(keyed.len() / 2 + 1);
        for (i, &(k, _)) in keyed.iter().enumerate() {
            if i == 0 || keyed[i - 1].0 != k {
                starts.push(i as u32);
                keys.push(k);
            }
        }
        starts.push(keyed.len() as u32);
        EdgeGroups {
            halfedges: keyed.into_iter().map(|(_, h)| h).collect(),
            starts,
            keys,
        }
    }
}

/// Half-edges grouped by undirected edge.
pub(super) struct EdgeGroups {
    halfedges: Vec<u32>,
    starts: Vec<u32>,
    /// The key of every group (see [`HalfEdges::key`]), increasing.
    pub(super) keys: Vec<u64>,
}

impl EdgeGroups {
    /// Every edge's half-edges.
    pub(super) fn iter(&self) -> impl Iterator<Item = &[u32]> + '_ {
        self.starts
            .windows(2)
            .map(|w| &self.halfedges[w[0] as usize..w[1] as usize])
    }

    /// `twin[h]`: the other half-edge of an edge with exactly two, or `u32::MAX`.
    pub(super) fn twins(&self, n_halfedges: usize) -> Vec<u32> {
        let mut twin = vec![u32::MAX; n_halfedges];
        for g in self.iter() {
            if let [h, t] = *g {
                twin[h as usize] = t;
                twin[t as usize] = h;
            }
        }
        twin
    }
}
