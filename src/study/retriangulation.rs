//! \[M\] §8 questions 1–3 at scale, for every method of `optimize --method`, on the study meshes
//! (a jittered grid, a random Delaunay square, an L-shape) of 1k–10k vertices. The 40-point
//! version with the C14 bookkeeping is [`super::c14_runs`].
//!
//! - **Q1** (does re-triangulation lower the energy?): over every iteration whose steps flipped
//!   edges, how often the energy after re-triangulation `E(M'')` is above the extrapolated
//!   `f(M')` the line search saw, and how often below (`hot` and `nsh`; the smoothers take no
//!   line search).
//! - **Q2** (the formula or the theory extrapolation?): `hot` and `nsh` driven once by the
//!   formula family `f` (signed boundary) and once by the theory family `t`, both judged by the
//!   same yardstick: ★1-HOT (formula, signed, no normalization) and the DEC Poisson error of
//!   the final mesh.
//! - **Q3** (how many local minima?): each method from `perturbations` perturbed copies of the
//!   input (every free vertex moved by up to `magnitude` mean edge lengths, seeded), counting
//!   the distinct final energies (relative gap above `distinct_tol`) and how far apart they are
//!   in ★1-HOT and in the Poisson L2 error.
//!
//! Every final mesh is judged by `optimize_compare::judge`, the same function as the
//! `optimize-study` table.
//!
//! ```no_run
//! use hotmesh::optimize::{study_meshes::StudyMesh, Method};
//! use hotmesh::study::retriangulation::{run_retriangulation_study, RetriangulationOptions};
//! let o = RetriangulationOptions { meshes: vec![StudyMesh::JitteredGrid], sizes: vec![1000], methods: vec![Method::Nsh, Method::Lloyd], ..RetriangulationOptions::default() };
//! let report = run_retriangulation_study(&o)?;
//! println!("{} runs in {:.1} s", report.runs.len(), report.wall_s);
//! # Ok::<(), hotmesh::Failure>(())
//! ```

use super::optimize_compare::{judge, CompareRow};
use crate::dec::Manufactured;
use crate::energy::{EnergySpec, Star};
use crate::mesh::{LabeledMesh, Labels};
use crate::optimize::study_meshes::{study_mesh, StudyMesh};
use crate::optimize::{optimize, IterRow, Method, MethodOptions, Retriangulator};
use crate::progress::Progress;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

/// What `run_retriangulation_study` runs: meshes × sizes × methods, each from the input and from perturbed copies.
#[derive(Clone, Debug, Serialize)]
pub struct RetriangulationOptions {
    /// The study meshes.
    pub meshes: Vec<StudyMesh>,
    /// Vertex counts of each mesh.
    pub sizes: Vec<usize>,
    /// The methods of `optimize --method` that run.
    pub methods: Vec<Method>,
    /// Iterations of `hot`/`nsh`, and of the smoothers.
    pub iters: usize,
    /// Perturbed copies of each input (Q3).
    pub perturbations: usize,
    /// How far each free vertex moves in a copy, in mean edge lengths.
    pub magnitude: f64,
    /// Relative gap above which two final energies count as distinct minima.
    pub distinct_tol: f64,
    /// The seed of the meshes and the perturbations.
    pub seed: u64,
    /// The manufactured Poisson problem that judges each final mesh.
    pub problem: Manufactured,
    /// Told one step per optimizer run (silent by default).
    #[serde(skip)]
    pub progress: Progress,
}

impl Default for RetriangulationOptions {
    fn default() -> Self {
        RetriangulationOptions {
            meshes: vec![StudyMesh::JitteredGrid, StudyMesh::RandomSquare, StudyMesh::UnitLShape],
            sizes: vec![1000, 4000, 10000],
            methods: Method::ALL.to_vec(),
            iters: 20,
            perturbations: 3,
            magnitude: 0.1,
            distinct_tol: 1e-6,
            seed: 1,
            problem: Manufactured::SinSin,
            progress: Progress::silent(),
        }
    }
}

/// One optimizer run: what its log says about Q1 and how its final mesh is judged.
#[derive(Clone, Debug, Serialize)]
pub struct RunRow {
    /// The study mesh's name.
    pub mesh: String,
    /// Vertices of the mesh.
    pub vertices: usize,
    /// The method.
    pub method: String,
    /// The family that drove the run: "f" (formula) or "t" (theory); "-" for the smoothers.
    pub driven_by: String,
    /// The start: 0 for the input, k for the k-th perturbed copy.
    pub start: usize,
    /// Iterations of the method itself (warm-start rows not counted) that flipped edges.
    pub flipping_iterations: usize,
    /// Of those, the ones where `E(M'') > f(M')` (re-triangulation raised the energy).
    pub raised: usize,
    /// … and where `E(M'') < f(M')`.
    pub lowered: usize,
    /// The final mesh, judged as `optimize-study` judges it.
    pub judged: CompareRow,
}

/// Q3 for one (mesh, size, method): the final states of every start.
#[derive(Clone, Debug, Serialize)]
pub struct MinimaRow {
    /// The study mesh's name.
    pub mesh: String,
    /// Vertices of the mesh.
    pub vertices: usize,
    /// The method.
    pub method: String,
    /// Starts run (the input and its perturbed copies).
    pub starts: usize,
    /// Distinct final energies among them.
    pub distinct: usize,
    /// The lowest final ★1-HOT.
    pub hot1_min: f64,
    /// The highest final ★1-HOT.
    pub hot1_max: f64,
    /// The lowest final Poisson L2 error.
    pub l2_min: f64,
    /// The highest final Poisson L2 error.
    pub l2_max: f64,
}

impl MinimaRow {
    /// `(max − min) / min` of the final ★1-HOT.
    pub fn hot1_spread(&self) -> f64 {
        (self.hot1_max - self.hot1_min) / self.hot1_min.abs()
    }
    /// `(max − min) / min` of the final Poisson L2 error.
    pub fn l2_spread(&self) -> f64 {
        (self.l2_max - self.l2_min) / self.l2_min.abs()
    }
}

/// What `run_retriangulation_study` found: every run and the Q3 minima.
#[derive(Clone, Debug, Serialize)]
pub struct RetriangulationReport {
    /// The options it ran with.
    pub options: RetriangulationOptions,
    /// Every run.
    pub runs: Vec<RunRow>,
    /// Q3, one row per (mesh, size, method).
    pub minima: Vec<MinimaRow>,
    /// The crate version that produced it.
    pub version: String,
    /// Wall time of the whole study, in seconds.
    pub wall_s: f64,
}

/// Q1 counts from a run's log: the method's own iterations that flipped edges.
fn q1_counts(rows: &[IterRow], method: Method) -> (usize, usize, usize) {
    if !matches!(method, Method::Hot | Method::Nsh) {
        return (0, 0, 0); // the smoothers have no f(M'): no line search on an extrapolation
    }
    let own: Vec<&IterRow> = rows.iter().filter(|r| r.stage == method.name() && r.flips > 0).collect();
    let raised = own.iter().filter(|r| r.after > r.trial).count();
    let lowered = own.iter().filter(|r| r.after < r.trial).count();
    (own.len(), raised, lowered)
}

/// A perturbed copy of `mesh`: every free vertex moved by up to `magnitude · ell` in each
/// coordinate, re-triangulated in the domain. A draw that folds a triangle is redrawn at half
/// the magnitude (at most 8 times; then the input itself).
fn perturbed(mesh: &LabeledMesh, fixed: &[bool], magnitude: f64, rng: &mut ChaCha8Rng) -> LabeledMesh {
    let ell = crate::optimize::mean_edge_length(mesh);
    let mut m = magnitude;
    for _ in 0..8 {
        let mut labels: Labels = mesh.labels.clone();
        for (v, p) in labels.points.iter_mut().enumerate() {
            if !fixed[v] {
                p[0] += m * ell * rng.random_range(-1.0..1.0);
                p[1] += m * ell * rng.random_range(-1.0..1.0);
            }
        }
        if let Ok((out, _)) = Retriangulator::Domain.apply(mesh, &labels) {
            return out;
        }
        m *= 0.5;
    }
    mesh.clone()
}

/// The number of distinct values: sorted, a new one wherever the relative gap to the previous
/// exceeds `tol`.
fn distinct(values: &[f64], tol: f64) -> usize {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.windows(2).filter(|w| (w[1] - w[0]) > tol * w[0].abs().max(w[1].abs())).count() + usize::from(!v.is_empty())
}

/// Runs the study (see the module docs).
pub fn run_retriangulation_study(o: &RetriangulationOptions) -> Result<RetriangulationReport, crate::Failure> {
    let start = Instant::now();
    let families = |m: Method| -> Vec<(&'static str, EnergySpec)> {
        // A smoother is driven by no energy, so it runs once; the HOT methods run on each family.
        if m.smoother().is_some() {
            vec![("-", EnergySpec::formula(Star::Star1))]
        } else {
            vec![("f", EnergySpec::formula(Star::Star1)), ("t", EnergySpec::theory(Star::Star1))]
        }
    };
    let total: usize = o.meshes.len() * o.sizes.len() * o.methods.iter().map(|&m| families(m).len() + o.perturbations).sum::<usize>();
    o.progress.begin(total as u64, "retriangulation study");
    let mut runs = Vec::new();
    let mut minima = Vec::new();
    for &kind in &o.meshes {
        for &n in &o.sizes {
            let input = study_mesh(kind, n, o.seed)?;
            let fixed = input.topology.boundary_vertex_mask();
            let mut rng = ChaCha8Rng::seed_from_u64(o.seed ^ (n as u64).rotate_left(17));
            let starts: Vec<LabeledMesh> = (0..o.perturbations).map(|_| perturbed(&input, &fixed, o.magnitude, &mut rng)).collect();
            for &method in &o.methods {
                let run = |start_index: usize, mesh: &LabeledMesh, driven_by: &str, spec: EnergySpec| -> Result<RunRow, String> {
                    o.progress.relabel(&format!("{} {n} {} {driven_by} start {start_index}", kind.name(), method.name()));
                    let mut mo = MethodOptions::new(method, spec);
                    mo.iters = o.iters;
                    mo.smooth.iters = o.iters;
                    let t0 = Instant::now();
                    let r = optimize(mesh, &mo, &mut |_| {}).map_err(|e| format!("{} {n} {}: {e}", kind.name(), method.name()))?;
                    let time = t0.elapsed().as_secs_f64();
                    let (flipping_iterations, raised, lowered) = q1_counts(&r.rows, method);
                    let judged = judge(kind.name(), method.name(), &r.mesh, time, r.rows.len(), r.start.clone(), o.problem);
                    o.progress.advance(1);
                    Ok(RunRow { mesh: kind.name().into(), vertices: input.n_vertices(), method: method.name().into(), driven_by: driven_by.into(), start: start_index, flipping_iterations, raised, lowered, judged })
                };
                let mut finals = Vec::new();
                for (name, spec) in families(method) {
                    let row = run(0, &input, name, spec)?;
                    if name != "t" {
                        finals.push((row.judged.hot1, row.judged.l2.unwrap_or(f64::NAN)));
                    }
                    runs.push(row);
                }
                let spec = families(method)[0].1;
                for (k, s) in starts.iter().enumerate() {
                    let row = run(k + 1, s, families(method)[0].0, spec)?;
                    finals.push((row.judged.hot1, row.judged.l2.unwrap_or(f64::NAN)));
                    runs.push(row);
                }
                let hot1: Vec<f64> = finals.iter().map(|f| f.0).collect();
                let l2: Vec<f64> = finals.iter().map(|f| f.1).collect();
                let range = |v: &[f64]| (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(f64::NEG_INFINITY, f64::max));
                let (hot1_min, hot1_max) = range(&hot1);
                let (l2_min, l2_max) = range(&l2);
                minima.push(MinimaRow {
                    mesh: kind.name().into(),
                    vertices: input.n_vertices(),
                    method: method.name().into(),
                    starts: finals.len(),
                    distinct: distinct(&hot1, o.distinct_tol),
                    hot1_min,
                    hot1_max,
                    l2_min,
                    l2_max,
                });
            }
        }
    }
    o.progress.end();
    Ok(RetriangulationReport { options: o.clone(), runs, minima, version: env!("CARGO_PKG_VERSION").to_string(), wall_s: start.elapsed().as_secs_f64() })
}

impl RetriangulationReport {
    /// The rows of one start and family, for the Q1/Q2 tables.
    fn input_runs(&self) -> impl Iterator<Item = &RunRow> {
        self.runs.iter().filter(|r| r.start == 0)
    }

    /// The report: the three tables and what they say, with the command that made them.
    pub fn to_markdown(&self, command: &str) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# [M] §8 Q1–Q3 at scale\n\n`{command}` (hotmesh {}, {:.0} s)\n", self.version, self.wall_s);
        let _ = writeln!(s, "## Q1: does re-triangulation raise or lower the energy?\n");
        let _ = writeln!(s, "Iterations of each run (from the input) whose steps flipped edges, and how often the energy after re-triangulation `E(M'')` was above or below the extrapolation `f(M')` the line search saw.\n");
        let _ = writeln!(s, "| mesh | vertices | method | driven by | flipping iterations | E(M'') > f(M') | E(M'') < f(M') |\n|---|---|---|---|---|---|---|");
        for r in self.input_runs().filter(|r| r.method == "hot" || r.method == "nsh") {
            let _ = writeln!(s, "| {} | {} | {} | {} | {} | {} | {} |", r.mesh, r.vertices, r.method, r.driven_by, r.flipping_iterations, r.raised, r.lowered);
        }
        let (raised, lowered): (usize, usize) = self.input_runs().fold((0, 0), |(a, b), r| (a + r.raised, b + r.lowered));
        let _ = writeln!(s, "\nIn all: E(M'') > f(M') in {raised} iterations, E(M'') < f(M') in {lowered}.\n");
        let _ = writeln!(s, "## Q2: formula- or theory-driven?\n");
        let _ = writeln!(s, "Final ★1-HOT (formula, signed boundary: the same yardstick for both) and Poisson L2 error of the runs from the input.\n");
        let _ = writeln!(s, "| mesh | vertices | method | ★1-HOT, f-driven | ★1-HOT, t-driven | L2, f-driven | L2, t-driven |\n|---|---|---|---|---|---|---|");
        let mut f_better = 0;
        let mut pairs = 0;
        for f in self.input_runs().filter(|r| r.driven_by == "f") {
            if let Some(t) = self.input_runs().find(|t| t.driven_by == "t" && t.mesh == f.mesh && t.vertices == f.vertices && t.method == f.method) {
                pairs += 1;
                f_better += usize::from(f.judged.hot1 < t.judged.hot1);
                let l2 = |r: &RunRow| r.judged.l2.map_or("-".into(), |x| format!("{x:.4e}"));
                let _ = writeln!(s, "| {} | {} | {} | {:.5e} | {:.5e} | {} | {} |", f.mesh, f.vertices, f.method, f.judged.hot1, t.judged.hot1, l2(f), l2(t));
            }
        }
        let _ = writeln!(s, "\nThe f-driven run ends lower in ★1-HOT in {f_better} of {pairs} pairs.\n");
        let _ = writeln!(s, "## Q3: how many local minima?\n");
        let _ = writeln!(s, "Each method from the input and {} perturbed copies (free vertices moved by up to {} mean edge lengths); final states with a relative ★1-HOT gap above {:e} count as distinct.\n", self.options.perturbations, self.options.magnitude, self.options.distinct_tol);
        let _ = writeln!(s, "| mesh | vertices | method | starts | distinct minima | ★1-HOT min | spread | L2 min | spread |\n|---|---|---|---|---|---|---|---|---|");
        for m in &self.minima {
            let _ = writeln!(s, "| {} | {} | {} | {} | {} | {:.5e} | {:.2e} | {:.4e} | {:.2e} |", m.mesh, m.vertices, m.method, m.starts, m.distinct, m.hot1_min, m.hot1_spread(), m.l2_min, m.l2_spread());
        }
        s
    }
}
