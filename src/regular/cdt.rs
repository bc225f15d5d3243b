//! spade's constrained Delaunay triangulation of points and boundary edges, restricted to the
//! domain the boundary encloses. It is the starting point of every constrained build and the
//! zero-weight reference that the constrained regular triangulation must agree with.
//!
//! ```
//! use hotmesh::regular::constrained_delaunay;
//! // An L-shaped hexagon, its boundary the constraints: the triangles fill the L and leave
//! // the notch, which is inside the convex hull, empty.
//! let points = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
//! let boundary: Vec<[usize; 2]> = (0..6).map(|i| [i, (i + 1) % 6]).collect();
//! let triangles = constrained_delaunay(&points, &boundary)?;
//! assert_eq!(triangles.len(), 4);
//! assert!(!triangles.iter().any(|t| t.contains(&2) && t.contains(&4)));
//! # Ok::<(), hotmesh::regular::cdt::CdtError>(())
//! ```

use crate::predicates::orient2d;
use spade::handles::FixedFaceHandle;
use std::cmp::Ordering;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

/// Why a constrained Delaunay triangulation of the input could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CdtError {
    /// A point spade cannot take.
    #[error("point {index} is not finite or too large for spade ({what})")]
    Point {
        /// The point.
        index: usize,
        /// Why.
        what: String,
    },
    /// Two points at one position.
    #[error("points {a} and {b} are at the same position")]
    Duplicate {
        /// The first point.
        a: usize,
        /// The second.
        b: usize,
    },
    /// A constraint naming a point that does not exist.
    #[error("constraint edge {edge:?} refers to a point that does not exist ({n} points)")]
    Index {
        /// The constraint.
        edge: [usize; 2],
        /// The number of points.
        n: usize,
    },
    /// Constraint edges that cross or overlap.
    #[error("constraint edges cross or overlap (at edge {edge:?})")]
    Crossing {
        /// One of them.
        edge: [usize; 2],
    },
    /// A constraint edge through another point.
    #[error("constraint edge {edge:?} passes through another point")]
    Split {
        /// The constraint.
        edge: [usize; 2],
    },
    /// No triangle: every point on one line.
    #[error("all points are collinear")]
    Collinear,
}

pub(crate) type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// Bulk-loads spade's CDT of `points` with `constraints`. Vertex `i` of the result is point
/// `i` (no duplicates are allowed, so spade keeps the order).
pub(crate) fn spade_cdt(points: &[[f64; 2]], constraints: &[[usize; 2]]) -> Result<Cdt, CdtError> {
    let n = points.len();
    for &e in constraints {
        if e[0] >= n || e[1] >= n {
            return Err(CdtError::Index { edge: e, n });
        }
    }
    let pts: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let mut conflicts = Vec::new();
    let cdt = Cdt::try_bulk_load_cdt(pts, constraints.to_vec(), |e| conflicts.push(e))
        .map_err(|e| CdtError::Point { index: 0, what: format!("{e:?}") })?;
    if cdt.num_vertices() != n {
        // spade drops duplicates; name the first pair.
        let mut idx: Vec<usize> = (0..n).collect();
        idx.sort_by(|&a, &b| points[a][0].total_cmp(&points[b][0]).then(points[a][1].total_cmp(&points[b][1])));
        for w in idx.windows(2) {
            if points[w[0]] == points[w[1]] {
                return Err(CdtError::Duplicate { a: w[0].min(w[1]), b: w[0].max(w[1]) });
            }
        }
        return Err(CdtError::Duplicate { a: 0, b: 0 });
    }
    if let Some(&e) = conflicts.first() {
        return Err(CdtError::Crossing { edge: e });
    }
    if cdt.all_vertices_on_line() {
        return Err(CdtError::Collinear);
    }
    let handles: Vec<_> = cdt.fixed_vertices().collect();
    for &[a, b] in constraints {
        let edge = cdt.get_edge_from_neighbors(handles[a], handles[b]);
        if !edge.is_some_and(|e| e.is_constraint_edge()) {
            return Err(CdtError::Split { edge: [a, b] });
        }
    }
    Ok(cdt)
}

/// The inner faces of `cdt` that lie inside the domain: an odd number of constraint edges
/// away from the unbounded face (so holes, an even number away, are excluded).
pub(crate) fn domain_faces(cdt: &Cdt) -> Vec<FixedFaceHandle<spade::handles::InnerTag>> {
    let nf = cdt.num_all_faces();
    // depth[f]: constraint crossings from the outer face; u32::MAX = not reached yet.
    let mut depth = vec![u32::MAX; nf];
    let outer = cdt.outer_face();
    depth[outer.fix().index()] = 0;
    // 0-1 BFS: crossing a constraint costs 1, any other edge 0.
    let mut deque = std::collections::VecDeque::new();
    deque.push_back(outer.fix());
    while let Some(f) = deque.pop_front() {
        let d = depth[f.index()];
        let face = cdt.face(f);
        let edges: Vec<_> = match face.as_inner() {
            Some(inner) => inner.adjacent_edges().to_vec(),
            // Hull edges have the outer face on their left.
            None => cdt.convex_hull().collect(),
        };
        for e in edges {
            let g = e.rev().face();
            let cost = u32::from(e.is_constraint_edge());
            let gi = g.fix().index();
            if d + cost < depth[gi] {
                depth[gi] = d + cost;
                if cost == 0 {
                    deque.push_front(g.fix());
                } else {
                    deque.push_back(g.fix());
                }
            }
        }
    }
    cdt.fixed_inner_faces().filter(|f| depth[f.index()] % 2 == 1).collect()
}

/// The constrained Delaunay triangulation of `points` inside the domain bounded by
/// `constraints`: its triangles, counter-clockwise, in input numbering.
pub fn constrained_delaunay(points: &[[f64; 2]], constraints: &[[usize; 2]]) -> Result<Vec<[usize; 3]>, CdtError> {
    let cdt = spade_cdt(points, constraints)?;
    Ok(face_triples(&cdt, &domain_faces(&cdt)))
}

pub(crate) fn face_triples(cdt: &Cdt, faces: &[FixedFaceHandle<spade::handles::InnerTag>]) -> Vec<[usize; 3]> {
    faces.iter().map(|&f| cdt.face(f).vertices().map(|v| v.fix().index())).collect()
}

/// Closed segments `ab` and `cd` share a point (exact orientation).
pub(crate) fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2, o3, o4) = (orient2d(a, b, c), orient2d(a, b, d), orient2d(c, d, a), orient2d(c, d, b));
    if o1 != o2 && o3 != o4 && o1 != Ordering::Equal && o2 != Ordering::Equal && o3 != Ordering::Equal && o4 != Ordering::Equal {
        return true;
    }
    let on = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        orient2d(p, q, r) == Ordering::Equal
            && r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    on(a, b, c) || on(a, b, d) || on(c, d, a) || on(c, d, b)
}

