//! Deflating the kernel of the Laplacian: the constants of the connected components.

use crate::spectrum::EigenOptions;
use stokes_complex::CellComplex;

impl EigenOptions<f64> {
    /// These options with the indicator (1 on its vertices, 0 elsewhere) of each connected
    /// component of `c` with more than one vertex deflated, at most `k` of them: they span the
    /// kernel of L = d₀ᵀ⋆₁d₀ (L·1 = 0 on every component, closed or not), on which the
    /// eigensolver would otherwise stall (a repaired scan may have hundreds of components).
    /// `k` of them suffice for `k` eigenpairs (the `k` smallest eigenvalues are then all zero);
    /// isolated vertices have none.
    pub fn deflating_components<C: CellComplex + ?Sized>(mut self, c: &C, k: usize) -> Self {
        let comps = c.connected_components();
        let mut size = vec![0usize; comps.count];
        for &v in &comps.vertex_component {
            size[v as usize] += 1;
        }
        for comp in (0..comps.count).filter(|&i| size[i] > 1).take(k) {
            let indicator = comps
                .vertex_component
                .iter()
                .map(|&x| if x as usize == comp { 1.0 } else { 0.0 })
                .collect();
            self = self.deflating(indicator);
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stokes_complex::{FaceList, PolygonComplex};

    #[test]
    fn one_indicator_per_component_of_more_than_one_vertex_at_most_k() {
        // two triangles apart and an isolated vertex 6
        let faces = FaceList::from_triangles(&[[0, 1, 2], [3, 4, 5]]);
        let c = PolygonComplex::new(7, &faces).unwrap();
        let o = EigenOptions::default().deflating_components(&c, 5);
        assert_eq!(
            o.deflate,
            vec![
                vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
                vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0]
            ]
        );
        let one = EigenOptions::default().deflating_components(&c, 1);
        assert_eq!(one.deflate.len(), 1);
    }
}
