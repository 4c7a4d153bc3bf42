//! # stokes-viz
//!
//! Pictures of discrete fields, with no dependency beyond `stokes-complex`: a small software
//! renderer ([`render`], [`render_marked`]) that draws a polygon mesh to an RGB [`Image`]
//! (fixed three-quarter camera framing the bounding box, two-sided Lambert shading, polygon
//! edges, curves and dots on top), SVG line plots ([`Plot`]) for convergence studies, and
//! colour maps ([`viridis`], [`LOOP_COLORS`]).
//!
//! Draw a scalar field (one value per vertex) on any embedded 2-complex and save it:
//!
//! ```
//! use stokes_complex::{generators, CellComplex};
//! use stokes_viz::{Style, draw_vertex_field};
//! let sphere = generators::icosphere(2).unwrap();
//! // the height z as the field
//! let z: Vec<f64> = sphere.positions().iter().map(|p| p[2]).collect();
//! let style = Style { width: 160, height: 120, ..Style::default() };
//! let img = draw_vertex_field(&sphere, &z, &style).unwrap();
//! assert_eq!((img.width(), img.height()), (160, 120));
//! // the background is white, the sphere in the middle is not
//! let px = |x: usize, y: usize| [0, 1, 2].map(|c| img.get(x, y, c));
//! assert_eq!(px(0, 0), [1.0, 1.0, 1.0]);
//! assert_ne!(px(80, 60), [1.0, 1.0, 1.0]);
//! // with the `image` feature of stokes-complex:
//! // stokes_complex::raster::write_image(&img, std::path::Path::new("sphere.png"))?;
//! ```
//!
//! Plot a convergence curve as SVG:
//!
//! ```
//! use stokes_viz::{Plot, Scale, Series, fitted_rate};
//! let points: Vec<[f64; 2]> = [0.1, 0.05, 0.025].iter().map(|&h: &f64| [h, h * h]).collect();
//! assert!((fitted_rate(&points).unwrap() - 2.0).abs() < 1e-12);
//! let plot = Plot {
//!     title: "error".into(),
//!     x_label: "h".into(),
//!     y_label: "‖u − uₕ‖".into(),
//!     x_scale: Scale::Log,
//!     y_scale: Scale::Log,
//!     series: vec![Series { label: "P1".into(), points }],
//! };
//! let svg = plot.to_svg().unwrap();
//! assert_eq!(svg.matches("<polyline").count(), 1);
//! ```

#![cfg_attr(docsrs, feature(doc_cfg))]

mod colour;
mod error;
mod plot;
mod render;

pub use colour::{LOOP_COLORS, PALE, to_bytes, vertex_function_colors, viridis};
pub use error::VizError;
pub use plot::{Plot, PlotError, Scale, Series, fitted_rate};
pub use render::{Mark, Style, loop_marks, polyline_marks, render, render_marked};
pub use stokes_complex::Image;

use stokes_complex::Embedding;
use stokes_complex::input::check_len;
use stokes_complex::io::MeshData;

/// The largest picture [`render`] draws, in pixels (2²⁶, e.g. 8192 × 8192).
pub const MAX_PIXELS: usize = 1 << 26;

/// Draws the vertex function `values` (one per vertex) on the 2-cells of `complex` (any
/// embedded complex: a `SurfaceMesh`, a `CubicalComplex`, a `DigitalSurface`, …), each face in
/// the [`viridis`] colour of its vertex mean, the range of the values mapped to [0, 1].
///
/// # Errors
/// [`VizError::Input`] (a length mismatch) unless there is one value per vertex;
/// [`VizError::PictureSize`] for an empty or oversized `style`.
pub fn draw_vertex_field<C: Embedding>(
    complex: &C,
    values: &[f64],
    style: &Style,
) -> Result<Image, VizError> {
    let mesh = MeshData::from_surface(complex);
    let colours = vertex_function_colors(&mesh, values)?;
    render(&mesh, Some(&colours), style)
}

/// Draws the face function `values` (one per 2-cell) on `complex`, each face in the
/// [`viridis`] colour of its value, the range of the values mapped to [0, 1].
///
/// # Errors
/// [`VizError::Input`] (a length mismatch) unless there is one value per 2-cell;
/// [`VizError::PictureSize`] for an empty or oversized `style`.
pub fn draw_face_field<C: Embedding>(
    complex: &C,
    values: &[f64],
    style: &Style,
) -> Result<Image, VizError> {
    let mesh = MeshData::from_surface(complex);
    check_len("face values", mesh.faces.len(), values.len())?;
    let (lo, span) = colour::finite_range(values);
    let colours: Vec<[f64; 3]> = values.iter().map(|&v| viridis((v - lo) / span)).collect();
    render(&mesh, Some(&colours), style)
}
