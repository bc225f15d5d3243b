//! \[N\]'s connectivity moves, interleaved with the continuous steps.
//!
//! Candidates, each a free interior vertex:
//!
//! - **Collapse**: an edge shorter than `collapse_ratio` times the local spacing (the mean
//!   length of the edges at its two endpoints) is one the optimization is collapsing. Default
//!   `collapse_ratio = 0.3`. The candidate is the edge's free endpoint (the later one when
//!   both are free).
//! - **Near-hidden**: a vertex whose dual cell (`⋆0`, the signed power-cell area) is below
//!   `hidden_ratio` times the mean `⋆0` of the interior vertices (default `0.1`), or negative:
//!   its power cell is nearly empty.
//!
//! A candidate is **removed** (flipped down to degree 3, merged away) and, by default,
//! **re-inserted** where the energy is worst: at the centroid of the triangle with the largest
//! energy contribution, among the `targets` largest that do not touch it. Its weight there is
//! the mean weight of that triangle. So the vertex count is kept: every removal is paired
//! with an insertion. With `allow_count_change`, a removal alone is tried first and kept
//! when it lowers the energy.
//!
//! A move is **accepted only if `E_RT` drops**: the energy of the constrained regular
//! triangulation after the move is strictly below the energy before it. Every attempt is
//! recorded ([`MoveAttempt`]) so that tests can check this.

use super::retri::Retriangulator;
use super::tri::FlipMesh;
use super::OptimizeError;
use crate::energy::{breakdown, energy, EnergySpec};
use crate::mesh::{LabeledMesh, Labels};
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MoveOptions {
    pub collapse_ratio: f64,
    pub hidden_ratio: f64,
    /// Most candidates tried per iteration (the most severe first).
    pub max_per_iter: usize,
    /// Insertion sites tried per candidate.
    pub targets: usize,
    pub allow_count_change: bool,
}

impl Default for MoveOptions {
    fn default() -> Self {
        MoveOptions { collapse_ratio: 0.3, hidden_ratio: 0.1, max_per_iter: 8, targets: 3, allow_count_change: false }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Why {
    Collapse,
    NearHidden,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MoveAttempt {
    pub vertex: usize,
    pub why: Why,
    /// Whether the vertex was re-inserted (false: removed only, `allow_count_change`).
    pub reinserted: bool,
    pub energy_before: f64,
    /// `NaN` when the move had no valid configuration.
    pub energy_after: f64,
    pub accepted: bool,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct MoveReport {
    pub collapses: usize,
    pub removals: usize,
    pub insertions: usize,
    pub energy_before: f64,
    pub energy_after: f64,
    pub attempts: Vec<MoveAttempt>,
}

impl MoveReport {
    /// Accepted collapses and removals.
    pub fn accepted(&self) -> usize {
        self.collapses + self.removals
    }
}

fn candidates(mesh: &LabeledMesh, fixed: &[bool], o: &MoveOptions) -> Vec<(f64, usize, Why)> {
    let n = mesh.n_vertices();
    let topo = &mesh.topology;
    let len = |e: &[crate::mesh::VertexId; 2]| {
        let (p, q) = (mesh.point(e[0]), mesh.point(e[1]));
        (p[0] - q[0]).hypot(p[1] - q[1])
    };
    let (mut sum, mut cnt) = (vec![0.0; n], vec![0usize; n]);
    for e in topo.edges() {
        let l = len(e);
        for v in e {
            sum[v.index()] += l;
            cnt[v.index()] += 1;
        }
    }
    let mean = |v: usize| if cnt[v] > 0 { sum[v] / cnt[v] as f64 } else { f64::INFINITY };
    let mut out = Vec::new();
    for e in topo.edges() {
        let (a, b) = (e[0].index(), e[1].index());
        let spacing = 0.5 * (mean(a) + mean(b));
        let r = len(e) / spacing;
        if r < o.collapse_ratio {
            let v = if !fixed[b] { b } else { a };
            if !fixed[v] {
                out.push((r / o.collapse_ratio, v, Why::Collapse));
            }
        }
    }
    if let Ok(stars) = crate::dec::hodge_stars::<f64>(mesh) {
        let interior: Vec<usize> = (0..n).filter(|&v| !fixed[v] && cnt[v] > 0).collect();
        let m = interior.iter().map(|&v| stars.star0[v]).sum::<f64>() / interior.len().max(1) as f64;
        for v in interior {
            let r = stars.star0[v] / m;
            if r < o.hidden_ratio {
                out.push((r / o.hidden_ratio, v, Why::NearHidden));
            }
        }
    }
    out.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let mut seen = vec![false; n];
    out.retain(|c| !std::mem::replace(&mut seen[c.1], true));
    out.truncate(o.max_per_iter);
    out
}

/// One move of vertex `v`: removal, and re-insertion at `site` (`None`: removal only).
fn try_move(mesh: &LabeledMesh, v: usize, site: Option<&Labels>) -> Option<LabeledMesh> {
    let mut fm = FlipMesh::from_topology(&mesh.topology);
    match site {
        Some(after) => {
            fm.relocate(&mesh.labels, after, v as u32).ok()?;
            Some(fm.to_mesh(after))
        }
        None => {
            let (t0, _) = fm.remove(&mesh.labels, v as u32).ok()?;
            fm.make_regular(&mesh.labels, Some(&[t0][..])).ok()?;
            Some(fm.to_mesh(&mesh.labels))
        }
    }
}

/// Tries the moves on `mesh` (see the module docs). Only the `Domain` re-triangulation has
/// the local operations; with `ConvexHull` nothing is tried.
pub fn apply_moves(
    mesh: &LabeledMesh,
    fixed: &[bool],
    spec: &EnergySpec,
    retri: Retriangulator,
    o: &MoveOptions,
) -> Result<(LabeledMesh, MoveReport), OptimizeError> {
    let mut current = mesh.clone();
    let mut e = energy::<f64>(&current, spec)?;
    let mut rep = MoveReport { energy_before: e, energy_after: e, ..Default::default() };
    if retri != Retriangulator::Domain {
        return Ok((current, rep));
    }
    for (_, v, why) in candidates(mesh, fixed, o) {
        let mut done = false;
        if o.allow_count_change {
            if let Some(m) = try_move(&current, v, None) {
                let e1 = energy::<f64>(&m, spec).unwrap_or(f64::NAN);
                let accepted = e1 < e;
                rep.attempts.push(MoveAttempt { vertex: v, why, reinserted: false, energy_before: e, energy_after: e1, accepted });
                if accepted {
                    (current, e, done) = (m, e1, true);
                    count(&mut rep, why, false);
                }
            }
        }
        if done {
            continue;
        }
        let per = breakdown::<f64>(&current, spec)?.per_triangle;
        let tris = current.topology.triangles();
        let mut order: Vec<usize> = (0..tris.len()).filter(|&t| !tris[t].iter().any(|x| x.index() == v)).collect();
        order.sort_by(|&a, &b| per[b].total_cmp(&per[a]).then(a.cmp(&b)));
        let mut best: Option<(f64, LabeledMesh)> = None;
        for &t in order.iter().take(o.targets) {
            let p = tris[t].map(|x| current.point(x));
            let w = tris[t].iter().map(|&x| current.weight(x)).sum::<f64>() / 3.0;
            let mut after = current.labels.clone();
            after.points[v] = [(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0];
            after.weights[v] = w;
            let e1 = try_move(&current, v, Some(&after)).map(|m| (energy::<f64>(&m, spec).unwrap_or(f64::NAN), m));
            if let Some((e1, m)) = e1 {
                if best.as_ref().is_none_or(|b| e1 < b.0) {
                    best = Some((e1, m));
                }
            }
        }
        let e1 = best.as_ref().map_or(f64::NAN, |b| b.0);
        let accepted = e1 < e;
        rep.attempts.push(MoveAttempt { vertex: v, why, reinserted: true, energy_before: e, energy_after: e1, accepted });
        if accepted {
            if let Some((e1, m)) = best {
                (current, e) = (m, e1);
                count(&mut rep, why, true);
            }
        }
    }
    rep.energy_after = e;
    Ok((current, rep))
}

fn count(rep: &mut MoveReport, why: Why, reinserted: bool) {
    match why {
        Why::Collapse => rep.collapses += 1,
        Why::NearHidden => rep.removals += 1,
    }
    if reinserted {
        rep.insertions += 1;
    }
}
