//! The five methods of `hotmesh optimize --method`, on one domain and one set of boundary
//! rules: boundary vertices fixed, boundary weights fixed, the input's boundary edges
//! constrained ([`Retriangulator::Domain`]).
//!
//! - `hot`: \[H\]'s loop — L-BFGS on positions then weights, the line search on the
//!   extrapolation `f(M')` (trial points that fold a triangle are rejected), re-triangulation
//!   after each step.
//! - `nsh` (default): \[N\]'s improvement — the line search on `E_RT` (every trial point is
//!   re-triangulated, so steps cross flip thresholds), strong Wolfe with the Armijo fallback at
//!   kinks, and the connectivity moves of [`super::moves`] after every iteration, vertex count
//!   kept. It starts from a warm start ([`NshStart`]; default `best`: the input, Lloyd's and
//!   ODT's results are all computed and the descent starts from the one with the lowest
//!   objective). Descent from there only lowers the objective, so `nsh` ends at or below the
//!   smoothers' energy by construction; `--nsh-start input` gives the cold start.
//! - `lloyd`, `odt`, `laplacian`: the classical smoothers ([`super::smooth`]).
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::optimize::{optimize, Method, MethodOptions};
//! // Every method behind one call; the log rows arrive as they are made.
//! let mesh = hotmesh::dec::unit_square_mesh(8, 0.3, 1);
//! for method in [Method::Laplacian, Method::Odt] {
//!     let mut o = MethodOptions::new(method, EnergySpec::formula(Star::Star1));
//!     o.iters = 5;
//!     let r = optimize(&mesh, &o, &mut |_| {})?;
//!     assert_eq!(r.mesh.n_vertices(), mesh.n_vertices());
//! }
//! # Ok::<(), hotmesh::optimize::OptimizeError>(())
//! ```

use super::log::IterRow;
use super::moves::MoveOptions;
use super::retri::Retriangulator;
use super::sizing::{SharedSizing, SizingField};
use super::smooth::{smooth_in_field, SmoothOptions, Smoother};
use super::{hot_loop_until, Direction, FixedVertices, Goal, Objective, OptimizeError, HotLoopOptions, HotLoopResult, StopReason};
use crate::energy::{energy_par, EnergySpec};
use crate::mesh::LabeledMesh;
use serde::Serialize;
use std::time::Instant;

/// What `hotmesh optimize --method` runs (see the module page).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// \[H\]'s loop: L-BFGS on the extrapolated energy, re-triangulating after each step.
    Hot,
    /// \[N\]'s method (the default): the line search on E_RT, connectivity moves, from the best warm start.
    Nsh,
    /// Lloyd / CVT: each vertex to its cell's centroid.
    Lloyd,
    /// Chen–Xu's optimal Delaunay triangulation: each vertex to the area-weighted mean of its triangles' circumcenters.
    Odt,
    /// Laplacian smoothing: each interior vertex to the mean of its neighbours.
    Laplacian,
    /// The DEC error of a problem with a known solution, minimized by nsh's loop (E_RT line
    /// search, L-BFGS on its adjoint gradient, no connectivity moves) from the best of the
    /// input, Lloyd's and ODT's results by that error: the DEC-optimal reference at this vertex
    /// count. Needs [`MethodOptions::goal`].
    DecError,
}

impl Method {
    /// Every method but `dec-error` (which needs a problem).
    pub const ALL: [Method; 5] = [Method::Hot, Method::Nsh, Method::Lloyd, Method::Odt, Method::Laplacian];
    /// The name in logs, reports and `--method`.
    pub fn name(self) -> &'static str {
        match self.smoother() {
            Some(s) => s.name(),
            None if self == Method::Hot => "hot",
            None if self == Method::DecError => "dec-error",
            None => "nsh",
        }
    }
    /// The smoother this method runs, for the smoother-like methods.
    pub fn smoother(self) -> Option<Smoother> {
        match self {
            Method::Hot | Method::Nsh | Method::DecError => None,
            Method::Lloyd => Some(Smoother::Lloyd),
            Method::Odt => Some(Smoother::Odt),
            Method::Laplacian => Some(Smoother::Laplacian),
        }
    }
}

/// Where `nsh`'s descent starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum NshStart {
    /// From the input mesh.
    Input,
    /// From Lloyd's result.
    Lloyd,
    /// From ODT's result.
    Odt,
    /// The lowest objective among the input, Lloyd's and ODT's results.
    Best,
}

/// What a method runs with: the method, its objective, iteration counts and options.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodOptions {
    /// The method.
    pub method: Method,
    /// The objective of `hot` and `nsh`; what every method's log reports.
    pub spec: EnergySpec,
    /// Iterations of `hot`/`nsh`.
    pub iters: usize,
    /// The smoothers' options (and nsh's warm starts').
    pub smooth: SmoothOptions,
    /// Whether hot and nsh move the weights too (boundary weights stay).
    pub optimize_weights: bool,
    /// Where nsh's descent starts.
    pub nsh_start: NshStart,
    /// nsh's connectivity moves.
    pub moves: MoveOptions,
    /// `hot` only: no re-triangulation (the labeled abstract triangulation moves).
    pub keep_connectivity: bool,
    /// What `dec-error` minimizes (the other methods ignore it).
    pub goal: Goal,
    /// How `hot`, `nsh` and `dec-error` choose each step's direction (L-BFGS by default).
    pub direction: Direction,
    /// `nsh` and `dec-error`: the descent's quality floor in degrees
    /// ([`HotLoopOptions::angle_floor_deg`]); the other methods refuse one.
    pub angle_floor_deg: Option<f64>,
}

impl MethodOptions {
    /// The defaults of `method` for the energy `spec`.
    pub fn new(method: Method, spec: EnergySpec) -> Self {
        MethodOptions {
            method,
            spec,
            iters: 200,
            smooth: SmoothOptions::default(),
            // nsh moves positions only by default: on the study meshes, descending in the
            // weights too lowers ★1-HOT a little more but raises the DEC Poisson error by 6-7%
            // over Lloyd's (report of `optimize-study --weights`), and the goal asks for both.
            optimize_weights: method != Method::Nsh,
            nsh_start: NshStart::Best,
            moves: MoveOptions::default(),
            keep_connectivity: false,
            goal: Goal::Energy,
            direction: HotLoopOptions::new(spec).direction,
            angle_floor_deg: None,
        }
    }

    /// The loop options of `hot` and `nsh`.
    pub fn loop_options(&self) -> HotLoopOptions {
        let mut o = HotLoopOptions::new(self.spec);
        o.max_iters = self.iters;
        o.optimize_weights = self.optimize_weights;
        o.fixed = FixedVertices::Boundary;
        o.fix_boundary_weights = true;
        o.retriangulate = !self.keep_connectivity;
        o.direction = self.direction;
        o.retriangulator = Retriangulator::Domain;
        // The domain re-triangulation rejects folds exactly; the hull test is not the domain.
        o.allow_inversion = false;
        o.confine_to_hull = false;
        match self.method {
            Method::Nsh => {
                o.objective = Objective::Regular;
                o.moves = Some(self.moves);
                o.angle_floor_deg = self.angle_floor_deg;
            }
            Method::DecError => {
                o.objective = Objective::Regular;
                o.goal = self.goal.clone();
                o.angle_floor_deg = self.angle_floor_deg;
            }
            _ => {}
        }
        o
    }
}

/// What a method returns.
#[derive(Clone, Debug, Serialize)]
pub struct MethodResult {
    /// The method that ran.
    pub method: Method,
    /// The optimized mesh.
    #[serde(skip)]
    pub mesh: LabeledMesh,
    /// Every iteration, the warm start's included (its rows carry the smoother's stage).
    pub rows: Vec<IterRow>,
    /// `nsh`: which start the descent took, and the objective of each candidate start.
    pub start: Option<String>,
    /// The objective (the loop's: sizing-weighted energy, or the DEC error) of each candidate
    /// start; [`MethodResult::final_objective`] is the same function at the end.
    pub start_energies: Vec<(String, f64)>,
    /// `nsh`, `dec-error`: the descent's objective at the end.
    pub final_objective: Option<f64>,
    /// `nsh --nsh-start best`: the candidate starts that failed, and why (the descent starts
    /// from the best of the others).
    pub failed_starts: Vec<(String, String)>,
    /// Why the last stage stopped.
    pub reason: Option<StopReason>,
    /// The energy of the input.
    pub initial_energy: f64,
    /// The energy of the result.
    pub final_energy: f64,
    /// Hidden vertices of the result.
    pub hidden: usize,
    /// Wall time of the run, in seconds.
    pub wall_s: f64,
}

fn boundary_mask(mesh: &LabeledMesh) -> Vec<bool> {
    mesh.topology.boundary_vertex_mask()
}

/// A descent that took a positive energy to zero or below did not find a better mesh: with the
/// signed boundary policy the boundary terms of a flattening boundary triangle are unbounded
/// below (★0-HOT on an L-shape: −2.5e3 after 40 iterations, a 5e-9° triangle). Such a run is
/// refused rather than written.
fn refuse_runaway(opts: &HotLoopOptions, initial: f64, last: f64) -> Result<(), OptimizeError> {
    if opts.goal == Goal::Energy && initial > 0.0 && !(last > 0.0) {
        return Err(OptimizeError::Runaway { initial, last, spec: opts.spec.to_string() });
    }
    Ok(())
}

/// The first stage of nsh's cold start: the same loop on ★0-HOT (same family, boundary,
/// normalization and sizing), from the input. On Delaunay meshes ★0-HOT is the CVT energy
/// (the second moment of each Voronoi cell about its vertex): smoother than ★1's and with wider
/// basins, so its minimizer is a better place for the ★1 descent to start than the input. On a
/// generated 2k-vertex square: the ★1 descent alone stops at ★1-HOT 1.464e-4; after the ★0
/// stage it ends at 1.377e-4, below Lloyd after 3,000 iterations (1.382e-4). `None` when the
/// objective is ★0 itself or not an energy.
fn star0_descent(
    mesh: &LabeledMesh,
    loop_options: &HotLoopOptions,
    observe: &mut super::Observer<'_>,
) -> Option<Result<(LabeledMesh, Vec<IterRow>), OptimizeError>> {
    if loop_options.goal != Goal::Energy || loop_options.spec.star == crate::energy::Star::Star0 {
        return None;
    }
    let mut first = loop_options.clone();
    first.spec.star = crate::energy::Star::Star0;
    // The boundary terms only where they are positive: with the signed policy, ★0-HOT is
    // unbounded below on an L-shape (a boundary triangle flattens: −1.7e8 after 55 iterations on
    // a graded 2k L, minimum angle 2e-9°), and the stage would hand the ★1 descent a wreck.
    first.spec.boundary = crate::energy::BoundaryPolicy::PositiveOnly;
    Some(hot_loop_until(mesh, &first, observe).and_then(|r| {
        // The stage is only a start: kept when the objective there is positive and no higher
        // than at the input, which bounds what it can cost.
        let objective = |m: &LabeledMesh| super::objective_value(loop_options, m);
        let (at_input, at_stage) = (objective(mesh)?, objective(&r.mesh)?);
        if !(at_stage > 0.0 && at_stage <= at_input) {
            return Err(OptimizeError::Smoother(format!(
                "the ★0 stage ended at objective {at_stage:e}, not in (0, {at_input:e}] (the input's): skipped"
            )));
        }
        let rows = r
            .history
            .iter()
            .map(|h| IterRow { stage: "nsh ★0".into(), ..h.row.clone() })
            .collect();
        Ok((r.mesh, rows))
    }))
}

/// dec-error's Hessian-graded Lloyd starts: their names and `γ` in `h ∝ |∇²u|^{-γ}`
/// ([`crate::dec::hessian_graded_spacing`]).
#[cfg(feature = "solver")]
const HESSIAN_GRADINGS: [(&str, f64); 3] = [("lloyd graded |u''|^-1/3", 1.0 / 3.0), ("lloyd graded |u''|^-1/2", 0.5), ("lloyd graded |u''|^-2/3", 2.0 / 3.0)];

/// An observer that remembers whether it asked to stop.
struct Watched<'a, 'b> {
    observe: &'a mut super::Observer<'b>,
    interrupted: &'a std::cell::Cell<bool>,
}

impl Watched<'_, '_> {
    fn watch(&self, flow: std::ops::ControlFlow<()>) -> std::ops::ControlFlow<()> {
        self.interrupted.set(self.interrupted.get() | flow.is_break());
        flow
    }
}

impl super::Observe for Watched<'_, '_> {
    fn row(&mut self, row: &IterRow) -> std::ops::ControlFlow<()> {
        let flow = self.observe.row(row);
        self.watch(flow)
    }
    fn unlogged(&mut self) -> std::ops::ControlFlow<()> {
        let flow = self.observe.unlogged();
        self.watch(flow)
    }
}

/// Runs `o.method` on `mesh`; `observe` sees every log row as it is made.
///
/// ```
/// use hotmesh::energy::{EnergySpec, Star};
/// use hotmesh::generate::{generate, Domain};
/// use hotmesh::optimize::{optimize, Method, MethodOptions};
/// let mesh = generate(&Domain::LShape.into(), 300, 0.3, 1)?;
/// let mut options = MethodOptions::new(Method::Lloyd, EnergySpec::formula(Star::Star1));
/// options.iters = 10;
/// let mut rows = 0;
/// let result = optimize(&mesh, &options, &mut |_row| rows += 1)?;
/// // The smoothers keep the boundary and the vertex count.
/// assert_eq!(result.mesh.n_vertices(), mesh.n_vertices());
/// assert!(rows > 0);
/// # Ok::<(), hotmesh::Error>(())
/// ```
pub fn optimize(mesh: &LabeledMesh, o: &MethodOptions, observe: &mut dyn FnMut(&IterRow)) -> Result<MethodResult, OptimizeError> {
    optimize_until(mesh, o, &mut |row: &IterRow| {
        observe(row);
        std::ops::ControlFlow::Continue(())
    })
}

/// [`optimize`] whose observer may stop the run after any iteration, warm starts included
/// ([`super::Observer`]): the result is then the mesh reached so far, with
/// [`StopReason::Interrupted`].
pub fn optimize_until(mesh: &LabeledMesh, o: &MethodOptions, observe: &mut super::Observer<'_>) -> Result<MethodResult, OptimizeError> {
    let t0 = Instant::now();
    // Whether the observer asked to stop: a smoother's run does not say, so it is watched here.
    let interrupted = std::cell::Cell::new(false);
    let mut watched = Watched { observe, interrupted: &interrupted };
    let observe: &mut super::Observer<'_> = &mut watched;
    if o.keep_connectivity && o.method != Method::Hot {
        return Err(OptimizeError::Options(format!("{} re-triangulates by definition; only hot can keep the connectivity", o.method.name())));
    }
    let fixed = boundary_mask(mesh);
    // On rayon's pool: the same bits as `energy` (the smoothers' whole run costs a few passes).
    let initial_energy = energy_par::<f64>(mesh, &o.spec)?;
    // The sizing field comes from this input, once, for every stage (warm starts and descent).
    let field = SizingField::of(mesh, &o.smooth.sizing).map_err(|e| OptimizeError::Options(e.0))?.map(|f| SharedSizing(std::sync::Arc::new(f)));
    let loop_options = {
        let mut lo = o.loop_options();
        if lo.goal == Goal::Energy && field.is_some() {
            lo.sizing = field.clone();
            // The moves judge a patch by the plain energy; with a sizing field they would
            // accept what the weighted objective rejects.
            lo.moves = None;
        }
        lo
    };
    let smoother_in = |kind: Smoother, field: Option<&SizingField>, observe: &mut super::Observer<'_>| smooth_in_field(mesh, kind, &fixed, &o.spec, &o.smooth, field, observe);
    let smoother = |kind: Smoother, observe: &mut super::Observer<'_>| smoother_in(kind, field.as_ref().map(|f| &*f.0), observe);
    let finish = |method: Method,
                  out: LabeledMesh,
                  rows: Vec<IterRow>,
                  start: Option<String>,
                  start_energies: Vec<(String, f64)>,
                  failed_starts: Vec<(String, String)>,
                  reason: Option<StopReason>,
                  final_objective: Option<f64>|
     -> Result<MethodResult, OptimizeError> {
        Ok(MethodResult {
            final_objective,
            method,
            final_energy: energy_par::<f64>(&out, &o.spec)?,
            hidden: out.topology.unreferenced_vertices().len(),
            mesh: out,
            rows,
            start,
            start_energies,
            failed_starts,
            reason,
            initial_energy,
            wall_s: t0.elapsed().as_secs_f64(),
        })
    };
    if o.angle_floor_deg.is_some() && !matches!(o.method, Method::Nsh | Method::DecError) {
        return Err(OptimizeError::Options(format!(
            "an angle floor applies to nsh and dec-error (their descents evaluate every trial mesh), not to {}",
            o.method.name()
        )));
    }
    match o.method {
        Method::Lloyd | Method::Odt | Method::Laplacian => {
            let kind = o.method.smoother().expect("a smoother method");
            let (out, rows) = smoother(kind, &mut *observe)?;
            // A smoother runs to its move tolerance; where the cap stops it first, it says so.
            let reason = Some(if interrupted.get() {
                StopReason::Interrupted
            } else if rows.last().is_some_and(|r| r.max_move < o.smooth.tol) {
                StopReason::MoveTolerance
            } else {
                StopReason::MaxIterations
            });
            finish(o.method, out, rows, None, Vec::new(), Vec::new(), reason, None)
        }
        Method::Hot => {
            let r = hot_loop_until(mesh, &loop_options, &mut *observe)?;
            refuse_runaway(&loop_options, r.initial_energy, r.final_energy)?;
            let rows = r.history.iter().map(|h| h.row.clone()).collect();
            finish(o.method, r.mesh, rows, None, Vec::new(), Vec::new(), Some(r.reason), None)
        }
        Method::DecError if o.goal == Goal::Energy => {
            Err(OptimizeError::Options("dec-error needs a problem with a known solution to minimize the error of".into()))
        }
        Method::Nsh | Method::DecError => {
            // Candidate starts are ranked by the objective the descent minimizes.
            let rank = |m: &LabeledMesh| super::objective_value(&loop_options, m);
            let mut rows = Vec::new();
            let mut starts: Vec<(String, LabeledMesh)> = Vec::new();
            let mut failed_starts = Vec::new();
            if matches!(o.nsh_start, NshStart::Input | NshStart::Best) {
                // The cold start is nsh's own two-stage descent: ★0-HOT first, then the
                // objective (see `star0_descent`); the plain input stays a candidate of `best`.
                match star0_descent(mesh, &loop_options, &mut *observe) {
                    Some(Ok((m, r))) => {
                        rows.extend(r);
                        if interrupted.get() {
                            return finish(o.method, m, rows, Some("input, ★0 descent".into()), Vec::new(), failed_starts, Some(StopReason::Interrupted), None);
                        }
                        starts.push(("input, ★0 descent".into(), m));
                    }
                    Some(Err(e)) => failed_starts.push(("input, ★0 descent".into(), e.to_string())),
                    None => {}
                }
                if o.nsh_start == NshStart::Best || starts.is_empty() {
                    starts.insert(0, ("input".into(), mesh.clone()));
                }
            }
            for (which, kind) in [(NshStart::Lloyd, Smoother::Lloyd), (NshStart::Odt, Smoother::Odt)] {
                if o.nsh_start == which || o.nsh_start == NshStart::Best {
                    match smoother(kind, &mut *observe) {
                        Ok((m, r)) => {
                            rows.extend(r);
                            if interrupted.get() {
                                // Stopped in a warm start: its mesh so far is the result.
                                return finish(o.method, m, rows, Some(kind.name().into()), Vec::new(), failed_starts, Some(StopReason::Interrupted), None);
                            }
                            starts.push((kind.name().into(), m));
                        }
                        // A candidate warm start that fails is one candidate fewer; the input
                        // is always one. Asked for by name, its failure is the run's.
                        Err(e) if o.nsh_start == NshStart::Best => failed_starts.push((kind.name().into(), e.to_string())),
                        Err(e) => return Err(e),
                    }
                }
            }
            // dec-error knows the solution, so more candidates are Lloyd with spacings graded by
            // u's Hessian, `h ∝ |∇²u|^{-γ}`: a local descent of the DEC error barely regrades a
            // mesh (each flip is a jump of the field error), so the limit it reports is only as
            // low as its best start. `γ = 1/3` equidistributes u's interpolation error; the DEC
            // error's best grading can be stronger (holed square, 2k vertices, field L2:
            // 6.12e-4 from the input-graded Lloyd, 5.07e-4 from γ = 1/3, 4.82e-4 from h ∝ r).
            #[cfg(feature = "solver")]
            if let (Goal::DecError(goal), NshStart::Best) = (&o.goal, o.nsh_start) {
                for (name, gamma) in HESSIAN_GRADINGS {
                    let spacing = crate::dec::hessian_graded_spacing(mesh, &goal.problem, gamma);
                    let graded = SizingField::of(mesh, &super::sizing::Sizing::Values(spacing))
                        .map_err(|e| OptimizeError::Smoother(e.0))
                        .and_then(|f| smoother_in(Smoother::Lloyd, f.as_ref(), &mut *observe));
                    match graded {
                        Ok((m, r)) => {
                            rows.extend(r.into_iter().map(|row| IterRow { stage: name.into(), ..row }));
                            if interrupted.get() {
                                return finish(o.method, m, rows, Some(name.into()), Vec::new(), failed_starts, Some(StopReason::Interrupted), None);
                            }
                            starts.push((name.into(), m));
                        }
                        Err(e) => failed_starts.push((name.into(), e.to_string())),
                    }
                }
            }
            let mut start_energies = Vec::new();
            for (name, m) in &starts {
                start_energies.push((name.clone(), rank(m)?));
            }
            // The lowest positive objective; ties go to the earlier (input first). A negative
            // ★-HOT comes from signed boundary terms of near-flat triangles, not from a better
            // mesh, so such a start is never chosen over the input.
            //
            // With an angle floor, only the starts whose smallest angle is certainly at least
            // `min(floor, the input's)` are candidates (the input always is; a start asked
            // for by name is used if it is the only one): so the result's smallest angle is
            // at least `min(floor, the input's)`.
            let eligible: Vec<bool> = match o.angle_floor_deg {
                None => vec![true; starts.len()],
                Some(floor) => {
                    let lower = |m: &LabeledMesh| {
                        let a = super::log::angles(m);
                        if a.inverted == 0 { a.min_deg - a.min_bound } else { f64::NEG_INFINITY }
                    };
                    let need = floor.min(lower(mesh));
                    let fits: Vec<bool> = starts.iter().map(|(_, m)| lower(m) >= need).collect();
                    if fits.contains(&true) { fits } else { vec![true; starts.len()] }
                }
            };
            let ok = |i: usize| eligible[i] && start_energies[i].1 > 0.0;
            let first = (0..starts.len()).find(|&i| eligible[i]).unwrap_or(0);
            let best = (0..starts.len()).fold(first, |b, i| {
                let (ei, eb) = (start_energies[i].1, start_energies[b].1);
                if ok(i) && (!ok(b) || ei < eb) { i } else { b }
            });
            // nsh descends from the best start. dec-error, a reference rather than a mesher,
            // descends from every candidate and keeps the lowest end: its descent stalls at the
            // first flip that would raise the error, so the lowest start is not the lowest end
            // (holed square, 2k: the γ = 1/3 start is lower, the γ = 1/2 start ends lower).
            let order: Vec<usize> = if o.method == Method::DecError {
                std::iter::once(best).chain((0..starts.len()).filter(|&i| i != best && ok(i))).collect()
            } else {
                vec![best]
            };
            let mut kept: Option<(usize, HotLoopResult)> = None;
            for i in order {
                let r = hot_loop_until(&starts[i].1, &loop_options, &mut *observe)?;
                refuse_runaway(&loop_options, r.initial_energy, r.final_energy)?;
                let stage = (o.method == Method::DecError).then(|| format!("dec-error from {}", starts[i].0));
                rows.extend(r.history.iter().map(|h| IterRow { stage: stage.clone().unwrap_or_else(|| h.row.stage.clone()), ..h.row.clone() }));
                let stop = r.reason == StopReason::Interrupted;
                if kept.as_ref().is_none_or(|(_, k)| r.final_energy < k.final_energy) {
                    kept = Some((i, r));
                }
                if stop {
                    break;
                }
            }
            let (i, r) = kept.expect("the best start is always descended from");
            let name = starts.swap_remove(i).0;
            finish(o.method, r.mesh, rows, Some(name), start_energies, failed_starts, Some(r.reason), Some(r.final_energy))
        }
    }
}
