//! A labeled mesh into the adjacency structure: its boundary edges get infinite (ghost)
//! triangles. Unconstrained, the boundary must be one cycle (the ghosts then triangulate the
//! outside around the infinite vertex); constrained, it may be several (outer boundary and
//! holes), and the ghosts only mark the boundary edges as constraints.

use super::failure::RepairFailure;
use super::tds::{nx, pv, FaceHandle, Tds, VertexHandle};
use crate::mesh::LabeledMesh;
use crate::predicates::WPoint;
use std::cmp::Ordering;

/// Imports a mesh whose triangles are consistently oriented; triangles that are clockwise or
/// flat are marked inverted (`bad`). Vertex ids are the mesh's.
pub(crate) fn import(mesh: &LabeledMesh, constrained: bool) -> Result<Tds, RepairFailure> {
    let topo = &mesh.topology;
    let n = mesh.n_vertices();
    let nt = topo.n_triangles();
    if nt == 0 {
        return Err(RepairFailure::Empty);
    }
    let pts: Vec<WPoint> =
        (0..n).map(|v| WPoint::new(mesh.labels.points[v], mesh.labels.weights[v])).collect();
    let mut tds = Tds::new(pts, (0..n as u32).collect(), nt + nt / 8 + 16);
    tds.constrained = constrained;
    for (t, tri) in topo.triangles().iter().enumerate() {
        let v = tri.map(|x| VertexHandle::new(x.index()));
        let id = tds.push_triangle(v);
        debug_assert_eq!(id.ix(), t);
        tds.bad.push(tds.orient(v[0], v[1], v[2]) != Ordering::Greater);
        for x in v {
            tds.vt[x.ix()] = id;
        }
    }
    let mut boundary = Vec::new();
    for t in topo.triangle_ids() {
        let v = tds.tv[t.index()];
        for k in 0..3 {
            match topo.twin(t, k) {
                Some(side) => {
                    // A consistently oriented neighbour traverses the edge the other way.
                    let o = side.opposite as usize;
                    let w = tds.tv[side.triangle.index()];
                    if w[nx(o)] != v[pv(k)] || w[pv(o)] != v[nx(k)] {
                        return Err(RepairFailure::Overlap(t.index(), side.triangle.index()));
                    }
                    tds.tn[t.index()][k] = FaceHandle::new(side.triangle.index());
                }
                None => boundary.push((FaceHandle::new(t.index()), k)),
            }
        }
    }
    tds.attach_hull(&boundary).map_err(RepairFailure::Boundary)?;
    let len = tds.tv.len();
    tds.bad.resize(len, false);
    tds.last = FaceHandle::new(0);
    Ok(tds)
}

/// `vs` in Hilbert order of their positions.
pub(crate) fn spatially_sorted(tds: &Tds, vs: &[VertexHandle]) -> Vec<VertexHandle> {
    let pts: Vec<[f64; 2]> = vs.iter().map(|&v| tds.pts[v.ix()].p).collect();
    crate::mesh::hilbert_order(&pts).into_iter().map(|i| vs[i]).collect()
}
