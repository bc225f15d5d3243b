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
//! triangulation after the move is below the energy before it by more than the rounding bound
//! of the change (evaluated exactly where the move acted: [`apply_moves`]). Every attempt is
//! recorded ([`MoveAttempt`]) so that tests can check this.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::optimize::moves::{apply_moves, MoveOptions};
//! use hotmesh::optimize::Retriangulator;
//! // Connectivity moves (collapses, removals, insertions) are kept only where they lower the energy.
//! let mesh = hotmesh::dec::unit_square_mesh(8, 0.4, 2);
//! let fixed = mesh.topology.boundary_vertex_mask();
//! let (after, report) = apply_moves(&mesh, &fixed, &EnergySpec::formula(Star::Star1), Retriangulator::Domain, &MoveOptions::default())?;
//! assert!(report.energy_after <= report.energy_before);
//! assert!(after.n_triangles() > 0);
//! # Ok::<(), hotmesh::optimize::OptimizeError>(())
//! ```

use super::retri::Retriangulator;
use super::tri::FlipMesh;
use super::OptimizeError;
use crate::energy::{breakdown, energy, evaluate, EnergySpec, Precision};
use crate::mesh::{LabeledMesh, Labels};
use serde::Serialize;

/// nsh's connectivity moves after each iteration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MoveOptions {
    /// An edge shorter than this times the local spacing (the mean length of the edges at its
    /// endpoints) makes its free endpoint a collapse candidate.
    pub collapse_ratio: f64,
    /// A vertex whose `⋆0` is below this times the interior vertices' mean `⋆0` (or negative)
    /// is a near-hidden candidate.
    pub hidden_ratio: f64,
    /// Most candidates tried per iteration (the most severe first).
    pub max_per_iter: usize,
    /// Insertion sites tried per candidate.
    pub targets: usize,
    /// Whether a move may change the vertex count (default: no, the count is kept).
    pub allow_count_change: bool,
}

impl Default for MoveOptions {
    fn default() -> Self {
        MoveOptions { collapse_ratio: 0.3, hidden_ratio: 0.1, max_per_iter: 8, targets: 3, allow_count_change: false }
    }
}

/// Why a vertex was a candidate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Why {
    /// An edge the optimization is collapsing.
    Collapse,
    /// A nearly empty power cell.
    NearHidden,
}

/// One move tried.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MoveAttempt {
    /// The vertex.
    pub vertex: usize,
    /// Why it was tried.
    pub why: Why,
    /// Whether the vertex was re-inserted (false: removed only, `allow_count_change`).
    pub reinserted: bool,
    /// The objective before.
    pub energy_before: f64,
    /// `NaN` when the move had no valid configuration.
    pub energy_after: f64,
    /// Whether the move lowered the objective and was kept.
    pub accepted: bool,
}

/// What an iteration's moves did.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct MoveReport {
    /// Collapses accepted.
    pub collapses: usize,
    /// Removals accepted.
    pub removals: usize,
    /// Insertions accepted.
    pub insertions: usize,
    /// The objective before the moves.
    pub energy_before: f64,
    /// After them.
    pub energy_after: f64,
    /// Every move tried.
    pub attempts: Vec<MoveAttempt>,
}

impl MoveReport {
    /// Accepted collapses and removals.
    pub fn accepted(&self) -> usize {
        self.collapses + self.removals
    }

    /// Takes back every move (a quality floor the moves together would break,
    /// [`super::HotLoopOptions::angle_floor_deg`]): the attempts stay in the log, none accepted.
    pub fn reject_all(&mut self) {
        (self.collapses, self.removals, self.insertions) = (0, 0, 0);
        self.energy_after = self.energy_before;
        self.attempts.iter_mut().for_each(|a| a.accepted = false);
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

/// The energy of the triangles in `slots` (those live in `fm`) and in `ring`, as a mesh of
/// their own, with its rigorous f64 error bound. `None` when it cannot be evaluated.
fn patch_energy(fm: &FlipMesh, slots: &[u32], ring: &[u32], labels: &Labels, spec: &EnergySpec) -> Option<(f64, f64)> {
    let tris: Vec<[u32; 3]> = slots.iter().filter_map(|&t| fm.live_triangle(t)).chain(ring.iter().map(|&t| fm.tri[t as usize])).collect();
    let mut verts: Vec<u32> = tris.iter().flatten().copied().collect();
    verts.sort_unstable();
    verts.dedup();
    let local = |v: u32| verts.binary_search(&v).expect("a patch vertex");
    let points: Vec<[f64; 2]> = verts.iter().map(|&v| labels.points[v as usize]).collect();
    let weights: Vec<f64> = verts.iter().map(|&v| labels.weights[v as usize]).collect();
    let tris: Vec<[usize; 3]> = tris.iter().map(|t| t.map(local)).collect();
    let patch = LabeledMesh::from_arrays(&points, Some(&weights), &tris).ok()?;
    let e = evaluate(&patch, spec, Precision::F64).ok()?;
    e.value.is_finite().then_some((e.value, e.error_bound))
}

/// The change of the energy from `before` (labels `lb`) to `after` (labels `la`), two states of
/// the same flip structure that differ only in the slots `touched`: the energy is a sum of
/// triangle and edge terms, so it is the energy of the changed triangles with the unchanged
/// ones across their edges (the ring, whose outer edges are alike in both states), after minus
/// before. Returns the change and a bound on its rounding error.
fn energy_change(before: &FlipMesh, after: &FlipMesh, touched: &[u32], lb: &Labels, la: &Labels, spec: &EnergySpec) -> Option<(f64, f64)> {
    let mut ring: Vec<u32> = touched.iter().flat_map(|&t| before.neighbours(t).chain(after.neighbours(t))).filter(|t| touched.binary_search(t).is_err()).collect();
    ring.sort_unstable();
    ring.dedup();
    let (e0, b0) = patch_energy(before, touched, &ring, lb, spec)?;
    let (e1, b1) = patch_energy(after, touched, &ring, la, spec)?;
    Some((e1 - e0, b0 + b1 + f64::EPSILON * (e1 - e0).abs()))
}

/// One tried move: the structure after it, its labels and the energy change.
struct Tried {
    fm: FlipMesh,
    labels: Labels,
    change: f64,
    touched: Vec<u32>,
}

/// Removes `v` from `fm` and, with `site`, re-inserts it there (labels `site`, near triangle
/// `hint`). `None` when the move has no valid configuration.
fn try_move(fm: &FlipMesh, labels: &Labels, v: usize, site: Option<(&Labels, u32)>, spec: &EnergySpec) -> Option<(Tried, f64)> {
    let mut a = fm.clone();
    a.take_touched();
    let after = match site {
        Some((after, hint)) => {
            a.relocate(labels, after, v as u32, Some(hint)).ok()?;
            after.clone()
        }
        None => {
            let removed = a.remove(labels, v as u32).ok()?;
            a.make_regular(labels, Some(&removed.region)).ok()?;
            labels.clone()
        }
    };
    let touched = a.take_touched();
    let (change, bound) = energy_change(fm, &a, &touched, labels, &after, spec)?;
    Some((Tried { fm: a, labels: after, change, touched }, bound))
}

/// Tries the moves on `mesh` (see the module docs). Only the `Domain` re-triangulation has
/// the local operations; with `ConvexHull` nothing is tried.
///
/// Every attempt is local: the flip structure is built once, a move touches only the old and
/// the new star of its vertex, and its energy change is evaluated on those triangles and their
/// neighbours (`energy_change`). A move is accepted only when the energy drops by more than
/// the rounding bound of that change, so an accepted drop is real. The insertion sites are
/// ranked once per call by the input's per-triangle energies; slots that an accepted move
/// changed are not offered again in the same call.
pub fn apply_moves(
    mesh: &LabeledMesh,
    fixed: &[bool],
    spec: &EnergySpec,
    retri: Retriangulator,
    o: &MoveOptions,
) -> Result<(LabeledMesh, MoveReport), OptimizeError> {
    let e0 = energy::<f64>(mesh, spec)?;
    let mut rep = MoveReport { energy_before: e0, energy_after: e0, ..Default::default() };
    if retri != Retriangulator::Domain {
        return Ok((mesh.clone(), rep));
    }
    let candidates = candidates(mesh, fixed, o);
    if candidates.is_empty() {
        return Ok((mesh.clone(), rep));
    }
    let mut fm = FlipMesh::from_topology(&mesh.topology);
    let mut labels = mesh.labels.clone();
    let mut e = e0;
    let per = breakdown::<f64>(mesh, spec)?.per_triangle;
    let mut ranked: Vec<u32> = (0..per.len() as u32).collect();
    ranked.sort_by(|&a, &b| per[b as usize].total_cmp(&per[a as usize]).then(a.cmp(&b)));
    let mut stale = vec![false; fm.n_slots()];
    let accept = |fm: &mut FlipMesh, labels: &mut Labels, e: &mut f64, stale: &mut [bool], t: Tried| {
        for &s in &t.touched {
            stale[s as usize] = true;
        }
        *e += t.change;
        (*fm, *labels) = (t.fm, t.labels);
    };
    for (_, v, why) in candidates {
        if !fm.vertex_used(crate::mesh::VertexId::new(v)) {
            continue;
        }
        if o.allow_count_change {
            if let Some((t, bound)) = try_move(&fm, &labels, v, None, spec) {
                let accepted = t.change < -bound;
                rep.attempts.push(MoveAttempt { vertex: v, why, reinserted: false, energy_before: e, energy_after: e + t.change, accepted });
                if accepted {
                    accept(&mut fm, &mut labels, &mut e, &mut stale, t);
                    count(&mut rep, why, false);
                    continue;
                }
            }
        }
        let sites = ranked
            .iter()
            .copied()
            .filter(|&t| !stale[t as usize] && fm.live_triangle(t).is_some_and(|tv| !tv.contains(&(v as u32))))
            .take(o.targets);
        let mut best: Option<(Tried, f64)> = None;
        for t in sites.collect::<Vec<_>>() {
            let tv = fm.tri[t as usize];
            let p = tv.map(|x| labels.points[x as usize]);
            let mut after = labels.clone();
            after.points[v] = [(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0];
            after.weights[v] = tv.iter().map(|&x| labels.weights[x as usize]).sum::<f64>() / 3.0;
            if let Some(tried) = try_move(&fm, &labels, v, Some((&after, t)), spec) {
                if best.as_ref().is_none_or(|b| tried.0.change < b.0.change) {
                    best = Some(tried);
                }
            }
        }
        let change = best.as_ref().map_or(f64::NAN, |b| b.0.change);
        let accepted = best.as_ref().is_some_and(|(t, bound)| t.change < -bound);
        rep.attempts.push(MoveAttempt { vertex: v, why, reinserted: true, energy_before: e, energy_after: e + change, accepted });
        if let (true, Some((t, _))) = (accepted, best) {
            accept(&mut fm, &mut labels, &mut e, &mut stale, t);
            count(&mut rep, why, true);
        }
    }
    if rep.accepted() == 0 {
        return Ok((mesh.clone(), rep));
    }
    let out = fm.to_mesh(&labels);
    // The reported energy is the whole mesh's again, not the sum of the patch changes.
    rep.energy_after = energy::<f64>(&out, spec)?;
    Ok((out, rep))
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
