//! Claim C14 over optimizer runs, and \[M\] §8 open questions 1–3.
//!
//! For each seed, a random Delaunay mesh of `n_points` uniform points in the unit square
//! (weights 0; boundary = hull, fixed) is optimized twice for the same star: once driven by
//! the formula extrapolation `f` (signed boundary) and once by the theory extrapolation `t`
//! (theory boundary). Every step whose trial mesh M' is not regular (re-triangulation changed
//! the connectivity) is compared:
//!
//! - **vs extrapolated**: objective(M'') against objective(M'), the extrapolated value the line
//!   search accepted (\[M\] §4's `★-HOT(M'')` vs `f(M')`, for the f-run);
//! - **vs previous**: objective(M'') against objective(M), the previous iterate;
//! - the same two with the yardstick ★-HOT (formula, signed boundary) on all three meshes,
//!   which for the t-run is the fair comparison with \[M\] §4.
//!
//! Question 1 compares the final meshes of f- and t-driven runs by one yardstick, ★-HOT on the
//! final regular mesh. Question 3 optimizes several random perturbations of one start and
//! counts distinct final energies (relative difference > `distinct_tol`).
//!
//! The study is a measurement: nothing here asserts what it finds.
//!
//! ```no_run
//! use hotmesh::study::{run_c14_study, C14StudyOptions};
//! // Five seeds instead of thirty, no Question 3 (a few seconds in release).
//! let o = C14StudyOptions { seeds: (1..=5).collect(), q3_seeds: 0, ..C14StudyOptions::default() };
//! let report = run_c14_study(&o);
//! println!("{}", report.to_markdown());
//! ```

use crate::optimize::{hot_loop, IterationRecord, HotLoopOptions, StopReason};
use crate::energy::{EnergySpec, Normalization, Star};
use crate::regular::convex_hull;
use crate::testmeshes::random_delaunay_unweighted;
use crate::progress::Progress;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::fmt::Write;

/// What [`run_c14_study`] runs. Defaults: seeds 1..=30, 40 points (about 30 interior), ★1,
/// no normalization, weights optimized (boundary weights fixed), 60 iterations, Q3 on the first 3 seeds with 8
/// perturbations of 0.1 mean edge lengths.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct C14StudyOptions {
    /// The seeds of the random meshes, one optimization pair per seed.
    pub seeds: Vec<u64>,
    /// Points per mesh (the hull's vertices are the fixed boundary).
    pub n_points: usize,
    /// The star both families optimize.
    pub star: Star,
    /// The normalization of both objectives.
    pub normalization: Normalization,
    /// Optimize the weights as well as the positions.
    pub optimize_weights: bool,
    /// Keep the weights of the (fixed) boundary vertices. Default on: with free boundary
    /// weights the formula family with the signed boundary drifts to large negative ★-HOT
    /// (hull edges with negative `h` count negatively, C5), e.g. −1e20 on seed 16.
    pub fix_boundary_weights: bool,
    /// The optimizer's iteration cap per run.
    pub max_iters: usize,
    /// The optimizer's relative stopping tolerance.
    pub tol: f64,
    /// Question 3: how many of the seeds, how many perturbed starts each, how far (in mean
    /// edge lengths) each free vertex is moved, and when two final energies count as distinct.
    pub q3_seeds: usize,
    /// Perturbed starts per Question 3 seed.
    pub q3_perturbations: usize,
    /// How far each free vertex is moved, in mean edge lengths.
    pub q3_magnitude: f64,
    /// Relative difference above which two final energies count as distinct minima.
    pub distinct_tol: f64,
    /// Told one step per optimization run (silent by default).
    #[serde(skip)]
    pub progress: Progress,
}

impl Default for C14StudyOptions {
    fn default() -> Self {
        C14StudyOptions {
            seeds: (1..=30).collect(),
            n_points: 40,
            star: Star::Star1,
            normalization: Normalization::None,
            optimize_weights: true,
            fix_boundary_weights: true,
            max_iters: 60,
            tol: 1e-9,
            q3_seeds: 3,
            q3_perturbations: 8,
            q3_magnitude: 0.1,
            distinct_tol: 1e-6,
            progress: Progress::silent(),
        }
    }
}

/// How often an energy after re-triangulation exceeded a reference, and by how much
/// (relative to `|reference|`).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Comparison {
    /// Cases compared.
    pub compared: usize,
    /// Cases where the energy after re-triangulation exceeded the reference.
    pub raised: usize,
    /// Cases where it did not.
    pub not_raised: usize,
    /// Mean and max of `(after − reference) / |reference|` over the raised cases (0 if none).
    pub mean_relative_increase: f64,
    /// The largest such increase.
    pub max_relative_increase: f64,
    /// Where the largest increase happened: `(seed, iteration)`.
    pub max_at: Option<(u64, usize)>,
    /// Mean of `(after − reference) / |reference|` over all compared cases (negative: the
    /// re-triangulation lowered the energy on average).
    pub mean_relative_change: f64,
    #[serde(skip)]
    sum_raised: f64,
    #[serde(skip)]
    sum_all: f64,
}

impl Comparison {
    /// The fraction of compared cases that were raised (0 when none was compared).
    pub fn fraction(&self) -> f64 {
        if self.compared == 0 {
            0.0
        } else {
            self.raised as f64 / self.compared as f64
        }
    }
    fn add(&mut self, after: f64, reference: f64, at: (u64, usize)) {
        let rel = (after - reference) / reference.abs().max(f64::MIN_POSITIVE);
        self.compared += 1;
        self.sum_all += rel;
        if after > reference {
            self.raised += 1;
            self.sum_raised += rel;
            if self.max_at.is_none() || rel > self.max_relative_increase {
                self.max_relative_increase = rel;
                self.max_at = Some(at);
            }
        } else {
            self.not_raised += 1;
        }
        self.mean_relative_increase = if self.raised > 0 { self.sum_raised / self.raised as f64 } else { 0.0 };
        self.mean_relative_change = self.sum_all / self.compared as f64;
    }
}

/// One optimizer run, summarized.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunSummary {
    /// The seed of the mesh.
    pub seed: u64,
    /// Vertices of the mesh.
    pub n_vertices: usize,
    /// Vertices the optimizer moves (the interior ones).
    pub n_free: usize,
    /// Iterations run.
    pub iterations: usize,
    /// Why the run stopped.
    pub reason: StopReason,
    /// ★-HOT (formula, signed boundary) of the start.
    pub initial_hot: f64,
    /// ★-HOT of the final mesh.
    pub final_hot: f64,
    /// The run's own objective on the final mesh.
    pub final_objective: f64,
    /// Steps whose M' was not regular, and the 2-2 flips and rebuilds spent on them.
    pub nonregular_steps: usize,
    /// 2-2 flips spent on those steps.
    pub flips: usize,
    /// Full rebuilds spent on those steps.
    pub rebuilds: usize,
    /// Vertices hidden (not in the regular triangulation) in the final mesh.
    pub hidden_final: usize,
}

/// Every step of every run of one family.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FamilyStats {
    /// The objective this family's runs minimize.
    pub spec: EnergySpec,
    /// Steps taken (line searches that moved), and those whose M' was not regular.
    pub steps: usize,
    /// Steps whose M' was not regular.
    pub nonregular_steps: usize,
    /// Objective(M'') vs objective(M') and vs objective(M).
    pub vs_extrapolated: Comparison,
    /// Objective(M'') against objective(M), the previous iterate.
    pub vs_previous: Comparison,
    /// ★-HOT(M'') vs f(M') and vs ★-HOT(M).
    pub hot_vs_extrapolated: Comparison,
    /// ★-HOT(M'') against ★-HOT(M).
    pub hot_vs_previous: Comparison,
    /// Steps whose M' had inverted triangles.
    pub inverted_trials: usize,
    /// Each run, summarized.
    pub runs: Vec<RunSummary>,
}

impl FamilyStats {
    fn new(spec: EnergySpec) -> Self {
        FamilyStats {
            spec,
            steps: 0,
            nonregular_steps: 0,
            vs_extrapolated: Comparison::default(),
            vs_previous: Comparison::default(),
            hot_vs_extrapolated: Comparison::default(),
            hot_vs_previous: Comparison::default(),
            inverted_trials: 0,
            runs: Vec::new(),
        }
    }
    fn add_history(&mut self, seed: u64, history: &[IterationRecord]) -> (usize, usize, usize) {
        let (mut nonreg, mut flips, mut rebuilds) = (0, 0, 0);
        for it in history {
            for s in &it.steps {
                if s.step > 0.0 {
                    self.steps += 1;
                }
                if s.inverted_trial > 0 {
                    self.inverted_trials += 1;
                }
                if !s.topology_changed {
                    continue;
                }
                nonreg += 1;
                if let Some(r) = &s.repair {
                    flips += r.flips;
                    rebuilds += usize::from(r.method == crate::regular::RepairMethod::Rebuild);
                }
                let at = (seed, it.iter);
                self.vs_extrapolated.add(s.energy_after, s.energy_trial, at);
                self.vs_previous.add(s.energy_after, s.energy_before, at);
                self.hot_vs_extrapolated.add(s.hot_after, s.hot_trial, at);
                self.hot_vs_previous.add(s.hot_after, s.hot_before, at);
            }
        }
        self.nonregular_steps += nonreg;
        (nonreg, flips, rebuilds)
    }
}

/// Question 1: the final meshes of f- and t-driven runs, both by ★-HOT on the regular mesh.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FinalComparison {
    /// `(seed, ★-HOT of the f-run's final mesh, ★-HOT of the t-run's final mesh)`.
    pub per_seed: Vec<(u64, f64, f64)>,
    /// Seeds whose f-run ends lower.
    pub f_better: usize,
    /// Seeds whose t-run ends lower.
    pub t_better: usize,
    /// Relative difference ≤ 1e-9.
    pub ties: usize,
    /// Mean of `(t − f) / |f|` (positive: the f-run ends lower).
    pub mean_relative_difference: f64,
    /// The same finals judged by the theory energy `t` (theory boundary), which is ≥ 0 (C4):
    /// `(seed, t of the f-run's final mesh, t of the t-run's final mesh)`, and who is lower.
    pub per_seed_t: Vec<(u64, f64, f64)>,
    /// Seeds whose f-run ends lower by `t`.
    pub f_better_by_t: usize,
    /// Seeds whose t-run ends lower by `t`.
    pub t_better_by_t: usize,
    /// Mean relative decrease from the common start, per family.
    pub mean_decrease_f: f64,
    /// Mean relative decrease of the t-runs.
    pub mean_decrease_t: f64,
}

/// Question 3 for one seed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MinimaStudy {
    /// The seed.
    pub seed: u64,
    /// The energy optimized.
    pub spec: EnergySpec,
    /// ★-HOT of each perturbed start's final mesh, in perturbation order.
    pub final_hot: Vec<f64>,
    /// Distinct values (clusters of sorted values with relative gaps > `distinct_tol`).
    pub distinct: usize,
    /// The lowest final ★-HOT.
    pub min: f64,
    /// The highest final ★-HOT.
    pub max: f64,
    /// `(max − min) / |min|`.
    pub relative_spread: f64,
    /// Runs that converged (stopped by tolerance, not by the iteration cap).
    pub converged: usize,
    /// Distinct values among the converged runs only.
    pub distinct_converged: usize,
}

/// What [`run_c14_study`] found: each family's steps and runs, Question 1's comparison of their final meshes, and Question 3's minima.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct C14Report {
    /// The options it ran with.
    pub options: C14StudyOptions,
    /// The seeds run.
    pub seeds: Vec<u64>,
    /// The runs driven by the formula extrapolation `f`.
    pub formula: FamilyStats,
    /// The runs driven by the theory extrapolation `t`.
    pub theory: FamilyStats,
    /// Question 1: the two families' final meshes compared.
    pub comparison: FinalComparison,
    /// Question 3: the minima found from perturbed starts.
    pub minima: Vec<MinimaStudy>,
}

fn run_options(spec: EnergySpec, o: &C14StudyOptions) -> HotLoopOptions {
    let mut opts = HotLoopOptions::new(spec);
    opts.max_iters = o.max_iters;
    opts.tol = o.tol;
    opts.optimize_weights = o.optimize_weights;
    opts.fix_boundary_weights = o.fix_boundary_weights;
    opts
}

/// Runs the study (deterministic: seeds name the meshes and the perturbations).
pub fn run_c14_study(o: &C14StudyOptions) -> C14Report {
    let f_spec = EnergySpec::formula(o.star).normalized(o.normalization);
    let t_spec = EnergySpec::theory(o.star).normalized(o.normalization);
    let mut formula = FamilyStats::new(f_spec);
    let mut theory = FamilyStats::new(t_spec);
    let mut comparison = FinalComparison::default();
    let total = (2 * o.seeds.len() + o.q3_seeds.min(o.seeds.len()) * o.q3_perturbations) as u64;
    let bar = &o.progress;
    bar.begin(total, "runs");
    let (mut sum_rel, mut dec_f, mut dec_t) = (0.0, 0.0, 0.0);
    for &seed in &o.seeds {
        let mesh = random_delaunay_unweighted(seed, o.n_points);
        let mut finals = [f64::NAN; 2];
        let mut finals_t = [f64::NAN; 2];
        for (k, (stats, spec)) in [(&mut formula, f_spec), (&mut theory, t_spec)].into_iter().enumerate() {
            bar.relabel(&format!("seed {seed} {spec}"));
            match hot_loop(&mesh, &run_options(spec, o)) {
                Ok(r) => {
                    let (nonregular_steps, flips, rebuilds) = stats.add_history(seed, &r.history);
                    finals[k] = r.final_hot;
                    finals_t[k] = crate::energy::energy::<f64>(&r.mesh, &t_spec).unwrap_or(f64::NAN);
                    let decrease = (r.initial_hot - r.final_hot) / r.initial_hot.abs();
                    if k == 0 {
                        dec_f += decrease;
                    } else {
                        dec_t += decrease;
                    }
                    stats.runs.push(RunSummary {
                        seed,
                        n_vertices: mesh.n_vertices(),
                        n_free: r.fixed.iter().filter(|&&f| !f).count(),
                        iterations: r.history.len(),
                        reason: r.reason,
                        initial_hot: r.initial_hot,
                        final_hot: r.final_hot,
                        final_objective: r.final_energy,
                        nonregular_steps,
                        flips,
                        rebuilds,
                        hidden_final: r.hidden.len(),
                    });
                }
                Err(e) => bar.note(&format!("seed {seed} {spec}: {e}")),
            }
            bar.advance(1);
        }
        let [ft, tt] = finals_t;
        comparison.per_seed_t.push((seed, ft, tt));
        if ft < tt {
            comparison.f_better_by_t += 1;
        } else if tt < ft {
            comparison.t_better_by_t += 1;
        }
        let [f, t] = finals;
        comparison.per_seed.push((seed, f, t));
        let rel = (t - f) / f.abs();
        sum_rel += rel;
        if rel.abs() <= 1e-9 {
            comparison.ties += 1;
        } else if f < t {
            comparison.f_better += 1;
        } else {
            comparison.t_better += 1;
        }
    }
    let n = o.seeds.len().max(1) as f64;
    comparison.mean_relative_difference = sum_rel / n;
    comparison.mean_decrease_f = dec_f / n;
    comparison.mean_decrease_t = dec_t / n;

    let mut minima = Vec::new();
    for &seed in o.seeds.iter().take(o.q3_seeds) {
        minima.push(local_minima(seed, f_spec, o, bar));
    }
    bar.end();
    C14Report { options: o.clone(), seeds: o.seeds.clone(), formula, theory, comparison, minima }
}

/// Question 3: optimize `q3_perturbations` random perturbations of the seed's mesh.
fn local_minima(seed: u64, spec: EnergySpec, o: &C14StudyOptions, bar: &Progress) -> MinimaStudy {
    let base = random_delaunay_unweighted(seed, o.n_points);
    let opts = run_options(spec, o);
    let hull = convex_hull(&base.labels.points);
    let mut boundary = vec![false; base.n_vertices()];
    for e in base.topology.boundary_edges() {
        for v in base.topology.edge(e) {
            boundary[v.index()] = true;
        }
    }
    let ell = {
        let topo = &base.topology;
        let s: f64 = topo.edges().iter().map(|&[a, b]| {
            let (p, q) = (base.point(a), base.point(b));
            (p[0] - q[0]).hypot(p[1] - q[1])
        }).sum();
        s / topo.n_edges().max(1) as f64
    };
    let r = o.q3_magnitude * ell;
    let mut final_hot = Vec::new();
    let mut converged = 0;
    let mut converged_hot = Vec::new();
    for k in 0..o.q3_perturbations {
        let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (k as u64 + 1));
        let mut m = base.clone();
        for v in 0..m.n_vertices() {
            if boundary[v] {
                continue;
            }
            let p0 = base.labels.points[v];
            // Redraw until the moved vertex stays strictly inside the domain.
            for _ in 0..100 {
                let p = [p0[0] + rng.random_range(-r..r), p0[1] + rng.random_range(-r..r)];
                if crate::optimize::strictly_inside(&hull, p) {
                    m.labels.points[v] = p;
                    break;
                }
            }
        }
        match hot_loop(&m, &opts) {
            Ok(res) => {
                converged += usize::from(res.converged);
                if res.converged {
                    converged_hot.push(res.final_hot);
                }
                final_hot.push(res.final_hot);
            }
            Err(e) => {
                bar.note(&format!("Q3 seed {seed} perturbation {k}: {e}"));
                final_hot.push(f64::NAN);
            }
        }
        bar.advance(1);
    }
    let clusters = |v: &[f64]| -> (usize, Vec<f64>) {
        let mut sorted: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        sorted.sort_by(f64::total_cmp);
        let n = if sorted.is_empty() {
            0
        } else {
            1 + sorted.windows(2).filter(|w| (w[1] - w[0]) > o.distinct_tol * w[0].abs()).count()
        };
        (n, sorted)
    };
    let (distinct, sorted) = clusters(&final_hot);
    let (distinct_converged, _) = clusters(&converged_hot);
    let (min, max) = (sorted.first().copied().unwrap_or(f64::NAN), sorted.last().copied().unwrap_or(f64::NAN));
    MinimaStudy { seed, spec, final_hot, distinct, min, max, relative_spread: (max - min) / min.abs(), converged, distinct_converged }
}

impl C14Report {
    /// The report as Markdown: a table per family, then Questions 1 and 3.
    pub fn to_markdown(&self) -> String {
        let o = &self.options;
        let mut s = String::new();
        let _ = writeln!(s, "# C14 and [M] §8 Q1–Q3 over optimizer runs\n");
        let _ = writeln!(
            s,
            "{} random Delaunay meshes (`testmeshes::random_delaunay(seed, {}, 0.0)`, boundary fixed), seeds {:?}; \
             ★{}, normalization {:?}, weights optimized: {} (boundary weights fixed: {}), at most {} iterations, tol {:e}.\n",
            self.seeds.len(),
            o.n_points,
            self.seeds,
            o.star.index(),
            o.normalization,
            o.optimize_weights,
            o.fix_boundary_weights,
            o.max_iters,
            o.tol
        );
        let _ = writeln!(s, "## Re-triangulation (C14, Q2)\n");
        let _ = writeln!(s, "Counted over steps whose M' was not regular. Relative increase = (after − reference)/|reference|, over the raised cases.\n");
        let _ = writeln!(s, "| driven by | steps | non-regular M' | inverted M' | comparison | raised | fraction | mean rel. increase | max rel. increase (seed, iter) | mean rel. change |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
        for fam in [&self.formula, &self.theory] {
            let rows = [
                ("obj(M'') > obj(M')", &fam.vs_extrapolated),
                ("obj(M'') > obj(M)", &fam.vs_previous),
                ("★-HOT(M'') > f(M')", &fam.hot_vs_extrapolated),
                ("★-HOT(M'') > ★-HOT(M)", &fam.hot_vs_previous),
            ];
            for (name, c) in rows {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} | {}/{} | {:.3} | {:.3e} | {:.3e} {:?} | {:.3e} |",
                    fam.spec,
                    fam.steps,
                    fam.nonregular_steps,
                    fam.inverted_trials,
                    name,
                    c.raised,
                    c.compared,
                    c.fraction(),
                    c.mean_relative_increase,
                    c.max_relative_increase,
                    c.max_at,
                    c.mean_relative_change
                );
            }
        }
        let c = &self.comparison;
        let _ = writeln!(s, "\n## Q1: formula- vs theory-driven runs, judged by ★-HOT (formula, signed) of the final regular mesh\n");
        let _ = writeln!(
            s,
            "f-run lower: {}, t-run lower: {}, ties: {}; mean (t − f)/|f| = {:.3e}; mean relative decrease from the start: f {:.4}, t {:.4}.\n",
            c.f_better, c.t_better, c.ties, c.mean_relative_difference, c.mean_decrease_f, c.mean_decrease_t
        );
        let _ = writeln!(
            s,
            "Judged by t (theory boundary) instead: f-run lower {}, t-run lower {}.\n",
            c.f_better_by_t, c.t_better_by_t
        );
        let _ = writeln!(s, "| seed | start ★-HOT | final ★-HOT (f-run) | final ★-HOT (t-run) | final t (f-run) | final t (t-run) | f iters / reason | t iters / reason |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
        for (i, (seed, f, t)) in c.per_seed.iter().enumerate() {
            let (fr, tr) = (self.formula.runs.get(i), self.theory.runs.get(i));
            let _ = writeln!(
                s,
                "| {seed} | {} | {f:.6e} | {t:.6e} | {:.6e} | {:.6e} | {} | {} |",
                fr.map_or("-".into(), |r| format!("{:.6e}", r.initial_hot)),
                c.per_seed_t[i].1,
                c.per_seed_t[i].2,
                fr.map_or("-".into(), |r| format!("{} / {:?}", r.iterations, r.reason)),
                tr.map_or("-".into(), |r| format!("{} / {:?}", r.iterations, r.reason)),
            );
        }
        if !self.minima.is_empty() {
            let _ = writeln!(
                s,
                "\n## Q3: local minima from {} perturbations (free vertices moved up to {} mean edge lengths), distinct if relative gap > {:e}\n",
                o.q3_perturbations, o.q3_magnitude, o.distinct_tol
            );
            let _ = writeln!(s, "| seed | energy | distinct | distinct among converged | min | max | relative spread | converged |");
            let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
            for q in &self.minima {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {:.6e} | {:.6e} | {:.3e} | {}/{} |",
                    q.seed, q.spec, q.distinct, q.distinct_converged, q.min, q.max, q.relative_spread, q.converged, q.final_hot.len()
                );
            }
        }
        s
    }
}
