//! Exact verification of a labeled mesh against the definition of a regular triangulation
//! ([SPEC §1](crate::docs::spec)): every interior edge locally regular, no inverted triangle, and the boundary is
//! the convex hull of the points. The first two alone (with hidden vertices truly hidden) make
//! the mesh the *constrained* regular triangulation of its own boundary, which is what a mesh
//! of a non-convex domain (an L-shape, a domain with holes) should be.

use super::import::import;
use super::tds::{VertexHandle, INF, NIL};
use crate::mesh::{LabeledMesh, TriangleId};
use crate::predicates::{orient2d, power_test, WPoint};
use std::cmp::Ordering;

/// What [`check`] found. Serializes to exactly the fields of `hotmesh check --json`.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct CheckReport {
    /// All of: no non-regular edge, no inverted triangle, `hull_ok`, and every unreferenced
    /// (hidden) vertex is truly hidden (see [`CheckReport::exposed_hidden`]).
    pub regular: bool,
    /// No non-regular interior edge and no inverted triangle, whatever the boundary.
    pub interior_regular: bool,
    /// `interior_regular`, and every unreferenced vertex is truly hidden inside the mesh's
    /// own boundary: the mesh is the constrained regular triangulation of its boundary edges.
    pub constrained_regular: bool,
    /// Interior edges `[i, j]` (`i < j`) whose opposite vertex `l` is strictly inside the
    /// weighted circle of the triangle `(i, j, k)` on the other side: exact, unperturbed.
    pub non_regular_edges: Vec<[usize; 2]>,
    /// Triangles that are clockwise or of zero area (exact orientation).
    pub inverted_triangles: Vec<usize>,
    /// The boundary is one closed counter-clockwise cycle that runs exactly along the convex
    /// hull of *all* the mesh's points (collinear hull points may or may not be vertices).
    pub hull_ok: bool,
    /// Unreferenced vertices whose lifted point is strictly below the lifted triangulation
    /// (so they should not be hidden). Computed only when the mesh is otherwise valid and has
    /// triangles. Not part of the JSON report.
    #[serde(skip)]
    pub exposed_hidden: Vec<usize>,
}

fn wp(mesh: &LabeledMesh, v: usize) -> WPoint {
    WPoint::new(mesh.labels.points[v], mesh.labels.weights[v])
}

/// Checks `mesh` exactly. Never panics.
pub fn check(mesh: &LabeledMesh) -> CheckReport {
    let topo = &mesh.topology;
    let pts = &mesh.labels.points;
    let orient_of = |t: TriangleId| {
        let [a, b, c] = topo.triangle(t).map(|v| pts[v.index()]);
        orient2d(a, b, c)
    };
    let inverted_triangles: Vec<usize> =
        topo.triangle_ids().filter(|&t| orient_of(t) != Ordering::Greater).map(|t| t.index()).collect();
    let mut non_regular_edges = Vec::new();
    for e in topo.edge_ids() {
        if let [Some(s0), Some(s1)] = topo.edge_sides(e) {
            let tri = topo.triangle(s0.triangle).map(|v| v.index());
            let l = topo.triangle(s1.triangle)[s1.opposite as usize].index();
            let o = orient_of(s0.triangle);
            if o == Ordering::Equal {
                continue; // undefined; the triangle is reported as inverted
            }
            let mut s = power_test(wp(mesh, tri[0]), wp(mesh, tri[1]), wp(mesh, tri[2]), wp(mesh, l));
            if o == Ordering::Less {
                s = s.reverse();
            }
            if s == Ordering::Greater {
                let [i, j] = topo.edge(e);
                non_regular_edges.push([i.index(), j.index()]);
            }
        }
    }
    let hull_ok = hull_ok(mesh);
    let interior_regular = non_regular_edges.is_empty() && inverted_triangles.is_empty();
    // Against the convex hull when the boundary is the hull, else inside the boundary.
    let exposed_hidden = if inverted_triangles.is_empty() { exposed_in(mesh, !hull_ok) } else { Vec::new() };
    CheckReport {
        regular: interior_regular && hull_ok && exposed_hidden.is_empty(),
        interior_regular,
        constrained_regular: interior_regular && exposed_hidden.is_empty(),
        non_regular_edges,
        inverted_triangles,
        hull_ok,
        exposed_hidden,
    }
}

/// The extreme points of the convex hull (distinct positions, counter-clockwise, collinear
/// points dropped), by Andrew's monotone chain with exact orientation.
pub fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    // `+ 0.0` turns −0 into +0, so that equal positions sort next to each other.
    let mut p: Vec<[f64; 2]> = points.iter().map(|q| [q[0] + 0.0, q[1] + 0.0]).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut h: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in iter {
            while h.len() >= start + 2 && orient2d(h[h.len() - 2], h[h.len() - 1], q) != Ordering::Greater {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

fn hull_ok(mesh: &LabeledMesh) -> bool {
    let topo = &mesh.topology;
    let pts = &mesh.labels.points;
    let hull = convex_hull(pts);
    if topo.n_triangles() == 0 {
        // Only a degenerate (collinear) point set has no triangle in its triangulation.
        return hull.len() < 3;
    }
    if hull.len() < 3 {
        return false;
    }
    let n = topo.n_vertices();
    let mut next = vec![u32::MAX; n];
    let mut count = 0usize;
    let mut start = usize::MAX;
    for e in topo.boundary_edges() {
        let Some(s) = topo.edge_sides(e)[0] else { return false };
        let tri = topo.triangle(s.triangle);
        let k = s.opposite as usize;
        let (a, b) = (tri[(k + 1) % 3].index(), tri[(k + 2) % 3].index());
        if next[a] != u32::MAX {
            return false;
        }
        next[a] = b as u32;
        count += 1;
        if pts[a] == hull[0] {
            start = a;
        }
    }
    if start == usize::MAX {
        return false;
    }
    // Walk the cycle from the vertex at hull[0].
    let h = hull.len();
    let mut cur = 0usize; // index in `hull` of the last extreme point passed
    let mut prev = hull[0];
    let mut v = start;
    for step in 1..=count {
        let w = next[v];
        if w == u32::MAX {
            return false;
        }
        v = w as usize;
        let p = pts[v];
        let target = hull[(cur + 1) % h];
        if p == target {
            cur += 1;
            prev = p;
            if cur == h {
                return step == count && v == start;
            }
            continue;
        }
        let from = hull[cur];
        if orient2d(from, target, p) != Ordering::Equal {
            return false;
        }
        let ax = if from[0] != target[0] { 0 } else { 1 };
        let forward = from[ax] < target[ax];
        let between = if forward {
            prev[ax] < p[ax] && p[ax] < target[ax]
        } else {
            prev[ax] > p[ax] && p[ax] > target[ax]
        };
        if !between {
            return false;
        }
        prev = p;
    }
    false
}

/// Unreferenced vertices whose lifted point lies strictly below the lifted triangulation or
/// outside the triangulated region: vertices that a regular triangulation would not hide.
/// Exact and unperturbed.
pub fn exposed_hidden(mesh: &LabeledMesh) -> Vec<usize> {
    exposed_in(mesh, false)
}

/// [`exposed_hidden`]; `constrained`: a vertex outside the mesh's boundary counts as exposed,
/// and the walk never leaves the mesh.
fn exposed_in(mesh: &LabeledMesh, constrained: bool) -> Vec<usize> {
    let unref = mesh.topology.unreferenced_vertices();
    if unref.is_empty() {
        return Vec::new();
    }
    if mesh.n_triangles() == 0 {
        // Collinear points: every vertex is unreferenced, hidden or not; the mesh alone
        // cannot say which (see `verify` for build results).
        return Vec::new();
    }
    let below = |tri: [usize; 3], v: usize| {
        let o = orient2d(mesh.labels.points[tri[0]], mesh.labels.points[tri[1]], mesh.labels.points[tri[2]]);
        let s = power_test(wp(mesh, tri[0]), wp(mesh, tri[1]), wp(mesh, tri[2]), wp(mesh, v));
        if o == Ordering::Less {
            s.reverse() == Ordering::Greater
        } else {
            s == Ordering::Greater
        }
    };
    let mut out = Vec::new();
    match import(mesh, constrained) {
        Ok(mut tds) => {
            let ids: Vec<VertexHandle> = unref.iter().map(|v| VertexHandle::new(v.index())).collect();
            for v in super::import::spatially_sorted(&tds, &ids) {
                let t = tds.locate(v);
                if t == NIL {
                    out.push(v.ix());
                    continue;
                }
                tds.last = t;
                let tri = tds.tv[t.ix()];
                if tri.contains(&INF) || below(tri.map(VertexHandle::ix), v.ix()) {
                    out.push(v.ix());
                }
            }
        }
        Err(_) => {
            let tris: Vec<[usize; 3]> =
                mesh.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect();
            for v in unref {
                let p = mesh.labels.points[v.index()];
                let inside = |t: &[usize; 3]| {
                    let [a, b, c] = t.map(|i| mesh.labels.points[i]);
                    let o = orient2d(a, b, c);
                    [orient2d(a, b, p), orient2d(b, c, p), orient2d(c, a, p)].iter().all(|&s| s != o.reverse())
                };
                match tris.iter().find(|t| inside(t)) {
                    Some(t) if !below(*t, v.index()) => {}
                    _ => out.push(v.index()),
                }
            }
        }
    }
    out.sort_unstable();
    out
}
