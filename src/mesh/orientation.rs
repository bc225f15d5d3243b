//! Orientation: exact signs of triangles and consistent reorientation.

use super::{LabeledMesh, MeshError, TriangleId};
use std::cmp::Ordering;
use std::collections::VecDeque;

/// What [`LabeledMesh::normalize_orientation`] changed.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct OrientationReport {
    /// Triangles whose vertex order was reversed.
    pub flipped: Vec<TriangleId>,
    /// Triangles that are clockwise after normalization: inverted relative to their component.
    pub inverted: Vec<TriangleId>,
    /// Triangles of zero area (their orientation is undefined; left as they were).
    pub degenerate: Vec<TriangleId>,
    /// Connected components of the orientation (one per piece of the mesh).
    pub components: usize,
}

/// The sign of twice the signed area, decided exactly ([`crate::predicates::orient2d`]).
pub(crate) fn exact_orientation(mesh: &LabeledMesh, t: TriangleId) -> Ordering {
    let [a, b, c] = mesh.topology.triangle(t).map(|v| mesh.point(v));
    crate::predicates::orient2d(a, b, c)
}

pub(super) fn normalize(mesh: &mut LabeledMesh) -> Result<OrientationReport, MeshError> {
    if let Some(report) = already_normalized(mesh) {
        return Ok(report);
    }
    let topo = mesh.topology.clone();
    let n = topo.n_triangles();
    // flip[t]: whether triangle t must be reversed to agree with its component's seed.
    let mut flip: Vec<Option<bool>> = vec![None; n];
    let mut components = Vec::new();
    for seed in 0..n {
        if flip[seed].is_some() {
            continue;
        }
        flip[seed] = Some(false);
        let mut members = vec![seed];
        let mut queue = VecDeque::from([seed]);
        while let Some(t) = queue.pop_front() {
            let tid = TriangleId::new(t);
            let tri = topo.triangle(tid);
            for k in 0..3 {
                let Some(side) = topo.twin(tid, k) else {
                    continue;
                };
                let u = side.triangle.index();
                // Consistent orientation: the shared edge runs in opposite directions in the
                // two triangles. `same` is true when it runs the same way.
                let (i, j) = super::edge_endpoints(k);
                let (a, b) = (tri[i], tri[j]);
                let other = topo.triangle(side.triangle);
                let (oi, oj) = super::edge_endpoints(side.opposite as usize);
                let same = other[oi] == a && other[oj] == b;
                let want = flip[t].unwrap_or(false) ^ same;
                match flip[u] {
                    None => {
                        flip[u] = Some(want);
                        members.push(u);
                        queue.push_back(u);
                    }
                    Some(f) if f != want => return Err(MeshError::NonOrientable { triangle: u }),
                    Some(_) => {}
                }
            }
        }
        components.push(members);
    }
    let mut flip: Vec<bool> = flip.into_iter().map(|f| f.unwrap_or(false)).collect();
    // Per component, choose the global sense that makes the signed area mostly positive.
    for members in &components {
        let signed: f64 = members
            .iter()
            .map(|&t| {
                let a = mesh.doubled_signed_area(TriangleId::new(t));
                if flip[t] {
                    -a
                } else {
                    a
                }
            })
            .sum();
        if signed < 0.0 {
            for &t in members {
                flip[t] = !flip[t];
            }
        }
    }
    let flipped: Vec<TriangleId> = (0..n).filter(|&t| flip[t]).map(TriangleId::new).collect();
    if !flipped.is_empty() {
        mesh.topology = std::sync::Arc::new(topo.with_flipped(&flip));
    }
    let mut report = OrientationReport {
        flipped,
        components: components.len(),
        ..Default::default()
    };
    for t in mesh.topology.triangle_ids() {
        match exact_orientation(mesh, t) {
            Ordering::Less => report.inverted.push(t),
            Ordering::Equal => report.degenerate.push(t),
            Ordering::Greater => {}
        }
    }
    Ok(report)
}

/// The report of [`normalize`] for a mesh it would leave as it is, without its search: every
/// triangle counter-clockwise in f64 (so every component's signed area is positive, in any
/// order of summation) and every interior edge run in opposite directions by its two
/// triangles (so the search would flip none). `None` when either fails: the search decides.
/// Most meshes arrive so, and at a million triangles the search's jumps across the mesh cost
/// more than the rest of loading.
fn already_normalized(mesh: &LabeledMesh) -> Option<OrientationReport> {
    let topo = &mesh.topology;
    // One pass over the triangles for both signs (the f64 one the search sums, and the exact
    // one the report lists), so that each triangle's points are read once.
    let mut report = OrientationReport::default();
    for t in topo.triangle_ids() {
        if mesh.doubled_signed_area(t) <= 0.0 {
            return None;
        }
        match exact_orientation(mesh, t) {
            Ordering::Less => report.inverted.push(t),
            Ordering::Equal => report.degenerate.push(t),
            Ordering::Greater => {}
        }
    }
    let mut parent: Vec<u32> = (0..topo.n_triangles() as u32).collect();
    fn root(parent: &mut [u32], mut a: u32) -> u32 {
        while parent[a as usize] != a {
            parent[a as usize] = parent[parent[a as usize] as usize];
            a = parent[a as usize];
        }
        a
    }
    let mut components = topo.n_triangles();
    for e in topo.edge_ids() {
        let [Some(s0), Some(s1)] = topo.edge_sides(e) else { continue };
        let directed = |side: super::EdgeSide| {
            let (i, j) = super::edge_endpoints(side.opposite as usize);
            let tri = topo.triangle(side.triangle);
            (tri[i], tri[j])
        };
        let ((a, b), (c, d)) = (directed(s0), directed(s1));
        if (a, b) != (d, c) {
            return None;
        }
        let (r0, r1) = (root(&mut parent, s0.triangle.0), root(&mut parent, s1.triangle.0));
        if r0 != r1 {
            parent[r0 as usize] = r1;
            components -= 1;
        }
    }
    report.components = components;
    Some(report)
}

#[cfg(test)]
mod tests {
    use super::super::LabeledMesh;

    /// The shortcut and the search give the same report on a mesh the shortcut takes (in two
    /// components), and the shortcut declines the rest.
    #[test]
    fn the_shortcut_reports_what_the_search_reports() {
        let p = [
            [0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0],
            [5.0, 0.0], [6.0, 0.0], [6.0, 1.0], [5.0, 1.0],
        ];
        let m = LabeledMesh::from_arrays(&p, None, &[[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]).unwrap();
        let short = super::already_normalized(&m).expect("counter-clockwise and consistent");
        assert_eq!(short.components, 2);
        // The search on the same mesh reversed (which the shortcut declines) flips all four
        // back and reports the same.
        let mut reversed = m.clone();
        reversed.topology = std::sync::Arc::new(m.topology.with_flipped(&[true; 4]));
        assert!(super::already_normalized(&reversed).is_none());
        let searched = reversed.normalize_orientation().unwrap();
        assert_eq!(searched.flipped.len(), 4);
        assert_eq!(searched, super::OrientationReport { flipped: searched.flipped.clone(), ..short });
        assert_eq!(reversed.topology, m.topology);
        // Two counter-clockwise triangles on the same side of their shared edge run it the same
        // way: declined, though every area is positive.
        let overlapping = LabeledMesh::from_arrays(&p[..4], None, &[[0, 1, 2], [0, 1, 3]]).unwrap();
        assert!(super::already_normalized(&overlapping).is_none());
    }

    #[test]
    fn clockwise_mesh_is_flipped_and_an_inverted_triangle_is_reported() {
        let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        // Both clockwise.
        let mut m = LabeledMesh::from_arrays(&p, None, &[[0, 2, 1], [0, 3, 2]]).unwrap();
        let r = m.normalize_orientation().unwrap();
        assert_eq!(r.flipped.len(), 2);
        assert!(r.inverted.is_empty());
        // A fold: move vertex 3 across the diagonal so its triangle turns over.
        let mut folded = m.with_vertex_moved(super::super::VertexId(3), [1.0, 0.2]);
        let r = folded.normalize_orientation().unwrap();
        assert_eq!(r.inverted.len(), 1);
    }
}
