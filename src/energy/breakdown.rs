//! Per-triangle and per-edge contributions, from the same visit as the totals.

use super::assemble::{chunk_ranges, visit, EnergyError, HeightCache, VertexLabels};
use super::spec::EnergySpec;
use crate::mesh::{LabeledMesh, Topology};
use crate::scalar::Scalar;

/// An energy with its parts.
#[derive(Clone, Debug)]
pub struct Breakdown<S> {
    pub spec: EnergySpec,
    pub total: S,
    /// Each triangle's signed contribution; they sum to `total`.
    pub per_triangle: Vec<S>,
    /// Each edge's signed contribution, indexed by `EdgeId`; they sum to `total`.
    pub per_edge: Vec<S>,
}

/// The breakdown of one energy over the mesh's own labels. Its rounding error is what
/// [`super::evaluate`] bounds: the same visit in [`super::Bounded`] numbers, not a separate pass.
pub fn breakdown<S: Scalar>(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
) -> Result<Breakdown<S>, EnergyError> {
    breakdown_with(&mesh.topology, &mesh.labels, spec)
}

/// The breakdown over any labels.
pub fn breakdown_with<S: Scalar, L: VertexLabels<S>>(
    topo: &Topology,
    labels: &L,
    spec: &EnergySpec,
) -> Result<Breakdown<S>, EnergyError> {
    let heights = if spec.needs_neighbors() {
        Some(HeightCache::build(topo, labels, false)?)
    } else {
        None
    };
    let mut per_triangle = vec![S::zero(); topo.n_triangles()];
    let mut per_edge = vec![S::zero(); topo.n_edges()];
    let mut total = S::zero();
    for range in chunk_ranges(topo.n_triangles()) {
        let mut chunk = S::zero();
        visit(
            topo,
            labels,
            std::slice::from_ref(spec),
            heights.as_ref(),
            range,
            |term| {
                let t = term.triangle.index();
                let e = topo.triangle_edges(term.triangle)[term.edge].index();
                per_triangle[t] =
                    std::mem::replace(&mut per_triangle[t], S::zero()) + term.value.clone();
                per_edge[e] = std::mem::replace(&mut per_edge[e], S::zero()) + term.value.clone();
                chunk = std::mem::replace(&mut chunk, S::zero()) + term.value;
            },
        )?;
        total = total + chunk;
    }
    Ok(Breakdown { spec: *spec, total, per_triangle, per_edge })
}
