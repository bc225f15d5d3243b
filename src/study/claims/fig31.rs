//! Figure 3.1 of \[M\] (a picture, judged here on its curve): the edge term `f_{1,2}(σ)` of the
//! formula family tends to −∞ as the free vertex moves onto σ, the theory term `t_{1,2}(σ)` to +∞.
//!
//! ```
//! use hotmesh::study::claims::{fig31, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = fig31::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "Fig 3.1");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict, F1, T1};
use crate::energy::{breakdown_with, Bounded, EnergySpec, MovedVertex, Vouching};
use crate::scalar::Scalar;
use crate::landscape::{Connectivity, GridSpec, GridSweep, Provenance};
use crate::mesh::{LabeledMesh, VertexId};
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "(Picture.) The formula-based f_{1,2}(σ) → −∞ as the free vertex moves toward σ, while the \
                             theory-based t_{1,2}(σ) → +∞.";

/// The free vertex (apex above σ).
pub const FREE: VertexId = VertexId(2);
/// σ = (-1,0)–(1,0).
pub const EDGE: [usize; 2] = [0, 1];
/// Samples of the curve along x = 0, from y = 2 down to [`Y_MIN`].
pub const SAMPLES: usize = 400;
/// The lowest height sampled.
pub const Y_MIN: f64 = 0.005;

/// The divergence judged over the last decade of heights, `y ≤ 10 Y_MIN`: it must hold at at
/// least this many samples (one sample says nothing about a limit) ...
pub const MIN_TAIL_SAMPLES: usize = 5;
/// ... and `|E|` must grow at least like `y^-MIN_RATE` across it.
pub const MIN_RATE: f64 = 0.5;

/// σ with the free apex (0, 1) above and the fixed apex (0, -√3) below, weights 0.
pub fn mesh() -> LabeledMesh {
    let s3 = 3f64.sqrt();
    LabeledMesh::from_arrays(&[[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, -s3]], None, &[[0, 1, 2], [1, 0, 3]]).expect("valid")
}

/// The curve `y ↦ (f_{1,2}(σ), t_{1,2}(σ))` with the free vertex at (0, y).
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// Heights, descending.
    pub y: Vec<f64>,
    /// `f_{1,2}(σ)` at each height (`None` where undefined).
    pub f: Vec<Option<f64>>,
    /// `t_{1,2}(σ)` at each height (`None` where undefined).
    pub t: Vec<Option<f64>>,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "Fig 3.1", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(_: &Options) -> Evidence {
    curve(SAMPLES)
}

/// The curve sampled at `samples` heights.
pub fn curve(samples: usize) -> Evidence {
    let line = edge_grid(&mesh(), FREE, EDGE, &GridSpec { x: [0.0, 0.0], y: [2.0, Y_MIN], nx: 1, ny: samples }, &[F1, T1], "");
    let mut values = line.values.into_iter();
    Evidence { y: line.ys, f: values.next().expect("f"), t: values.next().expect("t") }
}

/// A grid sweep of one edge's per-edge contribution: each spec's term on edge `edge` as vertex
/// `v` moves over `grid` (connectivity kept).
pub(crate) fn edge_grid(mesh: &LabeledMesh, v: VertexId, edge: [usize; 2], grid: &GridSpec, specs: &[EnergySpec], input: &str) -> GridSweep {
    use rayon::prelude::*;
    let xs = crate::landscape::linspace(grid.x[0], grid.x[1], grid.nx);
    let ys = crate::landscape::linspace(grid.y[0], grid.y[1], grid.ny);
    let e = mesh
        .topology
        .edge_ids()
        .find(|&e| {
            let [a, b] = mesh.topology.edge(e);
            (a.index(), b.index()) == (edge[0].min(edge[1]), edge[0].max(edge[1]))
        })
        .expect("edge exists");
    let pts: Vec<[f64; 2]> = ys.iter().flat_map(|&y| xs.iter().map(move |&x| [x, y])).collect();
    // In Bounded<f64>: every value carries its bound, as the other sweeps' do.
    let rows: Vec<Vec<Option<(f64, f64)>>> = pts
        .par_iter()
        .map(|p| {
            let labels = MovedVertex { base: &mesh.labels, vertex: v, point: p.map(Bounded::from_f64), weight: Bounded::from_f64(mesh.weight(v)) };
            specs
                .iter()
                .map(|s| breakdown_with::<Bounded<f64>, _>(&mesh.topology, &labels, s).ok().map(|b| b.per_edge[e.index()].vouched_f64()))
                .collect()
        })
        .collect();
    let values = (0..specs.len()).map(|s| rows.iter().map(|r| r[s].map(|x| x.0)).collect()).collect();
    let bounds = (0..specs.len()).map(|s| rows.iter().map(|r| r[s].map(|x| x.1)).collect()).collect();
    let mut provenance = Provenance::new::<Bounded<f64>>(input, v, specs, Connectivity::Keep);
    provenance.notes.push(format!("per-edge contribution of edge {}–{}", edge[0], edge[1]));
    GridSweep { provenance, grid: grid.clone(), xs, ys, values, bounds }
}

/// The last decade of the curve: `(y, value)` for `y ≤ 10 y_min`, in the order sampled (toward σ).
fn tail(y: &[f64], values: &[Option<f64>]) -> Vec<(f64, Option<f64>)> {
    let y_min = y.iter().copied().fold(f64::INFINITY, f64::min);
    y.iter().zip(values).filter(|(y, _)| **y <= 10.0 * y_min).map(|(&y, &v)| (y, v)).collect()
}

/// `ln(|E_last| / |E_first|) / ln(y_first / y_last)` over the tail.
fn growth_rate(t: &[(f64, f64)]) -> f64 {
    let (first, last) = (t[0], t[t.len() - 1]);
    (last.1.abs() / first.1.abs()).ln() / (first.0 / last.0).ln()
}

/// One term's divergence: defined and of sign `sign` at every tail sample, strictly monotone
/// toward ±∞, growing at least like `y^-MIN_RATE`.
fn diverges(v: &mut Verdict, name: &str, y: &[f64], values: &[Option<f64>], sign: f64) {
    let t = tail(y, values);
    let defined: Vec<(f64, f64)> = t.iter().filter_map(|&(y, e)| e.map(|e| (y, e))).collect();
    v.require(defined.len() == t.len(), || format!("{name}: undefined at {} of {} tail samples", t.len() - defined.len(), t.len()));
    v.require(defined.len() >= MIN_TAIL_SAMPLES, || format!("{name}: {} samples with y ≤ 10·y_min, need {MIN_TAIL_SAMPLES}", defined.len()));
    if defined.len() < 2 {
        return;
    }
    v.require(defined.iter().all(|s| s.1 * sign > 0.0), || format!("{name}: changes sign in the tail {defined:?}"));
    v.require(defined.windows(2).all(|w| (w[1].1 - w[0].1) * sign > 0.0), || format!("{name}: not monotone toward σ: {defined:?}"));
    let rate = growth_rate(&defined);
    v.require(rate > MIN_RATE, || format!("{name}: |E| grows like y^-{rate:.3} over the last decade, need rate > {MIN_RATE}"));
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    diverges(&mut v, "f_{1,2}(σ)", &e.y, &e.f, -1.0);
    diverges(&mut v, "t_{1,2}(σ)", &e.y, &e.t, 1.0);
    // The picture's scale: t is already large at the last sample.
    let last_t = e.t.iter().rev().flatten().next().copied().unwrap_or(f64::NAN);
    v.require(last_t > 1e3, || format!("t_{{1,2}}(σ) = {last_t:e} at the last sample, expected > 1e3"));
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    let last = |vals: &[Option<f64>]| vals.iter().rev().flatten().next().copied().unwrap_or(f64::NAN);
    let rate = |vals: &[Option<f64>]| {
        let d: Vec<(f64, f64)> = tail(&e.y, vals).into_iter().filter_map(|(y, v)| v.map(|v| (y, v))).collect();
        if d.len() < 2 { f64::NAN } else { growth_rate(&d) }
    };
    let y_min = e.y.iter().copied().fold(f64::INFINITY, f64::min);
    format!(
        "Vertex at (0, y), y from 2 down to {y_min} ({} samples). At (0, {y_min}): f(σ) = {:.4e}, t(σ) = {:.4e}. Over the \
         last decade (y ≤ {}, {} samples) |f(σ)| grows like y^-{:.3} and t(σ) like y^-{:.3}, each monotonically.",
        e.y.len(),
        last(&e.f),
        last(&e.t),
        10.0 * y_min,
        tail(&e.y, &e.f).len(),
        rate(&e.f),
        rate(&e.t)
    )
}
