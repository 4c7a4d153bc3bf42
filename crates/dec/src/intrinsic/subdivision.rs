//! The common subdivision of the input and the intrinsic triangulation: every intrinsic edge
//! traced over the input cuts each input triangle into convex polygons, each lying in exactly
//! one intrinsic triangle (Sharp, Soliman & Crane 2019, §5; Gillespie, Sharp & Crane,
//! "Integer coordinates for intrinsic geometry processing", 2021, §6).

use super::signpost::Reference;
use super::{IntrinsicTriangulation, next};
use crate::DecError;
use stokes_complex::NONE;

/// A vertex of the common subdivision: an input vertex (shared by both triangulations), or
/// the point where an intrinsic edge crosses an input edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SubdivisionVertex {
    /// Input (and intrinsic) vertex `v`.
    Vertex(u32),
    /// The crossing of input edge `input_edge` at parameter `input_t` (0 at its lower vertex,
    /// 1 at its higher) with intrinsic edge `intrinsic_edge` at parameter `intrinsic_t`
    /// (likewise from its lower vertex).
    Crossing {
        /// The input edge.
        input_edge: u32,
        /// The position along it.
        input_t: f64,
        /// The intrinsic edge.
        intrinsic_edge: u32,
        /// The position along it.
        intrinsic_t: f64,
    },
}

/// The common subdivision of an [`IntrinsicTriangulation`] and its input.
///
/// Vertices `0..n` are the input's vertices; vertex `n + k` is crossing `k`
/// ([`SubdivisionVertex::Crossing`]). Face `i` is a convex polygon
/// ([`face_vertices`](Self::face_vertices), counter-clockwise in the faces' orientation) lying
/// in input face [`input_face`](Self::input_face)`(i)` and intrinsic face
/// [`intrinsic_face`](Self::intrinsic_face)`(i)`; its corners are given by barycentric
/// coordinates in both ([`input_barycentric`](Self::input_barycentric),
/// [`intrinsic_barycentric`](Self::intrinsic_barycentric)). Faces are numbered by input face:
/// those of input face f are [`faces_in_input_face`](Self::faces_in_input_face)`(f)`.
#[derive(Clone, Debug)]
pub struct CommonSubdivision {
    pub(crate) n_vertices: usize,
    pub(crate) crossings: Vec<SubdivisionVertex>,
    /// The endpoints (lower, higher) of each crossing's input and intrinsic edge.
    pub(crate) crossing_ends: Vec<[[u32; 2]; 2]>,
    pub(crate) face_start: Vec<u32>,
    pub(crate) face_vertices: Vec<u32>,
    pub(crate) input_bary: Vec<[f64; 3]>,
    pub(crate) intrinsic_bary: Vec<[f64; 3]>,
    pub(crate) input_face: Vec<u32>,
    pub(crate) intrinsic_face: Vec<u32>,
    pub(crate) area: Vec<f64>,
    pub(crate) input_first: Vec<u32>,
    pub(crate) by_intrinsic_start: Vec<u32>,
    pub(crate) by_intrinsic: Vec<u32>,
}

/// A segment of a traced intrinsic edge inside one input face.
#[derive(Clone, Copy, Debug)]
struct Chord {
    /// Subdivision vertex at its start and end.
    a: u32,
    b: u32,
    /// The angle from the corner's first side, where an end is an input corner.
    alpha_a: f64,
    alpha_b: f64,
    /// The intrinsic half-edge it runs along.
    h: u32,
}

#[derive(Clone, Copy)]
enum Step {
    /// Along the boundary arc from boundary point `i` to `i + 1`.
    Arc(usize),
    /// Along a chord (local index), forward (from `a` to `b`) or backward.
    Chord(usize, bool),
}

/// One boundary point of an input face: its subdivision vertex and barycentric coordinates.
#[derive(Clone, Copy)]
struct BoundaryPoint {
    vertex: u32,
    bary: [f64; 3],
    corner: bool,
}

/// Scratch space of the per-face walk.
#[derive(Default)]
struct Walk {
    points: Vec<BoundaryPoint>,
    /// Per boundary point: for a crossing, its one chord (local) and whether it is its start;
    /// for a corner, its chords by increasing angle.
    at: Vec<Vec<(f64, usize, bool)>>,
    visited: Vec<bool>,
    region: Vec<usize>,
}

impl IntrinsicTriangulation {
    /// The common subdivision of this triangulation and its input (see
    /// [`CommonSubdivision`]): every flipped edge is traced ([`trace_edge`](Self::trace_edge)),
    /// the crossings are sorted along each input edge, and each input face is cut along the
    /// traced segments inside it, walking the resulting polygons counter-clockwise. With no
    /// flip it is the input itself, one polygon per face. Runs in O(#faces + #crossings ·
    /// log).
    ///
    /// # Errors
    /// Those of [`trace_edge`](Self::trace_edge); [`DecError::Correspondence`] if a polygon
    /// does not close consistently (crossings too close to order in floating point).
    pub fn common_subdivision(&self) -> Result<CommonSubdivision, DecError> {
        let r = self.reference()?;
        let r: &Reference = &r;
        let nv = self.n_vertices;
        let nf = r.faces.len();
        let mut crossings = Vec::new();
        let mut crossing_ends = Vec::new();
        let mut chords: Vec<(u32, Chord)> = Vec::new();
        for e in 0..self.lengths.len() {
            if self.original[e] {
                continue;
            }
            let h = self.edge_he[e] as usize;
            let tr = self.trace_halfedge(r, h)?;
            let base = (nv + crossings.len()) as u32;
            let [lo, _] = self.edge_vertices[e];
            let from_lo = self.faces[h / 3][h % 3] == lo;
            for c in &tr.crossings {
                let x = c.input_halfedge as usize;
                let ie = r.he_edge[x] as usize;
                let sigma = c.s / self.lengths[e];
                crossings.push(SubdivisionVertex::Crossing {
                    input_edge: ie as u32,
                    input_t: if r.tail(x) == r.edge_vertices[ie][0] as usize {
                        c.t
                    } else {
                        1.0 - c.t
                    },
                    intrinsic_edge: e as u32,
                    intrinsic_t: if from_lo { sigma } else { 1.0 - sigma },
                });
                crossing_ends.push([r.edge_vertices[ie], self.edge_vertices[e]]);
            }
            let m = tr.crossings.len();
            let (v, w) = (self.faces[h / 3][h % 3], self.faces[h / 3][next(h) % 3]);
            let sc = tr.start_corner as usize;
            let ec = tr.end_corner as usize;
            let alpha_start = r.wrap(v as usize, self.signpost_of(r, h)) - r.signpost[sc];
            let tw = self.twin[h] as usize;
            let alpha_end = r.wrap(w as usize, self.signpost_of(r, tw)) - r.signpost[ec];
            for (j, &f) in tr.faces.iter().enumerate() {
                let a = if j == 0 { v } else { base + j as u32 - 1 };
                let b = if j == m { w } else { base + j as u32 };
                chords.push((
                    f,
                    Chord {
                        a,
                        b,
                        alpha_a: alpha_start,
                        alpha_b: alpha_end,
                        h: h as u32,
                    },
                ));
            }
        }
        // crossings by input edge, sorted along it
        let ne_in = r.edge_vertices.len();
        let mut by_edge_start = vec![0u32; ne_in + 1];
        for c in &crossings {
            if let SubdivisionVertex::Crossing { input_edge, .. } = c {
                by_edge_start[*input_edge as usize + 1] += 1;
            }
        }
        for i in 0..ne_in {
            by_edge_start[i + 1] += by_edge_start[i];
        }
        let mut fill = by_edge_start.clone();
        let mut by_edge = vec![0u32; crossings.len()];
        let param = |k: u32| match crossings[k as usize] {
            SubdivisionVertex::Crossing { input_t, .. } => input_t,
            SubdivisionVertex::Vertex(_) => 0.0,
        };
        for (k, c) in crossings.iter().enumerate() {
            if let SubdivisionVertex::Crossing { input_edge, .. } = c {
                let slot = &mut fill[*input_edge as usize];
                by_edge[*slot as usize] = k as u32;
                *slot += 1;
            }
        }
        for e in 0..ne_in {
            let s = &mut by_edge[by_edge_start[e] as usize..by_edge_start[e + 1] as usize];
            if s.len() > 1 {
                s.sort_by(|&a, &b| param(a).total_cmp(&param(b)));
            }
        }
        // chords by input face
        chords.sort_by_key(|c| c.0);
        let mut sub = CommonSubdivision {
            n_vertices: nv,
            crossings,
            crossing_ends,
            face_start: vec![0],
            face_vertices: Vec::with_capacity(3 * nf),
            input_bary: Vec::with_capacity(3 * nf),
            intrinsic_bary: Vec::with_capacity(3 * nf),
            input_face: Vec::with_capacity(nf),
            intrinsic_face: Vec::with_capacity(nf),
            area: Vec::with_capacity(nf),
            input_first: Vec::with_capacity(nf + 1),
            by_intrinsic_start: Vec::new(),
            by_intrinsic: Vec::new(),
        };
        let mut walk = Walk::default();
        let mut local = vec![NONE; sub.crossings.len()];
        let mut next_chord = 0usize;
        for f in 0..nf {
            sub.input_first.push(sub.input_face.len() as u32);
            let first = next_chord;
            while next_chord < chords.len() && chords[next_chord].0 as usize == f {
                next_chord += 1;
            }
            let in_face: Vec<Chord> = chords[first..next_chord].iter().map(|c| c.1).collect();
            let area_f = r
                .area(f)
                .ok_or(DecError::InvalidMetric { simplex: f, dim: 2 })?;
            if in_face.is_empty() {
                self.whole_face(r, f, area_f, &mut sub)?;
            } else {
                self.cut_face(
                    r,
                    f,
                    area_f,
                    &in_face,
                    (&by_edge_start, &by_edge),
                    &mut local,
                    &mut walk,
                    &mut sub,
                )?;
            }
        }
        sub.input_first.push(sub.input_face.len() as u32);
        sub.index_by_intrinsic_face(self.faces.len());
        Ok(sub)
    }

    /// An input face no intrinsic edge enters: it is an intrinsic face (its sides are shared).
    fn whole_face(
        &self,
        r: &Reference,
        f: usize,
        area: f64,
        sub: &mut CommonSubdivision,
    ) -> Result<(), DecError> {
        let e = r.he_edge[3 * f] as usize;
        let fail = |reason| DecError::Correspondence {
            edge: e,
            vertices: self.edge_vertices[e],
            reason,
        };
        if !self.original[e] {
            return Err(fail(
                "an input face without traced edges has a flipped side",
            ));
        }
        let v0 = r.faces[f][0];
        let mut hh = self.edge_he[e] as usize;
        if self.faces[hh / 3][hh % 3] != v0 {
            let t = self.twin[hh];
            if t == NONE {
                return Err(fail(
                    "an input face lies outside the intrinsic triangulation",
                ));
            }
            hh = t as usize;
        }
        let t = hh / 3;
        let c = hh % 3;
        let corners = [c, (c + 1) % 3, (c + 2) % 3];
        if corners.map(|k| self.faces[t][k]) != r.faces[f] {
            return Err(fail(
                "an input face without traced edges is no intrinsic face",
            ));
        }
        for (i, &k) in corners.iter().enumerate() {
            sub.face_vertices.push(r.faces[f][i]);
            let mut b = [0.0; 3];
            b[i] = 1.0;
            sub.input_bary.push(b);
            let mut bt = [0.0; 3];
            bt[k] = 1.0;
            sub.intrinsic_bary.push(bt);
        }
        sub.finish_face(f, t, area);
        Ok(())
    }

    /// Cuts input face `f` along the traced segments inside it.
    #[allow(clippy::too_many_arguments)]
    fn cut_face(
        &self,
        r: &Reference,
        f: usize,
        area: f64,
        chords: &[Chord],
        (by_edge_start, by_edge): (&[u32], &[u32]),
        local: &mut [u32],
        walk: &mut Walk,
        sub: &mut CommonSubdivision,
    ) -> Result<(), DecError> {
        let nv = self.n_vertices as u32;
        let fail = |c: &Chord, reason| {
            let e = self.he_edge[c.h as usize] as usize;
            DecError::Correspondence {
                edge: e,
                vertices: self.edge_vertices[e],
                reason,
            }
        };
        // the boundary points, counter-clockwise
        walk.points.clear();
        for c in 0..3 {
            let mut b = [0.0; 3];
            b[c] = 1.0;
            walk.points.push(BoundaryPoint {
                vertex: r.faces[f][c],
                bary: b,
                corner: true,
            });
            let x = 3 * f + c;
            let ie = r.he_edge[x] as usize;
            let on = &by_edge[by_edge_start[ie] as usize..by_edge_start[ie + 1] as usize];
            let forward = r.tail(x) == r.edge_vertices[ie][0] as usize;
            let mut push = |k: u32| {
                let SubdivisionVertex::Crossing { input_t, .. } = sub.crossings[k as usize] else {
                    return;
                };
                let tau = if forward { input_t } else { 1.0 - input_t };
                let mut b = [0.0; 3];
                b[c] = 1.0 - tau;
                b[(c + 1) % 3] = tau;
                local[k as usize] = walk.points.len() as u32;
                walk.points.push(BoundaryPoint {
                    vertex: nv + k,
                    bary: b,
                    corner: false,
                });
            };
            if forward {
                on.iter().for_each(|&k| push(k));
            } else {
                on.iter().rev().for_each(|&k| push(k));
            }
        }
        let n = walk.points.len();
        walk.at.iter_mut().for_each(Vec::clear);
        walk.at.resize(n, Vec::new());
        let corner_of = |v: u32| r.faces[f].iter().position(|&u| u == v);
        let mut ends = Vec::with_capacity(chords.len());
        for (i, c) in chords.iter().enumerate() {
            let mut end = |v: u32, alpha: f64, start: bool| -> Result<usize, DecError> {
                let p = if v < nv {
                    let corner =
                        corner_of(v).ok_or_else(|| fail(c, "a chord ends off its face"))?;
                    // corners sit at boundary positions 0, and after the crossings of each side
                    walk.points
                        .iter()
                        .position(|b| b.corner && b.vertex == r.faces[f][corner])
                        .ok_or_else(|| fail(c, "a chord ends off its face"))?
                } else {
                    let p = local[(v - nv) as usize] as usize;
                    if p >= n || walk.points[p].vertex != v {
                        return Err(fail(c, "a chord ends off its face"));
                    }
                    p
                };
                walk.at[p].push((alpha, i, start));
                Ok(p)
            };
            let pa = end(c.a, c.alpha_a, true)?;
            let pb = end(c.b, c.alpha_b, false)?;
            ends.push((pa, pb));
        }
        for (p, list) in walk.at.iter_mut().enumerate() {
            if walk.points[p].corner {
                list.sort_by(|a, b| a.0.total_cmp(&b.0));
            } else if list.len() != 1 {
                return Err(fail(
                    &chords[0],
                    "an input-edge crossing has no single chord",
                ));
            }
        }
        let leave = |p: usize, walk: &Walk| -> Step {
            match walk.at[p].last() {
                Some(&(_, c, start)) => Step::Chord(c, start),
                None => Step::Arc(p),
            }
        };
        walk.visited.clear();
        walk.visited.resize(n, false);
        let mut regions = 0usize;
        for s0 in 0..n {
            if walk.visited[s0] {
                continue;
            }
            walk.region.clear();
            let mut face: Option<usize> = None;
            let mut step = Step::Arc(s0);
            let mut closed = false;
            for _ in 0..=4 * (n + chords.len()) {
                match step {
                    Step::Arc(i) => {
                        if walk.visited[i] {
                            closed = i == s0;
                            break;
                        }
                        walk.visited[i] = true;
                        let p = (i + 1) % n;
                        walk.region.push(p);
                        step = leave(p, walk);
                    }
                    Step::Chord(c, forward) => {
                        let h = chords[c].h as usize;
                        let left = if forward {
                            h / 3
                        } else {
                            self.twin[h] as usize / 3
                        };
                        if *face.get_or_insert(left) != left {
                            return Err(fail(
                                &chords[c],
                                "a subdivision polygon lies in two faces",
                            ));
                        }
                        let q = if forward { ends[c].1 } else { ends[c].0 };
                        walk.region.push(q);
                        step = if walk.points[q].corner {
                            let list = &walk.at[q];
                            let k = list.iter().position(|&(_, cc, _)| cc == c).unwrap_or(0);
                            if k > 0 {
                                Step::Chord(list[k - 1].1, list[k - 1].2)
                            } else {
                                Step::Arc(q)
                            }
                        } else {
                            Step::Arc(q)
                        };
                    }
                }
            }
            if !closed {
                return Err(fail(&chords[0], "a subdivision polygon does not close"));
            }
            let Some(t) = face else {
                return Err(fail(
                    &chords[0],
                    "a subdivision polygon touches no traced edge",
                ));
            };
            regions += 1;
            self.emit_region(f, t, area, walk, sub)
                .map_err(|reason| fail(&chords[0], reason))?;
        }
        if regions != chords.len() + 1 {
            return Err(fail(
                &chords[0],
                "the traced segments cut a face inconsistently",
            ));
        }
        Ok(())
    }

    /// Appends the polygon `walk.region` of input face `f`, lying in intrinsic face `t`.
    fn emit_region(
        &self,
        f: usize,
        t: usize,
        area_f: f64,
        walk: &Walk,
        sub: &mut CommonSubdivision,
    ) -> Result<(), &'static str> {
        let nv = self.n_vertices as u32;
        let mut twice = 0.0;
        let m = walk.region.len();
        for i in 0..m {
            let p = walk.points[walk.region[i]];
            let q = walk.points[walk.region[(i + 1) % m]];
            twice += p.bary[1] * q.bary[2] - q.bary[1] * p.bary[2];
            sub.face_vertices.push(p.vertex);
            sub.input_bary.push(p.bary);
            let mut bt = [0.0; 3];
            if p.vertex < nv {
                let c = self.faces[t]
                    .iter()
                    .position(|&u| u == p.vertex)
                    .ok_or("a subdivision vertex is no corner of its intrinsic face")?;
                bt[c] = 1.0;
            } else {
                let SubdivisionVertex::Crossing {
                    intrinsic_edge,
                    intrinsic_t,
                    ..
                } = sub.crossings[(p.vertex - nv) as usize]
                else {
                    return Err("a crossing is no crossing");
                };
                let c = (0..3)
                    .find(|&c| self.he_edge[3 * t + c] == intrinsic_edge)
                    .ok_or("a crossing is not on its intrinsic face")?;
                let forward = self.faces[t][c] == self.edge_vertices[intrinsic_edge as usize][0];
                let tau = if forward {
                    intrinsic_t
                } else {
                    1.0 - intrinsic_t
                };
                bt[c] = 1.0 - tau;
                bt[(c + 1) % 3] = tau;
            }
            sub.intrinsic_bary.push(bt);
        }
        sub.finish_face(f, t, twice * area_f);
        Ok(())
    }
}

impl CommonSubdivision {
    fn finish_face(&mut self, f: usize, t: usize, area: f64) {
        self.face_start.push(self.face_vertices.len() as u32);
        self.input_face.push(f as u32);
        self.intrinsic_face.push(t as u32);
        self.area.push(area);
    }

    fn index_by_intrinsic_face(&mut self, n_intrinsic: usize) {
        let mut start = vec![0u32; n_intrinsic + 1];
        for &t in &self.intrinsic_face {
            start[t as usize + 1] += 1;
        }
        for i in 0..n_intrinsic {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut by = vec![0u32; self.intrinsic_face.len()];
        for (i, &t) in self.intrinsic_face.iter().enumerate() {
            by[fill[t as usize] as usize] = i as u32;
            fill[t as usize] += 1;
        }
        self.by_intrinsic_start = start;
        self.by_intrinsic = by;
    }

    /// The number of polygons.
    pub fn num_faces(&self) -> usize {
        self.input_face.len()
    }

    /// The number of vertices: the input's plus the crossings.
    pub fn num_vertices(&self) -> usize {
        self.n_vertices + self.crossings.len()
    }

    /// Vertex `i`: an input vertex for `i < n`, else crossing `i − n`.
    pub fn vertex(&self, i: usize) -> SubdivisionVertex {
        if i < self.n_vertices {
            SubdivisionVertex::Vertex(i as u32)
        } else {
            self.crossings[i - self.n_vertices]
        }
    }

    fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.face_start[i] as usize..self.face_start[i + 1] as usize
    }

    /// The corners of polygon `i`, counter-clockwise.
    pub fn face_vertices(&self, i: usize) -> &[u32] {
        &self.face_vertices[self.range(i)]
    }

    /// The barycentric coordinates of polygon `i`'s corners in its input face.
    pub fn input_barycentric(&self, i: usize) -> &[[f64; 3]] {
        &self.input_bary[self.range(i)]
    }

    /// The barycentric coordinates of polygon `i`'s corners in its intrinsic face.
    pub fn intrinsic_barycentric(&self, i: usize) -> &[[f64; 3]] {
        &self.intrinsic_bary[self.range(i)]
    }

    /// The input face polygon `i` lies in.
    pub fn input_face(&self, i: usize) -> usize {
        self.input_face[i] as usize
    }

    /// The intrinsic face polygon `i` lies in.
    pub fn intrinsic_face(&self, i: usize) -> usize {
        self.intrinsic_face[i] as usize
    }

    /// The area of polygon `i`: `2|f|·A_b` with `|f|` the input face's area and `A_b` the
    /// shoelace area of its corners' barycentric coordinates `(b₁, b₂)`.
    pub fn area(&self, i: usize) -> f64 {
        self.area[i]
    }

    /// The polygons in input face `f`.
    pub fn faces_in_input_face(&self, f: usize) -> std::ops::Range<usize> {
        self.input_first[f] as usize..self.input_first[f + 1] as usize
    }

    /// The polygons in intrinsic face `t`.
    pub fn faces_in_intrinsic_face(&self, t: usize) -> &[u32] {
        &self.by_intrinsic
            [self.by_intrinsic_start[t] as usize..self.by_intrinsic_start[t + 1] as usize]
    }

    /// The number of input faces.
    pub fn num_input_faces(&self) -> usize {
        self.input_first.len() - 1
    }

    /// The number of intrinsic faces.
    pub fn num_intrinsic_faces(&self) -> usize {
        self.by_intrinsic_start.len() - 1
    }
}
