//! Per-triangle and per-edge contributions, from the same visit as the totals.

use super::assemble::{map_chunks, visit, EnergyError, Generic, HeightCache, LocalKernel, TermSum, VertexLabels};
use super::spec::EnergySpec;
use crate::mesh::{LabeledMesh, Topology};
use crate::scalar::Scalar;
use std::ops::Range;

/// An energy with its parts.
#[derive(Clone, Debug)]
pub struct Breakdown<S> {
    /// The energy broken down.
    pub spec: EnergySpec,
    /// Its total over the mesh.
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
    let chunks = chunk_parts(&Generic, topo, labels, spec, false, true)?;
    // Each edge sums its (at most two) terms in triangle order, as a sequential visit would:
    // the bits do not depend on how the chunks were computed.
    let mut per_edge = vec![S::zero(); topo.n_edges()];
    let mut t = 0;
    for chunk in &chunks {
        for terms in &chunk.edge_terms {
            let edges = topo.triangle_edges(crate::mesh::TriangleId::new(t));
            for (k, term) in terms.iter().enumerate() {
                if let Some(v) = term {
                    let e = edges[k].index();
                    per_edge[e] = std::mem::replace(&mut per_edge[e], S::zero()) + v.clone();
                }
            }
            t += 1;
        }
    }
    let (total, per_triangle) = join(chunks);
    Ok(Breakdown { spec: *spec, total, per_triangle, per_edge })
}

/// The total and each triangle's contribution (no per-edge parts), on rayon's pool when
/// `parallel`: the same bits either way, and the same total as [`breakdown_with`]. `kernel` says
/// how each triangle's terms are computed ([`Generic`], or the f64 static filter).
pub(crate) fn triangle_parts<S: Scalar, L: Sync, K: LocalKernel<S, L>>(
    kernel: &K,
    topo: &Topology,
    labels: &L,
    spec: &EnergySpec,
    parallel: bool,
) -> Result<(S, Vec<S>), EnergyError> {
    Ok(join(chunk_parts(kernel, topo, labels, spec, parallel, false)?))
}

/// What one chunk of the deterministic reduction contributes.
struct ChunkParts<S> {
    /// The chunk's terms summed in visit order (exactly as `totals_with` sums them).
    sum: S,
    per_triangle: Vec<S>,
    /// Each triangle's three signed edge terms (`None`: not counted); empty unless asked for.
    edge_terms: Vec<[Option<S>; 3]>,
}

fn chunk_parts<S: Scalar, L: Sync, K: LocalKernel<S, L>>(
    kernel: &K,
    topo: &Topology,
    labels: &L,
    spec: &EnergySpec,
    parallel: bool,
    keep_edge_terms: bool,
) -> Result<Vec<ChunkParts<S>>, EnergyError> {
    let heights = if spec.needs_neighbors() {
        Some(HeightCache::build_with(kernel, topo, labels, parallel)?)
    } else {
        None
    };
    let one_chunk = |range: Range<usize>| -> Result<ChunkParts<S>, EnergyError> {
        let first = range.start;
        let mut per_triangle = vec![S::zero(); range.len()];
        let mut edge_terms = if keep_edge_terms { vec![[None, None, None]; range.len()] } else { Vec::new() };
        let mut sum = K::Sum::new();
        // The visit hands over a triangle's terms one after another: each triangle's own sum is
        // closed when the next triangle's first term arrives.
        let mut open: Option<(usize, K::Sum)> = None;
        visit(kernel, topo, labels, std::slice::from_ref(spec), heights.as_ref(), range, |term| {
            let t = term.triangle.index() - first;
            match &mut open {
                Some((current, part)) if *current == t => part.add(term.value.clone()),
                _ => {
                    if let Some((done, part)) = open.take() {
                        per_triangle[done] = part.total();
                    }
                    let mut part = K::Sum::new();
                    part.add(term.value.clone());
                    open = Some((t, part));
                }
            }
            if keep_edge_terms {
                edge_terms[t][term.edge] = Some(term.value.clone());
            }
            sum.add(term.value);
        })?;
        if let Some((done, part)) = open {
            per_triangle[done] = part.total();
        }
        Ok(ChunkParts { sum: sum.total(), per_triangle, edge_terms })
    };
    map_chunks(topo.n_triangles(), parallel, one_chunk).into_iter().collect()
}

/// The total (chunk sums added in chunk order) and the per-triangle values in triangle order.
fn join<S: Scalar>(chunks: Vec<ChunkParts<S>>) -> (S, Vec<S>) {
    let mut total = S::zero();
    let mut per_triangle = Vec::with_capacity(chunks.iter().map(|c| c.per_triangle.len()).sum());
    for c in chunks {
        total = total + c.sum;
        per_triangle.extend(c.per_triangle);
    }
    (total, per_triangle)
}
