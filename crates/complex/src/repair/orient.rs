//! Connected components and consistent orientation by breadth-first search over faces.

use super::halfedges::HalfEdges;
use crate::FaceList;
use std::collections::VecDeque;

/// The components of a manifold face list (faces joined across edges of exactly two faces)
/// and, per face, whether to reverse it so that every orientable component is consistently
/// oriented.
pub(super) struct Orientation {
    /// The component of every face, numbered in order of their first face.
    pub(super) component: Vec<u32>,
    /// The number of components.
    pub(super) n_components: usize,
    /// Whether every component is orientable, per component.
    pub(super) orientable: Vec<bool>,
    /// Whether to reverse each face (always false on a non-orientable component).
    pub(super) reverse: Vec<bool>,
}

/// Components and orientation. Inside an orientable component the two consistent
/// orientations are weighed by `weight` (1 for a face of the input, 0 for a face the repair
/// added) and the one that reverses less weight is taken; ties keep the component's first
/// face. O(n log n).
pub(super) fn orient(faces: &FaceList, weight: impl Fn(usize) -> usize) -> Orientation {
    let he = HalfEdges::new(faces);
    let twin = he.edges().twins(he.len());
    let nf = faces.len();
    let offsets = faces.offsets();
    let mut component = vec![u32::MAX; nf];
    // +1 keep, -1 reverse, relative to the component's first face
    let mut sign = vec![0i8; nf];
    let mut orientable = Vec::new();
    let mut reverse = vec![false; nf];
    let mut queue = VecDeque::new();
    let mut members = Vec::new();
    for s in 0..nf {
        if component[s] != u32::MAX {
            continue;
        }
        let c = orientable.len() as u32;
        component[s] = c;
        sign[s] = 1;
        queue.push_back(s);
        members.clear();
        let mut ok = true;
        while let Some(f) = queue.pop_front() {
            members.push(f);
            for h in offsets[f]..offsets[f + 1] {
                let t = twin[h];
                if t == u32::MAX {
                    continue;
                }
                let t = t as usize;
                let g = he.face[t] as usize;
                // opposite directions agree; the same direction needs one of the two reversed
                let want = if he.origin(t) == he.origin(h) {
                    -sign[f]
                } else {
                    sign[f]
                };
                if component[g] == u32::MAX {
                    component[g] = c;
                    sign[g] = want;
                    queue.push_back(g);
                } else if sign[g] != want {
                    ok = false;
                }
            }
        }
        orientable.push(ok);
        if ok {
            let (mut keep, mut flip) = (0, 0);
            for &f in &members {
                if sign[f] > 0 {
                    keep += weight(f);
                } else {
                    flip += weight(f);
                }
            }
            let reversed = if flip > keep { 1 } else { -1 };
            for &f in &members {
                reverse[f] = sign[f] == reversed;
            }
        }
    }
    Orientation {
        component,
        n_components: orientable.len(),
        orientable,
        reverse,
    }
}
