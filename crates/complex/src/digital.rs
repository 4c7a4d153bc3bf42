//! Binary volumes and digital surfaces: the boundaries of voxel sets as closed quad surfaces.

use crate::{
    CellComplex, ComplexError, CubicalComplex, Embedded, Embedding, FaceList, Incidence,
    SurfaceMesh,
};
use petgraph::unionfind::UnionFind;

/// A 3-D binary image: `size = [nx, ny, nz]` voxels, stored with x fastest, then y, then z.
/// Voxel `(x, y, z)` is the unit cube `[x, x+1] × [y, y+1] × [z, z+1]` (times the spacing of
/// whatever is built from it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BinaryVolume {
    size: [usize; 3],
    data: Vec<bool>,
}

impl BinaryVolume {
    /// Wraps voxel values.
    ///
    /// # Errors
    /// [`ComplexError::InvalidGrid`] for a zero extent, [`ComplexError::LengthMismatch`] if
    /// `data` does not hold `nx·ny·nz` values.
    pub fn new(size: [usize; 3], data: Vec<bool>) -> Result<Self, ComplexError> {
        if size.contains(&0) {
            return Err(ComplexError::InvalidGrid(format!(
                "volume size {size:?} has a zero extent"
            )));
        }
        let n = size[0]
            .checked_mul(size[1])
            .and_then(|v| v.checked_mul(size[2]))
            .ok_or_else(|| ComplexError::InvalidGrid("volume size overflows".into()))?;
        if data.len() != n {
            return Err(ComplexError::LengthMismatch {
                what: "voxel values",
                expected: n,
                got: data.len(),
            });
        }
        Ok(BinaryVolume { size, data })
    }

    /// The voxels `(x, y, z)` for which `inside(x, y, z)` holds.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn from_fn(
        size: [usize; 3],
        mut inside: impl FnMut(usize, usize, usize) -> bool,
    ) -> Result<Self, ComplexError> {
        let mut data = Vec::with_capacity(size.iter().product());
        for z in 0..size[2] {
            for y in 0..size[1] {
                for x in 0..size[0] {
                    data.push(inside(x, y, z));
                }
            }
        }
        Self::new(size, data)
    }

    /// Samples an implicit function: voxel `(x, y, z)` is inside when `f` is negative at its
    /// centre, with voxel centres spread uniformly over the box `[lo, hi]`.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn from_implicit(
        size: [usize; 3],
        lo: [f64; 3],
        hi: [f64; 3],
        f: impl Fn([f64; 3]) -> f64,
    ) -> Result<Self, ComplexError> {
        let h: [f64; 3] = std::array::from_fn(|a| (hi[a] - lo[a]) / size[a].max(1) as f64);
        Self::from_fn(size, |x, y, z| {
            let p = [
                lo[0] + (x as f64 + 0.5) * h[0],
                lo[1] + (y as f64 + 0.5) * h[1],
                lo[2] + (z as f64 + 0.5) * h[2],
            ];
            f(p) < 0.0
        })
    }

    /// The size in voxels.
    pub fn size(&self) -> [usize; 3] {
        self.size
    }

    /// The voxel values, x fastest.
    pub fn data(&self) -> &[bool] {
        &self.data
    }

    /// Voxel `(x, y, z)`; false outside the volume.
    pub fn get(&self, x: i64, y: i64, z: i64) -> bool {
        let s = self.size;
        if x < 0 || y < 0 || z < 0 || x as usize >= s[0] || y as usize >= s[1] || z as usize >= s[2]
        {
            return false;
        }
        self.data[x as usize + s[0] * (y as usize + s[1] * z as usize)]
    }

    /// The number of voxels that are set.
    pub fn count(&self) -> usize {
        self.data.iter().filter(|&&b| b).count()
    }

    /// The solid cubical complex: the closure of the set voxels.
    ///
    /// # Errors
    /// [`ComplexError::Empty`] when no voxel is set; size limits of [`CubicalComplex`].
    pub fn to_cubical(&self, spacing: f64) -> Result<CubicalComplex, ComplexError> {
        CubicalComplex::from_mask(&self.size, &self.data, spacing)
    }
}

/// How a digital surface resolves the non-manifold configurations of a voxel set.
///
/// Where two set voxels share only an edge (a linel with four surfels) or only a corner, the
/// boundary of their union is not a manifold. The convention picks which voxels count as
/// connected and so how the surface is glued there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Adjacency {
    /// (6, 18): set voxels are 6-connected, the background 18-connected. Voxels touching along
    /// an edge or at a corner are separate pieces of surface there: linels and pointels are
    /// duplicated, each surface wraps its own voxel. The default (as the usual digital topology
    /// of the object in DGtal's (6,18) setting).
    #[default]
    Object6,
    /// (18, 6): set voxels touching along an edge are connected: the surface passes between
    /// them, gluing each surfel to the one across the same background voxel.
    Object18,
}

/// One quad face of a digital surface: the square between a set voxel and an unset one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Surfel {
    /// The set voxel it bounds.
    pub voxel: [usize; 3],
    /// The axis of its normal (0, 1, 2).
    pub axis: u8,
    /// +1 when the outward normal is +e_axis, −1 when it is −e_axis.
    pub direction: i8,
}

impl Surfel {
    /// The Khalimsky coordinates of the surfel in the volume's doubled grid (voxel `p` at
    /// `2p + 1`).
    pub fn khalimsky(&self) -> [usize; 3] {
        let mut c = [
            2 * self.voxel[0] + 1,
            2 * self.voxel[1] + 1,
            2 * self.voxel[2] + 1,
        ];
        let a = self.axis as usize;
        if self.direction > 0 {
            c[a] += 1;
        } else {
            c[a] -= 1;
        }
        c
    }

    /// The outward unit normal.
    pub fn normal(&self) -> [f64; 3] {
        let mut n = [0.0; 3];
        n[self.axis as usize] = self.direction as f64;
        n
    }
}

/// The boundary of a set of voxels: a closed, oriented (outward normals) quad surface of
/// surfels (faces), linels (edges) and pointels (vertices), embedded in R³ with the voxels as
/// cubes of side `spacing`.
///
/// Surfels are numbered voxel by voxel (x fastest), and for each voxel in the order −x, +x,
/// −y, +y, −z, +z; vertices in order of first use. At non-manifold configurations linels and
/// pointels are duplicated according to the [`Adjacency`] convention, so the result is always
/// a 2-manifold: a valid [`SurfaceMesh`] (two of whose edges may share their endpoints under
/// [`Adjacency::Object18`]).
///
/// ```
/// use stokes_complex::{BinaryVolume, CellComplex, DigitalSurface, Adjacency};
/// let cube = BinaryVolume::from_fn([2, 2, 2], |_, _, _| true).unwrap();
/// let s = DigitalSurface::new(&cube, 1.0, Adjacency::Object6).unwrap();
/// assert_eq!(s.cell_counts(), vec![26, 48, 24]);
/// assert_eq!(s.euler_characteristic(), 2);
/// ```
#[derive(Clone, Debug)]
pub struct DigitalSurface {
    mesh: Embedded<SurfaceMesh>,
    surfels: Vec<Surfel>,
    spacing: f64,
}

/// For a normal along `a`, the two in-plane axes (b, c) with e_b × e_c = e_a.
fn plane_axes(a: usize) -> (usize, usize) {
    ((a + 1) % 3, (a + 2) % 3)
}

impl DigitalSurface {
    /// The boundary of the set voxels of `volume`.
    ///
    /// # Errors
    /// [`ComplexError::Empty`] when no voxel is set.
    pub fn new(
        volume: &BinaryVolume,
        spacing: f64,
        adjacency: Adjacency,
    ) -> Result<Self, ComplexError> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(ComplexError::InvalidGrid(format!(
                "spacing {spacing} must be positive and finite"
            )));
        }
        let s = volume.size();
        let mut surfels = Vec::new();
        for z in 0..s[2] {
            for y in 0..s[1] {
                for x in 0..s[0] {
                    if !volume.get(x as i64, y as i64, z as i64) {
                        continue;
                    }
                    for axis in 0..3u8 {
                        for direction in [-1i8, 1] {
                            let mut q = [x as i64, y as i64, z as i64];
                            q[axis as usize] += direction as i64;
                            if !volume.get(q[0], q[1], q[2]) {
                                surfels.push(Surfel {
                                    voxel: [x, y, z],
                                    axis,
                                    direction,
                                });
                            }
                        }
                    }
                }
            }
        }
        if surfels.is_empty() {
            return Err(ComplexError::Empty);
        }
        let ns = surfels.len();
        if 4 * ns >= u32::MAX as usize {
            return Err(ComplexError::TooLarge(4 * ns));
        }
        // pointel ids on the (n+1)³ lattice
        let pext = [s[0] + 1, s[1] + 1, s[2] + 1];
        let pid = |p: [usize; 3]| (p[0] + pext[0] * (p[1] + pext[1] * p[2])) as u64;
        let mut corner_pointel: Vec<[usize; 3]> = Vec::with_capacity(4 * ns);
        for sf in &surfels {
            let a = sf.axis as usize;
            let (b, c) = plane_axes(a);
            let mut q0 = sf.voxel;
            let mut eb = [0usize; 3];
            let mut ec = [0usize; 3];
            eb[b] = 1;
            ec[c] = 1;
            let add = |p: [usize; 3], d: [usize; 3]| [p[0] + d[0], p[1] + d[1], p[2] + d[2]];
            if sf.direction > 0 {
                q0[a] += 1;
                corner_pointel.extend([q0, add(q0, eb), add(add(q0, eb), ec), add(q0, ec)]);
            } else {
                corner_pointel.extend([q0, add(q0, ec), add(add(q0, eb), ec), add(q0, eb)]);
            }
        }
        // half-edge (s, i) runs from corner 4s+i to corner 4s+(i+1)%4; group by linel
        let head = |h: usize| (h & !3) | ((h + 1) & 3);
        let mut keyed: Vec<(u64, u64, u32)> = (0..4 * ns)
            .map(|h| {
                let (p, q) = (pid(corner_pointel[h]), pid(corner_pointel[head(h)]));
                (p.min(q), p.max(q), h as u32)
            })
            .collect();
        keyed.sort_unstable();
        let mut twin = vec![u32::MAX; 4 * ns];
        let mut i = 0;
        while i < keyed.len() {
            let mut j = i + 1;
            while j < keyed.len() && keyed[j].0 == keyed[i].0 && keyed[j].1 == keyed[i].1 {
                j += 1;
            }
            let group: Vec<usize> = keyed[i..j].iter().map(|k| k.2 as usize).collect();
            match group.len() {
                2 => {
                    twin[group[0]] = group[1] as u32;
                    twin[group[1]] = group[0] as u32;
                }
                4 => {
                    // pair the surfels that share their set voxel (Object6) or their unset one
                    let key = |h: usize| {
                        let sf = surfels[h / 4];
                        let mut v = sf.voxel.map(|x| x as i64);
                        if adjacency == Adjacency::Object18 {
                            v[sf.axis as usize] += sf.direction as i64;
                        }
                        v
                    };
                    let g0 = group[0];
                    let partner = group[1..]
                        .iter()
                        .copied()
                        .find(|&h| key(h) == key(g0))
                        .ok_or_else(|| {
                            ComplexError::InvalidGrid("inconsistent linel configuration".into())
                        })?;
                    let rest: Vec<usize> = group[1..]
                        .iter()
                        .copied()
                        .filter(|&h| h != partner)
                        .collect();
                    for (a, b) in [(g0, partner), (rest[0], rest[1])] {
                        twin[a] = b as u32;
                        twin[b] = a as u32;
                    }
                }
                n => {
                    return Err(ComplexError::InvalidGrid(format!(
                        "a linel with {n} surfels cannot occur in a voxel set"
                    )));
                }
            }
            i = j;
        }
        // glue corners along paired half-edges; the classes are the vertices
        let mut uf = UnionFind::<u32>::new(4 * ns);
        for h in 0..4 * ns {
            let t = twin[h] as usize;
            if t < h {
                continue;
            }
            uf.union(h as u32, head(t) as u32);
            uf.union(head(h) as u32, t as u32);
        }
        let mut vertex_of_root = vec![u32::MAX; 4 * ns];
        let mut positions = Vec::new();
        let mut corners = Vec::with_capacity(4 * ns);
        for h in 0..4 * ns {
            let r = uf.find_mut(h as u32) as usize;
            if vertex_of_root[r] == u32::MAX {
                vertex_of_root[r] = positions.len() as u32;
                let p = corner_pointel[h];
                positions.push([
                    p[0] as f64 * spacing,
                    p[1] as f64 * spacing,
                    p[2] as f64 * spacing,
                ]);
            }
            corners.push(vertex_of_root[r]);
        }
        let mut faces = FaceList::with_capacity(ns, 4 * ns);
        for q in corners.chunks(4) {
            faces.push(q);
        }
        let mesh = SurfaceMesh::from_pairing(positions.len(), &faces, twin)?;
        Ok(DigitalSurface {
            mesh: Embedded::new(mesh, positions)?,
            surfels,
            spacing,
        })
    }

    /// The surface as an embedded quad mesh.
    pub fn mesh(&self) -> &Embedded<SurfaceMesh> {
        &self.mesh
    }

    /// The surfels, indexed like the faces.
    pub fn surfels(&self) -> &[Surfel] {
        &self.surfels
    }

    /// The voxel side.
    pub fn spacing(&self) -> f64 {
        self.spacing
    }
}

impl CellComplex for DigitalSurface {
    fn cell_shape(&self) -> crate::CellShape {
        crate::CellShape::Cube
    }

    fn dim(&self) -> usize {
        2
    }
    fn num_cells(&self, k: usize) -> usize {
        self.mesh.num_cells(k)
    }
    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        self.mesh.boundary(k)
    }
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        self.mesh.cell_vertices(k, i)
    }
}

impl Embedding for DigitalSurface {
    fn vertex_position(&self, v: usize) -> [f64; 3] {
        self.mesh.vertex_position(v)
    }
}
