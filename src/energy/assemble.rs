//! Assembly: how the local terms of every triangle become an energy.
//!
//! This is the single evaluation path. It visits every (triangle, edge) pair once, asks
//! [`edge_factor`] whether the term counts with sign +1, −1 or not at all, and hands the signed
//! term to a sink. Totals, per-triangle and per-edge breakdowns, and several energies at once are
//! different sinks over the same visit.
//!
//! Determinism: triangles are cut into chunks of [`CHUNK`] triangles; each chunk is summed in
//! triangle order, and the chunk sums are added in chunk order. The parallel path computes the
//! same chunk sums on several threads, so 1 thread and N threads give the same bits.

use super::spec::{BoundaryPolicy, EnergySpec, Family};
use super::terms::LocalTerms;
use crate::mesh::{LabeledMesh, Labels, Topology, TriangleId, VertexId};
use crate::scalar::Scalar;
use rayon::prelude::*;
use std::cmp::Ordering;
use std::ops::Range;

/// Triangles per chunk of the deterministic reduction.
pub const CHUNK: usize = 4096;

/// Why an energy (or its gradient) could not be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EnergyError {
    /// A triangle of zero area (its circumcenter, and so its energy, is undefined).
    #[error("triangle {triangle} has zero area: its energy is undefined")]
    ZeroArea {
        /// The triangle.
        triangle: usize,
    },
    /// The Sb energy with an odd distance power (not rational, so not exact).
    #[error("the Sb energy needs an even distance power (got {0}) to stay rational")]
    OddSbPower(u32),
    /// A fixed-vertex mask whose length is not the number of vertices.
    #[error("the fixed-vertex mask has {got} entries for {expected} vertices")]
    FixedMask {
        /// Its length.
        got: usize,
        /// The number of vertices.
        expected: usize,
    },
    /// A coordinate or weight that is NaN or infinite.
    #[error("vertex {vertex}: a coordinate or the weight is not finite")]
    NotFinite {
        /// The vertex.
        vertex: usize,
    },
    /// The total is not finite in the precision used.
    #[error("the energy is not finite in {precision} (it overflows: rescale the mesh towards unit size, or use mpfr or exact)")]
    Overflow {
        /// "f64", "exact" or "this precision".
        precision: &'static str,
    },
    /// An MPFR precision outside 64..=4096 bits.
    #[error("mpfr:{bits}: MPFR precisions run from 64 to 4096 bits")]
    UnsupportedPrecision {
        /// The bits asked for.
        bits: u32,
    },
}

/// Where the positions and weights come from, in the scalar of the evaluation. The mesh's own
/// f64 labels are one source; a sweep that moves one vertex in MPFR is another.
pub trait VertexLabels<S>: Sync {
    /// Vertex `v`'s position in `S`.
    fn point(&self, v: VertexId) -> [S; 2];
    /// Vertex `v`'s weight in `S`.
    fn weight(&self, v: VertexId) -> S;
}

impl<S: Scalar> VertexLabels<S> for Labels {
    #[inline(always)]
    fn point(&self, v: VertexId) -> [S; 2] {
        self.points[v.index()].map(S::from_f64)
    }
    #[inline(always)]
    fn weight(&self, v: VertexId) -> S {
        S::from_f64(self.weights[v.index()])
    }
}

/// The mesh's labels with one vertex replaced, in any scalar (e.g. an MPFR position on an
/// approach sequence that f64 cannot represent).
pub struct MovedVertex<'a, S> {
    /// Every other vertex's labels.
    pub base: &'a Labels,
    /// The vertex replaced.
    pub vertex: VertexId,
    /// Its position.
    pub point: [S; 2],
    /// Its weight.
    pub weight: S,
}

impl<S: Scalar> VertexLabels<S> for MovedVertex<'_, S> {
    fn point(&self, v: VertexId) -> [S; 2] {
        if v == self.vertex {
            self.point.clone()
        } else {
            self.base.point(v)
        }
    }
    fn weight(&self, v: VertexId) -> S {
        if v == self.vertex {
            self.weight.clone()
        } else {
            self.base.weight(v)
        }
    }
}

/// The 9 inputs of triangle `t`.
#[inline(always)]
pub fn triangle_inputs<S: Scalar, L: VertexLabels<S>>(
    topo: &Topology,
    labels: &L,
    t: TriangleId,
) -> ([[S; 2]; 3], [S; 3]) {
    let tri = topo.triangle(t);
    (tri.map(|v| labels.point(v)), tri.map(|v| labels.weight(v)))
}

#[inline(always)]
fn local_terms<S: Scalar, L: VertexLabels<S>>(
    topo: &Topology,
    labels: &L,
    t: TriangleId,
) -> Result<LocalTerms<S>, EnergyError> {
    let (x, w) = triangle_inputs(topo, labels, t);
    LocalTerms::new(&x, &w).map_err(|_| EnergyError::ZeroArea {
        triangle: t.index(),
    })
}

/// What the visit reads of one triangle: the heights `H_k` (whose signs the families and
/// boundary policies read) and, per energy, the three normalized edge values before any sign.
pub(crate) trait TriangleTerms<S> {
    fn height(&self, k: usize) -> S;
    fn edge_values(&self, spec: &EnergySpec) -> [S; 3];
}

impl<S: Scalar> TriangleTerms<S> for LocalTerms<S> {
    #[inline(always)]
    fn height(&self, k: usize) -> S {
        self.h_num(k).clone()
    }
    #[inline(always)]
    fn edge_values(&self, spec: &EnergySpec) -> [S; 3] {
        let normalizer = self.normalizer(spec.normalization);
        std::array::from_fn(|k| self.edge_value(k, spec, normalizer.as_ref()))
    }
}

/// How a visit gets a triangle's terms from the labels. [`Generic`] runs the one generic kernel
/// in `S`; `filter::StaticFilter` runs it in f64 and bounds its error statically, for
/// `Bounded<f64>` evaluations of the mesh's own labels. Either way the formulas are the kernel's.
pub(crate) trait LocalKernel<S, L>: Sync {
    type Terms: TriangleTerms<S>;
    /// How this kernel's terms are added up.
    type Sum: TermSum<S>;
    fn terms(&self, topo: &Topology, labels: &L, t: TriangleId) -> Result<Self::Terms, EnergyError>;
    /// The three heights alone (the neighbours' signs), without the moments' divisions.
    fn heights(&self, topo: &Topology, labels: &L, t: TriangleId) -> Result<[S; 3], EnergyError>;
}

/// A sum of terms in the order they are added, as the deterministic reduction needs it.
pub(crate) trait TermSum<S> {
    fn new() -> Self;
    fn add(&mut self, term: S);
    fn total(&self) -> S;
}

/// Terms added in `S`'s own arithmetic.
pub(crate) struct Running<S>(S);

impl<S: Scalar> TermSum<S> for Running<S> {
    #[inline(always)]
    fn new() -> Self {
        Running(S::zero())
    }
    #[inline(always)]
    fn add(&mut self, term: S) {
        self.0 = std::mem::replace(&mut self.0, S::zero()) + term;
    }
    fn total(&self) -> S {
        self.0.clone()
    }
}

/// The generic kernel, in the scalar of the evaluation.
pub(crate) struct Generic;

impl<S: Scalar, L: VertexLabels<S>> LocalKernel<S, L> for Generic {
    type Terms = LocalTerms<S>;
    type Sum = Running<S>;
    #[inline(always)]
    fn terms(&self, topo: &Topology, labels: &L, t: TriangleId) -> Result<LocalTerms<S>, EnergyError> {
        local_terms(topo, labels, t)
    }
    #[inline(always)]
    fn heights(&self, topo: &Topology, labels: &L, t: TriangleId) -> Result<[S; 3], EnergyError> {
        let (x, w) = triangle_inputs(topo, labels, t);
        let g = crate::geometry::triangle_geometry(&x, &w).map_err(|_| EnergyError::ZeroArea { triangle: t.index() })?;
        Ok(g.edges.map(|e| e.h_num))
    }
}

/// Whether an edge term counts with +1, −1 or 0. `own_h` is this triangle's `H` for the edge,
/// `twin_h` the other triangle's (`None` on the boundary). This function *is* the definition of
/// the families and boundary policies ([SPEC §3](crate::docs::spec)):
///
/// - interior edge, formula family: +1;
/// - interior edge, theory family: `sgn(H_k + H_l)` (both share `L`, so this is `sgn(h_k + h_l)`);
/// - boundary edge: +1 (`signed`), `sgn(H)` (`theory`), `[H > 0]` (`positive-only`), or 0
///   (`interior`).
#[inline(always)]
pub fn edge_factor<S: Scalar>(spec: &EnergySpec, own_h: &S, twin_h: Option<&S>) -> i8 {
    factor_of(spec, twin_h.is_some(), deciding(spec, own_h, twin_h).as_ref())
}

/// The value whose sign decides an edge term's factor under `spec`, or `None` where no sign
/// decides: the term counts +1 whatever the signs, or (a boundary edge under `interior`) not at
/// all (the case analysis of [`edge_factor`]).
#[inline(always)]
fn deciding<S: Scalar>(spec: &EnergySpec, own_h: &S, twin_h: Option<&S>) -> Option<S> {
    match twin_h {
        Some(other) => match spec.family {
            Family::Formula => None,
            Family::Theory => Some(own_h.clone() + other.clone()),
        },
        None => match spec.boundary {
            BoundaryPolicy::Signed | BoundaryPolicy::Interior => None,
            BoundaryPolicy::Theory | BoundaryPolicy::PositiveOnly => Some(own_h.clone()),
        },
    }
}

/// The factor, from the deciding value (`interior`: the edge has a twin).
#[inline(always)]
fn factor_of<S: Scalar>(spec: &EnergySpec, interior: bool, decider: Option<&S>) -> i8 {
    let sign = |o: Ordering| match o {
        Ordering::Less => -1,
        Ordering::Equal => 0,
        Ordering::Greater => 1,
    };
    match decider {
        None if !interior && spec.boundary == BoundaryPolicy::Interior => 0,
        None => 1,
        Some(d) if interior || spec.boundary == BoundaryPolicy::Theory => sign(d.sign()),
        Some(d) => i8::from(d.sign() == Ordering::Greater),
    }
}

/// A term under its factor from [`edge_factor`]: `value`, `−value`, or `None` when it does not
/// count. The one place a sign factor is applied (the energy visit and every gradient kernel's
/// value).
#[inline(always)]
pub fn apply_sign<S: Scalar>(factor: i8, value: S) -> Option<S> {
    match factor {
        1 => Some(value),
        -1 => Some(-value),
        _ => None,
    }
}

/// The `H` of every half-edge, for the families that need the neighbor's sign.
pub struct HeightCache<S> {
    h: Vec<[S; 3]>,
}

impl<S: Scalar> HeightCache<S> {
    /// Every triangle's three heights, computed once (in parallel when asked: the same values).
    pub fn build<L: VertexLabels<S>>(
        topo: &Topology,
        labels: &L,
        parallel: bool,
    ) -> Result<Self, EnergyError> {
        Self::build_with(&Generic, topo, labels, parallel)
    }

    pub(crate) fn build_with<L, K: LocalKernel<S, L>>(
        kernel: &K,
        topo: &Topology,
        labels: &L,
        parallel: bool,
    ) -> Result<Self, EnergyError>
    where
        L: Sync,
    {
        let compute = |range: Range<usize>| -> Result<Vec<[S; 3]>, EnergyError> {
            range.map(|t| kernel.heights(topo, labels, TriangleId::new(t))).collect()
        };
        let parts = map_chunks(topo.n_triangles(), parallel, compute);
        let mut h = Vec::with_capacity(topo.n_triangles());
        for p in parts {
            h.extend(p?);
        }
        Ok(HeightCache { h })
    }
    /// The height of edge `k` of triangle `t`.
    pub fn get(&self, t: TriangleId, k: usize) -> &S {
        &self.h[t.index()][k]
    }

    /// The sign factors of triangle `t`'s three edges under `spec` (see [`edge_factor`]).
    pub fn factors(&self, topo: &Topology, spec: &EnergySpec, t: TriangleId) -> [i8; 3] {
        std::array::from_fn(|k| {
            let twin = topo
                .twin(t, k)
                .map(|side| self.get(side.triangle, side.opposite as usize));
            edge_factor(spec, self.get(t, k), twin)
        })
    }
}

/// What a visit reports for each counted term.
pub struct Term<S> {
    pub triangle: TriangleId,
    /// The local edge (opposite local vertex `edge`).
    pub edge: usize,
    /// Which of the energies being evaluated.
    pub spec: usize,
    pub value: S,
}

/// Visits triangles `range`, calling `sink` with every counted term of every spec.
pub(crate) fn visit<S, L, K, F>(
    kernel: &K,
    topo: &Topology,
    labels: &L,
    specs: &[EnergySpec],
    heights: Option<&HeightCache<S>>,
    range: Range<usize>,
    mut sink: F,
) -> Result<(), EnergyError>
where
    S: Scalar,
    K: LocalKernel<S, L>,
    F: FnMut(Term<S>),
{
    for t in range {
        let tid = TriangleId::new(t);
        let local = kernel.terms(topo, labels, tid)?;
        for (s, spec) in specs.iter().enumerate() {
            let values = local.edge_values(spec);
            // [H]'s signed formula counts every term as it stands: no edge lookup needed.
            if spec.every_term_counts() {
                let [v0, v1, v2] = values;
                for (k, value) in [(0, v0), (1, v1), (2, v2)] {
                    sink(Term { triangle: tid, edge: k, spec: s, value });
                }
                continue;
            }
            for (k, term) in values.into_iter().enumerate() {
                let own_h = local.height(k);
                let twin = topo.twin(tid, k);
                let twin_h = match (twin, spec.needs_neighbors()) {
                    (None, _) => None,
                    (Some(side), true) => match heights {
                        Some(cache) => {
                            Some(cache.get(side.triangle, side.opposite as usize).clone())
                        }
                        // Without a cache, recompute the neighbor (slower, same value).
                        None => Some(kernel.terms(topo, labels, side.triangle)?.height(side.opposite as usize)),
                    },
                    // The formula family ignores the neighbor's value: any stand-in will do.
                    (Some(_), false) => Some(own_h.clone()),
                };
                let decider = deciding(spec, &own_h, twin_h.as_ref());
                let factor = factor_of(spec, twin_h.is_some(), decider.as_ref());
                let signed = match decider {
                    // A sign a bounded type cannot vouch for: count the term as chosen, with a
                    // bound that covers +term, −term and 0.
                    Some(d) if !d.sign_is_certain() => {
                        Some(apply_sign(factor, term.clone()).unwrap_or_else(S::zero).or_any_sign_of(&term))
                    }
                    _ => apply_sign(factor, term),
                };
                if let Some(value) = signed {
                    sink(Term {
                        triangle: tid,
                        edge: k,
                        spec: s,
                        value,
                    });
                }
            }
        }
    }
    Ok(())
}

pub(crate) fn chunk_ranges(n: usize) -> Vec<Range<usize>> {
    (0..n.div_ceil(CHUNK))
        .map(|c| c * CHUNK..((c + 1) * CHUNK).min(n))
        .collect()
}

/// `job` on each chunk of `0..n`, on rayon's pool when `parallel`, the results in chunk order:
/// the one place the deterministic reduction's chunks are handed out.
pub(crate) fn map_chunks<T: Send>(n: usize, parallel: bool, job: impl Fn(Range<usize>) -> T + Sync + Send) -> Vec<T> {
    let chunks = chunk_ranges(n);
    if parallel {
        chunks.into_par_iter().map(job).collect()
    } else {
        chunks.into_iter().map(job).collect()
    }
}

/// Totals of several energies in one pass over the mesh, summed deterministically.
pub fn totals_with<S: Scalar, L: VertexLabels<S>>(
    topo: &Topology,
    labels: &L,
    specs: &[EnergySpec],
    parallel: bool,
) -> Result<Vec<S>, EnergyError> {
    let heights = if specs.iter().any(EnergySpec::needs_neighbors) {
        Some(HeightCache::build(topo, labels, parallel)?)
    } else {
        None
    };
    let chunk_sum = |range: Range<usize>| -> Result<Vec<S>, EnergyError> {
        let mut acc = vec![S::zero(); specs.len()];
        visit(&Generic, topo, labels, specs, heights.as_ref(), range, |term| {
            let slot = &mut acc[term.spec];
            *slot = std::mem::replace(slot, S::zero()) + term.value;
        })?;
        Ok(acc)
    };
    let parts = map_chunks(topo.n_triangles(), parallel, chunk_sum);
    let mut total = vec![S::zero(); specs.len()];
    for part in parts {
        for (t, p) in total.iter_mut().zip(part?) {
            *t = std::mem::replace(t, S::zero()) + p;
        }
    }
    Ok(total)
}

/// One energy of a mesh, in scalar `S`, single-threaded. A total that is not finite in `S`
/// (f64 overflows on coordinates near 1e77 and beyond) is [`EnergyError::Overflow`], never
/// `Ok(NaN)` or `Ok(inf)`.
///
/// ```
/// use hotmesh::energy::{energy, EnergySpec, Star};
/// use hotmesh::scalar::{Exact, Mpfr, Scalar};
/// let mesh = hotmesh::testmeshes::fig51();
/// let spec = EnergySpec::formula(Star::Star1);
/// let exact: Exact = energy(&mesh, &spec)?;
/// let wide: Mpfr<128> = energy(&mesh, &spec)?;
/// assert_eq!(exact.to_fraction_string(), "8187/8"); // [M]'s value (SPEC §4, C5)
/// assert_eq!(wide.to_f64(), 8187.0 / 8.0);
/// # Ok::<(), hotmesh::energy::EnergyError>(())
/// ```
pub fn energy<S: Scalar>(mesh: &LabeledMesh, spec: &EnergySpec) -> Result<S, EnergyError> {
    one_energy(mesh, spec, false)
}

/// [`energy`] on one thread or on rayon's pool (the same bits either way).
fn one_energy<S: Scalar>(mesh: &LabeledMesh, spec: &EnergySpec, parallel: bool) -> Result<S, EnergyError> {
    let total: S = totals_with(&mesh.topology, &mesh.labels, std::slice::from_ref(spec), parallel)?.remove(0);
    if !total.is_finite_scalar() {
        // The name of a precision is not 'static in general; the common ones are.
        let precision = match S::precision_name().as_str() {
            "f64" => "f64",
            "exact" => "exact",
            _ => "this precision",
        };
        return Err(EnergyError::Overflow { precision });
    }
    Ok(total)
}

/// The energy of one triangle on its own, in scalar `S`: its vertices in the order given, every
/// edge a boundary edge (so `spec`'s boundary policy decides each term). Labels that are not
/// finite are [`EnergyError::NotFinite`]. For \[H\]'s signed formula every term counts whatever
/// the neighbours, so a mesh's energy is the sum of its triangles' energies.
///
/// ```
/// use hotmesh::energy::{triangle_energy, EnergySpec, Star};
/// use hotmesh::scalar::Exact;
/// let e: Exact = triangle_energy([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [0.0; 3], &EnergySpec::formula(Star::Star1))?;
/// println!("★1-HOT of the unit right triangle: {e}");
/// # Ok::<(), hotmesh::energy::EnergyError>(())
/// ```
pub fn triangle_energy<S: Scalar>(points: [[f64; 2]; 3], weights: [f64; 3], spec: &EnergySpec) -> Result<S, EnergyError> {
    if let Some(vertex) = (0..3).find(|&i| !(points[i][0].is_finite() && points[i][1].is_finite() && weights[i].is_finite())) {
        return Err(EnergyError::NotFinite { vertex });
    }
    // Three distinct indices and finite labels: nothing `from_arrays` checks can fail.
    let mesh = LabeledMesh::from_arrays(&points, Some(&weights), &[[0, 1, 2]]).expect("one triangle with finite labels");
    energy(&mesh, spec)
}

/// The same value as [`energy`], bit for bit (and the same error on overflow), computed on
/// rayon's thread pool.
pub fn energy_par<S: Scalar>(mesh: &LabeledMesh, spec: &EnergySpec) -> Result<S, EnergyError> {
    one_energy(mesh, spec, true)
}

/// Several energies in one pass (the geometry of each triangle is computed once).
pub fn energies<S: Scalar>(
    mesh: &LabeledMesh,
    specs: &[EnergySpec],
    parallel: bool,
) -> Result<Vec<S>, EnergyError> {
    totals_with(&mesh.topology, &mesh.labels, specs, parallel)
}
