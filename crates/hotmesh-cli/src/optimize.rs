//! `hotmesh optimize` and `hotmesh optimize-study`.

use super::args::EnergyArgs;
use super::commands::{Session, provenance, spec_json};
use hotmesh::energy::{evaluate, Precision};
use hotmesh::io::save;
use hotmesh::study::optimize_compare::{run_compare, CompareOptions};
use hotmesh::optimize::log::to_csv;
use hotmesh::plot::energy_history;
use hotmesh::optimize::study_meshes::StudyMesh;
use hotmesh::dec::{DecErrorGoal, ErrorNorm, Manufactured, Solution};
use hotmesh::optimize::sizing::Sizing;
use hotmesh::optimize::{optimize, Goal, IterRow, Method, MethodOptions, NshStart};
use anyhow::{bail, Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::io::IsTerminal;
use std::path::PathBuf;

/// `optimize --direction`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DirectionArg {
    Lbfgs,
    NewtonCg,
    SteepestDescent,
}

#[derive(Args, Debug, Clone)]
#[command(after_long_help = "\
Methods (boundary vertices and weights fixed, the input's boundary edges constrained, vertex \
count kept):
  nsh    [N]'s method: the line search evaluates E_RT, the energy of the re-triangulated trial \
point (steps cross flips); strong Wolfe (c1 = 1e-4, c2 = 0.9) with Armijo backtracking \
(rho = 1/2) where a kink defeats it; edge collapse / near-hidden vertex removal, each paired \
with an insertion and accepted only when E_RT drops. Starts from the best of the input, \
Lloyd's and ODT's results (--nsh-start).
  hot    [H]'s loop: the line search on the extrapolation f(M'), re-triangulation after.
  lloyd  Lloyd / CVT: every free vertex to its (domain-clipped) Voronoi cell's centroid.
  odt    Chen-Xu's optimal Delaunay triangulation update.
  laplacian  Laplacian smoothing: every free vertex to the mean of its neighbours (the oldest \
smoother, a baseline below Lloyd and ODT).
  dec-error  The DEC Poisson error of --problem itself (--error-norm: l2-field, the default, \
the L2 error of the interpolated solution over the domain; l2, nodal; pN, a smooth surrogate \
of the max norm), minimized by nsh's loop on its adjoint gradient (one Cholesky \
factorization, two solves per evaluation), from the best of the input, Lloyd's and ODT's \
results by that error. A reference, not a mesher: it knows the solution, and answers how good \
a mesh with this many vertices can be for this problem.

The per-iteration log (--log CSV, --log-json) has E(M), f(M'), E(M''), flips, collapses, \
removals, insertions, step lengths, gradient norm, min/max angle, inverted, hidden, wall time.")]
pub struct OptimizeArgs {
    pub mesh: PathBuf,
    #[command(flatten)]
    pub energy: EnergyArgs,
    /// The optimized mesh (.json, .node/.ele, .msh, .vtu).
    #[arg(short, long)]
    pub output: PathBuf,
    #[arg(long, value_enum, default_value = "nsh")]
    pub method: Method,
    /// Iterations of hot/nsh.
    #[arg(long, default_value_t = 200)]
    pub iters: usize,
    /// Most iterations of Lloyd/ODT (also for nsh's warm start).
    #[arg(long, default_value_t = 300)]
    pub smooth_iters: usize,
    /// Lloyd/ODT/Laplacian (and nsh's warm starts): log every N-th iteration and the last one.
    /// The update never reads the log, so the mesh is the same bits for every N; the rows left
    /// out save their two energy passes and angle scan (about 40% of a smoother's step).
    #[arg(long, default_value_t = 1, value_name = "N", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub log_every: usize,
    /// Lloyd/ODT/Laplacian (and nsh's warm starts): how far one step may move a vertex: none
    /// (the whole way to its target), or half-inradius (at most half the smallest inradius of
    /// its triangles, optimesh's safeguard: runs comparable step for step with optimesh's).
    #[arg(long, value_enum, default_value = "none")]
    pub step_limit: hotmesh::optimize::smooth::StepLimit,
    /// The spacing every method keeps (Lloyd, ODT, hot, nsh, and the warm starts): input (the
    /// input's own local spacing, smoothed; a graded mesh stays graded), uniform (the classical
    /// methods), a FILE with one spacing per input vertex (one number a line, in vertex order),
    /// or an expression in x, y, r, theta (the language of poisson --exact), e.g.
    /// "0.01 + 0.05*r", evaluated at the input's vertices.
    #[arg(long, default_value = "input", value_name = "input|uniform|FILE|EXPR")]
    pub sizing: String,
    /// Where nsh's descent starts.
    #[arg(long, value_enum, default_value = "best")]
    pub nsh_start: NshStart,
    /// Whether to optimize the interior weights too (default: hot yes, nsh no — with weights,
    /// nsh's DEC Poisson error on the study meshes is 6-7% above Lloyd's).
    #[arg(long)]
    pub weights: Option<bool>,
    /// hot only: keep the connectivity (the labeled abstract triangulation moves; no
    /// re-triangulation). The other methods re-triangulate by definition and refuse it.
    #[arg(long)]
    pub keep_connectivity: bool,
    /// dec-error: the problem with a known solution whose DEC error is minimized (every
    /// method: the problem whose error is reported before and after).
    #[arg(long, value_enum)]
    pub problem: Option<Manufactured>,
    /// Your own exact solution u(x, y) instead of --problem (the language of poisson --exact,
    /// e.g. "exp(x)*sin(y)"): dec-error minimizes its DEC error, every method reports it
    /// before and after. f = −Δu and the gradients of u and f come from dual numbers.
    #[arg(long, value_name = "EXPR", conflicts_with = "problem")]
    pub exact: Option<String>,
    /// dec-error: the norm of the error minimized: l2-field (∫ (Π u_h − u)² over the domain,
    /// Π u_h the piecewise-linear interpolant: interpolation error included), l2 (the
    /// ⋆0-weighted nodal error) or pN (Σ ⋆0 |e|^N). The nodal norms have one value per vertex
    /// against two coordinates, so they can be driven nearly to zero by fitting the vertices to
    /// the problem: a fit, not a limit (2.95e-3 -> 5.3e-5 on a 600-vertex L, whose field error
    /// is then 1.1e-3, twice the field optimum's 5.6e-4).
    #[arg(long, default_value = "l2-field")]
    pub error_norm: ErrorNorm,
    /// Let nsh's moves remove a vertex without re-inserting it, when that lowers the energy.
    #[arg(long)]
    pub allow_count_change: bool,
    /// hot, nsh and dec-error: each step's direction: L-BFGS (memory 7), truncated Newton
    /// (conjugate gradients on H d = -g, at most --max-cg Hessian-vector products a step; exact
    /// products for the plain energy, gradient differences with a sizing field or dec-error),
    /// or steepest descent.
    #[arg(long, value_enum, default_value = "lbfgs")]
    pub direction: DirectionArg,
    /// --direction newton-cg: the most Hessian-vector products per step.
    #[arg(long, default_value_t = 20, value_name = "K")]
    pub max_cg: usize,
    /// nsh and dec-error: a quality floor. The descent never accepts a mesh whose smallest
    /// angle is not certainly at least DEG degrees, and starts only from a candidate that meets
    /// it: the result's smallest angle is at least the smaller of DEG and the input's. dec-error without a floor accepts slivers where they lower the
    /// error; with one it answers "how good can a mesh of this quality be for the problem".
    #[arg(long, value_name = "DEG")]
    pub min_angle: Option<f64>,
    /// The per-iteration log as CSV.
    #[arg(long)]
    pub log: Option<PathBuf>,
    /// The per-iteration log as JSON.
    #[arg(long)]
    pub log_json: Option<PathBuf>,
    /// The energy against iteration (.png or .svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print the run as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug, Clone)]
pub struct StudyArgs {
    /// Output folder for report.md, report.json and the energy pictures.
    #[arg(long, default_value = "out/optimize-study")]
    pub out: PathBuf,
    /// Vertices of each study mesh (8 to 1,000,000: every method runs on every mesh).
    #[arg(long, default_value_t = 2000, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(8..=1_000_000))]
    pub vertices: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, default_value_t = 200)]
    pub iters: usize,
    #[arg(long, default_value_t = 300)]
    pub smooth_iters: usize,
    /// Whether hot and nsh also optimize the interior weights (default: hot yes, nsh no).
    #[arg(long)]
    pub weights: Option<bool>,
    /// Which meshes (default: all three).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub meshes: Vec<StudyMesh>,
    #[arg(long)]
    pub json: bool,
}

/// `--sizing`: a keyword, a file of per-vertex spacings, or an expression sampled at the
/// vertices. Every value must be a positive finite spacing (checked here, with the line or the
/// vertex named, and again by the library).
fn sizing_of(arg: &str, mesh: &hotmesh::mesh::LabeledMesh) -> Result<Sizing> {
    let n = mesh.n_vertices();
    let values: Vec<f64> = match arg {
        "input" => return Ok(Sizing::Input),
        "uniform" => return Ok(Sizing::Uniform),
        path if std::path::Path::new(path).is_file() => {
            let text = std::fs::read_to_string(path).with_context(|| format!("--sizing {path}"))?;
            let mut v = Vec::with_capacity(n);
            for (i, line) in text.lines().enumerate() {
                let t = line.trim();
                if t.is_empty() || t.starts_with('#') {
                    continue;
                }
                let x: f64 = t.parse().map_err(|_| anyhow::anyhow!("{path}:{}: {t:?} is not a number", i + 1))?;
                if !(x.is_finite() && x > 0.0) {
                    bail!("{path}:{}: the spacing {x} is not positive and finite", i + 1);
                }
                v.push(x);
            }
            if v.len() != n {
                bail!("{path}: {} spacings for a mesh of {n} vertices (one per vertex, in order)", v.len());
            }
            v
        }
        expr => {
            let e: hotmesh::dec::expr::Expr = expr
                .parse()
                .map_err(|m: hotmesh::Failure| anyhow::anyhow!("--sizing: not input, uniform or a file, and not an expression: {m}"))?;
            let v: Vec<f64> = mesh.labels.points.iter().map(|p| e.at(p[0], p[1])).collect();
            if let Some(k) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                let p = mesh.labels.points[k];
                bail!("--sizing {expr}: the spacing at vertex {k} ({}, {}) is {}: it must be positive and finite", p[0], p[1], v[k]);
            }
            v
        }
    };
    Ok(Sizing::Values(values))
}

fn bar(len: u64, msg: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::new(len);
    b.set_style(ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} {wide_msg}").unwrap_or_else(|_| ProgressStyle::default_bar()));
    b.set_message(msg.to_string());
    b
}

pub fn cmd_optimize(session: &Session, a: &OptimizeArgs) -> Result<()> {
    if a.energy.precision != Precision::F64 {
        bail!(
            "--precision {}: optimize runs its line searches in f64 only (a higher precision would make every trial evaluation tens of times slower); the final energies are re-evaluated with the auto precision ladder and printed with their error estimates",
            a.energy.precision
        );
    }
    super::output::distinct_outputs(
        &a.mesh,
        &[("-o", Some(&a.output)), ("--log", a.log.as_deref()), ("--log-json", a.log_json.as_deref()), ("--plot", a.plot.as_deref())],
    )?;
    let loaded = session.load_mesh(&a.mesh)?;
    let spec = a.energy.spec();
    // The line searches run in f64: where the objective (or a squared edge length) is not a
    // finite f64, nothing the optimizer printed would mean anything.
    let start = hotmesh::energy::energy::<f64>(&loaded.mesh, &spec);
    let squares_finite = loaded.mesh.topology.edges().iter().all(|&[i, j]| {
        let (p, q) = (loaded.mesh.point(i), loaded.mesh.point(j));
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).is_finite()
    });
    if !(squares_finite && start.as_ref().is_ok_and(|e| e.is_finite())) {
        bail!(
            "{}: {spec} is {} in f64 and the optimizer works in f64: the coordinates are too large or too small (rescale the mesh towards unit size)",
            a.mesh.display(),
            start.map_or_else(|e| e.to_string(), |e| format!("{e:e}"))
        );
    }
    let mut o = MethodOptions::new(a.method, spec);
    o.iters = a.iters;
    o.smooth.iters = a.smooth_iters;
    o.smooth.log_every = a.log_every;
    o.smooth.step_limit = a.step_limit;
    o.nsh_start = a.nsh_start;
    o.smooth.sizing = sizing_of(&a.sizing, &loaded.mesh)?;
    if let Some(w) = a.weights {
        o.optimize_weights = w;
    }
    o.moves.allow_count_change = a.allow_count_change;
    o.keep_connectivity = a.keep_connectivity;
    o.angle_floor_deg = a.min_angle;
    o.direction = match a.direction {
        DirectionArg::Lbfgs => o.direction,
        DirectionArg::NewtonCg => hotmesh::optimize::Direction::NewtonCg { max_cg: a.max_cg },
        DirectionArg::SteepestDescent => hotmesh::optimize::Direction::SteepestDescent,
    };
    let problem = super::dec::problem_arg(a.exact.as_deref(), a.problem)?;
    match (a.method, &problem) {
        (Method::DecError, None) => bail!("--method dec-error needs --problem or --exact: the problem whose DEC error is minimized"),
        (Method::DecError, Some(problem)) => o.goal = Goal::DecError(DecErrorGoal { problem: problem.clone(), norm: a.error_norm }),
        _ => {}
    }
    // dec-error runs five smoothers (Lloyd, ODT, three Hessian-graded Lloyds) and descends from
    // every start (those and the input); a descent that converges early leaves the bar short.
    let total = match a.method {
        Method::DecError => 6 * a.iters + 5 * a.smooth_iters,
        _ => a.iters + 2 * a.smooth_iters,
    };
    let pb = bar(total as u64, a.method.name());
    // A row stands for the iterations since its stage's row before it (`--log-every`).
    let mut before: Option<(String, usize)> = None;
    let mut observe = |r: &IterRow| {
        pb.inc(hotmesh::optimize::log::iterations_since(before.as_ref().map(|(s, i)| (s.as_str(), *i)), r) as u64);
        before = Some((r.stage.clone(), r.iter));
        pb.set_message(format!("{} iter {} E = {:.6e}", r.stage, r.iter, r.after));
    };
    let r = optimize(&loaded.mesh, &o, &mut observe).with_context(|| format!("{}: optimizing with {}", a.mesh.display(), a.method.name()))?;
    pb.finish_and_clear();
    for (name, why) in &r.failed_starts {
        eprintln!("warning: the {name} warm start failed and was skipped: {why}");
    }
    super::output::write_atomic(&a.output, |tmp| Ok(save(tmp, &r.mesh, &[])?))?;
    if let Some(p) = &a.log {
        super::output::write_atomic(p, |tmp| Ok(std::fs::write(tmp, to_csv(&r.rows))?))?;
    }
    if let Some(p) = &a.log_json {
        super::output::write_atomic(p, |tmp| Ok(std::fs::write(tmp, serde_json::to_string_pretty(&r.rows)?)?))?;
    }
    if let Some(p) = &a.plot {
        energy_history(p, &r.rows, &format!("{} on {}: {spec}", a.method.name(), loaded.source), &format!("hotmesh {}", env!("CARGO_PKG_VERSION")))?;
    }
    let initial = evaluate(&loaded.mesh, &spec, Precision::Auto)?;
    let fin = evaluate(&r.mesh, &spec, Precision::Auto)?;
    // The yardstick: ★-HOT as [H] computes it (formula, signed boundary), same star and
    // normalization.
    let yard = hotmesh::energy::EnergySpec::formula(spec.star).normalized(spec.normalization);
    let (hot0, hot1) = (evaluate(&loaded.mesh, &yard, Precision::Auto)?, evaluate(&r.mesh, &yard, Precision::Auto)?);
    let angles = hotmesh::optimize::log::angles(&r.mesh);
    // The problem's DEC error before and after (f64 solves whose residual is checked).
    let dec_errors = match &problem {
        // Each with its rigorous bounds, or refused (exit 3) where the solve cannot be bounded.
        Some(problem) => Some((
            hotmesh::dec::certify::solve_vouched(&loaded.mesh, &problem).with_context(|| format!("{}: the DEC error of the input", a.mesh.display()))?,
            hotmesh::dec::certify::solve_vouched(&r.mesh, &problem).context("the DEC error of the optimized mesh")?,
        )),
        None => None,
    };
    if a.json {
        let obj = json!({
            "method": a.method,
            "spec": spec_json(&spec),
            "options": o,
            "initial_energy": initial.value,
            "final_energy": fin.value,
            "initial_hot": hot0.value,
            "final_hot": hot1.value,
            "evaluated": { "initial": initial, "final": fin, "initial_hot": hot0, "final_hot": hot1 },
            "start": r.start,
            "start_energies": r.start_energies,
            "final_objective": r.final_objective,
            "failed_starts": r.failed_starts,
            "reason": r.reason,
            "iterations": hotmesh::optimize::log::iterations_run(&r.rows),
            "hidden": r.hidden,
            "dec_error": dec_errors.as_ref().map(|(i, f)| json!({
                "problem": problem,
                "initial": i.norms, "final": f.norms,
                "initial_bounds": i.bounds, "final_bounds": f.bounds,
            })),
            "inverted": angles.inverted,
            "min_angle_deg": angles.min_deg,
            "max_angle_deg": angles.max_deg,
            "angle_bounds": { "min": angles.min_bound, "max": angles.max_bound },
            "wall_s": r.wall_s,
            "rows": r.rows,
            "output": a.output.display().to_string(),
            "provenance": provenance(&loaded),
        });
        println!("{}", serde_json::to_string_pretty(&obj)?);
    } else {
        println!(
            "{} {spec}: {:.10e} -> {:.10e} (relative error bounds {}, {}; precision {}) in {} iterations{}",
            a.method.name(),
            initial.value,
            fin.value,
            hotmesh::energy::rounded_up(initial.relative_error_bound, 1),
            hotmesh::energy::rounded_up(fin.relative_error_bound, 1),
            fin.precision,
            hotmesh::optimize::log::iterations_run(&r.rows),
            r.start.as_ref().map_or(String::new(), |s| format!(", started from {s}"))
        );
        use hotmesh::optimize::log::degrees_text;
        println!(
            "angles {} to {}, {} inverted, {} hidden, {:.1} s",
            degrees_text(angles.min_deg, angles.min_bound),
            degrees_text(angles.max_deg, angles.max_bound),
            angles.inverted,
            r.hidden,
            r.wall_s
        );
        if r.reason == Some(hotmesh::optimize::StopReason::MaxIterations) {
            eprintln!("note: stopped at the iteration cap, not converged (raise --iters / --smooth-iters)");
        }
        if let (Some((i, f)), Some(problem)) = (&dec_errors, &problem) {
            use super::output::vouched;
            let l2 = |v: &hotmesh::dec::certify::VouchedSolve| match v.norms.l2.filter(|_| v.bounds.l2.is_finite()) {
                Some(x) => vouched(x, v.bounds.l2),
                None => format!("{} (|⋆0|-weighted: some ⋆0 ≤ 0 or not certainly > 0)", vouched(v.norms.l2_abs, v.bounds.l2_abs)),
            };
            println!(
                "DEC error of {}: L2 {} -> {}, max {} -> {}, field L2 {} -> {} (rigorous bounds on the f64 solves)",
                problem.describe(),
                l2(i),
                l2(f),
                vouched(i.norms.max, i.bounds.max),
                vouched(f.norms.max, f.bounds.max),
                vouched(i.norms.l2_field, i.bounds.l2_field),
                vouched(f.norms.l2_field, f.bounds.l2_field)
            );
        }
        eprintln!("wrote {}", a.output.display());
    }
    Ok(())
}

pub fn cmd_optimize_study(a: &StudyArgs) -> Result<()> {
    let o = CompareOptions {
        meshes: if a.meshes.is_empty() { StudyMesh::ALL.to_vec() } else { a.meshes.clone() },
        vertices: a.vertices,
        seed: a.seed,
        iters: a.iters,
        smooth_iters: a.smooth_iters,
        optimize_weights: a.weights,
        ..CompareOptions::default()
    };
    let pb = bar((o.meshes.len() * 5) as u64, "optimize-study");
    let report = run_compare(&o, &mut |mesh, method| {
        pb.inc(1);
        pb.set_message(format!("{mesh}: {method}"));
    })
    .map_err(anyhow::Error::msg)?;
    pb.finish_and_clear();
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let md = report.to_markdown();
    std::fs::write(a.out.join("report.md"), &md)?;
    std::fs::write(a.out.join("report.json"), serde_json::to_string_pretty(&report)?)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{md}");
        eprintln!("wrote {}", a.out.join("report.md").display());
    }
    Ok(())
}
