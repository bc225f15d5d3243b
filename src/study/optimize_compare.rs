//! `hotmesh optimize-study`: every method on the study meshes, judged the same way — ★1- and
//! ★2-HOT (formula, signed boundary, no normalization; evaluated with the `auto` precision
//! ladder, so each value carries its error estimate), angles, inverted triangles, hidden
//! vertices, constrained regularity, the DEC Poisson error (`sin(πx) sin(πy)`, Dirichlet data
//! on the boundary), and time. Rows: the input, `hot`, `nsh` (default warm start), `nsh-cold`
//! (`nsh` from the input, to show what the warm start contributes), `lloyd`, `odt`. All at
//! equal vertex count: the moves keep it.
//!
//! The goal checks of the report are computed from the rows, never typed in.
//!
//! ```no_run
//! use hotmesh::optimize::study_meshes::StudyMesh;
//! use hotmesh::study::optimize_compare::{run_compare, CompareOptions};
//! let o = CompareOptions { meshes: vec![StudyMesh::JitteredGrid], vertices: 500, iters: 20, smooth_iters: 20, ..CompareOptions::default() };
//! let report = run_compare(&o, &mut |mesh, method| eprintln!("{mesh}: {method}"))?;
//! println!("{}", report.to_markdown());
//! # Ok::<(), hotmesh::Failure>(())
//! ```

use crate::optimize::log::{angles, degrees_text};
use crate::optimize::method::{optimize, Method, MethodOptions, NshStart};
use crate::optimize::study_meshes::{study_mesh, StudyMesh};
use crate::dec::Manufactured;
use crate::energy::{evaluate, EnergySpec, Precision, Star};
use crate::mesh::LabeledMesh;
use serde::Serialize;
use std::fmt::Write;
use std::time::Instant;

/// What [`run_compare`] runs: the meshes, their size, the iteration counts and the Poisson problem that judges them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareOptions {
    /// The study meshes, each generated once and handed to every method.
    pub meshes: Vec<StudyMesh>,
    /// Vertices per mesh (about; the generator rounds).
    pub vertices: usize,
    /// The seed of the meshes.
    pub seed: u64,
    /// Iterations of `hot` and `nsh`.
    pub iters: usize,
    /// Iterations of `lloyd` and `odt`.
    pub smooth_iters: usize,
    /// The manufactured Poisson problem whose DEC error judges each mesh.
    pub problem: Manufactured,
    /// Whether hot and nsh also optimize the (interior) weights; `None`: each method's
    /// default (hot: yes, nsh: no).
    pub optimize_weights: Option<bool>,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions { meshes: StudyMesh::ALL.to_vec(), vertices: 2000, seed: 1, iters: 200, smooth_iters: 300, problem: Manufactured::SinSin, optimize_weights: None }
    }
}

/// One method's final mesh, judged.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareRow {
    /// The study mesh's name.
    pub mesh: String,
    /// The method (`input` for the unoptimized mesh).
    pub method: String,
    /// Vertices of the final mesh.
    pub vertices: usize,
    /// ★1-HOT (formula, signed boundary), by the `auto` ladder.
    pub hot1: f64,
    /// `hot1`'s rigorous relative error bound.
    pub hot1_rel_err: f64,
    /// ★2-HOT, likewise.
    pub hot2: f64,
    /// `hot2`'s rigorous relative error bound.
    pub hot2_rel_err: f64,
    /// The smallest angle, in degrees.
    pub min_angle_deg: f64,
    /// The largest angle, in degrees.
    pub max_angle_deg: f64,
    /// Rigorous bounds on the two angles ([`crate::optimize::log::Angles`]).
    pub min_angle_bound: f64,
    /// See `min_angle_bound`.
    pub max_angle_bound: f64,
    /// Inverted triangles.
    pub inverted: usize,
    /// Vertices hidden (in no triangle).
    pub hidden: usize,
    /// Every interior edge locally regular (constrained regular triangulation).
    pub regular: bool,
    /// `⋆0`-weighted L2 error; `None` when some interior `⋆0 ≤ 0`.
    pub l2: Option<f64>,
    /// The L2 error weighted by `|⋆0|`, always defined.
    pub l2_abs: f64,
    /// The max error over vertices.
    pub max_err: f64,
    /// Rigorous bounds on the three errors ([`crate::dec::certify`]).
    pub error_bounds: Option<crate::dec::certify::NormBounds>,
    /// Wall time of the method, in seconds.
    pub time_s: f64,
    /// Iterations the method ran.
    pub iterations: usize,
    /// `nsh`: the warm start the descent took.
    pub start: Option<String>,
}

/// The goals for one mesh, computed from its rows: `nsh` against `lloyd` and `odt`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GoalCheck {
    /// The study mesh's name.
    pub mesh: String,
    /// `nsh`'s ★1-HOT is below `lloyd`'s.
    pub below_lloyd: bool,
    /// `nsh`'s ★1-HOT is below `odt`'s.
    pub below_odt: bool,
    /// `nsh`'s ⋆0-weighted L2 error over `lloyd`'s (`None` when either is undefined).
    pub l2_ratio_to_lloyd: Option<f64>,
    /// That ratio is at most 1.05.
    pub l2_ok: bool,
    /// `nsh`'s mesh is constrained regular.
    pub regular: bool,
    /// `nsh`'s mesh has no inverted triangle.
    pub no_inverted: bool,
    /// `nsh`'s ★1- and ★2-HOT are positive.
    pub positive: bool,
    /// `nsh`'s mesh hides no vertex.
    pub no_hidden: bool,
    /// Every goal above is met.
    pub met: bool,
}

/// What [`run_compare`] found: every row and the goal checks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareReport {
    /// The options it ran with.
    pub options: CompareOptions,
    /// Every method on every mesh, the input included.
    pub rows: Vec<CompareRow>,
    /// The goals, one per mesh.
    pub goals: Vec<GoalCheck>,
    /// The crate version that produced it.
    pub version: String,
}

/// Judges one final mesh: ★1/★2-HOT (the `auto` ladder), angles, regularity, the Poisson error.
pub(crate) fn judge(mesh_name: &str, method: &str, m: &LabeledMesh, time_s: f64, iterations: usize, start: Option<String>, problem: Manufactured) -> CompareRow {
    // The rigorous bound (the ladder climbs until it is within 1e-12), not the estimate.
    let eval = |star| evaluate(m, &EnergySpec::formula(star), Precision::Auto).map_or((f64::NAN, f64::NAN), |e| (e.value, e.relative_error_bound));
    let (hot1, hot1_rel_err) = eval(Star::Star1);
    let (hot2, hot2_rel_err) = eval(Star::Star2);
    let a = angles(m);
    let rep = crate::regular::check(m);
    // The norms with their rigorous bounds, or none (a solve that cannot be bounded is a
    // failed one here).
    let (l2, l2_abs, max_err, error_bounds) = match crate::dec::certify::solve_vouched(m, &problem) {
        Ok(v) => (v.norms.l2.filter(|_| v.bounds.l2.is_finite()), v.norms.l2_abs, v.norms.max, Some(v.bounds)),
        Err(_) => (None, f64::NAN, f64::NAN, None),
    };
    CompareRow {
        mesh: mesh_name.into(),
        method: method.into(),
        vertices: m.n_vertices(),
        hot1,
        hot1_rel_err,
        hot2,
        hot2_rel_err,
        min_angle_deg: a.min_deg,
        max_angle_deg: a.max_deg,
        min_angle_bound: a.min_bound,
        max_angle_bound: a.max_bound,
        inverted: a.inverted,
        hidden: m.topology.unreferenced_vertices().len(),
        regular: rep.non_regular_edges.is_empty() && rep.inverted_triangles.is_empty(),
        l2,
        l2_abs,
        max_err,
        error_bounds,
        time_s,
        iterations,
        start,
    }
}

/// Runs the study. `progress(mesh, method)` is called before each run.
pub fn run_compare(o: &CompareOptions, progress: &mut dyn FnMut(&str, &str)) -> Result<CompareReport, crate::Failure> {
    let mut rows = Vec::new();
    let mut goals = Vec::new();
    let spec = EnergySpec::formula(Star::Star1);
    for &kind in &o.meshes {
        let input = study_mesh(kind, o.vertices, o.seed)?;
        let name = kind.name();
        rows.push(judge(name, "input", &input, 0.0, 0, None, o.problem));
        let runs: [(&str, Method, NshStart); 6] = [
            ("hot", Method::Hot, NshStart::Best),
            ("nsh", Method::Nsh, NshStart::Best),
            ("nsh-cold", Method::Nsh, NshStart::Input),
            ("lloyd", Method::Lloyd, NshStart::Best),
            ("odt", Method::Odt, NshStart::Best),
            ("laplacian", Method::Laplacian, NshStart::Best),
        ];
        for (label, method, start) in runs {
            progress(name, label);
            let mut mo = MethodOptions::new(method, spec);
            mo.iters = o.iters;
            mo.smooth.iters = o.smooth_iters;
            mo.nsh_start = start;
            if let Some(w) = o.optimize_weights {
                mo.optimize_weights = w;
            }
            let t = Instant::now();
            let r = optimize(&input, &mo, &mut |_| {}).map_err(|e| format!("{name}, {label}: {e}"))?;
            let time = t.elapsed().as_secs_f64();
            rows.push(judge(name, label, &r.mesh, time, r.rows.len(), r.start.clone(), o.problem));
        }
        let get = |m: &str| rows.iter().rev().find(|r| r.mesh == name && r.method == m).cloned();
        if let (Some(n), Some(l), Some(d)) = (get("nsh"), get("lloyd"), get("odt")) {
            let ratio = match (n.l2, l.l2) {
                (Some(a), Some(b)) => Some(a / b),
                _ => None,
            };
            let g = GoalCheck {
                mesh: name.into(),
                below_lloyd: n.hot1 < l.hot1,
                below_odt: n.hot1 < d.hot1,
                l2_ratio_to_lloyd: ratio,
                l2_ok: ratio.is_some_and(|r| r <= 1.05),
                regular: n.regular,
                no_inverted: n.inverted == 0,
                positive: n.hot1 > 0.0 && n.hot2 > 0.0,
                no_hidden: n.hidden == 0,
                met: false,
            };
            let met = g.below_lloyd && g.below_odt && g.l2_ok && g.regular && g.no_inverted && g.positive && g.no_hidden;
            goals.push(GoalCheck { met, ..g });
        }
    }
    Ok(CompareReport { options: o.clone(), rows, goals, version: env!("CARGO_PKG_VERSION").into() })
}

fn opt(x: Option<f64>) -> String {
    x.map_or("undefined".into(), |v| format!("{v:.4e}"))
}

impl CompareReport {
    /// The report as Markdown: one table of every row, then the goals.
    pub fn to_markdown(&self) -> String {
        let o = &self.options;
        let mut s = String::new();
        let _ = writeln!(s, "# Mesh optimization: hot, nsh, Lloyd and ODT on the same domains\n");
        let _ = writeln!(
            s,
            "About {} vertices per mesh, seed {}, {} iterations of hot/nsh, up to {} of Lloyd/ODT. \
             Boundary vertices and weights fixed; the input's boundary edges are constraints. \
             Every method keeps the vertex count. ★-HOT: formula family, signed boundary, no \
             normalization, evaluated with the auto precision ladder (relative error estimate \
             ≤ 1e-12 or the estimate is given). Poisson: {:?}, DEC with the mesh's weighted \
             stars; L2 is ⋆0-weighted. hot/nsh optimize {}. hotmesh {}.\n",
            o.vertices, o.seed, o.iters, o.smooth_iters, o.problem, match o.optimize_weights {
                None => "by their defaults (hot: positions and interior weights; nsh: positions)",
                Some(true) => "positions and interior weights",
                Some(false) => "positions only (weights stay 0)",
            }, self.version
        );
        let _ = writeln!(s, "| mesh | method | V | ★1-HOT | ★2-HOT | min angle | max angle | inverted | hidden | regular | Poisson L2 | Poisson max | time (s) | start |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for r in &self.rows {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.4e} | {:.4e} | {} | {} | {} | {} | {} | {} | {:.4e} | {:.1} | {} |",
                r.mesh,
                r.method,
                r.vertices,
                r.hot1,
                r.hot2,
                degrees_text(r.min_angle_deg, r.min_angle_bound),
                degrees_text(r.max_angle_deg, r.max_angle_bound),
                r.inverted,
                r.hidden,
                if r.regular { "yes" } else { "NO" },
                opt(r.l2),
                r.max_err,
                r.time_s,
                r.start.as_deref().unwrap_or("")
            );
        }
        let _ = writeln!(s, "\n## The goal, per mesh (nsh against lloyd and odt)\n");
        let _ = writeln!(s, "| mesh | ★1 < lloyd | ★1 < odt | L2 / lloyd | ≤ 1.05 | regular | none inverted | positive | none hidden | met |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
        let yn = |b: bool| if b { "yes" } else { "NO" };
        for g in &self.goals {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                g.mesh,
                yn(g.below_lloyd),
                yn(g.below_odt),
                g.l2_ratio_to_lloyd.map_or("undefined".into(), |r| format!("{r:.4}")),
                yn(g.l2_ok),
                yn(g.regular),
                yn(g.no_inverted),
                yn(g.positive),
                yn(g.no_hidden),
                yn(g.met)
            );
        }
        s
    }
}
