//! The isometric layout of a flat metric in the plane, cut open along a dual spanning tree's
//! complement.

use super::FlatMetric;
use crate::FieldsError;
use std::collections::VecDeque;
use std::io::Write;
use std::path::Path;
use stokes_complex::NONE;
use stokes_complex::io::{IoError, write_atomic};
use stokes_dec::triangle::angles_and_cotangents;

/// An isometric immersion of a flat metric's triangulation in the plane: per-corner `(u, v)`
/// coordinates, the surface cut open along every edge not crossed by the dual spanning tree
/// (BFS from face 0) along which the faces were unfolded.
///
/// Each face is placed once, from its BFS parent's shared edge: its third vertex at the
/// metric's distances from the shared edge's endpoints, on the side given by the orientation.
/// So every face of the layout is congruent to its face of the metric (lengths equal up to
/// round-off), positively oriented (counter-clockwise), and faces sharing a tree edge share
/// its two endpoints exactly; across the other edges (the cut) a vertex has several positions.
/// Around an interior vertex of the cut-open surface the angle sum is 2π − K, with K the
/// metric's curvature there: 2π for a flat vertex, 2π − K̄ at a cone.
#[derive(Clone, Debug)]
pub struct Layout {
    faces: Vec<[u32; 3]>,
    uv: Vec<[f64; 2]>,
    parent: Vec<u32>,
    /// Per corner: the index of its vertex of the cut-open surface.
    uv_index: Vec<u32>,
    /// Per vertex of the cut-open surface: its position.
    uv_vertices: Vec<[f64; 2]>,
}

impl Layout {
    /// The faces (vertex ids of the original mesh; those of the intrinsic triangulation).
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// The plane coordinates by corner: corner `c` of face `f` at index `3f + c`.
    pub fn uv(&self) -> &[[f64; 2]] {
        &self.uv
    }

    /// The vertices of the cut-open surface (its "texture vertices"): corners glued across
    /// tree edges share one, so a vertex of the input appears once per side of the cut it
    /// touches.
    pub fn uv_vertices(&self) -> &[[f64; 2]] {
        &self.uv_vertices
    }

    /// For each corner `3f + c`, the index of its vertex in [`uv_vertices`](Self::uv_vertices).
    pub fn uv_index(&self) -> &[u32] {
        &self.uv_index
    }

    /// The face each face was unfolded from (`u32::MAX` for the root, face 0).
    pub fn parent_faces(&self) -> &[u32] {
        &self.parent
    }

    /// The angle at corner `c` of face `f` measured in the layout (radians, in `[0, π]`).
    pub fn corner_angle(&self, f: usize, c: usize) -> f64 {
        let p = self.uv[3 * f + c];
        let a = self.uv[3 * f + (c + 1) % 3];
        let b = self.uv[3 * f + (c + 2) % 3];
        let (x1, y1) = (a[0] - p[0], a[1] - p[1]);
        let (x2, y2) = (b[0] - p[0], b[1] - p[1]);
        (x1 * y2 - y1 * x2).abs().atan2(x1 * x2 + y1 * y2)
    }

    /// Writes the layout as a Wavefront OBJ file, atomically ([`write_atomic`]), as
    /// [`write_obj_to`](Self::write_obj_to).
    ///
    /// # Errors
    /// [`FieldsError::FieldLengthMismatch`] if `positions` is not one per vertex;
    /// [`FieldsError::RicciIo`] if the file cannot be written.
    pub fn write_obj(
        &self,
        path: &Path,
        positions: Option<&[[f64; 3]]>,
    ) -> Result<(), FieldsError> {
        let pos = self.obj_positions(positions)?;
        write_atomic(path, |w| self.write_obj_lines(w, &pos))?;
        Ok(())
    }

    /// Writes the layout as Wavefront OBJ to `w`: one `v` line per vertex (`positions`, or the
    /// first layout position of the vertex with z = 0 when `None`), one `vt` line per vertex
    /// of the cut-open surface ([`uv_vertices`](Self::uv_vertices)), and faces
    /// `f v/vt v/vt v/vt`.
    ///
    /// # Errors
    /// [`FieldsError::FieldLengthMismatch`] if `positions` is not one per vertex;
    /// [`FieldsError::RicciIo`] (an [`IoError::Io`] with an empty path) if writing fails.
    pub fn write_obj_to(
        &self,
        w: &mut dyn Write,
        positions: Option<&[[f64; 3]]>,
    ) -> Result<(), FieldsError> {
        let pos = self.obj_positions(positions)?;
        self.write_obj_lines(w, &pos)?;
        Ok(())
    }

    /// The `v` lines of the OBJ file: `positions`, or the layout with z = 0.
    fn obj_positions(&self, positions: Option<&[[f64; 3]]>) -> Result<Vec<[f64; 3]>, FieldsError> {
        let n = self
            .faces
            .iter()
            .flat_map(|f| f.iter())
            .map(|&v| v as usize + 1)
            .max()
            .unwrap_or(0);
        let n = positions.map_or(n, |p| p.len().max(n));
        let mut pos = vec![[0.0f64; 3]; n];
        match positions {
            Some(p) => {
                if p.len() < n {
                    return Err(FieldsError::FieldLengthMismatch {
                        what: "vertex positions of the layout",
                        expected: n,
                        got: p.len(),
                    });
                }
                pos.copy_from_slice(&p[..n]);
            }
            None => {
                for (f, face) in self.faces.iter().enumerate().rev() {
                    for (c, &v) in face.iter().enumerate() {
                        let q = self.uv[3 * f + c];
                        pos[v as usize] = [q[0], q[1], 0.0];
                    }
                }
            }
        }
        Ok(pos)
    }

    fn write_obj_lines(&self, w: &mut dyn Write, pos: &[[f64; 3]]) -> Result<(), IoError> {
        let io = |source: std::io::Error| IoError::Io {
            path: std::path::PathBuf::new(),
            source,
        };
        writeln!(w, "# stokes ricci: flat layout, one vt per corner").map_err(io)?;
        for p in pos {
            writeln!(w, "v {} {} {}", p[0], p[1], p[2]).map_err(io)?;
        }
        for q in &self.uv_vertices {
            writeln!(w, "vt {} {}", q[0], q[1]).map_err(io)?;
        }
        for (f, face) in self.faces.iter().enumerate() {
            let t = [0, 1, 2].map(|c| self.uv_index[3 * f + c] + 1);
            writeln!(
                w,
                "f {}/{} {}/{} {}/{}",
                face[0] + 1,
                t[0],
                face[1] + 1,
                t[1],
                face[2] + 1,
                t[2]
            )
            .map_err(io)?;
        }
        Ok(())
    }
}

/// Unfolds the metric: BFS over faces from face 0 through interior edges.
pub(crate) fn layout(m: &FlatMetric) -> Result<Layout, FieldsError> {
    let nf = m.faces.len();
    let mut uv = vec![[f64::NAN; 2]; 3 * nf];
    let mut parent = vec![NONE; nf];
    let mut placed = vec![false; nf];
    let len = |h: usize| m.lengths[m.halfedge_edge[h] as usize];
    let angles = |f: usize| -> Result<[f64; 3], FieldsError> {
        let l = [len(3 * f), len(3 * f + 1), len(3 * f + 2)];
        match angles_and_cotangents(l) {
            // corner c is opposite half-edge c + 1
            Some((a, _)) => Ok([a[1], a[2], a[0]]),
            None => Err(FieldsError::RicciTriangleInequality {
                iteration: m.iterations,
                face: f,
                lengths: l,
            }),
        }
    };
    // union–find over corners: corners glued across a tree edge are one vertex of the
    // cut-open surface
    let mut uf: Vec<u32> = (0..3 * nf as u32).collect();
    fn find(uf: &mut [u32], mut x: u32) -> u32 {
        while uf[x as usize] != x {
            uf[x as usize] = uf[uf[x as usize] as usize];
            x = uf[x as usize];
        }
        x
    }
    let mut queue = VecDeque::new();
    for root in 0..nf {
        if placed[root] {
            continue;
        }
        let a = angles(root)?;
        uv[3 * root] = [0.0, 0.0];
        uv[3 * root + 1] = [len(3 * root), 0.0];
        let l2 = len(3 * root + 2);
        uv[3 * root + 2] = [l2 * a[0].cos(), l2 * a[0].sin()];
        placed[root] = true;
        queue.push_back(root);
        while let Some(f) = queue.pop_front() {
            for c in 0..3 {
                let h = 3 * f + c;
                let t = m.twin[h];
                if t == NONE {
                    continue;
                }
                let t = t as usize;
                let g = t / 3;
                if placed[g] {
                    continue;
                }
                // h runs a → b in f; t runs b → a in g; the third vertex w of g lies to the
                // right of a → b
                let pa = uv[h];
                let pb = uv[3 * f + (c + 1) % 3];
                let ct = t % 3;
                let ca = (ct + 1) % 3; // corner of a in g
                let cw = (ct + 2) % 3;
                let ag = angles(g)?;
                let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
                let d = (dx * dx + dy * dy).sqrt();
                let (ux, uy) = (dx / d, dy / d);
                let th = -ag[ca];
                let (cs, sn) = (th.cos(), th.sin());
                let law = len(3 * g + ca); // half-edge a → w
                let w = [
                    pa[0] + law * (cs * ux - sn * uy),
                    pa[1] + law * (sn * ux + cs * uy),
                ];
                uv[3 * g + ct] = pb;
                uv[3 * g + ca] = pa;
                uv[3 * g + cw] = w;
                for (x, y) in [(3 * g + ct, 3 * f + (c + 1) % 3), (3 * g + ca, h)] {
                    let (rx, ry) = (find(&mut uf, x as u32), find(&mut uf, y as u32));
                    uf[rx as usize] = ry;
                }
                placed[g] = true;
                parent[g] = f as u32;
                queue.push_back(g);
            }
        }
    }
    let mut class = vec![u32::MAX; 3 * nf];
    let mut uv_index = vec![0u32; 3 * nf];
    let mut uv_vertices = Vec::new();
    for k in 0..3 * nf {
        let r = find(&mut uf, k as u32) as usize;
        if class[r] == u32::MAX {
            class[r] = uv_vertices.len() as u32;
            uv_vertices.push(uv[r]);
        }
        uv_index[k] = class[r];
    }
    Ok(Layout {
        faces: m.faces.clone(),
        uv,
        parent,
        uv_index,
        uv_vertices,
    })
}
