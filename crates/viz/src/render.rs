//! A small software renderer: meshes to PNG pictures with a fixed camera that frames the
//! object, two-sided Lambert shading and the polygon edges drawn on top.

use crate::VizError;
use crate::colour::LOOP_COLORS;
use stokes_complex::Image;
use stokes_complex::io::MeshData;

/// How to draw a mesh.
pub struct Style {
    /// Picture width in pixels.
    pub width: usize,
    /// Picture height in pixels.
    pub height: usize,
    /// Draw polygon edges.
    pub edges: bool,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            width: 800,
            height: 600,
            edges: true,
        }
    }
}

type V3 = [f64; 3];
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn unit(a: V3) -> V3 {
    let n = dot(a, a).sqrt();
    if n > 0.0 {
        [a[0] / n, a[1] / n, a[2] / n]
    } else {
        a
    }
}

/// Renders the faces of `mesh` (a surface; tetrahedral meshes draw their boundary faces if
/// given as faces) with one colour per face (RGB in [0, 1]); `None` paints them all blue.
///
/// # Errors
/// As [`render_marked`].
pub fn render(
    mesh: &MeshData,
    face_colors: Option<&[[f64; 3]]>,
    style: &Style,
) -> Result<Image, VizError> {
    render_marked(mesh, face_colors, style, &[])
}

#[allow(clippy::too_many_arguments)]
fn raster_triangle(
    t: &[V3; 3],
    real: [bool; 3],
    color: V3,
    edge_px: f64,
    edges: bool,
    w: usize,
    h: usize,
    rgb: &mut [f64],
    depth: &mut [f64],
) {
    let area =
        (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
    if area.abs() < 1e-12 || t.iter().any(|v| v[2] <= 0.0) {
        return;
    }
    let x0 = t
        .iter()
        .map(|v| v[0])
        .fold(f64::INFINITY, f64::min)
        .floor()
        .max(0.0) as usize;
    let x1 = t
        .iter()
        .map(|v| v[0])
        .fold(f64::NEG_INFINITY, f64::max)
        .ceil()
        .min(w as f64 - 1.0);
    let y0 = t
        .iter()
        .map(|v| v[1])
        .fold(f64::INFINITY, f64::min)
        .floor()
        .max(0.0) as usize;
    let y1 = t
        .iter()
        .map(|v| v[1])
        .fold(f64::NEG_INFINITY, f64::max)
        .ceil()
        .min(h as f64 - 1.0);
    if x1 < 0.0 || y1 < 0.0 {
        return;
    }
    // pixel distance to each edge line, for the wireframe
    let edge_len = |i: usize| {
        let (a, b) = (t[(i + 1) % 3], t[(i + 2) % 3]);
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2))
            .sqrt()
            .max(1e-12)
    };
    let lens = [edge_len(0), edge_len(1), edge_len(2)];
    for y in y0..=y1 as usize {
        for x in x0..=x1 as usize {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let e = |a: &V3, b: &V3| (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
            let l = [
                e(&t[1], &t[2]) / area,
                e(&t[2], &t[0]) / area,
                e(&t[0], &t[1]) / area,
            ];
            if l.iter().any(|&v| v < -1e-9) {
                continue;
            }
            let z = l[0] * t[0][2] + l[1] * t[1][2] + l[2] * t[2][2];
            let i = x + w * y;
            if z >= depth[i] {
                continue;
            }
            depth[i] = z;
            // barycentric l[k] is zero on the edge opposite vertex k: (k+1, k+2)
            let mut c = color;
            if edges {
                for k in 0..3 {
                    let edge_index = (k + 1) % 3; // triangle edge (k+1 → k+2) in `real` order
                    let is_real = real[edge_index];
                    let d = l[k] * area.abs() / lens[k];
                    if is_real && d < edge_px {
                        c = c.map(|v| v * 0.35);
                    }
                }
            }
            rgb[3 * i..3 * i + 3].copy_from_slice(&c);
        }
    }
}

/// A mark drawn over a rendered mesh, in the mesh's own 3-D coordinates and seen through the
/// same camera as the faces ([`render_marked`]).
#[derive(Clone, Copy, Debug)]
pub enum Mark {
    /// The segment from `a` to `b`, `width` pixels wide (antialiased), hidden where the
    /// surface lies in front of it.
    Segment {
        /// First end.
        a: [f64; 3],
        /// Second end.
        b: [f64; 3],
        /// RGB in [0, 1].
        color: [f64; 3],
        /// Width in pixels.
        width: f64,
    },
    /// A filled disc of `radius` pixels with a dark outline, centred at the projection of
    /// `at`; drawn on top of everything when `at` is visible, not at all when it is hidden.
    Dot {
        /// Centre.
        at: [f64; 3],
        /// Radius in pixels.
        radius: f64,
        /// RGB in [0, 1].
        color: [f64; 3],
    },
}

/// The camera of [`render`]: a three-quarter view of the bounding box (straight down the z
/// axis for a flat mesh), at 3.2 bounding radii, the box filling 95 % of the shorter side.
struct Camera {
    eye: V3,
    view_dir: V3,
    right: V3,
    up: V3,
    focal: f64,
    half: [f64; 2],
    radius: f64,
}

impl Camera {
    fn framing(mesh: &MeshData, w: usize, h: usize) -> Option<Camera> {
        let p = &mesh.positions;
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for &v in mesh.faces.indices() {
            let q = *p.get(v as usize)?;
            for a in 0..3 {
                lo[a] = lo[a].min(q[a]);
                hi[a] = hi[a].max(q[a]);
            }
        }
        if !lo[0].is_finite() {
            return None;
        }
        let center = [
            0.5 * (lo[0] + hi[0]),
            0.5 * (lo[1] + hi[1]),
            0.5 * (lo[2] + hi[2]),
        ];
        let radius = (0.5 * dot(sub(hi, lo), sub(hi, lo)).sqrt()).max(1e-12);
        let flat = hi[2] - lo[2] < 1e-9 * radius;
        let view_dir = if flat {
            [0.0, 0.0, 1.0]
        } else {
            unit([0.9, -1.4, 1.0])
        };
        let up0 = if flat {
            [0.0, 1.0, 0.0]
        } else {
            [0.0, 0.0, 1.0]
        };
        let right = unit(cross(up0, view_dir));
        let up = cross(view_dir, right);
        let dist = 3.2 * radius;
        let eye = [
            center[0] + dist * view_dir[0],
            center[1] + dist * view_dir[1],
            center[2] + dist * view_dir[2],
        ];
        let focal = 0.5 * w.min(h) as f64 / (radius / dist * 0.95);
        Some(Camera {
            eye,
            view_dir,
            right,
            up,
            focal,
            half: [0.5 * w as f64, 0.5 * h as f64],
            radius,
        })
    }

    /// Screen x, y (pixels, y down) and the depth along the view direction.
    fn project(&self, q: V3) -> V3 {
        let d = sub(q, self.eye);
        let z = -dot(d, self.view_dir);
        let s = self.focal / z.max(1e-12);
        [
            self.half[0] + s * dot(d, self.right),
            self.half[1] - s * dot(d, self.up),
            z,
        ]
    }
}

/// Renders `mesh` as [`render`] does (the `Camera` framing, two-sided Lambert shading of
/// each polygon's Newell normal, edges on top; a blank picture for a mesh without faces or
/// with a face index out of range; faces past the end of `face_colors` are blue), then draws `marks` over it: segments with a depth test against the surface (a tolerance of 1 % of
/// the bounding radius, so that curves lying on the surface stay visible), then dots on top.
pub fn render_marked(
    mesh: &MeshData,
    face_colors: Option<&[[f64; 3]]>,
    style: &Style,
    marks: &[Mark],
) -> Result<Image, VizError> {
    let (w, h) = (style.width, style.height);
    if w == 0 || h == 0 || w.saturating_mul(h) > crate::MAX_PIXELS {
        return Err(VizError::PictureSize {
            width: w,
            height: h,
        });
    }
    let mut rgb = vec![1.0f64; w * h * 3];
    let mut depth = vec![f64::INFINITY; w * h];
    let Some(cam) = Camera::framing(mesh, w, h) else {
        return picture(w, h, rgb);
    };
    let p = &mesh.positions;
    let light = unit([
        0.3 * cam.right[0] + 0.5 * cam.up[0] + cam.view_dir[0],
        0.3 * cam.right[1] + 0.5 * cam.up[1] + cam.view_dir[1],
        0.3 * cam.right[2] + 0.5 * cam.up[2] + cam.view_dir[2],
    ]);
    let screen: Vec<V3> = p.iter().map(|&q| cam.project(q)).collect();
    for (f, face) in mesh.faces.iter().enumerate() {
        if face.len() < 3 {
            continue;
        }
        let base = face_colors
            .and_then(|c| c.get(f).copied())
            .unwrap_or([0.35, 0.55, 0.85]);
        let mut n = [0.0; 3];
        for i in 0..face.len() {
            let (a, b) = (p[face[i] as usize], p[face[(i + 1) % face.len()] as usize]);
            n[0] += (a[1] - b[1]) * (a[2] + b[2]);
            n[1] += (a[2] - b[2]) * (a[0] + b[0]);
            n[2] += (a[0] - b[0]) * (a[1] + b[1]);
        }
        let shade = 0.3 + 0.7 * dot(unit(n), light).abs();
        let color = base.map(|c| (c * shade).min(1.0));
        for t in 1..face.len() - 1 {
            let tri = [face[0], face[t], face[t + 1]].map(|v| screen[v as usize]);
            let real = [t == 1, true, t + 2 == face.len()];
            raster_triangle(
                &tri,
                real,
                color,
                0.9,
                style.edges,
                w,
                h,
                &mut rgb,
                &mut depth,
            );
        }
    }
    let bias = 0.01 * cam.radius;
    let blend = |x: usize, y: usize, c: [f64; 3], alpha: f64, rgb: &mut [f64]| {
        let i = 3 * (x + w * y);
        for k in 0..3 {
            rgb[i + k] = (1.0 - alpha) * rgb[i + k] + alpha * c[k];
        }
    };
    for m in marks {
        if let Mark::Segment { a, b, color, width } = *m {
            let (pa, pb) = (cam.project(a), cam.project(b));
            if pa[2] <= 0.0 || pb[2] <= 0.0 {
                continue;
            }
            let r = 0.5 * width.max(0.5) + 1.0;
            let xs = (pa[0].min(pb[0]) - r).floor().max(0.0);
            let xe = (pa[0].max(pb[0]) + r).ceil().min(w as f64 - 1.0);
            let ys = (pa[1].min(pb[1]) - r).floor().max(0.0);
            let ye = (pa[1].max(pb[1]) + r).ceil().min(h as f64 - 1.0);
            if xe < xs || ye < ys {
                continue;
            }
            let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
            let len2 = (dx * dx + dy * dy).max(1e-12);
            for y in ys as usize..=ye as usize {
                for x in xs as usize..=xe as usize {
                    let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                    let t = (((px - pa[0]) * dx + (py - pa[1]) * dy) / len2).clamp(0.0, 1.0);
                    let (qx, qy) = (pa[0] + t * dx, pa[1] + t * dy);
                    let d = ((px - qx).powi(2) + (py - qy).powi(2)).sqrt();
                    let alpha = (0.5 * width + 0.5 - d).clamp(0.0, 1.0);
                    let z = pa[2] + t * (pb[2] - pa[2]);
                    if alpha > 0.0 && z <= depth[x + w * y] + bias {
                        blend(x, y, color, alpha, &mut rgb);
                    }
                }
            }
        }
    }
    for m in marks {
        if let Mark::Dot { at, radius, color } = *m {
            let c = cam.project(at);
            if c[2] <= 0.0 || !(c[0] >= 0.0 && c[0] < w as f64 && c[1] >= 0.0 && c[1] < h as f64) {
                continue;
            }
            if c[2] > depth[c[0] as usize + w * c[1] as usize] + bias {
                continue;
            }
            let r = radius.max(1.0) + 1.5;
            let xs = (c[0] - r).floor().max(0.0) as usize;
            let xe = (c[0] + r).ceil().min(w as f64 - 1.0) as usize;
            let ys = (c[1] - r).floor().max(0.0) as usize;
            let ye = (c[1] + r).ceil().min(h as f64 - 1.0) as usize;
            for y in ys..=ye {
                for x in xs..=xe {
                    let d =
                        ((x as f64 + 0.5 - c[0]).powi(2) + (y as f64 + 0.5 - c[1]).powi(2)).sqrt();
                    // a dark ring of 1.5 px around the disc
                    let outer = (radius + 1.5 + 0.5 - d).clamp(0.0, 1.0);
                    if outer > 0.0 {
                        blend(x, y, [0.05, 0.05, 0.05], outer, &mut rgb);
                    }
                    let inner = (radius + 0.5 - d).clamp(0.0, 1.0);
                    if inner > 0.0 {
                        blend(x, y, color, inner, &mut rgb);
                    }
                }
            }
        }
    }
    picture(w, h, rgb)
}

/// The RGB picture of `w × h` pixels (sizes checked by the caller).
fn picture(w: usize, h: usize, rgb: Vec<f64>) -> Result<Image, VizError> {
    Image::new(w, h, 3, rgb).map_err(|_| VizError::PictureSize {
        width: w,
        height: h,
    })
}

/// The segments of a polyline through `vertices` (indices into `positions`).
pub fn polyline_marks(
    positions: &[[f64; 3]],
    vertices: &[usize],
    color: [f64; 3],
    width: f64,
) -> Vec<Mark> {
    vertices
        .windows(2)
        .map(|p| Mark::Segment {
            a: positions[p[0]],
            b: positions[p[1]],
            color,
            width,
        })
        .collect()
}

/// Vertex loops (e.g. homology generators) as polylines in [`LOOP_COLORS`], loop `k` in
/// colour `k mod 6`.
pub fn loop_marks(positions: &[[f64; 3]], loops: &[&[usize]], width: f64) -> Vec<Mark> {
    loops
        .iter()
        .enumerate()
        .flat_map(|(k, l)| polyline_marks(positions, l, LOOP_COLORS[k % LOOP_COLORS.len()], width))
        .collect()
}
