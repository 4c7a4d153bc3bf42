//! General simplicial complexes of dimension 0 to 3 (graphs, triangle complexes, tetrahedral
//! meshes), manifold or not.

use crate::{CellComplex, ComplexError, Incidence};

/// A simplicial complex of dimension at most 3, from a list of simplices.
///
/// Any valid complex is accepted, manifold or not (homology of non-manifold complexes is
/// legitimate): branching edges, pinched vertices, dangling edges, several components.
///
/// **Numbering and orientation.** Vertices keep their input numbering (unreferenced vertices
/// are kept). The simplices of the top dimension n keep input order and their input
/// orientation (the order of their vertices). Every lower-dimensional simplex of degree
/// 1 ≤ k < n, whether derived as a face or given explicitly, is stored once with its vertices
/// ascending, which is its orientation, and these are numbered in lexicographic order of their
/// sorted vertex tuples (as PyDEC does).
///
/// **Boundary.** ∂[v₀,…,vₖ] = Σᵢ (−1)ⁱ [v₀,…,v̂ᵢ,…,vₖ], each face then re-expressed in its
/// stored orientation (sign × parity of the sorting permutation).
///
/// ```
/// use stokes_complex::{CellComplex, SimplicialComplex};
/// // the boundary of a tetrahedron: a sphere
/// let s = SimplicialComplex::new(4, [[0u32, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).unwrap();
/// assert_eq!(s.cell_counts(), vec![4, 6, 4]);
/// assert_eq!(s.euler_characteristic(), 2);
/// ```
#[derive(Clone, Debug)]
pub struct SimplicialComplex {
    n_vertices: usize,
    dim: usize,
    /// `simplices[k]` for k ≥ 1: flat vertex lists, k+1 per simplex.
    simplices: [Vec<u32>; 4],
    /// `boundary[k-1]` = ∂ₖ.
    boundary: Vec<Incidence>,
}

const PAD: u32 = u32::MAX;

/// The sorted, padded key of a simplex and the parity (+1/−1) of the sorting permutation.
fn sorted_key(v: &[u32]) -> ([u32; 4], i8) {
    let mut key = [PAD; 4];
    key[..v.len()].copy_from_slice(v);
    let mut parity = 1i8;
    // insertion sort on at most 4 elements, counting transpositions
    for i in 1..v.len() {
        let mut j = i;
        while j > 0 && key[j - 1] > key[j] {
            key.swap(j - 1, j);
            parity = -parity;
            j -= 1;
        }
    }
    (key, parity)
}

impl SimplicialComplex {
    /// Builds the complex on `n_vertices` vertices from simplices given as vertex lists
    /// (1 to 4 vertices each). Lower-dimensional faces are derived.
    ///
    /// # Errors
    /// [`ComplexError::Empty`] with no vertices, [`ComplexError::BadCellSize`] for an empty
    /// list, [`ComplexError::DimensionTooLarge`] for more than 4 vertices,
    /// [`ComplexError::IndexOutOfRange`], [`ComplexError::RepeatedVertex`] and
    /// [`ComplexError::RepeatedCell`] (two simplices of the top dimension with the same vertex
    /// set), each naming the simplex by its input position.
    pub fn new<I, S>(n_vertices: usize, simplices: I) -> Result<Self, ComplexError>
    where
        I: IntoIterator<Item = S>,
        S: AsRef<[u32]>,
    {
        if n_vertices == 0 {
            return Err(ComplexError::Empty);
        }
        if n_vertices >= u32::MAX as usize {
            return Err(ComplexError::TooLarge(n_vertices));
        }
        let mut given: [Vec<(usize, [u32; 4])>; 4] = Default::default();
        let mut top: Vec<u32> = Vec::new();
        let mut top_dim = 0usize;
        let mut top_ids: Vec<usize> = Vec::new();
        for (idx, s) in simplices.into_iter().enumerate() {
            let s = s.as_ref();
            if s.is_empty() {
                return Err(ComplexError::BadCellSize {
                    cell: idx,
                    len: 0,
                    expected: "a simplex needs at least one vertex",
                });
            }
            if s.len() > 4 {
                return Err(ComplexError::DimensionTooLarge {
                    cell: idx,
                    dim: s.len() - 1,
                });
            }
            for (i, &v) in s.iter().enumerate() {
                if v as usize >= n_vertices {
                    return Err(ComplexError::IndexOutOfRange {
                        cell: idx,
                        vertex: v as u64,
                        n_vertices,
                    });
                }
                if s[..i].contains(&v) {
                    return Err(ComplexError::RepeatedVertex {
                        cell: idx,
                        vertex: v,
                    });
                }
            }
            let k = s.len() - 1;
            if k > top_dim {
                // the earlier top simplices become "given lower" ones
                for (j, chunk) in top.chunks(top_dim + 1).enumerate() {
                    given[top_dim].push((top_ids[j], sorted_key(chunk).0));
                }
                top.clear();
                top_ids.clear();
                top_dim = k;
            }
            if k == top_dim {
                top.extend_from_slice(s);
                top_ids.push(idx);
            } else if k > 0 {
                given[k].push((idx, sorted_key(s).0));
            }
        }
        // repeated top simplices
        {
            let mut keys: Vec<([u32; 4], usize)> = top
                .chunks(top_dim + 1)
                .zip(&top_ids)
                .map(|(c, &i)| (sorted_key(c).0, i))
                .collect();
            keys.sort_unstable();
            for w in keys.windows(2) {
                if w[0].0 == w[1].0 {
                    return Err(ComplexError::RepeatedCell {
                        first: w[0].1.min(w[1].1),
                        second: w[0].1.max(w[1].1),
                    });
                }
            }
        }
        Self::assemble(n_vertices, top_dim, top, given)
    }

    fn assemble(
        n_vertices: usize,
        dim: usize,
        top: Vec<u32>,
        given: [Vec<(usize, [u32; 4])>; 4],
    ) -> Result<Self, ComplexError> {
        let mut simplices: [Vec<u32>; 4] = Default::default();
        let mut keys: [Vec<[u32; 4]>; 4] = Default::default();
        if dim > 0 {
            simplices[dim] = top;
        }
        // derive faces top-down
        for k in (1..dim).rev() {
            let upper = &simplices[k + 1];
            let mut ks: Vec<[u32; 4]> = Vec::with_capacity(upper.len() + given[k].len());
            for s in upper.chunks(k + 2) {
                for i in 0..k + 2 {
                    let mut face = [0u32; 3];
                    let mut m = 0;
                    for (j, &v) in s.iter().enumerate() {
                        if j != i {
                            face[m] = v;
                            m += 1;
                        }
                    }
                    ks.push(sorted_key(&face[..k + 1]).0);
                }
            }
            ks.extend(given[k].iter().map(|g| g.1));
            ks.sort_unstable();
            ks.dedup();
            simplices[k] = ks.iter().flat_map(|key| key[..k + 1].to_vec()).collect();
            keys[k] = ks;
        }
        for k in 1..=dim {
            let n = simplices[k].len() / (k + 1);
            if n >= u32::MAX as usize {
                return Err(ComplexError::TooLarge(n));
            }
        }
        let mut boundary = Vec::with_capacity(dim);
        for k in 1..=dim {
            let nrows = if k == 1 {
                n_vertices
            } else {
                keys[k - 1].len()
            };
            let mut rows = Vec::with_capacity(simplices[k].len());
            let mut signs = Vec::with_capacity(simplices[k].len());
            for s in simplices[k].chunks(k + 1) {
                for i in 0..=k {
                    let mut face = [0u32; 3];
                    let mut m = 0;
                    for (j, &v) in s.iter().enumerate() {
                        if j != i {
                            face[m] = v;
                            m += 1;
                        }
                    }
                    let alt: i8 = if i % 2 == 0 { 1 } else { -1 };
                    if k == 1 {
                        rows.push(face[0]);
                        signs.push(alt);
                    } else {
                        let (key, parity) = sorted_key(&face[..k]);
                        let r = keys[k - 1]
                            .binary_search(&key)
                            .expect("every face was derived");
                        rows.push(r as u32);
                        signs.push(alt * parity);
                    }
                }
            }
            boundary.push(Incidence::from_fixed_columns(nrows, k + 1, rows, signs));
        }
        Ok(SimplicialComplex {
            n_vertices,
            dim,
            simplices,
            boundary,
        })
    }

    /// The k-simplices as a flat list of vertex indices, k+1 per simplex, in their stored
    /// orientation (k ≥ 1; empty above the dimension).
    pub fn simplices(&self, k: usize) -> &[u32] {
        if (1..=3).contains(&k) {
            &self.simplices[k]
        } else {
            &[]
        }
    }

    /// The index of the simplex with the given vertices (any order) and the sign relating the
    /// given vertex order to the stored orientation, if it exists.
    pub fn find(&self, vertices: &[u32]) -> Option<(usize, i8)> {
        let k = vertices.len().checked_sub(1)?;
        if k == 0 {
            return ((vertices[0] as usize) < self.n_vertices).then_some((vertices[0] as usize, 1));
        }
        if k > self.dim {
            return None;
        }
        let (key, parity) = sorted_key(vertices);
        let list = &self.simplices[k];
        if k < self.dim {
            // lexicographically sorted: binary search over chunks
            let n = list.len() / (k + 1);
            let (mut lo, mut hi) = (0usize, n);
            while lo < hi {
                let mid = (lo + hi) / 2;
                let c = &list[mid * (k + 1)..(mid + 1) * (k + 1)];
                match c.cmp(&key[..k + 1]) {
                    std::cmp::Ordering::Less => lo = mid + 1,
                    std::cmp::Ordering::Greater => hi = mid,
                    std::cmp::Ordering::Equal => return Some((mid, parity)),
                }
            }
            None
        } else {
            list.chunks(k + 1).enumerate().find_map(|(i, c)| {
                let (ck, cp) = sorted_key(c);
                (ck == key).then_some((i, parity * cp))
            })
        }
    }
}

impl CellComplex for SimplicialComplex {
    fn dim(&self) -> usize {
        self.dim
    }

    fn num_cells(&self, k: usize) -> usize {
        match k {
            0 => self.n_vertices,
            k if k <= self.dim => self.simplices[k].len() / (k + 1),
            _ => 0,
        }
    }

    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        if k == 0 || k > self.dim {
            return Err(ComplexError::DegreeOutOfRange { k, dim: self.dim });
        }
        Ok(&self.boundary[k - 1])
    }

    /// The oriented vertex tuple of the simplex.
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        if k == 0 {
            return vec![i as u32];
        }
        self.simplices[k][i * (k + 1)..(i + 1) * (k + 1)].to_vec()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check_boundary_of_boundary;

    #[test]
    fn tetrahedron_and_its_faces() {
        let t = SimplicialComplex::new(4, [[0u32, 1, 2, 3]]).unwrap();
        assert_eq!(t.cell_counts(), vec![4, 6, 4, 1]);
        assert_eq!(t.euler_characteristic(), 1);
        check_boundary_of_boundary(&t).unwrap();
        // ∂[0,1,2,3] = [1,2,3] − [0,2,3] + [0,1,3] − [0,1,2]
        let d3 = t.boundary(3).unwrap();
        let col: Vec<_> = d3.column(0).collect();
        let want = [
            (t.find(&[1, 2, 3]).unwrap().0, 1),
            (t.find(&[0, 2, 3]).unwrap().0, -1),
            (t.find(&[0, 1, 3]).unwrap().0, 1),
            (t.find(&[0, 1, 2]).unwrap().0, -1),
        ];
        assert_eq!(col, want);
    }

    #[test]
    fn odd_orientation_of_top_cell() {
        let t = SimplicialComplex::new(3, [[1u32, 0, 2]]).unwrap();
        // ∂[1,0,2] = [0,2] − [1,2] + [1,0] = [0,2] − [1,2] − [0,1]
        let d2 = t.boundary(2).unwrap();
        let mut col: Vec<_> = d2.column(0).collect();
        col.sort();
        assert_eq!(col, vec![(0, -1), (1, 1), (2, -1)]);
        assert_eq!(t.find(&[2, 0, 1]), Some((0, -1)));
    }

    #[test]
    fn mixed_dimensions_and_errors() {
        let s = SimplicialComplex::new(5, vec![vec![0u32, 1, 2], vec![2, 3], vec![4]]).unwrap();
        assert_eq!(s.cell_counts(), vec![5, 4, 1]);
        assert_eq!(s.connected_components().count, 2);
        assert!(matches!(
            SimplicialComplex::new(3, [[0u32, 1, 3]]),
            Err(ComplexError::IndexOutOfRange {
                cell: 0,
                vertex: 3,
                ..
            })
        ));
        assert!(matches!(
            SimplicialComplex::new(3, [[0u32, 1, 1]]),
            Err(ComplexError::RepeatedVertex { cell: 0, vertex: 1 })
        ));
        assert!(matches!(
            SimplicialComplex::new(3, [[0u32, 1, 2], [2, 1, 0]]),
            Err(ComplexError::RepeatedCell {
                first: 0,
                second: 1
            })
        ));
        assert!(matches!(
            SimplicialComplex::new(0, Vec::<Vec<u32>>::new()),
            Err(ComplexError::Empty)
        ));
    }
}
