//! An adversarial search for [M] §7's open conjecture (claim C13): does the formula-based
//! HOT-bar energy (★1, ★2) keep a barrier when the weights are unequal?
//!
//! A barrier means `E(M(x)) → +∞` as the free vertex `x` approaches any point of its kernel's
//! boundary, for every *regular* weighted mesh `M`. The search draws regular weightings of a
//! vertex patch, a target point on the kernel boundary and an approach direction, evaluates the
//! energy at geometrically shrinking distances in MPFR-256 (f64 would cancel), and classifies
//! the approach by the sign of the last value and the log-log slope of `|E|` against the
//! distance. A configuration where `E` stays bounded or tends to −∞ is a counterexample.

use crate::energy::{totals_with, EnergySpec, HeightCache, MovedVertex, Normalization, Star};
use crate::geometry::kernel_polygon;
use crate::mesh::{LabeledMesh, VertexId};
use crate::scalar::{Exact, Mpfr256, Scalar};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::cmp::Ordering;

/// How an approach to the kernel boundary behaves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Verdict {
    /// `E → +∞`: the barrier holds along this approach.
    Barrier,
    /// `E → -∞`: no barrier (the optimizer is pulled toward inversion).
    NegativeBlowup,
    /// `E` stays bounded: no barrier.
    Bounded,
}

/// One probed approach.
#[derive(Clone, Debug, Serialize)]
pub struct Probe {
    pub weights: Vec<f64>,
    /// The kernel-boundary point approached.
    pub target: [f64; 2],
    /// The unit direction the vertex comes from (pointing into the kernel).
    pub direction: [f64; 2],
    /// `(distance, energy)` along the approach.
    pub samples: Vec<(f64, f64)>,
    /// Slope of `log|E|` against `log distance` over the last two samples.
    pub slope: f64,
    pub verdict: Verdict,
}

/// What was searched and what was found, per energy.
#[derive(Clone, Debug, Serialize)]
pub struct SearchReport {
    pub spec: EnergySpec,
    pub seed: u64,
    /// Weightings drawn, and how many of them were regular (the others are skipped).
    pub drawn: usize,
    pub regular: usize,
    pub approaches: usize,
    pub barrier: usize,
    pub negative_blowup: usize,
    pub bounded: usize,
    /// The counterexample with the most negative final energy, if any.
    pub worst: Option<Probe>,
}

/// Whether every interior edge is locally regular (`h_k + h_l ≥ 0`, exactly; proofs/C5.md) —
/// with a convex boundary this makes the mesh regular for its weights.
pub fn locally_regular(mesh: &LabeledMesh) -> bool {
    let Ok(h) = HeightCache::<Exact>::build(&mesh.topology, &mesh.labels, false) else { return false };
    mesh.topology.edge_ids().all(|e| match mesh.topology.edge_sides(e) {
        [Some(a), Some(b)] => {
            let s = h.get(a.triangle, a.opposite as usize).clone() + h.get(b.triangle, b.opposite as usize).clone();
            s.sign() != Ordering::Less
        }
        _ => true,
    })
}

/// The distances of an approach: 10⁻², 10⁻³, …, 10⁻⁷ of the patch size.
pub const DEPTHS: [f64; 6] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7];

/// Evaluates `spec` with `vertex` at `target + δ·direction` for each depth, in MPFR-256.
pub fn approach(mesh: &LabeledMesh, vertex: VertexId, spec: &EnergySpec, target: [f64; 2], direction: [f64; 2], scale: f64) -> Option<Vec<(f64, f64)>> {
    DEPTHS
        .iter()
        .map(|&d| {
            let delta = Mpfr256::from_f64(d * scale);
            let point = [0, 1].map(|c| Mpfr256::from_f64(target[c]) + delta.clone() * Mpfr256::from_f64(direction[c]));
            let labels = MovedVertex { base: &mesh.labels, vertex, point, weight: Mpfr256::from_f64(mesh.weight(vertex)) };
            let e = totals_with::<Mpfr256, _>(&mesh.topology, &labels, std::slice::from_ref(spec), false).ok()?;
            Some((d * scale, e[0].to_f64()))
        })
        .collect()
}

/// Classifies an approach from its last two samples.
pub fn classify(samples: &[(f64, f64)]) -> (f64, Verdict) {
    let n = samples.len();
    let ((d1, e1), (d2, e2)) = (samples[n - 2], samples[n - 1]);
    let slope = (e2.abs().max(1e-300).ln() - e1.abs().max(1e-300).ln()) / (d2.ln() - d1.ln());
    let verdict = if slope > -0.25 {
        Verdict::Bounded
    } else if e2 > 0.0 {
        Verdict::Barrier
    } else {
        Verdict::NegativeBlowup
    };
    (slope, verdict)
}

/// Searches `draws` random weightings of `mesh` (weights uniform in `[0, max_weight)`, the free
/// vertex's included), skipping non-regular ones, and for each probes `targets` approaches: a
/// random point on the kernel boundary, from a random direction within 60° of the inward normal.
pub fn search(mesh: &LabeledMesh, vertex: VertexId, star: Star, draws: usize, targets: usize, max_weight: f64, seed: u64) -> SearchReport {
    let spec = EnergySpec::formula(star).normalized(Normalization::Area2);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut report = SearchReport { spec, seed, drawn: 0, regular: 0, approaches: 0, barrier: 0, negative_blowup: 0, bounded: 0, worst: None };
    let Some(kernel) = kernel_polygon::<f64>(mesh, vertex) else { return report };
    let ring = &kernel.vertices;
    if ring.len() < 3 {
        return report;
    }
    let scale = ring.iter().map(|p| ((p[0] - ring[0][0]).powi(2) + (p[1] - ring[0][1]).powi(2)).sqrt()).fold(0.0, f64::max);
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
            let t = rng.random_range(0.02..0.98);
            let target = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            // The kernel is counter-clockwise, so the inward normal is the edge turned left.
            let normal = [-(b[1] - a[1]) / len, (b[0] - a[0]) / len];
            let angle: f64 = rng.random_range(-1.0..1.0);
            let (s, c) = angle.sin_cos();
            let direction = [c * normal[0] - s * normal[1], s * normal[0] + c * normal[1]];
            let Some(samples) = approach(&m, vertex, &spec, target, direction, scale) else { continue };
            report.approaches += 1;
            let (slope, verdict) = classify(&samples);
            match verdict {
                Verdict::Barrier => report.barrier += 1,
                Verdict::NegativeBlowup => report.negative_blowup += 1,
                Verdict::Bounded => report.bounded += 1,
            }
            if verdict != Verdict::Barrier {
                let last = samples[samples.len() - 1].1;
                let worse = report.worst.as_ref().is_none_or(|w| last < w.samples[w.samples.len() - 1].1);
                if worse {
                    report.worst = Some(Probe { weights: m.labels.weights.clone(), target, direction, samples, slope, verdict });
                }
            }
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
