//! Reading the input of a command: a mesh file, an image, a volume or a built-in.

use clap::Args;
use std::path::PathBuf;
use stokes_complex::Image;
use stokes_complex::io::{self, MeshData, vol::GrayVolume};

/// The input options shared by the commands that take a complex.
#[derive(Args, Debug, Clone)]
pub struct InputArgs {
    /// A mesh file: .obj, .ply, .off or MEDIT .mesh; `-` reads standard input.
    #[arg(long, value_name = "FILE", group = "input")]
    pub mesh: Option<PathBuf>,
    /// The format of --mesh, whatever its name; without it, the extension, or for `-` the
    /// content (`ply`, an OFF header, `MeshVersionFormatted`, else OBJ).
    #[arg(long = "format", value_enum, value_name = "FORMAT", requires = "mesh")]
    pub mesh_format: Option<crate::stdio::MeshFormatArg>,
    /// An image file (.png, .pgm, .ppm): its pixel grid.
    #[arg(long, value_name = "FILE", group = "input")]
    pub image: Option<PathBuf>,
    /// A voxel volume: a DGtal .vol file or a directory of PNG/PGM slices.
    #[arg(long, value_name = "FILE|DIR", group = "input")]
    pub volume: Option<PathBuf>,
    /// A built-in input (torus, sphere, klein-bottle, projective-plane, mobius, disk,
    /// annulus, genus2, cube-tets, voxel-ball, voxel-torus, noisy-cube, voxel-cube,
    /// voxel-cylinder); each command's default input is named in its description.
    #[arg(long, value_name = "NAME", group = "input")]
    pub builtin: Option<String>,
    /// For volumes (and images where a command reads them as a pixel set): cells with a
    /// value above this threshold (0–255) are set.
    #[arg(long, default_value_t = 0)]
    pub threshold: u8,
}

/// A loaded input.
pub enum Input {
    /// A mesh (surface or tetrahedral).
    Mesh(MeshData, String),
    /// An image.
    Image(Image, String),
    /// A gray volume.
    Volume(GrayVolume, String),
}

impl InputArgs {
    /// Loads whatever was asked for.
    pub fn load(&self) -> crate::CliResult<Input> {
        if let Some(p) = &self.mesh {
            let (mesh, name) = crate::stdio::read_mesh(p, self.mesh_format)?;
            return Ok(Input::Mesh(mesh, name));
        }
        if let Some(p) = &self.image {
            return Ok(Input::Image(
                stokes_complex::raster::read_image(p)?,
                p.display().to_string(),
            ));
        }
        if let Some(p) = &self.volume {
            let v = if p.is_dir() {
                stokes_complex::raster::read_png_slices(p)?
            } else {
                io::vol::read_volume(p)?
            };
            return Ok(Input::Volume(v, p.display().to_string()));
        }
        let name = self.builtin.as_deref().unwrap_or("torus");
        if let Some(v) = crate::builtin::volume(name)? {
            return Ok(Input::Volume(v, format!("built-in {name}")));
        }
        Ok(Input::Mesh(
            crate::builtin::mesh(name)?,
            format!("built-in {name}"),
        ))
    }
}
