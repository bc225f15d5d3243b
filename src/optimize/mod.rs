//! The \[H\]/\[M\] mesh optimization loop ([SPEC §6](crate::docs::spec), \[M\] §2), \[N\]'s `nsh` and the classical
//! smoothers, behind [`optimize`]:
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::optimize::study_meshes::{study_mesh, StudyMesh};
//! use hotmesh::optimize::{optimize, Method, MethodOptions};
//!
//! let mesh = study_mesh(StudyMesh::JitteredGrid, 80, 1).expect("a generated mesh");
//! let mut options = MethodOptions::new(Method::Nsh, EnergySpec::formula(Star::Star1));
//! options.iters = 5;
//! let result = optimize(&mesh, &options, &mut |_row| {})?;
//! assert!(result.final_energy < result.initial_energy);
//! println!("nsh from the {:?} start: {} -> {}", result.start, result.initial_energy, result.final_energy);
//! # Ok::<(), hotmesh::optimize::OptimizeError>(())
//! ```
//!
//! The loop, [`hot_loop`] (what the `hot` method runs):
//!
//! ```text
//! repeat
//!   positions: direction d^x at (x^n, w^n); α by a strong Wolfe line search on M'
//!   (the labeled abstract triangulation: same connectivity, moved labels); rebuild → M''
//!   weights:   direction d^w at (x^{n+1}, w^n); β by the same line search; rebuild
//! until converged
//! ```
//!
//! # Choices (documented, all in [`HotLoopOptions`])
//!
//! - **Direction.** L-BFGS (memory 7, Nocedal–Wright Alg. 7.4), one memory per block
//!   (positions, weights). Both memories are **cleared whenever re-triangulation changes the
//!   connectivity**: the energy is then a different function of the labels. An empty memory
//!   gives steepest descent, which is also the fallback when the L-BFGS direction is not a
//!   descent direction or its line search fails. [`Direction::SteepestDescent`] forces it.
//! - **Line search.** Strong Wolfe, `c1 = 1e-4`, `c2 = 0.9` (the usual quasi-Newton values),
//!   bracketing + zoom with safeguarded cubic interpolation ([`line_search`]). The step is
//!   capped so that no vertex moves more than `max_displacement` mean edge lengths (a weight
//!   no more than `max_displacement` squared mean edge lengths) in one search: the formula
//!   family can go to −∞ on inverted meshes (\[M\] Fig. 3.1), and the cap keeps the search finite.
//!   First trial: `α = 1` with L-BFGS memory, else the step that moves the fastest vertex by
//!   `0.1` mean edge lengths.
//! - **Undefined trial points are `+∞`**: a zero-area triangle (energy error), a free interior
//!   vertex leaving the initial convex hull (`confine_to_hull`, default on: moving out would
//!   change the domain), and, when `allow_inversion` is off, any clockwise triangle. With
//!   `allow_inversion` on (default, as in \[H\]/\[M\]), `M'` may be inverted and the energy is
//!   the extrapolation of the chosen family.
//! - **Convergence** after a full iteration (positions then weights), in this order:
//!   the relative energy change `|E_n − E_{n+1}| / |E_n| < tol` (default 1e-9); every block's
//!   scaled gradient `‖g‖_∞ ℓ^k / |E| ≤ gtol` (default 1e-10; `ℓ` the initial mean edge
//!   length, `k` = 1 for positions, 2 for weights); no block found a step with sufficient
//!   decrease; `max_iters`.
//! - **Fixed vertices** default to every boundary vertex (of the input and of its regular
//!   triangulation). Their weights stay fixed too (`fix_boundary_weights`, default on): free
//!   boundary weights let the signed boundary terms run the energy negative (−1.75 on 2,000
//!   uniform random points, with 262 hidden vertices).
//! - **Objective** ([`Objective`]): \[H\]'s extrapolation `f(M')`, or \[N\]'s `E_RT`, the energy of
//!   the re-triangulated trial point. With `E_RT` the L-BFGS memories are kept across flips
//!   (it is one function of the labels, continuous across a flip by C15), and the line search
//!   falls back to Armijo backtracking where the strong Wolfe search fails at a kink.
//! - **Determinism.** Energies and gradients come from the deterministic assembly of
//!   [`crate::grad::gradient`]; trial points are `x₀ + α d` componentwise; nothing depends on
//!   the thread count or on hashing order.
//!
//! Every step is recorded ([`StepRecord`]): the objective on `M`, on `M'` and on `M''`, the
//! yardstick ★-HOT (formula, signed boundary) on the same three meshes, the repair report,
//! step length, gradient norm. This is what claim C14 is measured from (`study::c14_runs`).

// `!(x < 0.0)` is deliberate throughout: it is true for NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod cells;
pub mod graded;
mod lbfgs;
pub mod line_search;
pub mod log;
pub mod method;
pub mod moves;
pub mod retri;
pub mod sizing;
pub mod smooth;
pub mod study_meshes;
pub mod tri;

pub use line_search::WolfeParams;
pub use log::IterRow;
pub use method::{optimize, optimize_until, Method, MethodOptions, MethodResult, NshStart};
pub use moves::MoveOptions;
pub use retri::Retriangulator;

use crate::energy::{energy, EnergyError, EnergySpec};
use crate::grad::{gradient, Gradient, GradientMethod, Wrt};
use crate::mesh::{LabeledMesh, Labels, VertexId};
use crate::predicates::orient2d;
use crate::regular::{convex_hull, repair, RegularError, RepairReport};
use line_search::SearchRule;
use std::time::Instant;
use lbfgs::{dot, Lbfgs};
use serde::Serialize;
use std::cmp::Ordering;

/// How the descent direction is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// Along minus the gradient.
    SteepestDescent,
    /// L-BFGS with this many curvature pairs, restarted after every re-triangulation that
    /// changes the connectivity.
    Lbfgs {
        /// The number of curvature pairs kept.
        memory: usize,
    },
    /// Truncated Newton: the step solves `H d = −g` by conjugate gradients, at most `max_cg`
    /// Hessian-vector products, stopped early where the residual is a tenth of `|g|` or the
    /// curvature is not positive (then the last iterate, or `−g` at the first). The products are
    /// exact (`grad::hvp`, forward duals over the adjoint) for the plain energy, central
    /// differences of two gradients for a sizing-weighted or DEC-error objective.
    NewtonCg {
        /// The most Hessian-vector products per step.
        max_cg: usize,
    },
}

/// Which vertices keep their positions.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FixedVertices {
    /// Every boundary vertex of the input mesh and of its regular triangulation.
    Boundary,
    /// Every vertex moves (the domain may change).
    Nothing,
    /// Exactly these (`mask[v]` = vertex `v` is fixed).
    Mask(Vec<bool>),
}

/// What [`hot_loop`] does. [`HotLoopOptions::new`] gives the documented defaults.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HotLoopOptions {
    /// The energy minimized (star, family f or t, boundary policy, normalization).
    pub spec: EnergySpec,
    /// The energy every record also reports on M, M', M'': by default ★-HOT as \[H\] computes
    /// it (formula, signed boundary) with the same star and normalization.
    pub yardstick: EnergySpec,
    /// Which vertices stay where they are.
    pub fixed: FixedVertices,
    /// Whether the positions move.
    pub optimize_positions: bool,
    /// Whether the weights move.
    pub optimize_weights: bool,
    /// Also keep the weights of fixed vertices.
    pub fix_boundary_weights: bool,
    /// The iteration cap.
    pub max_iters: usize,
    /// Relative energy change per iteration below which the loop has converged.
    pub tol: f64,
    /// Scaled gradient norm below which a block is stationary.
    pub gtol: f64,
    /// Re-triangulate (regular::repair) after every step. `false` keeps the connectivity.
    pub retriangulate: bool,
    /// How the descent direction is chosen.
    pub direction: Direction,
    /// `c1`, `c2`, evaluation budget (`alpha_max` is set per search from `max_displacement`).
    pub wolfe: WolfeParams,
    /// Largest move of one vertex in one line search, in initial mean edge lengths.
    pub max_displacement: f64,
    /// Whether a trial point may have clockwise triangles.
    pub allow_inversion: bool,
    /// Whether a free interior vertex may leave the initial convex hull.
    pub confine_to_hull: bool,
    /// A quality floor in degrees (E_RT objective only): a trial point whose smallest angle is
    /// not certainly at least the floor (the angle's lower bound, [`log::angles`]) is undefined
    /// to the line search, and connectivity moves that would break it are not taken. A start
    /// below the floor keeps its own smallest angle as the floor, so the run never makes the
    /// worst triangle worse than its start or the floor. `None`: no floor (the DEC-error
    /// objective then accepts slivers where they lower the error).
    pub angle_floor_deg: Option<f64>,
    /// What the line search evaluates: the extrapolation on M' (\[H\]) or E_RT (\[N\]).
    pub objective: Objective,
    /// How M'' is made from moved labels.
    pub retriangulator: Retriangulator,
    /// \[N\]'s connectivity moves after each iteration (`None`: no moves).
    pub moves: Option<MoveOptions>,
    /// What is minimized: the energy `spec` (default) or the DEC error of a problem.
    pub goal: Goal,
    /// A sizing field the energy honours: `Σ_Δ ρ(c_Δ) E_Δ` with `ρ = (h_ref/h)⁴`
    /// ([`crate::grad::density_weighted_gradient`]); `None`: the plain energy.
    pub sizing: Option<sizing::SharedSizing>,
}

/// The function the loop minimizes.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Goal {
    /// The energy of [`HotLoopOptions::spec`].
    Energy,
    /// The DEC error of a problem with a known solution ([`crate::dec::dec_error()`]), with its
    /// adjoint gradient: the reference `dec-error` method, not a mesher (it knows the solution).
    #[cfg(feature = "solver")]
    DecError(crate::dec::DecErrorGoal),
}

/// What the line search sees at a trial point `x + α d`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// `f(M')`: the moved labels on the current connectivity, extrapolated (\[H\], \[M\] §2).
    /// M'' is made after the search.
    Extrapolated,
    /// `E_RT(x, w) = E(RT(x, w))`: the trial point is re-triangulated before it is evaluated,
    /// so a step can cross flip thresholds (\[N\]'s "recompute just beyond the flip"). E_RT has
    /// kinks at flips; the search accepts them (see [`line_search`]).
    Regular,
}

impl HotLoopOptions {
    /// The defaults for the energy `spec`: L-BFGS, positions then weights, boundary fixed.
    pub fn new(spec: EnergySpec) -> Self {
        HotLoopOptions {
            spec,
            yardstick: EnergySpec::formula(spec.star).normalized(spec.normalization),
            fixed: FixedVertices::Boundary,
            optimize_positions: true,
            optimize_weights: true,
            fix_boundary_weights: true,
            max_iters: 100,
            tol: 1e-9,
            gtol: 1e-10,
            retriangulate: true,
            direction: Direction::Lbfgs { memory: 7 },
            wolfe: WolfeParams::default(),
            max_displacement: 1.0,
            allow_inversion: true,
            confine_to_hull: true,
            angle_floor_deg: None,
            objective: Objective::Extrapolated,
            retriangulator: Retriangulator::ConvexHull,
            moves: None,
            goal: Goal::Energy,
            sizing: None,
        }
    }
}

impl Default for HotLoopOptions {
    fn default() -> Self {
        Self::new(EnergySpec::formula(crate::energy::Star::Star1))
    }
}

/// The two blocks of variables, stepped in turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Block {
    /// The positions of the free vertices.
    Positions,
    /// The weights of the free vertices.
    Weights,
}

/// Which direction a step used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StepDirection {
    /// Along minus the gradient.
    SteepestDescent,
    /// L-BFGS.
    Lbfgs,
    /// Truncated Newton (conjugate gradients on `H d = −g`).
    NewtonCg,
    /// No step: the block is stationary (`gtol`) or no step with sufficient decrease exists.
    None,
}

/// One line search and the re-triangulation after it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepRecord {
    /// Which block of variables the step moved.
    pub block: Block,
    /// The objective on M (the current mesh): `φ(0)`.
    pub energy_before: f64,
    /// The objective on M' (same connectivity, moved labels): `φ(α)`, the extrapolation.
    pub energy_trial: f64,
    /// The objective on M'' (after re-triangulation; equal to `energy_trial` when nothing
    /// changed or in no-rebuild mode).
    pub energy_after: f64,
    /// The yardstick ★-HOT on M, M' (`f(M')`), M''.
    pub hot_before: f64,
    /// See `hot_before`.
    pub hot_trial: f64,
    /// See `hot_before`.
    pub hot_after: f64,
    /// The accepted step `α` (0 when no step was taken).
    pub step: f64,
    /// `φ'(0) = gᵀd`.
    pub dir_deriv: f64,
    /// `φ'(α)` at the accepted step.
    pub final_deriv: f64,
    /// `‖g‖₂` over the free variables of this block, on M.
    pub grad_norm: f64,
    /// The largest vertex move (positions) or weight change (weights) of the step.
    pub max_change: f64,
    /// How its direction was chosen.
    pub direction: StepDirection,
    /// Energy+gradient evaluations of the line search(es).
    pub evals: usize,
    /// Both strong Wolfe conditions hold at the accepted step.
    pub strong_wolfe: bool,
    /// Which rule accepted the step.
    pub rule: SearchRule,
    /// What the search evaluated; the sufficient-decrease condition holds on `energy_trial`
    /// (extrapolated) or on `energy_after` (`E_RT`).
    pub objective: Objective,
    /// Flips of the re-triangulation that made M''.
    pub flips: usize,
    /// Clockwise or flat triangles of M'.
    pub inverted_trial: usize,
    /// The repair that produced M'' (`None` in no-rebuild mode).
    pub repair: Option<RepairReport>,
    /// Whether M'' has other triangles than M'.
    pub topology_changed: bool,
    /// Hidden vertices of M''.
    pub hidden: usize,
    /// A rigorous bound on `energy_trial` against the exact value of what it evaluates
    /// ([`log::energy_bound`]), where M' is not the mesh the step returns (else the loop takes
    /// the iteration's `after` bound, see `trial_on_result`); `None` for the DEC error.
    pub trial_bound: Option<f64>,
    /// Whether M' is the mesh the step returns, so that `energy_trial` is `energy_after` of the
    /// same mesh.
    pub trial_on_result: bool,
}

/// One iteration of the loop: a position step, then (optionally) a weight step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct IterationRecord {
    /// The iteration, from 0.
    pub iter: usize,
    /// Its position step and, if any, its weight step.
    pub steps: Vec<StepRecord>,
    /// The objective at the start and at the end of the iteration.
    pub energy_start: f64,
    /// See `energy_start`.
    pub energy_end: f64,
    /// The connectivity moves after the steps (`None` when moves are off).
    pub moves: Option<moves::MoveReport>,
    /// The log row of the iteration.
    pub row: IterRow,
}

/// Why the loop stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// The objective decreased by less than `ftol` relatively.
    RelativeDecrease,
    /// The gradient norm fell below `gtol`.
    GradientNorm,
    /// No step of sufficient decrease exists along the direction.
    LineSearchFailed,
    /// The iteration cap was reached.
    MaxIterations,
    /// A smoother's largest move fell below its tolerance ([`smooth::SmoothOptions::tol`]).
    MoveTolerance,
    /// The observer asked to stop (a user's Ctrl-C, through the Python package).
    Interrupted,
}

/// What a run reports to as it goes. Each answer is `Continue` (go on) or `Break` (stop after
/// this iteration, [`StopReason::Interrupted`], the result then being the mesh reached so far).
/// A closure `FnMut(&IterRow) -> ControlFlow<()>` is one: it sees the rows and nothing else
/// (name the argument's type, `|row: &IterRow| ...`: passed as a trait object, a closure's
/// argument lifetime is not inferred).
pub trait Observe {
    /// Every log row, as it is made.
    fn row(&mut self, row: &IterRow) -> std::ops::ControlFlow<()>;
    /// An iteration that makes no row (a smoother's, with `log_every` above 1): only the chance
    /// to stop, so that a user's Ctrl-C is heard between any two iterations. Where it asks to
    /// stop, the iteration is logged after all, and its row is the run's last.
    fn unlogged(&mut self) -> std::ops::ControlFlow<()> {
        std::ops::ControlFlow::Continue(())
    }
}

impl<F: FnMut(&IterRow) -> std::ops::ControlFlow<()>> Observe for F {
    fn row(&mut self, row: &IterRow) -> std::ops::ControlFlow<()> {
        self(row)
    }
}

/// The observer a run takes ([`Observe`]).
pub type Observer<'a> = dyn Observe + 'a;

impl StopReason {
    /// Whether the stop is a convergence (decrease or gradient test), not a cap or a failure.
    pub fn converged(self) -> bool {
        matches!(self, StopReason::RelativeDecrease | StopReason::GradientNorm | StopReason::MoveTolerance)
    }
}

/// What a run of the loop returns: the mesh, every iteration and why it stopped.
#[derive(Clone, Debug)]
pub struct HotLoopResult {
    /// The final mesh (regular unless `retriangulate` is off).
    pub mesh: LabeledMesh,
    /// Every iteration.
    pub history: Vec<IterationRecord>,
    /// Whether `reason` is a convergence.
    pub converged: bool,
    /// Why the loop stopped.
    pub reason: StopReason,
    /// The repair that made the input regular before the first step.
    pub initial_repair: Option<RepairReport>,
    /// The objective and yardstick of the starting (repaired) mesh and of the final one.
    pub initial_energy: f64,
    /// The objective at the end.
    pub final_energy: f64,
    /// The yardstick ★-HOT at the start.
    pub initial_hot: f64,
    /// The yardstick ★-HOT at the end.
    pub final_hot: f64,
    /// Which vertices were fixed.
    pub fixed: Vec<bool>,
    /// Hidden vertices of the final mesh.
    pub hidden: Vec<usize>,
}

/// Why an optimization could not run or was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptimizeError {
    /// An energy or gradient evaluation failed.
    #[error("energy: {0}")]
    Energy(#[from] EnergyError),
    /// A regular triangulation failed.
    #[error("regular triangulation: {0}")]
    Regular(#[from] RegularError),
    /// Options that do not fit together, or do not fit the mesh (in words).
    #[error("invalid options: {0}")]
    Options(String),
    /// A smoother could not go on (its re-triangulation failed).
    #[error("{0}")]
    Smoother(String),
    /// A re-triangulation rejected the result.
    #[error("{0}")]
    Rejected(#[from] retri::Rejected),
    #[error(
        "{spec} went from {initial:e} to {last:e}: the descent ran the energy to zero or below, which \
         the signed boundary terms of a flattening boundary triangle allow on non-convex domains; \
         the mesh it reached is degenerate and was not written (use --boundary positive-only or interior)"
    )]
    /// A descent took a positive energy to zero or below (a signed boundary term ran away): refused, not written.
    Runaway {
        /// The energy at the start.
        initial: f64,
        /// The last energy reached.
        last: f64,
        /// The energy's name.
        spec: String,
    },
    /// A DEC solve of the dec-error objective failed.
    #[cfg(feature = "solver")]
    #[error("DEC error objective: {0}")]
    Dec(#[from] crate::dec::DecError),
}

/// Mean edge length: the length scale of steps and of the gradient tolerance.
pub(crate) fn mean_edge_length(mesh: &LabeledMesh) -> f64 {
    let topo = &mesh.topology;
    let (mut sum, mut n) = (0.0, 0usize);
    for &[a, b] in topo.edges() {
        let (p, q) = (mesh.point(a), mesh.point(b));
        sum += ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        n += 1;
    }
    if n == 0 || !(sum > 0.0) {
        1.0
    } else {
        sum / n as f64
    }
}

fn count_inverted(mesh: &LabeledMesh) -> usize {
    mesh.topology
        .triangles()
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| mesh.point(v));
            orient2d(a, b, c) != Ordering::Greater
        })
        .count()
}

/// `p` strictly inside the counter-clockwise convex polygon `hull`.
pub(crate) fn strictly_inside(hull: &[[f64; 2]], p: [f64; 2]) -> bool {
    hull.len() >= 3 && (0..hull.len()).all(|i| orient2d(hull[i], hull[(i + 1) % hull.len()], p) == Ordering::Greater)
}

/// The loop's objective at `mesh`: the energy of `opts.spec` (weighted by the sizing field when
/// there is one) or the DEC error.
pub(crate) fn objective_value(opts: &HotLoopOptions, mesh: &LabeledMesh) -> Result<f64, OptimizeError> {
    match (&opts.goal, &opts.sizing) {
        // The value of the gradient pass (not `energy`'s own kernel), so that it is the very
        // number the line search compares.
        (Goal::Energy, None) => Ok(gradient(mesh, &opts.spec, GradientMethod::Analytic, Wrt::Weights, None)?.value),
        (Goal::Energy, Some(field)) => {
            let density = |p: [f64; 2]| field.0.relative_density_and_gradient(p);
            Ok(crate::grad::density_weighted_gradient(mesh, &opts.spec, &density, Wrt::Weights, None)?.value)
        }
        #[cfg(feature = "solver")]
        (Goal::DecError(goal), _) => Ok(crate::dec::dec_error(mesh, goal)?),
    }
}

struct Ctx<'a> {
    opts: &'a HotLoopOptions,
    fixed: Vec<bool>,
    weight_fixed: Option<Vec<bool>>,
    /// Vertices that must stay strictly inside `hull`.
    confined: Vec<bool>,
    hull: Vec<[f64; 2]>,
    ell: f64,
    /// [`HotLoopOptions::angle_floor_deg`], lowered to the start's smallest angle.
    angle_floor: Option<f64>,
}

impl Ctx<'_> {
    /// [`log::energy_bound`] of the loop's objective: the energy, plain or sizing-weighted, has
    /// a bounded evaluation; the DEC error has none (`None`).
    fn objective_bound(&self, mesh: &LabeledMesh, value: f64) -> Option<f64> {
        if self.opts.goal != Goal::Energy {
            return None;
        }
        let density = self.opts.sizing.as_ref().map(|field| move |p: [f64; 2]| field.0.relative_density_and_gradient(p).0);
        log::energy_bound(mesh, &self.opts.spec, density.as_ref().map(|d| d as &dyn Fn([f64; 2]) -> f64), value)
    }
    fn wrt(block: Block) -> Wrt {
        match block {
            Block::Positions => Wrt::Positions,
            Block::Weights => Wrt::Weights,
        }
    }
    fn grad(&self, mesh: &LabeledMesh, block: Block) -> Result<(f64, Vec<f64>), OptimizeError> {
        let mask = match block {
            Block::Positions => Some(self.fixed.as_slice()),
            Block::Weights => self.weight_fixed.as_deref(),
        };
        let (value, grad_x, grad_w) = match &self.opts.goal {
            Goal::Energy => {
                let g: Gradient = match &self.opts.sizing {
                    None => gradient(mesh, &self.opts.spec, GradientMethod::Analytic, Self::wrt(block), mask)?,
                    Some(field) => {
                        let density = |p: [f64; 2]| field.0.relative_density_and_gradient(p);
                        crate::grad::density_weighted_gradient(mesh, &self.opts.spec, &density, Self::wrt(block), mask)?
                    }
                };
                (g.value, g.grad_x, g.grad_w)
            }
            #[cfg(feature = "solver")]
            Goal::DecError(goal) => {
                let mut g = crate::dec::dec_error_gradient(mesh, goal, Some(&self.fixed))?;
                if let Some(m) = &self.weight_fixed {
                    g.grad_w.iter_mut().zip(m).filter(|(_, f)| **f).for_each(|(d, _)| *d = 0.0);
                }
                (g.value, g.grad_x, g.grad_w)
            }
        };
        let flat = match block {
            Block::Positions => grad_x.iter().flat_map(|p| p.iter().copied()).collect(),
            Block::Weights => grad_w,
        };
        Ok((value, flat))
    }
    fn objective(&self, mesh: &LabeledMesh) -> Result<f64, OptimizeError> {
        objective_value(self.opts, mesh)
    }
    /// `H p` of the objective over `block` at `mesh`: exact for the plain energy, else a central
    /// difference of two gradients (a sizing-weighted energy or the DEC error has no HVP
    /// kernel), with the step `√u` of the block's scale along `p`.
    fn hessian_times(&self, mesh: &LabeledMesh, block: Block, p: &[f64]) -> Result<Vec<f64>, OptimizeError> {
        let mask = match block {
            Block::Positions => Some(self.fixed.as_slice()),
            Block::Weights => self.weight_fixed.as_deref(),
        };
        if self.opts.goal == Goal::Energy && self.opts.sizing.is_none() {
            return Ok(crate::grad::hvp(mesh, &self.opts.spec, p, Self::wrt(block), mask)?.hv);
        }
        let pmax = Self::max_change(block, p);
        if !(pmax > 0.0) {
            return Ok(vec![0.0; p.len()]);
        }
        let eps = f64::EPSILON.sqrt() * self.scale(block) / pmax;
        let x = Self::values(mesh, block);
        let at = |sign: f64| {
            let moved: Vec<f64> = x.iter().zip(p).map(|(xi, pi)| xi + sign * eps * pi).collect();
            self.grad(&Self::with_values(mesh, block, &moved), block).map(|(_, g)| g)
        };
        let (plus, minus) = (at(1.0)?, at(-1.0)?);
        Ok(plus.iter().zip(&minus).map(|(a, b)| (a - b) / (2.0 * eps)).collect())
    }

    /// The truncated Newton direction of [`Direction::NewtonCg`]: conjugate gradients on
    /// `H d = −g`, from `d = 0`.
    fn newton_direction(&self, mesh: &LabeledMesh, block: Block, g: &[f64], max_cg: usize) -> Result<Vec<f64>, OptimizeError> {
        let mut d = vec![0.0; g.len()];
        let mut r: Vec<f64> = g.iter().map(|x| -x).collect();
        let mut p = r.clone();
        let mut rr = dot(&r, &r);
        let stop = 1e-2 * rr; // |r| ≤ |g| / 10
        for k in 0..max_cg.max(1) {
            let hp = self.hessian_times(mesh, block, &p)?;
            let curvature = dot(&p, &hp);
            if !(curvature > 0.0) || !curvature.is_finite() {
                // Negative curvature: the model has no minimum along p. Keep what CG has (a
                // descent direction), or steepest descent before the first step.
                return Ok(if k == 0 { r } else { d });
            }
            let alpha = rr / curvature;
            for i in 0..d.len() {
                d[i] += alpha * p[i];
                r[i] -= alpha * hp[i];
            }
            let rr_next = dot(&r, &r);
            if rr_next <= stop {
                break;
            }
            let beta = rr_next / rr;
            for i in 0..p.len() {
                p[i] = r[i] + beta * p[i];
            }
            rr = rr_next;
        }
        Ok(d)
    }
    fn hot(&self, mesh: &LabeledMesh) -> f64 {
        energy::<f64>(mesh, &self.opts.yardstick).unwrap_or(f64::NAN)
    }
    fn values(mesh: &LabeledMesh, block: Block) -> Vec<f64> {
        match block {
            Block::Positions => mesh.labels.points.iter().flat_map(|p| p.iter().copied()).collect(),
            Block::Weights => mesh.labels.weights.clone(),
        }
    }
    fn with_values(mesh: &LabeledMesh, block: Block, x: &[f64]) -> LabeledMesh {
        let labels = match block {
            Block::Positions => Labels {
                points: x.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
                weights: mesh.labels.weights.clone(),
            },
            Block::Weights => Labels { points: mesh.labels.points.clone(), weights: x.to_vec() },
        };
        LabeledMesh { topology: mesh.topology.clone(), labels }
    }
    /// The largest per-vertex change of `d`.
    fn max_change(block: Block, d: &[f64]) -> f64 {
        match block {
            Block::Positions => d.chunks_exact(2).map(|c| c[0].hypot(c[1])).fold(0.0, f64::max),
            Block::Weights => d.iter().map(|x| x.abs()).fold(0.0, f64::max),
        }
    }
    fn scale(&self, block: Block) -> f64 {
        match block {
            Block::Positions => self.ell,
            Block::Weights => self.ell * self.ell,
        }
    }
    /// No triangle of `mesh` is inverted, and its smallest angle is certainly at or above
    /// the floor (true without a floor).
    fn meets_angle_floor(&self, mesh: &LabeledMesh) -> bool {
        self.angle_floor.is_none_or(|floor| {
            let a = log::angles(mesh);
            a.inverted == 0 && a.min_deg - a.min_bound >= floor
        })
    }
    /// Is the trial mesh admissible (else its energy is +∞)?
    fn admissible(&self, mesh: &LabeledMesh, block: Block) -> bool {
        if block == Block::Positions && self.opts.confine_to_hull {
            for (v, &c) in self.confined.iter().enumerate() {
                if c && !strictly_inside(&self.hull, mesh.labels.points[v]) {
                    return false;
                }
            }
        }
        self.opts.allow_inversion || count_inverted(mesh) == 0
    }
}

struct Memories {
    x: Lbfgs,
    w: Lbfgs,
}

impl Memories {
    fn get(&mut self, block: Block) -> &mut Lbfgs {
        match block {
            Block::Positions => &mut self.x,
            Block::Weights => &mut self.w,
        }
    }
}

/// A trial point of a line search: the mesh it evaluated (M' or RT of it), the gradient and
/// the re-triangulation that made it (E_RT only).
struct Trial {
    mesh: LabeledMesh,
    grad: Vec<f64>,
    retri: Option<retri::Retriangulated>,
}

impl Ctx<'_> {
    /// `φ(α)`, `φ'(α)` at the labels `x` of `block`, or `None` for an undefined point.
    fn evaluate(&self, mesh: &LabeledMesh, block: Block, x: &[f64], d: &[f64]) -> Option<(f64, f64, Trial)> {
        let moved = Ctx::with_values(mesh, block, x);
        let (trial, info) = match self.opts.objective {
            Objective::Extrapolated => {
                if !self.admissible(&moved, block) {
                    return None;
                }
                (moved, None)
            }
            Objective::Regular => {
                let (m, info) = self.opts.retriangulator.apply(mesh, &moved.labels).ok()?;
                if !self.meets_angle_floor(&m) {
                    return None;
                }
                (m, Some(info))
            }
        };
        let (v, g) = self.grad(&trial, block).ok()?;
        v.is_finite().then(|| (v, dot(&g, d), Trial { mesh: trial, grad: g, retri: info }))
    }
}

/// One line search on `block` from `mesh`, then (extrapolated objective) the re-triangulation.
fn step(ctx: &Ctx, mesh: &LabeledMesh, block: Block, mem: &mut Memories) -> Result<(StepRecord, LabeledMesh), OptimizeError> {
    let opts = ctx.opts;
    let (phi0, g0) = ctx.grad(mesh, block)?;
    let hot_before = ctx.hot(mesh);
    let grad_norm = dot(&g0, &g0).sqrt();
    let ginf = g0.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let mut rec = StepRecord {
        block,
        energy_before: phi0,
        energy_trial: phi0,
        energy_after: phi0,
        hot_before,
        hot_trial: hot_before,
        hot_after: hot_before,
        step: 0.0,
        dir_deriv: 0.0,
        final_deriv: 0.0,
        grad_norm,
        max_change: 0.0,
        direction: StepDirection::None,
        evals: 0,
        strong_wolfe: false,
        rule: SearchRule::None,
        objective: opts.objective,
        flips: 0,
        inverted_trial: count_inverted(mesh),
        repair: None,
        topology_changed: false,
        hidden: mesh.topology.unreferenced_vertices().len(),
        trial_bound: None,
        trial_on_result: true,
    };
    if ginf * ctx.scale(block) <= opts.gtol * phi0.abs().max(f64::MIN_POSITIVE) || ginf == 0.0 {
        return Ok((rec, mesh.clone()));
    }
    let x0 = Ctx::values(mesh, block);
    let mut found = None;
    let mut tries = 0;
    while found.is_none() && tries < 2 {
        tries += 1;
        // A direction whose line search failed is retried once as steepest descent.
        let direction = if tries > 1 { Direction::SteepestDescent } else { opts.direction };
        let memory = mem.get(block);
        let (mut d, mut kind) = match direction {
            Direction::Lbfgs { .. } if !memory.is_empty() => (memory.direction(&g0), StepDirection::Lbfgs),
            Direction::NewtonCg { max_cg } => (ctx.newton_direction(mesh, block, &g0, max_cg)?, StepDirection::NewtonCg),
            _ => (g0.iter().map(|x| -x).collect(), StepDirection::SteepestDescent),
        };
        let mut dphi0 = dot(&g0, &d);
        if !(dphi0 < 0.0) || !dphi0.is_finite() {
            memory.clear();
            d = g0.iter().map(|x| -x).collect();
            dphi0 = dot(&g0, &d);
            kind = StepDirection::SteepestDescent;
        }
        let dmax = Ctx::max_change(block, &d);
        if !(dmax > 0.0) {
            break;
        }
        let alpha_max = opts.max_displacement * ctx.scale(block) / dmax;
        let alpha_init = match kind {
            StepDirection::Lbfgs | StepDirection::NewtonCg => 1.0,
            _ => 0.1 * ctx.scale(block) / dmax,
        }
        .min(alpha_max);
        let params = WolfeParams { alpha_max, ..opts.wolfe };
        let eval = |a: f64| {
            let x: Vec<f64> = x0.iter().zip(&d).map(|(xi, di)| xi + a * di).collect();
            ctx.evaluate(mesh, block, &x, &d)
        };
        let outcome = line_search::search(phi0, dphi0, alpha_init, &params, opts.objective == Objective::Regular, eval);
        rec.evals += outcome.evals;
        match outcome.point {
            Some(p) => {
                rec.step = p.alpha;
                rec.dir_deriv = dphi0;
                rec.final_deriv = p.deriv;
                rec.energy_trial = p.value;
                rec.max_change = p.alpha * dmax;
                rec.direction = kind;
                rec.strong_wolfe = outcome.strong_wolfe;
                rec.rule = outcome.rule;
                let trial = p.payload;
                let s: Vec<f64> = d.iter().map(|di| p.alpha * di).collect();
                let y: Vec<f64> = trial.grad.iter().zip(&g0).map(|(a, b)| a - b).collect();
                if let Direction::Lbfgs { .. } = opts.direction {
                    memory.push(s, y);
                }
                found = Some((trial, s_labels(&x0, &d, p.alpha)));
            }
            None => {
                memory.clear();
                if kind == StepDirection::SteepestDescent {
                    break;
                }
            }
        }
    }
    let Some((trial, x)) = found else {
        return Ok((rec, mesh.clone()));
    };
    if opts.objective == Objective::Regular {
        // The search evaluated E_RT: the accepted point is M'' already. f(M') is the same
        // labels on the old connectivity, for the log ([M] §8 Q2).
        let moved = Ctx::with_values(mesh, block, &x);
        rec.energy_after = rec.energy_trial;
        // A log entry only (f(M'), [M] §8 Q1): the value alone, not a gradient pass.
        // With its bound from the same (bounded) pass; the bare pass where that fails.
        match log::bounded_energy(&moved, &opts.spec) {
            Some((value, bound)) => (rec.energy_trial, rec.trial_bound) = (value, Some(bound)),
            None => rec.energy_trial = energy::<f64>(&moved, &opts.spec).unwrap_or(f64::NAN),
        }
        rec.trial_on_result = false;
        rec.hot_trial = ctx.hot(&moved);
        rec.hot_after = ctx.hot(&trial.mesh);
        rec.inverted_trial = count_inverted(&moved);
        let info = trial.retri.unwrap_or(retri::Retriangulated { flips: 0, hidden: 0, changed: false, repair: None });
        rec.flips = info.flips;
        rec.topology_changed = info.changed;
        rec.repair = info.repair;
        rec.hidden = trial.mesh.topology.unreferenced_vertices().len();
        return Ok((rec, trial.mesh));
    }
    let trial = trial.mesh;
    rec.hot_trial = ctx.hot(&trial);
    rec.inverted_trial = count_inverted(&trial);
    if !opts.retriangulate {
        rec.energy_after = rec.energy_trial;
        rec.hot_after = rec.hot_trial;
        return Ok((rec, trial));
    }
    let (next, info) = match opts.retriangulator.apply(&trial, &trial.labels) {
        Ok(r) => r,
        // The domain re-triangulation cannot take this M' (a vertex would be hidden): no step.
        Err(_) => {
            rec.direction = StepDirection::None;
            rec.step = 0.0;
            rec.energy_trial = phi0;
            return Ok((rec, mesh.clone()));
        }
    };
    rec.topology_changed = info.changed;
    if info.changed {
        rec.trial_bound = ctx.objective_bound(&trial, rec.energy_trial);
        rec.trial_on_result = false;
    }
    rec.hidden = next.topology.unreferenced_vertices().len();
    rec.flips = info.flips;
    rec.repair = info.repair;
    if rec.topology_changed {
        // The extrapolated objective is a different function of the labels on the new
        // connectivity: curvature pairs from the old one say nothing about it.
        mem.x.clear();
        mem.w.clear();
        rec.energy_after = ctx.objective(&next)?;
        rec.hot_after = ctx.hot(&next);
    } else {
        rec.energy_after = rec.energy_trial;
        rec.hot_after = rec.hot_trial;
    }
    Ok((rec, next))
}

fn s_labels(x0: &[f64], d: &[f64], alpha: f64) -> Vec<f64> {
    x0.iter().zip(d).map(|(xi, di)| xi + alpha * di).collect()
}

/// The fixed-vertex mask of `opts.fixed` for `mesh` and its starting triangulation.
fn fixed_mask(opts: &HotLoopOptions, mesh: &LabeledMesh, current: &LabeledMesh) -> Result<Vec<bool>, OptimizeError> {
    let n = mesh.n_vertices();
    Ok(match &opts.fixed {
        FixedVertices::Boundary => {
            let (a, b) = (mesh.topology.boundary_vertex_mask(), current.topology.boundary_vertex_mask());
            a.iter().zip(&b).map(|(x, y)| x | y).collect()
        }
        FixedVertices::Nothing => vec![false; n],
        FixedVertices::Mask(m) if m.len() == n => m.clone(),
        FixedVertices::Mask(m) => {
            return Err(OptimizeError::Options(format!("fixed mask has {} entries for {n} vertices", m.len())));
        }
    })
}

/// Runs the optimization loop of [SPEC §6](crate::docs::spec) on `mesh` (see the module docs for every choice).
///
/// With `retriangulate` on, the input is first made regular, and every step ends on a
/// regular triangulation. Same input and options give the same bits.
pub fn hot_loop(mesh: &LabeledMesh, opts: &HotLoopOptions) -> Result<HotLoopResult, OptimizeError> {
    hot_loop_observed(mesh, opts, &mut |_| {})
}

/// [`hot_loop`], calling `observe` with every iteration's log row as it is made (the CLI
/// draws its progress bar from it).
pub fn hot_loop_observed(mesh: &LabeledMesh, opts: &HotLoopOptions, observe: &mut dyn FnMut(&IterRow)) -> Result<HotLoopResult, OptimizeError> {
    hot_loop_until(mesh, opts, &mut |row: &IterRow| {
        observe(row);
        std::ops::ControlFlow::Continue(())
    })
}

/// [`hot_loop_observed`] whose observer may stop the run ([`Observer`]).
pub fn hot_loop_until(mesh: &LabeledMesh, opts: &HotLoopOptions, observe: &mut Observer<'_>) -> Result<HotLoopResult, OptimizeError> {
    let start = Instant::now();
    if !opts.optimize_positions && !opts.optimize_weights {
        return Err(OptimizeError::Options("neither positions nor weights are optimized".into()));
    }
    if !(opts.wolfe.c1 > 0.0 && opts.wolfe.c1 < opts.wolfe.c2 && opts.wolfe.c2 < 1.0) {
        return Err(OptimizeError::Options(format!("need 0 < c1 < c2 < 1, got c1 = {}, c2 = {}", opts.wolfe.c1, opts.wolfe.c2)));
    }
    if opts.objective == Objective::Regular && !opts.retriangulate {
        return Err(OptimizeError::Options("the E_RT objective re-triangulates every trial point; it cannot keep the connectivity".into()));
    }
    if let Some(floor) = opts.angle_floor_deg {
        if opts.objective != Objective::Regular {
            // With the extrapolated objective the accepted mesh is re-triangulated after the
            // search, which the floor would not see.
            return Err(OptimizeError::Options("an angle floor needs the E_RT objective (nsh, dec-error)".into()));
        }
        if !(floor > 0.0 && floor < 60.0) {
            return Err(OptimizeError::Options(format!("the angle floor must lie strictly between 0 and 60 degrees, got {floor}")));
        }
    }
    let (mut current, initial_repair) = if opts.retriangulate {
        match opts.retriangulator {
            Retriangulator::ConvexHull => {
                let (r, rep) = repair(mesh)?;
                (r.mesh, Some(rep))
            }
            Retriangulator::Domain => (opts.retriangulator.apply(mesh, &mesh.labels)?.0, None),
        }
    } else {
        (mesh.clone(), None)
    };
    let fixed = fixed_mask(opts, mesh, &current)?;
    let n = mesh.n_vertices();
    let hull = convex_hull(&current.labels.points);
    let confined = (0..n).map(|v| !fixed[v] && strictly_inside(&hull, current.labels.points[v])).collect();
    let angle_floor = opts.angle_floor_deg.map(|floor| {
        let a = log::angles(&current);
        floor.min(a.min_deg - a.min_bound)
    });
    let ctx = Ctx {
        opts,
        weight_fixed: opts.fix_boundary_weights.then(|| fixed.clone()),
        fixed,
        confined,
        hull,
        ell: mean_edge_length(&current),
        angle_floor,
    };
    let memory = match opts.direction {
        Direction::Lbfgs { memory } => memory,
        Direction::SteepestDescent | Direction::NewtonCg { .. } => 0,
    };
    let mut mem = Memories { x: Lbfgs::new(memory), w: Lbfgs::new(memory) };
    let initial_energy = ctx.objective(&current)?;
    let initial_hot = ctx.hot(&current);
    let mut history = Vec::new();
    let mut reason = StopReason::MaxIterations;
    let blocks: Vec<Block> = [(opts.optimize_positions, Block::Positions), (opts.optimize_weights, Block::Weights)]
        .into_iter()
        .filter_map(|(on, b)| on.then_some(b))
        .collect();
    for iter in 0..opts.max_iters {
        let mut steps = Vec::with_capacity(2);
        for &block in &blocks {
            let (rec, next) = step(&ctx, &current, block, &mut mem)?;
            current = next;
            steps.push(rec);
        }
        let energy_start = steps[0].energy_before;
        let mut energy_end = steps[steps.len() - 1].energy_after;
        let move_report = match &opts.moves {
            Some(mo) => {
                let (next, mut rep) = moves::apply_moves(&current, &ctx.fixed, &opts.spec, opts.retriangulator, mo)?;
                if rep.accepted() > 0 && !ctx.meets_angle_floor(&next) {
                    // The moves together break the floor: none is taken.
                    rep.reject_all();
                }
                if rep.accepted() > 0 {
                    current = next;
                    energy_end = rep.energy_after;
                    // The vertex set moved: the curvature pairs are stale.
                    mem.x.clear();
                    mem.w.clear();
                }
                Some(rep)
            }
            None => None,
        };
        let stationary = steps.iter().all(|s| s.direction == StepDirection::None && s.evals == 0);
        let stuck = steps.iter().all(|s| s.direction == StepDirection::None);
        let mut row = iteration_row(iter, &steps, move_report.as_ref(), &current, energy_start, energy_end, ctx.ell, start);
        row.after_bound = ctx.objective_bound(&current, energy_end);
        // M' of the last step is the iteration's mesh when the step kept its connectivity and
        // no move followed: its bound is the one just computed.
        let moved_something = move_report.as_ref().is_some_and(|r| r.accepted() > 0);
        if steps.last().is_some_and(|s| s.trial_on_result) && !moved_something {
            row.trial_bound = row.after_bound;
        }
        let interrupted = observe.row(&row).is_break();
        history.push(IterationRecord { iter, steps, energy_start, energy_end, moves: move_report, row });
        if interrupted {
            reason = StopReason::Interrupted;
            break;
        }
        let rel = (energy_start - energy_end).abs() / energy_start.abs().max(f64::MIN_POSITIVE);
        if moved_something {
            continue;
        }
        if stationary {
            reason = StopReason::GradientNorm;
            break;
        }
        if stuck {
            reason = StopReason::LineSearchFailed;
            break;
        }
        if rel < opts.tol {
            reason = StopReason::RelativeDecrease;
            break;
        }
    }
    let final_energy = ctx.objective(&current)?;
    let final_hot = ctx.hot(&current);
    let hidden = current.topology.unreferenced_vertices().iter().map(|v: &VertexId| v.index()).collect();
    Ok(HotLoopResult {
        mesh: current,
        history,
        converged: reason.converged(),
        reason,
        initial_repair,
        initial_energy,
        final_energy,
        initial_hot,
        final_hot,
        fixed: ctx.fixed,
        hidden,
    })
}

#[allow(clippy::too_many_arguments)]
fn iteration_row(
    iter: usize,
    steps: &[StepRecord],
    moves: Option<&moves::MoveReport>,
    mesh: &LabeledMesh,
    energy: f64,
    after: f64,
    ell: f64,
    start: Instant,
) -> IterRow {
    let by = |b: Block| steps.iter().find(|s| s.block == b);
    let rule = by(Block::Positions).or(steps.first()).map_or(SearchRule::None, |s| s.rule);
    IterRow {
        stage: if moves.is_some() { "nsh" } else { "hot" }.into(),
        iter,
        energy,
        trial: steps.last().map_or(energy, |s| s.energy_trial),
        after,
        flips: steps.iter().map(|s| s.flips).sum(),
        collapses: moves.map_or(0, |m| m.collapses),
        removals: moves.map_or(0, |m| m.removals),
        insertions: moves.map_or(0, |m| m.insertions),
        step_x: by(Block::Positions).map_or(0.0, |s| s.step),
        step_w: by(Block::Weights).map_or(0.0, |s| s.step),
        search: rule.name().into(),
        grad_norm: steps.iter().map(|s| s.grad_norm * s.grad_norm).sum::<f64>().sqrt(),
        max_move: by(Block::Positions).map_or(0.0, |s| s.max_change) / ell,
        hidden: mesh.topology.unreferenced_vertices().len(),
        vertices: mesh.n_vertices(),
        wall_s: start.elapsed().as_secs_f64(),
        trial_bound: steps.last().and_then(|s| s.trial_bound),
        ..Default::default()
    }
    .with_angles(log::angles(mesh))
}
