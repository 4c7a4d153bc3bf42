//! The built-in inputs, so that every command runs without files.

use stokes_complex::generators;
use stokes_complex::io::{GrayVolume, MeshData};

/// Names accepted by `--builtin`.
pub const NAMES: &[&str] = &[
    "torus",
    "sphere",
    "klein-bottle",
    "projective-plane",
    "mobius",
    "disk",
    "annulus",
    "genus2",
    "cube-tets",
    "voxel-ball",
    "voxel-torus",
    "noisy-cube",
    "voxel-cube",
    "voxel-cylinder",
];

/// The built-in volume called `name`, if it is one.
pub fn volume(name: &str) -> crate::CliResult<Option<GrayVolume>> {
    Ok(match name {
        "voxel-ball" => Some(GrayVolume::from_binary(&generators::voxel_ball(24, 0.8)?)),
        "voxel-torus" => Some(GrayVolume::from_binary(&generators::voxel_torus(
            32, 0.6, 0.25,
        )?)),
        // a 24³ cube (margin 4) and a cylinder of radius 8 and height 16 in 24³
        "voxel-cube" => Some(GrayVolume::from_binary(
            &stokes_phasefield::digital::voxel_cube(24, 4)?,
        )),
        "voxel-cylinder" => Some(GrayVolume::from_binary(
            &stokes_phasefield::digital::voxel_cylinder(24, 8.0, 4)?,
        )),
        _ => None,
    })
}

/// The built-in mesh called `name`.
pub fn mesh(name: &str) -> crate::CliResult<MeshData> {
    Ok(match name {
        "torus" => MeshData::from_surface(&generators::torus(1.0, 0.4, 32, 16)?),
        "sphere" => MeshData::from_surface(&generators::icosphere(3)?),
        "klein-bottle" => MeshData::from_surface(&generators::klein_bottle(24, 12)?),
        "projective-plane" => MeshData::from_surface(&generators::projective_plane(2)?),
        "mobius" => MeshData::from_surface(&generators::mobius_strip(32, 4)?),
        "disk" => MeshData::from_surface(&generators::disk(8, 24)?),
        "annulus" => MeshData::from_surface(&generators::annulus(0.5, 1.0, 6, 32)?),
        "genus2" => MeshData::from_surface(&generators::genus_surface(2, 4)?),
        // the unit cube with 16 squares per side edge (3072 triangles) and Gaussian vertex
        // noise of σ = 1% of its side (seed 1)
        "noisy-cube" => MeshData::from_surface(&stokes_phasefield::mesh::add_vertex_noise(
            &stokes_phasefield::mesh::cube_mesh(16)?,
            0.01,
            1,
        )?),
        "cube-tets" => {
            let c = generators::cube_tetrahedra(4, 1.0)?;
            let positions = c.positions().to_vec();
            let tets = c
                .simplices(3)
                .chunks(4)
                .map(|t| [t[0], t[1], t[2], t[3]])
                .collect();
            MeshData {
                positions,
                tets,
                ..Default::default()
            }
        }
        other => {
            return Err(format!("unknown built-in '{other}' (known: {})", NAMES.join(", ")).into());
        }
    })
}
