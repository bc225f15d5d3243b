//! An adversarial search for \[M\] §7's conjecture (claim C13, refuted for ★1 and proved for
//! ★2 under the `signed` policy in [proofs/C13.md](crate::docs::proofs::c13); the search is the computational evidence): does the formula-based
//! HOT-bar energy (★1, ★2) keep a barrier when the weights are unequal?
//!
//! A barrier means `E(M(x)) → +∞` as the free vertex `x` approaches any point of its kernel's
//! boundary, for every *regular* weighted mesh `M`. Two searches:
//!
//! - [`search`] draws regular weightings of a vertex patch, a target on the kernel boundary (a
//!   kernel vertex or a random edge point) and an approach direction up to 75° off the inward
//!   normal;
//! - [`search_p_roots`] attacks the case where a counterexample would have to be ([proofs/C13.md](crate::docs::proofs::c13)
//!   proves ★2-bar ≥ L²/(36a) there too, with rate 1). Along an approach to a
//!   point `c` of a link edge, HOT-bar's leading term is `∝ p_ij(c)^k / δ³`, so a counterexample
//!   for ★2 can only sit where `p_ij(c) = 0`. The search picks a rational point `c` on a link
//!   edge and *solves* for the free vertex's weight that makes `p_ij(c) = 0` exactly
//!   (`q(τ) = L²τ² + (w_j − w_i − L²)τ + (w_i − w_k)` is linear in `w_k`), keeps the weighting
//!   if the mesh is regular, and approaches `c` from several directions.
//!
//! Every approach is evaluated at geometrically shrinking distances in MPFR-256 (f64 would
//! cancel) with the target and the solved weight carried exactly into MPFR, and classified by
//! least-squares log-log slopes over the tail ([`classify_approach`]). A configuration where `E`
//! stays bounded or tends to −∞ is a counterexample.
//!
//! Weights are drawn non-negative without loss of generality: the energies depend on weight
//! differences only (`d_ij = (L² + w_i − w_j) / 2L`), and the solved weight may be negative.
//!
//! ```
//! use hotmesh::energy::Star;
//! use hotmesh::mesh::VertexId;
//! use hotmesh::study::barrier_search::{hexagon_fan, search};
//! // A few random weightings of the hexagon fan, probed toward its kernel's boundary (C13 runs
//! // thousands).
//! let fan = hexagon_fan();
//! let report = search(&fan, VertexId::new(0), Star::Star2, 2, 2, 0.05, 1);
//! assert_eq!(report.drawn, 2);
//! println!("{} approaches, {} counterexamples", report.approaches, report.counterexamples());
//! ```

use crate::energy::{Bounded, EnergySpec, MovedVertex, Normalization, Star};
use crate::mesh::kernel_polygon;
use crate::landscape::barrier::locally_regular_with;
use crate::landscape::polynomial::EdgeQuadratic;
use crate::landscape::{approach_sweep, classify_approach, ApproachSpec, ApproachSweep, LandscapeError, Limit, SweepOptions};
use crate::mesh::{LabeledMesh, VertexId};
use crate::scalar::{Exact, Mpfr256, Scalar};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;

/// How an approach to the kernel boundary behaves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Verdict {
    /// `E → +∞`: the barrier holds along this approach.
    Barrier,
    /// `E → -∞`: no barrier (the optimizer is pulled toward inversion).
    NegativeBlowup,
    /// `E` converges: no barrier.
    Bounded,
    /// Neither test was conclusive (counted, never taken as a counterexample).
    Unclear,
}

impl Verdict {
    fn of(limit: &Limit) -> Self {
        match limit {
            Limit::PlusInfinity { .. } => Verdict::Barrier,
            Limit::MinusInfinity { .. } => Verdict::NegativeBlowup,
            Limit::Finite { .. } => Verdict::Bounded,
            Limit::Unclear => Verdict::Unclear,
        }
    }
}

/// One probed approach.
#[derive(Clone, Debug, Serialize)]
pub struct Probe {
    /// The weights of the patch; the free vertex's is `free_weight` (exact, as a fraction).
    pub weights: Vec<f64>,
    /// The free vertex's weight, exactly (`p/q`).
    pub free_weight: String,
    /// The kernel-boundary point approached.
    pub target: [f64; 2],
    /// The unit direction the vertex comes from (pointing into the kernel).
    pub direction: [f64; 2],
    /// `(distance, energy)` along the approach.
    pub samples: Vec<(f64, f64)>,
    /// Least-squares slope of `log|E|` against `log distance` over the tail.
    pub slope: f64,
    /// How the energy behaves along the approach.
    pub verdict: Verdict,
}

/// What was searched and what was found, per energy.
#[derive(Clone, Debug, Serialize)]
pub struct SearchReport {
    /// The energy searched.
    pub spec: EnergySpec,
    /// `"random kernel-boundary targets"` or `"roots of p_ij (solved free weight)"`.
    pub strategy: String,
    /// The seed of the weightings.
    pub seed: u64,
    /// Weightings drawn, and how many of them were regular (the others are skipped).
    pub drawn: usize,
    /// Of those, the regular ones (the others are skipped).
    pub regular: usize,
    /// Approaches probed.
    pub approaches: usize,
    /// Of those, energies that blew up to +∞ (a barrier).
    pub barrier: usize,
    /// Energies that blew up to −∞ (a counterexample).
    pub negative_blowup: usize,
    /// Energies that stayed bounded (a counterexample).
    pub bounded: usize,
    /// Approaches whose tail fit no verdict.
    pub unclear: usize,
    /// The range of blow-up rates `−slope` seen on barrier approaches.
    pub barrier_rates: Option<(f64, f64)>,
    /// The counterexample with the most negative final energy (else the bounded one), if any.
    pub worst: Option<Probe>,
}

impl SearchReport {
    fn new(spec: EnergySpec, strategy: &str, seed: u64) -> Self {
        SearchReport {
            spec,
            strategy: strategy.into(),
            seed,
            drawn: 0,
            regular: 0,
            approaches: 0,
            barrier: 0,
            negative_blowup: 0,
            bounded: 0,
            unclear: 0,
            barrier_rates: None,
            worst: None,
        }
    }

    /// The approaches that contradict the conjecture: a negative blow-up or a bounded energy.
    pub fn counterexamples(&self) -> usize {
        self.negative_blowup + self.bounded
    }

    fn record(&mut self, probe: Probe) {
        self.approaches += 1;
        match probe.verdict {
            Verdict::Barrier => {
                self.barrier += 1;
                let r = -probe.slope;
                self.barrier_rates = Some(self.barrier_rates.map_or((r, r), |(lo, hi)| (lo.min(r), hi.max(r))));
                return;
            }
            Verdict::NegativeBlowup => self.negative_blowup += 1,
            Verdict::Bounded => self.bounded += 1,
            Verdict::Unclear => {
                self.unclear += 1;
                return;
            }
        }
        let last = |p: &Probe| p.samples.last().map_or(f64::INFINITY, |s| s.1);
        if self.worst.as_ref().is_none_or(|w| last(&probe) < last(w)) {
            self.worst = Some(probe);
        }
    }
}

/// Whether every interior edge is locally regular (`h_k + h_l ≥ 0`, exactly; [proofs/C5.md](crate::docs::proofs::c5)) —
/// with a convex boundary this makes the mesh regular for its weights.
pub fn locally_regular(mesh: &LabeledMesh) -> bool {
    locally_regular_with(&mesh.topology, &mesh.labels)
}

/// The distances of an approach, in units of the patch size: `10⁻², 10⁻³, …, 10⁻¹¹`.
pub const DEPTHS: ApproachDepths = ApproachDepths { start: 1e-2, ratio: 0.1, steps: 10 };

/// A geometric schedule of approach distances: `start · ratio^n`, `n = 0..steps`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproachDepths {
    /// The first distance.
    pub start: f64,
    /// The factor from one distance to the next.
    pub ratio: f64,
    /// How many distances.
    pub steps: usize,
}

/// Evaluates `spec` with `vertex` (weight `weight`) at `target + δ·direction` for each of
/// [`DEPTHS`] (times `scale`), in MPFR-256, through the landscape's one approach loop
/// ([`approach_sweep`]); `None` where an evaluation fails (a triangle of zero area).
pub fn approach(
    mesh: &LabeledMesh,
    vertex: VertexId,
    spec: &EnergySpec,
    target: &[Mpfr256; 2],
    weight: &Mpfr256,
    direction: [f64; 2],
    scale: f64,
) -> Result<ApproachSweep, LandscapeError> {
    // In Bounded<MPFR-256>: target and weight are taken as exact, every value carries its bound.
    let sequence = ApproachSpec {
        target: target.clone().map(Bounded::exact),
        direction: direction.map(Bounded::from_f64),
        start: DEPTHS.start * scale,
        ratio: DEPTHS.ratio,
        steps: DEPTHS.steps,
        weight: Some(Bounded::exact(weight.clone())),
    };
    let opts = SweepOptions { parallel: false, ..SweepOptions::default() };
    approach_sweep::<Bounded<Mpfr256>>(mesh, vertex, &sequence, std::slice::from_ref(spec), &opts)
}

/// Probes one approach and classifies it.
#[allow(clippy::too_many_arguments)]
fn probe(
    mesh: &LabeledMesh,
    vertex: VertexId,
    spec: &EnergySpec,
    target: [Exact; 2],
    weight: &Exact,
    direction: [f64; 2],
    scale: f64,
) -> Probe {
    let to_mpfr = |q: &Exact| crate::scalar::Mpfr(rug::Float::with_val(256, q.as_rational()));
    let sweep = approach(mesh, vertex, spec, &target.clone().map(|c| to_mpfr(&c)), &to_mpfr(weight), direction, scale);
    // The vertex exists (the search picked it from the mesh), so the sweep cannot fail; an
    // empty one classifies as unclear rather than as a verdict.
    let (deltas, values, verdict) = match sweep {
        Ok(mut s) => (s.deltas, s.values.remove(0), s.verdicts.remove(0)),
        Err(_) => (Vec::new(), Vec::new(), classify_approach(&[], &[], None)),
    };
    let mut weights = mesh.labels.weights.clone();
    weights[vertex.index()] = weight.to_f64();
    Probe {
        weights,
        free_weight: weight.to_fraction_string(),
        target: target.map(|c| c.to_f64()),
        direction,
        samples: deltas.iter().zip(&values).filter_map(|(&d, v)| v.map(|v| (d, v))).collect(),
        slope: verdict.value_slope,
        verdict: Verdict::of(&verdict.limit),
    }
}

/// A unit direction `angle` radians off the inward normal of the counter-clockwise edge `a → b`.
fn inward(a: [f64; 2], b: [f64; 2], angle: f64) -> [f64; 2] {
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    let normal = [-(b[1] - a[1]) / len, (b[0] - a[0]) / len];
    let (s, c) = angle.sin_cos();
    [c * normal[0] - s * normal[1], s * normal[0] + c * normal[1]]
}

/// The kernel of `vertex` (counter-clockwise) and its diameter, when it is a polygon.
fn kernel_ring(mesh: &LabeledMesh, vertex: VertexId) -> Option<(Vec<[f64; 2]>, f64)> {
    let ring = kernel_polygon::<f64>(mesh, vertex)?.vertices;
    if ring.len() < 3 {
        return None;
    }
    let scale = ring
        .iter()
        .flat_map(|p| ring.iter().map(move |q| (p[0] - q[0]).hypot(p[1] - q[1])))
        .fold(0.0, f64::max);
    Some((ring, scale))
}

/// Searches `draws` random weightings of `mesh` (weights uniform in `[0, max_weight)`, the free
/// vertex's included), skipping non-regular ones, and for each probes `targets` approaches: a
/// kernel vertex (a quarter of the time) or a random point of a kernel edge, from a random
/// direction up to 75° off the inward normal.
pub fn search(mesh: &LabeledMesh, vertex: VertexId, star: Star, draws: usize, targets: usize, max_weight: f64, seed: u64) -> SearchReport {
    let spec = EnergySpec::formula(star).normalized(Normalization::Area2);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut report = SearchReport::new(spec, "random kernel-boundary targets", seed);
    let Some((ring, scale)) = kernel_ring(mesh, vertex) else { return report };
    for _ in 0..draws {
        report.drawn += 1;
        let mut m = mesh.clone();
        for w in m.labels.weights.iter_mut() {
            *w = rng.random_range(0.0..max_weight);
        }
        if !locally_regular(&m) {
            continue;
        }
        report.regular += 1;
        for _ in 0..targets {
            let side = rng.random_range(0..ring.len());
            let (a, b) = (ring[side], ring[(side + 1) % ring.len()]);
            let t = if rng.random_range(0..4) == 0 { 0.0 } else { rng.random_range(0.02..0.98) };
            let target = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])].map(Exact::from_f64);
            let direction = inward(a, b, rng.random_range(-1.3..1.3));
            report.record(probe(&m, vertex, &spec, target, &Exact::from_f64(m.weight(vertex)), direction, scale));
        }
    }
    report
}

/// The roots of `p` (the ★2 case where the leading term vanishes; [proofs/C13.md](crate::docs::proofs::c13) proves the
/// barrier there, rate 1): for `draws` random link weightings (uniform in `[0, max_weight)`), a
/// random link edge `(i, j)` and a rational `τ = k/64` in `(0, 1)`, solves exactly for the free
/// vertex's weight that makes `p_ij` vanish at `c = x_i + τ (x_j − x_i)`, keeps the weighting if
/// the mesh (free vertex where it is) is regular, and approaches `c` from five directions
/// (0°, ±35°, ±70° off the inward normal). The patch must be convex, so that its kernel is the
/// link polygon and `c` lies on the kernel boundary.
pub fn search_p_roots(mesh: &LabeledMesh, vertex: VertexId, star: Star, draws: usize, max_weight: f64, seed: u64) -> SearchReport {
    let spec = EnergySpec::formula(star).normalized(Normalization::Area2);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut report = SearchReport::new(spec, "roots of p_ij (solved free weight)", seed);
    let Some((_, scale)) = kernel_ring(mesh, vertex) else { return report };
    let links = mesh.patch(vertex).link_edges;
    let exact_point = |v: VertexId| mesh.point(v).map(Exact::from_f64);
    for _ in 0..draws {
        report.drawn += 1;
        let mut m = mesh.clone();
        for w in m.labels.weights.iter_mut() {
            *w = rng.random_range(0.0..max_weight);
        }
        let (i, j) = links[rng.random_range(0..links.len())];
        let tau = Exact::ratio(rng.random_range(1..64), 64);
        let (a, b) = (exact_point(i), exact_point(j));
        let (wi, wj) = (Exact::from_f64(m.weight(i)), Exact::from_f64(m.weight(j)));
        let wk = EdgeQuadratic::centre_weight_vanishing_at(&a, &b, &wi, &wj, &tau);
        let start = MovedVertex { base: &m.labels, vertex, point: exact_point(vertex), weight: wk.clone() };
        if !locally_regular_with(&m.topology, &start) {
            continue;
        }
        report.regular += 1;
        let target = EdgeQuadratic::new(&a, &b, &wi, &wj, &wk).point_at(&tau);
        for angle in [0.0, 0.6, -0.6, 1.2, -1.2] {
            let direction = inward(m.point(i), m.point(j), angle);
            report.record(probe(&m, vertex, &spec, target.clone(), &wk, direction, scale));
        }
    }
    report
}

/// A regular hexagon (circumradius 1) fanned around a free centre vertex 0.
pub fn hexagon_fan() -> LabeledMesh {
    let mut points = vec![[0.0, 0.0]];
    for k in 0..6 {
        let a = std::f64::consts::PI / 3.0 * k as f64;
        points.push([a.cos(), a.sin()]);
    }
    let tris: Vec<[usize; 3]> = (0..6).map(|k| [0, 1 + k, 1 + (k + 1) % 6]).collect();
    LabeledMesh::from_arrays(&points, None, &tris).expect("valid hexagon")
}

/// A seeded convex fan: 5 to 8 vertices at random angles on the unit circle (every gap below
/// 120°) around a free vertex 0 placed at random near the centre.
pub fn convex_fan(seed: u64) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let k = rng.random_range(5..9usize);
    let gap = std::f64::consts::TAU / k as f64;
    let mut points = vec![[rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)]];
    for i in 0..k {
        let a = (i as f64 + rng.random_range(-0.3..0.3)) * gap;
        points.push([a.cos(), a.sin()]);
    }
    let tris: Vec<[usize; 3]> = (0..k).map(|i| [0, 1 + i, 1 + (i + 1) % k]).collect();
    LabeledMesh::from_arrays(&points, None, &tris).expect("valid fan")
}
