//! Discretisation per degree: a dual structure whose Hodge star in each degree comes from a
//! dual of its own (as the Hodge tags of CombinatorialSpaces.jl choose a discretisation per
//! operator), e.g. Meyer et al.'s mixed vertex areas for ⋆₀ with the circumcentric ⋆₁:
//!
//! ```
//! use stokes_dec::{Calculus, Circumcentric, D0, Dim2, MixedVoronoi, PerDegree};
//! let sphere = stokes_complex::generators::icosphere(1).unwrap();
//! let calc = Calculus::<_, Dim2>::with_dual(
//!     &sphere,
//!     PerDegree::new(Circumcentric).star(0, MixedVoronoi),
//! )
//! .unwrap();
//! assert_eq!(calc.dual_name(), "star0 mixed, else circumcentric");
//! let _mass = calc.star::<D0>().unwrap();
//! ```

use crate::DecError;
use crate::dual::{DualStructure, Volumes};
use crate::geometry::Geometry;
use std::sync::Arc;

/// A dual structure assembled degree by degree: ⋆ₖ (the dual volumes of k-cells) from the
/// dual chosen for degree k with [`star`](Self::star), every other degree and the primal
/// volumes from the base dual. Its [name](DualStructure::name) lists the choices, e.g.
/// `"star0 mixed, else circumcentric"`.
#[derive(Clone)]
pub struct PerDegree {
    base: Arc<dyn DualStructure>,
    chosen: Vec<(usize, Arc<dyn DualStructure>)>,
    name: String,
}

impl PerDegree {
    /// Every degree from `base`.
    pub fn new(base: impl DualStructure + 'static) -> Self {
        let base: Arc<dyn DualStructure> = Arc::new(base);
        let name = base.name().to_string();
        PerDegree {
            base,
            chosen: Vec::new(),
            name,
        }
    }

    /// ⋆ₖ from `dual` (a later choice for the same degree replaces an earlier one).
    pub fn star(mut self, k: usize, dual: impl DualStructure + 'static) -> Self {
        self.chosen.retain(|(j, _)| *j != k);
        self.chosen.push((k, Arc::new(dual)));
        self.chosen.sort_by_key(|(j, _)| *j);
        let parts: Vec<String> = self
            .chosen
            .iter()
            .map(|(j, d)| format!("star{j} {}", d.name()))
            .collect();
        self.name = format!("{}, else {}", parts.join(", "), self.base.name());
        self
    }
}

impl std::fmt::Debug for PerDegree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PerDegree({})", self.name)
    }
}

impl DualStructure for PerDegree {
    fn name(&self) -> &str {
        &self.name
    }
    /// The base's volumes with `dual[k]` replaced by the chosen dual's for each chosen k.
    ///
    /// # Errors
    /// Those of every dual involved; [`DecError::Unsupported`] if a chosen dual defines no
    /// dual volumes in its degree.
    fn volumes(&self, g: &dyn Geometry) -> Result<Volumes, DecError> {
        let mut v = self.base.volumes(g)?;
        for (k, dual) in &self.chosen {
            let other = dual.volumes(g)?;
            let d =
                other
                    .dual
                    .into_iter()
                    .nth(*k)
                    .flatten()
                    .ok_or_else(|| DecError::Unsupported {
                        operator: format!("star{k}"),
                        dual: dual.name().into(),
                        reason: format!("it defines no dual volumes in degree {k}"),
                    })?;
            if let Some(slot) = v.dual.get_mut(*k) {
                *slot = Some(d);
            }
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Barycentric, Calculus, Circumcentric, D0, D1, Dim2, Matrix, MixedVoronoi};

    fn diagonal(m: &Matrix) -> Vec<f64> {
        m.diagonal().map(<[f64]>::to_vec).unwrap_or_default()
    }

    #[test]
    fn each_degree_comes_from_its_own_dual() {
        let torus = stokes_complex::generators::torus(1.0, 0.3, 10, 6).unwrap();
        let per = Calculus::<_, Dim2>::with_dual(
            &torus,
            PerDegree::new(Circumcentric)
                .star(0, Barycentric)
                .star(0, MixedVoronoi),
        )
        .unwrap();
        assert_eq!(per.dual_name(), "star0 mixed, else circumcentric");
        let mixed = Calculus::<_, Dim2>::with_dual(&torus, MixedVoronoi).unwrap();
        let circ = Calculus::<_, Dim2>::new(&torus).unwrap();
        let s0 = |c: &Calculus<_, Dim2>| diagonal(c.star::<D0>().unwrap().matrix());
        let s1 = |c: &Calculus<_, Dim2>| diagonal(c.star::<D1>().unwrap().matrix());
        assert_eq!(s0(&per), s0(&mixed));
        assert_eq!(s1(&per), s1(&circ));
        assert_ne!(s0(&per), s0(&circ));
        // a dual without volumes in the chosen degree is named in the error
        let bad = Calculus::<_, Dim2>::with_dual(
            &torus,
            PerDegree::new(Barycentric).star(1, MixedVoronoi),
        )
        .unwrap();
        assert!(matches!(
            bad.star::<D1>(),
            Err(DecError::Unsupported { .. })
        ));
    }
}
