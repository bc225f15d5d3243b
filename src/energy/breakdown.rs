//! Per-triangle and per-edge contributions and the condition estimate, from the same visit as
//! the totals.

use super::assemble::{chunk_ranges, visit, EnergyError, HeightCache, VertexLabels};
use super::condition::term_error_bounds;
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
    /// `Σ |term|` over every counted (triangle, edge) term, in f64.
    pub abs_sum: f64,
    /// An estimate of the relative error of an f64 evaluation, in units of the f64 epsilon:
    /// the local rounding amplification of every term (cancellation in its area, heights and
    /// weighted distances), plus the summation, over `|total|`. `Σ|terms| / |Σ terms|` is the
    /// special case with well-conditioned terms. Infinite when the total is zero.
    pub condition: f64,
    /// The estimated absolute error of an f64 evaluation, `(local + summation) · ε`: finite even
    /// where the total is zero (and `condition` infinite).
    pub error_bound: f64,
}

impl<S: Scalar> Breakdown<S> {
    /// `condition · ε`: the estimated relative error of the f64 value.
    pub fn relative_error_estimate(&self) -> f64 {
        self.condition * f64::EPSILON
    }
}

/// The breakdown of one energy over the mesh's own labels.
pub fn breakdown<S: Scalar>(
    mesh: &LabeledMesh,
    spec: &EnergySpec,
) -> Result<Breakdown<S>, EnergyError> {
    breakdown_with(&mesh.topology, &mesh.labels, &mesh.labels, spec)
}

/// The breakdown over any labels; `f64_labels` are the same labels in f64, for the condition
/// estimate (which is about the f64 rounding whatever `S` is).
pub fn breakdown_with<S: Scalar, L: VertexLabels<S>, F: VertexLabels<f64>>(
    topo: &Topology,
    labels: &L,
    f64_labels: &F,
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
    let mut abs_sum = 0.0;
    let mut local_error = 0.0;
    let mut n_terms = 0usize;
    let mut current_triangle = usize::MAX;
    let mut amplification = [0.0f64; 3];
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
                if t != current_triangle {
                    current_triangle = t;
                    let (x, w) = super::assemble::triangle_inputs(topo, f64_labels, term.triangle);
                    amplification = term_error_bounds(&x, &w, spec.star, spec.normalization);
                }
                let e = topo.triangle_edges(term.triangle)[term.edge].index();
                let a = term.value.to_f64().abs();
                abs_sum += a;
                local_error += amplification[term.edge];
                n_terms += 1;
                per_triangle[t] =
                    std::mem::replace(&mut per_triangle[t], S::zero()) + term.value.clone();
                per_edge[e] = std::mem::replace(&mut per_edge[e], S::zero()) + term.value.clone();
                chunk = std::mem::replace(&mut chunk, S::zero()) + term.value;
            },
        )?;
        total = total + chunk;
    }
    // Blocked summation: at most CHUNK additions within a chunk (3 terms per triangle) plus one
    // per chunk, each contributing ε |partial sum| ≤ ε Σ|terms|.
    let depth = (3 * super::assemble::CHUNK).min(n_terms.max(1))
        + n_terms.div_ceil(3 * super::assemble::CHUNK);
    let absolute = local_error + depth as f64 * abs_sum;
    let condition = absolute / total.to_f64().abs();
    Ok(Breakdown {
        spec: *spec,
        total,
        per_triangle,
        per_edge,
        abs_sum,
        condition,
        error_bound: absolute * f64::EPSILON,
    })
}
