//! The patch (star) of a vertex and its ordered link.

use super::{LabeledMesh, TriangleId, VertexId};

/// The triangles around a vertex and the link edges opposite it.
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// The vertex whose patch this is.
    pub center: VertexId,
    /// The triangles that have `center` as a corner.
    pub triangles: Vec<TriangleId>,
    /// Link edges `(a, b)`, oriented so that `(center, a, b)` follows the triangle's order.
    pub link_edges: Vec<(VertexId, VertexId)>,
    /// The link vertices in cyclic order when the link is a single cycle or path.
    pub link_cycle: Option<Vec<VertexId>>,
    /// Whether the link closes up (the vertex is interior).
    pub interior: bool,
}

impl Patch {
    pub(super) fn of(mesh: &LabeledMesh, v: VertexId) -> Patch {
        let incident = mesh.topology.vertex_triangles(v);
        let mut triangles = Vec::new();
        let mut link_edges = Vec::new();
        for (t, k) in incident {
            let tri = mesh.topology.triangle(t);
            triangles.push(t);
            link_edges.push((tri[(k + 1) % 3], tri[(k + 2) % 3]));
        }
        let (link_cycle, interior) = order_link(&link_edges);
        Patch {
            center: v,
            triangles,
            link_edges,
            link_cycle,
            interior,
        }
    }
}

/// Chains the link edges into one path or cycle, if they form one.
fn order_link(edges: &[(VertexId, VertexId)]) -> (Option<Vec<VertexId>>, bool) {
    if edges.is_empty() {
        return (None, false);
    }
    let next = |a: VertexId| edges.iter().find(|e| e.0 == a).map(|e| e.1);
    let has_prev = |a: VertexId| edges.iter().any(|e| e.1 == a);
    // A path starts at a vertex with no predecessor; a cycle may start anywhere.
    let start = edges
        .iter()
        .map(|e| e.0)
        .find(|&a| !has_prev(a))
        .unwrap_or(edges[0].0);
    let mut cycle = vec![start];
    let mut cur = start;
    while let Some(n) = next(cur) {
        if n == start {
            let ok = cycle.len() == edges.len();
            return (ok.then_some(cycle), ok);
        }
        if cycle.contains(&n) || cycle.len() > edges.len() {
            return (None, false);
        }
        cycle.push(n);
        cur = n;
    }
    let ok = cycle.len() == edges.len() + 1;
    (ok.then_some(cycle), false)
}
