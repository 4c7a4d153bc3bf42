//! `stokes.volume(array)`: boolean pixel and voxel sets as cubical complexes.

use crate::error::Res;
use pyo3::prelude::*;
use stokes_complex::{BinaryVolume, CubicalComplex};

/// A 2-D or 3-D set of pixels or voxels (numpy axes in C order: the last axis is x).
#[pyclass(frozen, module = "stokes._stokes")]
pub struct VolumeHandle {
    /// The numpy shape, `(h, w)` or `(d, h, w)`.
    pub shape: Vec<usize>,
    /// The cells, C order (x fastest).
    pub mask: Vec<bool>,
}

impl VolumeHandle {
    /// The size in the library's order (x first).
    pub fn size(&self) -> Vec<usize> {
        self.shape.iter().rev().copied().collect()
    }

    /// The closure of the set cells, unit spacing.
    pub fn complex(&self) -> Res<CubicalComplex> {
        Ok(CubicalComplex::from_mask(&self.size(), &self.mask, 1.0)?)
    }

    /// A 3-D set as a binary volume.
    pub fn binary(&self) -> Res<BinaryVolume> {
        let s = self.size();
        Ok(BinaryVolume::new([s[0], s[1], s[2]], self.mask.clone())?)
    }
}

#[pymethods]
impl VolumeHandle {
    /// A set from its numpy shape and C-order flags.
    #[new]
    fn new(shape: Vec<usize>, mask: numpy::PyReadonlyArray1<'_, bool>) -> PyResult<Self> {
        let mask = mask.as_array().to_vec();
        if !(2..=3).contains(&shape.len()) {
            return Err(crate::error::stokes_error(format!(
                "a volume is a 2-D or 3-D array, got {} dimensions",
                shape.len()
            )));
        }
        if shape.iter().product::<usize>() != mask.len() {
            return Err(crate::error::stokes_error(
                "the shape does not match the data",
            ));
        }
        Ok(VolumeHandle { shape, mask })
    }

    /// The number of set cells.
    #[getter]
    fn count(&self) -> usize {
        self.mask.iter().filter(|&&b| b).count()
    }
}
