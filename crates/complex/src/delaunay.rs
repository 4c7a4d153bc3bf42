//! Delaunay and constrained Delaunay triangulations of planar point sets (feature
//! `delaunay`, on the `spade` crate).

use crate::{ComplexError, Embedded, FaceList, SurfaceMesh};
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, DelaunayTriangulation, Point2, Triangulation};

/// Inserts the points in order, so that spade's vertex `i` is point `i`.
fn insert_all<T: Triangulation<Vertex = Point2<f64>>>(
    t: &mut T,
    points: &[[f64; 2]],
) -> Result<Vec<FixedVertexHandle>, ComplexError> {
    if points.len() < 3 {
        return Err(ComplexError::Empty);
    }
    let mut handles = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(ComplexError::NonFiniteCoordinate { vertex: i });
        }
        let h = t
            .insert(Point2::new(p[0], p[1]))
            .map_err(|_| ComplexError::NonFiniteCoordinate { vertex: i })?;
        if h.index() != i {
            return Err(ComplexError::RepeatedCell {
                first: h.index(),
                second: i,
            });
        }
        handles.push(h);
    }
    Ok(handles)
}

fn to_mesh<T: Triangulation<Vertex = Point2<f64>>>(
    t: &T,
    points: &[[f64; 2]],
    keep: impl Fn(spade::handles::FixedFaceHandle<spade::handles::InnerTag>) -> bool,
) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    let mut faces = FaceList::with_capacity(t.num_inner_faces(), 3 * t.num_inner_faces());
    for f in t.inner_faces() {
        if !keep(f.fix()) {
            continue;
        }
        let [a, b, c] = f.vertices().map(|v| v.fix().index() as u32);
        faces.push(&[a, b, c]);
    }
    if faces.is_empty() {
        return Err(ComplexError::DegenerateFace { face: 0, area: 0.0 });
    }
    let positions = points.iter().map(|p| [p[0], p[1], 0.0]).collect();
    Embedded::new(SurfaceMesh::new(points.len(), &faces)?, positions)
}

/// The Delaunay triangulation of planar points, as a triangle surface in the plane z = 0
/// with counter-clockwise faces (normal +z). Vertex `i` is point `i`.
///
/// # Errors
/// [`ComplexError::Empty`] with fewer than 3 points, [`ComplexError::NonFiniteCoordinate`],
/// [`ComplexError::RepeatedCell`] naming two equal points, [`ComplexError::DegenerateFace`]
/// when all points are collinear.
///
/// ```
/// use stokes_complex::{delaunay, CellComplex};
/// let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.4, 0.6]];
/// let m = delaunay::triangulate(&pts).unwrap();
/// assert_eq!(m.num_cells(2), 4);
/// assert_eq!(m.euler_characteristic(), 1);
/// ```
pub fn triangulate(points: &[[f64; 2]]) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    let mut t = DelaunayTriangulation::<Point2<f64>>::new();
    insert_all(&mut t, points)?;
    to_mesh(&t, points, |_| true)
}

/// Which triangles of a constrained triangulation to keep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// All triangles of the convex hull.
    Hull,
    /// The triangles inside the closed constraint loops: those reached from outside the hull
    /// by crossing an odd number of constraint edges (so holes are holes).
    Inside,
}

/// The constrained Delaunay triangulation of planar points with the given segments (pairs of
/// point indices) as edges.
///
/// # Errors
/// As [`triangulate`], plus [`ComplexError::IndexOutOfRange`] for a segment with a bad index
/// (naming the segment) and [`ComplexError::InvalidParameter`] for segments that cross.
pub fn triangulate_constrained(
    points: &[[f64; 2]],
    segments: &[[u32; 2]],
    region: Region,
) -> Result<Embedded<SurfaceMesh>, ComplexError> {
    let mut t = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    let handles = insert_all(&mut t, points)?;
    for (s, seg) in segments.iter().enumerate() {
        for &v in seg {
            if v as usize >= points.len() {
                return Err(ComplexError::IndexOutOfRange {
                    cell: s,
                    vertex: v as u64,
                    n_vertices: points.len(),
                });
            }
        }
        let (a, b) = (handles[seg[0] as usize], handles[seg[1] as usize]);
        if a == b {
            continue;
        }
        if !t.can_add_constraint(a, b) {
            return Err(ComplexError::InvalidParameter {
                name: "segment",
                value: s.to_string(),
                reason: "it crosses an earlier segment",
            });
        }
        t.add_constraint(a, b);
    }
    match region {
        Region::Hull => to_mesh(&t, points, |_| true),
        Region::Inside => {
            // parity flood fill: crossing a constraint edge flips inside/outside
            let mut depth = vec![u32::MAX; t.all_faces().len()];
            let mut stack = Vec::new();
            for e in t.convex_hull() {
                for side in [e, e.rev()] {
                    if let Some(inner) = side.face().as_inner() {
                        let i = inner.fix().index();
                        if depth[i] == u32::MAX {
                            depth[i] = u32::from(t.is_constraint_edge(e.as_undirected().fix()));
                            stack.push(inner.fix());
                        }
                    }
                }
            }
            while let Some(f) = stack.pop() {
                let d = depth[f.index()];
                for e in t.face(f).adjacent_edges() {
                    if let Some(g) = e.rev().face().as_inner() {
                        let i = g.fix().index();
                        if depth[i] == u32::MAX {
                            depth[i] = d + u32::from(t.is_constraint_edge(e.as_undirected().fix()));
                            stack.push(g.fix());
                        }
                    }
                }
            }
            to_mesh(&t, points, |f| depth[f.index()] % 2 == 1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CellComplex;

    #[test]
    fn square_with_hole() {
        let mut pts = vec![[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]];
        pts.extend([[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]]);
        let segs: Vec<[u32; 2]> = (0..4u32)
            .map(|i| [i, (i + 1) % 4])
            .chain((0..4u32).map(|i| [4 + i, 4 + (i + 1) % 4]))
            .collect();
        let hull = triangulate_constrained(&pts, &segs, Region::Hull).unwrap();
        assert_eq!(hull.num_cells(2), 10);
        let inside = triangulate_constrained(&pts, &segs, Region::Inside).unwrap();
        assert_eq!(inside.num_cells(2), 8);
        assert_eq!(inside.euler_characteristic(), 0);
        assert_eq!(inside.boundary_loops().len(), 2);
    }

    #[test]
    fn bad_points() {
        assert!(matches!(
            triangulate(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]),
            Err(ComplexError::RepeatedCell {
                first: 0,
                second: 2
            })
        ));
        assert!(matches!(
            triangulate(&[[0.0, 0.0], [1.0, 0.0], [f64::NAN, 0.0]]),
            Err(ComplexError::NonFiniteCoordinate { vertex: 2 })
        ));
        assert!(triangulate(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).is_err());
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(triangulate_constrained(&pts, &[[0, 2], [1, 3]], Region::Hull).is_err());
        assert!(triangulate_constrained(&pts, &[[0, 9]], Region::Hull).is_err());
    }
}
