//! The classical smoothers, Lloyd/CVT and ODT, on the same domain and boundary rules as the
//! HOT loops: boundary vertices fixed, the domain's boundary edges constrained, regular
//! re-triangulation by flips after every iteration. The smoothers move positions only: every
//! weight is kept, bit for bit (zero weights, the classical case, give Delaunay meshes and
//! Voronoi cells; others the regular triangulation and power cells, [`super::cells`]).
//!
//! One iteration moves every free vertex to its target ([`super::cells`]) at once (Jacobi).
//! A vertex whose move would fold one of its triangles on the current connectivity has its
//! move halved, up to 30 times, and is left in place if that does not help: the smoothers
//! never produce an inverted mesh. They stop when the largest move is below `tol` mean edge
//! lengths, or after `iters` iterations.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::optimize::smooth::{smooth, SmoothOptions, Smoother};
//! let mesh = hotmesh::dec::unit_square_mesh(10, 0.4, 3);
//! let fixed = mesh.topology.boundary_vertex_mask();
//! // A row at every 5th iteration (and the last): the mesh is the same for every `log_every`.
//! let opts = SmoothOptions { iters: 10, tol: 0.0, log_every: 5, ..SmoothOptions::default() };
//! let observe = &mut |_: &hotmesh::optimize::IterRow| std::ops::ControlFlow::Continue(());
//! let (smoothed, rows) = smooth(&mesh, Smoother::Lloyd, &fixed, &EnergySpec::formula(Star::Star1), &opts, observe)?;
//! assert_eq!(rows.iter().map(|r| r.iter).collect::<Vec<_>>(), [4, 9]);
//! // The boundary stays where it was.
//! assert!((0..mesh.n_vertices()).filter(|&v| fixed[v]).all(|v| smoothed.labels.points[v] == mesh.labels.points[v]));
//! # Ok::<(), hotmesh::optimize::OptimizeError>(())
//! ```

use super::cells::{inradius, laplacian_target, lloyd_target, odt_target, DomainBoundary, Sample, Stars};
use super::log::{angles, IterRow};
use super::retri::Rejected;
use super::tri::FlipMesh;
use super::sizing::{Sizing, SizingField};
use super::OptimizeError;
use crate::energy::{energy_par, EnergySpec};
use crate::mesh::{LabeledMesh, Labels};
use crate::predicates::orient2d;
use rayon::prelude::*;
use serde::Serialize;
use std::cmp::Ordering;
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
/// A classical smoother (see the module page).
pub enum Smoother {
    /// Each vertex to its cell's centroid.
    Lloyd,
    /// Each vertex to the area-weighted mean of its triangles' circumcenters.
    Odt,
    /// Each vertex to the mean of its neighbours.
    Laplacian,
}

impl Smoother {
    /// The name in logs, reports and `--method`.
    pub fn name(self) -> &'static str {
        match self {
            Smoother::Lloyd => "lloyd",
            Smoother::Odt => "odt",
            Smoother::Laplacian => "laplacian",
        }
    }
}

/// How far a smoother may move a vertex in one step (folds halve the step either way).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum StepLimit {
    /// The whole way to the target.
    #[default]
    None,
    /// At most half the smallest inradius of the vertex's triangles (optimesh's safeguard, so
    /// that its runs can be reproduced step for step): slower, more cautious progress.
    HalfInradius,
}

/// How long a smoother runs and what spacing it keeps.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SmoothOptions {
    /// The iteration cap.
    pub iters: usize,
    /// Stop when no vertex moves more than `tol` mean edge lengths.
    pub tol: f64,
    /// The spacing Lloyd and ODT keep (default: the input's; Laplacian smoothing has none).
    pub sizing: Sizing,
    /// Log (measure and observe) every `log_every`-th iteration and the last one; 0 counts as
    /// 1. The update never reads the log, so the result does not depend on it, and skipping
    /// the rows nobody reads saves their two energy passes and angle scan: about 40% of a step.
    pub log_every: usize,
    /// How far one step may move a vertex.
    pub step_limit: StepLimit,
}

impl Default for SmoothOptions {
    fn default() -> Self {
        SmoothOptions { iters: 300, tol: 1e-5, sizing: Sizing::Input, log_every: 1, step_limit: StepLimit::None }
    }
}

/// Triangles that are clockwise or flat under `labels`.
fn folded(mesh: &LabeledMesh, labels: &Labels) -> Vec<usize> {
    mesh.topology
        .triangles()
        .par_iter()
        .with_min_len(4096)
        .enumerate()
        .filter(|(_, t)| {
            let [a, b, c] = t.map(|v| labels.points[v.index()]);
            orient2d(a, b, c) != Ordering::Greater
        })
        .map(|(i, _)| i)
        .collect()
}

/// Runs `kind` from `mesh` (made regular in its domain first, with its own weights). `spec` is only measured
/// (logged), never used by the update. `observe` sees every row as it is made, and stops the run
/// after that iteration by returning `Break`. Rows are made at every `opts.log_every`-th
/// iteration and the last one (whether the cap or the move tolerance ends the run); each says
/// which iteration it is.
pub fn smooth(
    mesh: &LabeledMesh,
    kind: Smoother,
    fixed: &[bool],
    spec: &EnergySpec,
    opts: &SmoothOptions,
    observe: &mut super::Observer<'_>,
) -> Result<(LabeledMesh, Vec<IterRow>), OptimizeError> {
    // The density is fixed from the smoother's input, once: the grading it was given.
    let field = SizingField::of(mesh, &opts.sizing).map_err(|e| OptimizeError::Options(format!("{}: {e}", kind.name())))?;
    smooth_in_field(mesh, kind, fixed, spec, opts, field.as_ref(), observe)
}

/// [`smooth`] with the sizing field already made from `opts.sizing` (`None`: uniform), so
/// that a caller running several stages on one input makes it once.
pub fn smooth_in_field(
    mesh: &LabeledMesh,
    kind: Smoother,
    fixed: &[bool],
    spec: &EnergySpec,
    opts: &SmoothOptions,
    density: Option<&SizingField>,
    observe: &mut super::Observer<'_>,
) -> Result<(LabeledMesh, Vec<IterRow>), OptimizeError> {
    let start = Instant::now();
    // One flip structure for the whole run: the smoothers only flip (no slot dies), so its
    // slots stay the triangles of `current` and it need not be rebuilt from the topology
    // every iteration.
    let mut flip_mesh = FlipMesh::from_topology(&mesh.topology);
    let initial_flips = flip_mesh
        .make_regular(&mesh.labels, None)
        .map_err(|e| OptimizeError::Smoother(format!("{}: the input cannot be made regular in its domain: {}", kind.name(), Rejected::Stuck(e))))?;
    let _ = flip_mesh.take_touched();
    let mut current = if initial_flips == 0 { mesh.clone() } else { flip_mesh.to_mesh(&mesh.labels) };
    let boundary = DomainBoundary::of(&current);
    let mut flipped_since_start = false;
    let ell = super::mean_edge_length(&current);
    let mut rows = Vec::new();
    let free: Vec<usize> = (0..current.n_vertices()).filter(|&v| !fixed[v]).collect();
    // Each free vertex's slot in `free` (the fold test halves the step of a triangle's vertices).
    let mut index_of = vec![usize::MAX; current.n_vertices()];
    for (i, &v) in free.iter().enumerate() {
        index_of[v] = i;
    }
    // The energy at the start of an iteration is the last one's `after`, where that was measured.
    let mut e_next = Some(energy_par::<f64>(&current, spec)?);
    let log_every = opts.log_every.max(1);
    // The view of the last iteration's mesh, and the triangles its flips changed since.
    let (mut stars_before, mut changed): (Option<Stars>, Vec<usize>) = (None, Vec::new());
    for iter in 0..opts.iters {
        let sample = match kind {
            Smoother::Lloyd => Some(Sample::Circumcenter),
            Smoother::Odt => Some(Sample::Centroid),
            Smoother::Laplacian => None,
        };
        // The stars patched where the last iteration's flips changed them.
        let stars = match stars_before.take() {
            Some(s) => s.update(&current, &changed, density.zip(sample)),
            None => Stars::new(&current, density.zip(sample)),
        };
        let targets: Vec<Option<[f64; 2]>> = free
            .par_iter()
            .with_min_len(256)
            .map(|&v| {
                if stars.star(v).is_empty() {
                    return None;
                }
                match kind {
                    Smoother::Lloyd => lloyd_target(&current, &stars, &boundary, v, density),
                    Smoother::Odt => odt_target(&current, &stars, v),
                    Smoother::Laplacian => laplacian_target(&current, &stars, v),
                }
            })
            .collect();
        let old = &current.labels;
        // The fraction of the way to its target each vertex moves (the fold test halves it).
        let mut scale: Vec<f64> = match opts.step_limit {
            StepLimit::None => vec![1.0; free.len()],
            StepLimit::HalfInradius => {
                let radii: Vec<f64> = (0..current.topology.n_triangles()).into_par_iter().with_min_len(1024).map(|t| inradius(&current, t)).collect();
                free.par_iter()
                    .zip(&targets)
                    .with_min_len(256)
                    .map(|(&v, target)| {
                        let (p, t) = (old.points[v], target.unwrap_or(old.points[v]));
                        let cap = 0.5 * stars.star(v).iter().map(|&t| radii[t as usize]).fold(f64::INFINITY, f64::min);
                        let step = ((t[0] - p[0]).powi(2) + (t[1] - p[1]).powi(2)).sqrt();
                        if step > cap { cap / step } else { 1.0 }
                    })
                    .collect()
            }
        };
        stars_before = Some(stars);
        let mut labels = old.clone();
        let place = |labels: &mut Labels, scale: &[f64]| {
            for (i, &v) in free.iter().enumerate() {
                if let Some(t) = targets[i] {
                    let p = old.points[v];
                    labels.points[v] = [p[0] + scale[i] * (t[0] - p[0]), p[1] + scale[i] * (t[1] - p[1])];
                }
            }
        };
        place(&mut labels, &scale);
        // Whether the last fold test passed: the re-triangulation need not test again.
        let mut unfolded = false;
        for round in 0..=30 {
            let bad = folded(&current, &labels);
            if bad.is_empty() {
                unfolded = true;
                break;
            }
            for t in bad {
                for v in current.topology.triangles()[t] {
                    let i = index_of[v.index()];
                    if i != usize::MAX {
                        scale[i] = if round == 30 { 0.0 } else { scale[i] * 0.5 };
                    }
                }
            }
            place(&mut labels, &scale);
        }
        // The largest squared move, one square root at the end (hypot per vertex cost as much
        // as the fold test).
        let max_move = free
            .iter()
            .map(|&v| {
                let (p, q) = (old.points[v], labels.points[v]);
                (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
            })
            .fold(0.0, f64::max)
            .sqrt()
            / ell;
        // Whether this iteration makes a row: known before the flips, so that an unlogged
        // iteration skips every measurement.
        let last = iter + 1 == opts.iters || max_move < opts.tol;
        let scheduled = last || (iter + 1) % log_every == 0;
        // Asked to stop at an iteration that makes no row: it makes one after all, the last.
        let stop_asked = !scheduled && observe.unlogged().is_break();
        let logged = scheduled || stop_asked;
        // Each energy with its bound from one bounded pass (the bare pass where that fails).
        let bounded = |m: &LabeledMesh| match super::log::bounded_energy(m, spec) {
            Some((value, bound)) => Ok((value, Some(bound))),
            None => energy_par::<f64>(m, spec).map(|value| (value, None)),
        };
        // Measured as the iteration before would have measured its `after`: the row is the
        // same, bit for bit, whatever `log_every` is.
        let e0 = match e_next.take() {
            Some(e) if logged => e,
            _ if logged => bounded(&current)?.0,
            _ => f64::NAN,
        };
        let trial_mesh = LabeledMesh { topology: current.topology, labels };
        let (trial, trial_bound) = if logged { bounded(&trial_mesh).unwrap_or((f64::NAN, None)) } else { (f64::NAN, None) };
        let flips = if unfolded { flip_mesh.make_regular_unfolded(&trial_mesh.labels) } else { flip_mesh.make_regular(&trial_mesh.labels, None) }
            .map_err(|e| OptimizeError::Smoother(format!("{} smoothing, iteration {iter}: {}", kind.name(), Rejected::Stuck(e))))?;
        // Without a flip the re-triangulated mesh is the trial mesh: its energy is the trial's.
        // With flips, the trial's topology is patched where they changed it (edges numbered by
        // history until the end of the run; energies sum over triangles, which keep their
        // numbers, so no value depends on it).
        let unflipped = flips == 0;
        changed = flip_mesh.take_touched().into_iter().map(|t| t as usize).collect();
        current = trial_mesh;
        if !unflipped {
            std::sync::Arc::make_mut(&mut current.topology).reconnect(&changed, |t| flip_mesh.slot_triangle(t), |t, k| flip_mesh.across(t, k));
            flipped_since_start = true;
        }
        if !logged {
            continue;
        }
        let (after, after_bound) = if unflipped && trial.is_finite() { (trial, trial_bound) } else { bounded(&current)? };
        e_next = Some(after);
        let row = IterRow {
            stage: kind.name().into(),
            iter,
            energy: e0,
            trial,
            after,
            flips,
            search: "smoother".into(),
            max_move,
            hidden: current.topology.unreferenced_vertices().len(),
            vertices: current.n_vertices(),
            wall_s: start.elapsed().as_secs_f64(),
            after_bound,
            trial_bound,
            ..Default::default()
        }
        .with_angles(angles(&current));
        let stop = observe.row(&row).is_break() || stop_asked;
        rows.push(row);
        if stop || max_move < opts.tol {
            break;
        }
    }
    // The canonical edge numbering (as if the mesh were read from a file).
    if flipped_since_start {
        current = flip_mesh.to_mesh_of(current.labels);
    }
    Ok((current, rows))
}
