//! Graphs as 1-complexes: vertices, oriented edges, and ∂₁.

use crate::{CellComplex, ComplexError, Incidence};

/// A graph as an oriented 1-complex: `n` vertices numbered 0..n and edges in input order,
/// edge e = (a, b) oriented from a to b, so ∂₁e = b − a (column e of ∂₁ holds −1 at a and
/// +1 at b). Parallel edges are allowed (each its own 1-cell); loops (a, a) are not (their
/// boundary would be 0, not a difference of two vertices).
///
/// With the unit metric (every edge of length 1, `stokes_dec::Geometry`) or given lengths
/// (`stokes_dec::Intrinsic`), a calculus on it has the Hodge stars of the segment dual:
/// ⋆₀(v) = ½ Σ_{e ∋ v} ℓₑ (half of every incident edge), ⋆₁(e) = 1/ℓₑ, so that d₀ᵀ⋆₁d₀ is
/// the graph Laplacian with weights 1/ℓ.
///
/// ```
/// use stokes_complex::{CellComplex, Graph};
/// let g = Graph::new(4, vec![[0, 1], [1, 2], [2, 0], [2, 3]]).unwrap();
/// assert_eq!(g.cell_counts(), vec![4, 4]);
/// assert_eq!(g.euler_characteristic(), 0); // one cycle, one component
/// assert_eq!(g.degrees(), vec![2, 2, 3, 1]);
/// assert!(Graph::new(2, vec![[0, 2]]).is_err()); // vertex 2 does not exist
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Graph {
    n_vertices: usize,
    edges: Vec<[u32; 2]>,
    d1: Incidence,
}

impl Graph {
    /// The graph on `n_vertices` vertices with the given edges.
    ///
    /// # Errors
    /// [`ComplexError::Empty`] without edges; [`ComplexError::IndexOutOfRange`] naming the
    /// edge and the vertex at or beyond `n_vertices`; [`ComplexError::RepeatedVertex`] for a
    /// loop (a, a); [`ComplexError::TooLarge`] beyond 32-bit indices.
    pub fn new(n_vertices: usize, edges: Vec<[u32; 2]>) -> Result<Self, ComplexError> {
        if edges.is_empty() {
            return Err(ComplexError::Empty);
        }
        if n_vertices > u32::MAX as usize {
            return Err(ComplexError::TooLarge(n_vertices));
        }
        if edges.len() > u32::MAX as usize {
            return Err(ComplexError::TooLarge(edges.len()));
        }
        let mut row_idx = Vec::with_capacity(2 * edges.len());
        let mut sign = Vec::with_capacity(2 * edges.len());
        for (e, &[a, b]) in edges.iter().enumerate() {
            for v in [a, b] {
                if v as usize >= n_vertices {
                    return Err(ComplexError::IndexOutOfRange {
                        cell: e,
                        vertex: u64::from(v),
                        n_vertices,
                    });
                }
            }
            if a == b {
                return Err(ComplexError::RepeatedVertex { cell: e, vertex: a });
            }
            row_idx.extend([a, b]);
            sign.extend([-1i8, 1]);
        }
        let d1 = Incidence::from_fixed_columns(n_vertices, 2, row_idx, sign);
        Ok(Graph {
            n_vertices,
            edges,
            d1,
        })
    }

    /// The edges (a, b), in input order.
    pub fn edges(&self) -> &[[u32; 2]] {
        &self.edges
    }

    /// The number of edges at every vertex.
    pub fn degrees(&self) -> Vec<u32> {
        self.d1.row_counts()
    }

    /// The vertices on no edge, in increasing order.
    pub fn isolated_vertices(&self) -> Vec<usize> {
        let d = self.degrees();
        (0..self.n_vertices).filter(|&v| d[v] == 0).collect()
    }
}

impl CellComplex for Graph {
    fn dim(&self) -> usize {
        1
    }

    fn num_cells(&self, k: usize) -> usize {
        match k {
            0 => self.n_vertices,
            1 => self.edges.len(),
            _ => 0,
        }
    }

    fn boundary(&self, k: usize) -> Result<&Incidence, ComplexError> {
        if k == 1 {
            Ok(&self.d1)
        } else {
            Err(ComplexError::DegreeOutOfRange { k, dim: 1 })
        }
    }

    /// Vertex i is `[i]`; edge e = (a, b) is `[a, b]`.
    fn cell_vertices(&self, k: usize, i: usize) -> Vec<u32> {
        match k {
            0 => {
                assert!(i < self.n_vertices, "vertex {i} does not exist");
                vec![i as u32]
            }
            1 => self.edges[i].to_vec(),
            _ => panic!("a graph has no {k}-cells"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check_boundary_of_boundary;

    #[test]
    fn incidence_orients_edges_from_first_to_second_vertex() {
        let g = Graph::new(3, vec![[2, 0], [0, 1]]).unwrap();
        assert_eq!(
            g.boundary(1).unwrap().to_dense(),
            vec![vec![1, -1], vec![0, 1], vec![-1, 0]]
        );
        assert!(check_boundary_of_boundary(&g).is_ok());
        assert_eq!(g.boundary_facets(), vec![1, 2]);
        assert_eq!(
            Graph::new(5, vec![[0, 1]]).unwrap().isolated_vertices(),
            vec![2, 3, 4]
        );
    }

    #[test]
    fn bad_edges_are_named() {
        assert_eq!(
            Graph::new(3, vec![[0, 1], [1, 3]]),
            Err(ComplexError::IndexOutOfRange {
                cell: 1,
                vertex: 3,
                n_vertices: 3
            })
        );
        assert_eq!(
            Graph::new(3, vec![[1, 1]]),
            Err(ComplexError::RepeatedVertex { cell: 0, vertex: 1 })
        );
        assert_eq!(Graph::new(3, vec![]), Err(ComplexError::Empty));
    }
}
