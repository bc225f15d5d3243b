//! `poisson`, `dec`, `convergence` and `dec-study`: the DEC commands.

use super::commands::{Session, provenance};
use hotmesh::dec::expr::Expr;
use hotmesh::dec::{certify, dirichlet_system, finite_hodge_stars, solve_system_keeping_factor, Backend, Domain, Manufactured, Problem, Solution, Stage, StarSummary};
use hotmesh::study::{producers, refinement_study, RefinementOptions, RefinementReport, WeightUse};
use hotmesh::io::{Field, FieldLocation};
use hotmesh::mesh::LabeledMesh;
use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::json;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
pub struct PoissonArgs {
    pub mesh: PathBuf,
    #[arg(long, value_enum, default_value = "sin-sin")]
    pub problem: Manufactured,
    /// Your own exact solution u(x, y) instead of --problem, e.g. "exp(x)*sin(y)" or
    /// "r^(2/3)*sin(2*theta/3)": + - * / ^, parentheses, x, y, r, theta (in [0, 2π)), pi, e,
    /// sin cos tan exp log sqrt sinh cosh tanh atan abs pow(a, b). f = −Δu is derived from it
    /// by second-order dual numbers; the Dirichlet data is u on the boundary.
    #[arg(long, value_name = "EXPR", conflicts_with = "problem")]
    pub exact: Option<String>,
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug, Clone)]
pub struct DecArgs {
    pub mesh: PathBuf,
    /// Write ⋆0 (per vertex), ⋆1 (per edge) and ⋆2 (per triangle) to the file given by -o.
    #[arg(long, requires = "output")]
    pub stars: bool,
    /// .csv (columns star,id,vertices,value), .json, or .vtu (⋆0 point data, ⋆2 triangle cell
    /// data, ⋆1 on line cells, one per edge, after the triangles).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print the summary as JSON (all vertices and edges with a star ≤ 0).
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug, Clone)]
pub struct ConvergenceArgs {
    #[arg(long, value_enum, default_value = "square")]
    pub domain: Domain,
    /// The known solution. Default: sin-sin on the square and the disk, lshape-corner on the
    /// L-shape, log-radius on the holed square.
    #[arg(long, value_enum)]
    pub problem: Option<Manufactured>,
    /// Number of refinement levels (2 to 12).
    #[arg(long, default_value_t = 4, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=12))]
    pub levels: usize,
    /// Vertices at the coarsest level (10 to 10,000,000; the finest level, base × factor^(levels−1),
    /// at most 10,000,000 too).
    #[arg(long, default_value_t = 500, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(10..=super::generate::MAX_VERTICES as u64))]
    pub base: usize,
    /// Vertex-count ratio between levels (4 halves h; 2 to 16).
    #[arg(long, default_value_t = 4, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=16))]
    pub factor: usize,
    /// Mesh producers, comma-separated: input (the generated mesh), lloyd, odt, laplacian (the
    /// classical smoothers), hot ([H]'s loop, positions and weights), nsh ([N]'s improvement, positions),
    /// nsh-w (nsh, positions and weights). All optimize ★1-HOT with the boundary fixed.
    #[arg(long, value_delimiter = ',', default_value = "input")]
    pub method: Vec<String>,
    /// Optimizer iterations at most.
    #[arg(long, default_value_t = 50)]
    pub iters: usize,
    /// Also solve each mesh with its weights set to zero (same triangulation).
    #[arg(long)]
    pub unweighted: bool,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder: convergence.csv, report.md, convergence.png.
    #[arg(long, default_value = "out/convergence")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: bool,
}

fn default_problem(d: Domain) -> Manufactured {
    match d {
        Domain::Square | Domain::Disk => Manufactured::SinSin,
        Domain::LShape => Manufactured::LShapeCorner,
        Domain::Holed => Manufactured::LogRadius,
    }
}

/// The problem `--exact EXPR` or `--problem NAME` names (`--exact` first; clap makes them
/// exclusive): what `poisson` solves and `optimize` measures or minimizes.
pub fn problem_arg(exact: Option<&str>, builtin: Option<Manufactured>) -> Result<Option<Problem>> {
    Ok(match exact {
        Some(e) => Some(Problem::Expr(e.parse::<Expr>().map_err(anyhow::Error::msg).context("--exact")?)),
        None => builtin.map(Problem::Builtin),
    })
}

pub fn cmd_poisson(session: &Session, a: &PoissonArgs) -> Result<()> {
    let path = &a.mesh;
    // The stages before the solver's own: loading, the stars, the assembly.
    let mut stages = Vec::new();
    let loaded = Stage::timed(&mut stages, "load", || session.load_mesh(path))?;
    let m = &loaded.mesh;
    let problem = problem_arg(a.exact.as_deref(), Some(a.problem))?.expect("--problem has a default");
    problem.check_fits(m).with_context(|| format!("{}: {}", path.display(), if a.exact.is_some() { "--exact" } else { "--problem" }))?;
    let stars = Stage::timed(&mut stages, "Hodge stars", || finite_hodge_stars(m)).with_context(|| format!("{}: Hodge stars", path.display()))?;
    // f and g at the vertices: libm's values, with rigorous bounds on the exact ones.
    let data = Stage::timed(&mut stages, "data", || certify::BoundedData::of(m, &problem));
    let sys = Stage::timed(&mut stages, "assembly", || dirichlet_system(m, &stars, &data.f_values(), &data.g_values()))
    .with_context(|| format!("{}: Poisson assembly", path.display()))?;
    let (sol, factor) = solve_system_keeping_factor(&sys, Backend::FaerLlt).with_context(|| format!("{}: Poisson solve", path.display()))?;
    stages.extend(sol.stages.iter().cloned());
    let err = Stage::timed(&mut stages, "error norms", || hotmesh::dec::error_norms(m, &stars, &sol.u, &problem));
    // Every printed norm is vouched for by a rigorous bound, or the command refuses (exit 3).
    let bounded = Stage::timed(&mut stages, "bounded stars", || certify::bounded_stars(m)).with_context(|| format!("{}: Hodge stars", path.display()))?;
    let solve_bound = Stage::timed(&mut stages, "solve bound", || certify::bound_solution(m, &bounded, &sys, &data, &sol.u, factor.as_ref()))
        .with_context(|| format!("{}: {}", path.display(), problem.describe()))?;
    let bounds = Stage::timed(&mut stages, "norm bounds", || certify::vouched_norms(m, &bounded, &sol.u, &solve_bound, &problem, &err));
    // l2 is printed only where its definition (every interior ⋆0 > 0) is certain.
    let l2 = err.l2.filter(|_| bounds.l2.is_finite());
    for (name, b) in [("|⋆0|-L2", bounds.l2_abs), ("max", bounds.max), ("field L2", bounds.l2_field)] {
        if !b.is_finite() {
            return Err(anyhow::Error::new(hotmesh::dec::DecError::Unvouched { vertex: 0, why: format!("the {name} error's bound is not finite") }))
                .with_context(|| path.display().to_string());
        }
    }
    let summary = StarSummary::new(m, &stars);
    if a.json {
        let obj = json!({
            "problem": problem.describe(),
            "l2": l2,
            "l2_abs": err.l2_abs,
            "l2_field": err.l2_field,
            "max": err.max,
            "bounds": {
                "l2": l2.map(|_| bounds.l2),
                "l2_abs": bounds.l2_abs,
                "l2_field": bounds.l2_field,
                "max": bounds.max,
                "solution_max": solve_bound.max,
                "by": solve_bound.by,
                "what": "rigorous bounds on |printed − exact|: exact = the DEC solution of the f64 mesh in exact arithmetic, with the exact f, g and u of the problem as written (exact π, exact elementary functions) at the vertices (and at the quadrature points for l2_field)",
            },
            "solver": format!("{:?}", sol.method),
            "backend": sol.backend,
            "ordering": sol.ordering,
            "factor_nnz": sol.factor_nnz,
            "residual": sol.residual,
            "nonpositive_star1": sol.nonpositive_star1,
            "interior_vertices": sol.n_interior,
            "star0_sum": summary.star0_sum,
            "star0_abs_sum": summary.star0_abs_sum,
            "mesh_area": summary.mesh_area,
            "notes": summary.notes,
            "stage_seconds": stages,
            "provenance": provenance(&loaded),
        });
        println!("{}", serde_json::to_string_pretty(&obj)?);
    } else {
        let l2 = match (err.l2, l2) {
            (_, Some(v)) => super::output::vouched(v, bounds.l2),
            (Some(_), None) => "undecided (the sign of some interior ⋆0 is not certain)".to_string(),
            (None, None) => "undefined (some interior ⋆0 ≤ 0)".to_string(),
        };
        println!(
            "{} on {} ({} interior vertices): L2 error {l2}, |⋆0|-L2 {}, max {}, field L2 (interpolant, 7-point rule) {}",
            problem.describe(), loaded.source, sol.n_interior, super::output::vouched(err.l2_abs, bounds.l2_abs), super::output::vouched(err.max, bounds.max), super::output::vouched(err.l2_field, bounds.l2_field)
        );
        let fill = match (sol.factor_nnz, sol.ordering) {
            (Some(nnz), Some(o)) => format!(", nnz(L) {nnz} ({o:?} order)"),
            _ => String::new(),
        };
        println!(
            "  solver {:?} ({:?}){fill}, residual {:.1e} (checked), {} edges with ⋆1 ≤ 0; the solution is within {} of the exact DEC solution at every vertex (an H-matrix certificate)",
            sol.method, sol.backend, sol.residual, sol.nonpositive_star1, hotmesh::energy::rounded_up(solve_bound.max, 1)
        );
        for n in summary.notes.iter().skip(1) {
            println!("  note: {n}");
        }
    }
    Ok(())
}

/// The vertex count of each refinement level, `base · factor^k`, refused (exit 2) when the
/// finest exceeds [`super::generate::MAX_VERTICES`] (checked: no wrap-around).
fn level_sizes(levels: usize, base: usize, factor: usize) -> Result<Vec<usize>> {
    let max = super::generate::MAX_VERTICES;
    (0..levels)
        .map(|k| {
            factor
                .checked_pow(k as u32)
                .and_then(|p| p.checked_mul(base))
                .filter(|&n| n <= max)
                .ok_or_else(|| anyhow::anyhow!("--base {base} × --factor {factor}^{k} is more than {max} vertices at level {}: choose fewer levels or a smaller base", k + 1))
        })
        .collect()
}

fn list(v: &[usize], max: usize) -> String {
    let mut s: Vec<String> = v.iter().take(max).map(|x| x.to_string()).collect();
    if v.len() > max {
        s.push(format!("… ({} more)", v.len() - max));
    }
    s.join(" ")
}

fn extension(p: &Path) -> String {
    p.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase()
}

fn write_stars(path: &Path, m: &LabeledMesh, s: &hotmesh::dec::HodgeStars<f64>, summary: &StarSummary, prov: serde_json::Value) -> Result<()> {
    let topo = &m.topology;
    match extension(path).as_str() {
        "csv" => {
            let mut out = String::from("star,id,vertices,value\n");
            for (v, x) in s.star0.iter().enumerate() {
                let _ = writeln!(out, "0,{v},{v},{x:e}");
            }
            for (e, [i, j]) in topo.edges().iter().enumerate() {
                let _ = writeln!(out, "1,{e},{i} {j},{:e}", s.star1[e]);
            }
            for (t, [a, b, c]) in topo.triangles().iter().enumerate() {
                let _ = writeln!(out, "2,{t},{a} {b} {c},{:e}", s.star2[t]);
            }
            std::fs::write(path, out).with_context(|| format!("{}: cannot write", path.display()))?;
        }
        "json" => {
            let edges: Vec<[usize; 2]> = topo.edges().iter().map(|e| e.map(|v| v.index())).collect();
            let obj = json!({
                "star0": s.star0, "star1": s.star1, "star2": s.star2, "edges": edges,
                "summary": summary, "provenance": prov,
            });
            std::fs::write(path, serde_json::to_string(&obj)?).with_context(|| format!("{}: cannot write", path.display()))?;
        }
        "vtu" => {
            let fields = [
                Field { name: "star0", location: FieldLocation::Point, values: &s.star0 },
                Field { name: "star2", location: FieldLocation::Cell, values: &s.star2 },
            ];
            hotmesh::io::write_vtu_with_edges(path, m, &fields, &[("star1", &s.star1)])
                .with_context(|| format!("{}: cannot write", path.display()))?;
        }
        other => bail!("{}: unknown star output format {other:?} (use .csv, .json or .vtu)", path.display()),
    }
    Ok(())
}

pub fn cmd_dec(session: &Session, a: &DecArgs) -> Result<()> {
    super::output::distinct_outputs(&a.mesh, &[("-o", a.output.as_deref())])?;
    let loaded = session.load_mesh(&a.mesh)?;
    let m = &loaded.mesh;
    let stars = finite_hodge_stars(m).with_context(|| format!("{}: Hodge stars", a.mesh.display()))?;
    let summary = StarSummary::new(m, &stars);
    if let (true, Some(out)) = (a.stars, &a.output) {
        write_stars(out, m, &stars, &summary, provenance(&loaded))?;
        eprintln!("wrote {}", out.display());
    } else if a.output.is_some() {
        bail!("-o names where the stars go: add --stars");
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&json!({"summary": summary, "provenance": provenance(&loaded)}))?);
        return Ok(());
    }
    println!(
        "{}: {} vertices, {} edges, {} triangles",
        loaded.source, summary.n_vertices, summary.n_edges, summary.n_triangles
    );
    println!(
        "⋆0 ≤ 0 at {} vertices ({} interior): {}",
        summary.nonpositive_star0.len(),
        summary.nonpositive_star0_interior,
        list(&summary.nonpositive_star0, 30)
    );
    println!(
        "⋆1 ≤ 0 on {} edges ({} on the boundary): {}",
        summary.nonpositive_star1.len(),
        summary.nonpositive_star1_boundary,
        list(&summary.nonpositive_star1, 30)
    );
    if !summary.nonpositive_star2.is_empty() {
        println!("⋆2 ≤ 0 on {} triangles: {}", summary.nonpositive_star2.len(), list(&summary.nonpositive_star2, 30));
    }
    for n in &summary.notes {
        println!("{n}");
    }
    Ok(())
}

/// Runs every method (and weight use) of a convergence command, rendering progress.
fn run_refinement(a: &ConvergenceArgs, domain: Domain, problem: Manufactured, levels: &[usize]) -> Result<Vec<RefinementReport>> {
    let methods: Vec<_> = a
        .method
        .iter()
        .map(|m| producers::producer(m.trim(), a.iters).map_err(anyhow::Error::msg))
        .collect::<Result<_>>()?;
    let uses = if a.unweighted { vec![WeightUse::Weighted, WeightUse::Unweighted] } else { vec![WeightUse::Weighted] };
    let bar = indicatif::ProgressBar::new((methods.len() * levels.len()) as u64);
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]").expect("static template"));
    let mut out = Vec::new();
    for p in &methods {
        bar.set_message(format!("{:?} {}", domain, p.name));
        let opts = RefinementOptions { domain, problem, levels: levels.to_vec(), seed: a.seed, weights: uses.clone() };
        out.extend(refinement_study(&opts, p, &mut |k, _| {
            if k > 0 {
                bar.inc(1);
            }
        }));
    }
    bar.finish_and_clear();
    Ok(out)
}

/// A log-log picture of the L2 and max errors against h, one curve per report and norm.
pub fn refinement_plot(path: &Path, title: &str, reports: &[RefinementReport], caption: &str) -> Result<()> {
    use hotmesh::plot::{curve_plot, CurveOptions, Series};
    let mut series = Vec::new();
    for r in reports {
        let x: Vec<f64> = r.rows.iter().map(|row| row.h).collect();
        let tag = format!("{:?} {} {:?}", r.domain, r.method, r.weights);
        series.push(Series { label: format!("{tag} l2"), x: x.clone(), y: r.rows.iter().map(|row| row.norms.map(|n| n.l2_abs)).collect() });
        series.push(Series { label: format!("{tag} max"), x, y: r.rows.iter().map(|row| row.norms.map(|n| n.max)).collect() });
    }
    let opts = CurveOptions {
        title: title.to_string(),
        x_label: "h".into(),
        y_label: "error".into(),
        log_x: true,
        log_abs_y: true,
        size: (1000, 700),
        marks: vec![],
        caption: caption.to_string(),
    };
    Ok(curve_plot(path, &series, &opts)?)
}

pub fn cmd_convergence(a: &ConvergenceArgs) -> Result<()> {
    if a.levels < 2 || a.base < 10 || a.factor < 2 {
        bail!("need --levels ≥ 2, --base ≥ 10 and --factor ≥ 2 (got {}, {}, {})", a.levels, a.base, a.factor);
    }
    let problem = a.problem.unwrap_or_else(|| default_problem(a.domain));
    let levels = level_sizes(a.levels, a.base, a.factor)?;
    let reports = run_refinement(a, a.domain, problem, &levels)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create", a.out.display()))?;
    let mut csv = String::new();
    for (k, r) in reports.iter().enumerate() {
        let c = r.to_csv();
        csv += if k == 0 { &c } else { c.split_once('\n').map_or("", |x| x.1) };
    }
    let command = format!(
        "hotmesh convergence --domain {:?} --problem {:?} --levels {} --base {} --factor {} --method {} --seed {}{}",
        a.domain, problem, a.levels, a.base, a.factor, a.method.join(","), a.seed, if a.unweighted { " --unweighted" } else { "" }
    )
    .to_lowercase();
    std::fs::write(a.out.join("convergence.csv"), csv)?;
    let title = format!("DEC convergence: {:?} on the {:?} domain", problem, a.domain);
    std::fs::write(a.out.join("report.md"), hotmesh::study::refinement::reports_markdown(&title, &reports, &command))?;
    refinement_plot(&a.out.join("convergence.png"), &title, &reports, &command)?;
    // No level solved: nothing was measured, and a run that measured nothing has failed (the
    // report saying why is written first).
    if reports.iter().all(|r| r.rows.iter().all(|row| row.norms.is_none())) {
        let why = reports
            .iter()
            .flat_map(|r| r.rows.iter().map(move |row| (r, row)))
            .find_map(|(r, row)| row.error.as_ref().map(|e| format!("{} level {}: {e}", r.method, row.level)))
            .unwrap_or_else(|| "no level produced a solution".into());
        let message = format!("every level failed ({why}); {} says why for each", a.out.join("report.md").display());
        // Every level solved but none could be vouched for: a refusal (exit 3), not a failure.
        let rows = || reports.iter().flat_map(|r| &r.rows);
        if let Some(vertex) = rows().find_map(|row| row.unvouched_at).filter(|_| rows().all(|row| row.unvouched_at.is_some())) {
            let refusal = hotmesh::dec::DecError::Unvouched { vertex, why: "at every level".into() };
            return Err(anyhow::Error::new(refusal).context(message));
        }
        bail!(message);
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&json!({"reports": reports, "command": command}))?);
    } else {
        for r in &reports {
            let [l2, max] = r.order_strings();
            println!("{:?} {:?} {} {:?}: order l2 {l2}, max {max} (theory l2 {:.3})", r.domain, r.problem, r.method, r.weights, r.expected_l2_order);
        }
        eprintln!("wrote {}/convergence.csv, report.md, convergence.png", a.out.display());
    }
    Ok(())
}

#[derive(Args, Debug, Clone)]
pub struct DecStudyArgs {
    /// Domains, comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "square,disk,lshape")]
    pub domains: Vec<Domain>,
    /// Mesh producers, comma-separated (input is always included as the reference): input,
    /// lloyd, odt, laplacian, hot, nsh, nsh-w (see `convergence --help`).
    #[arg(long, value_delimiter = ',', default_value = "input,lloyd,odt,hot,nsh,nsh-w")]
    pub method: Vec<String>,
    /// Number of refinement levels (2 to 12).
    #[arg(long, default_value_t = 3, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=12))]
    pub levels: usize,
    /// Vertices at the coarsest level (10 to 10,000,000; the finest level at most 10,000,000 too).
    #[arg(long, default_value_t = 1000, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(10..=super::generate::MAX_VERTICES as u64))]
    pub base: usize,
    /// Vertex-count ratio between levels (2 to 16).
    #[arg(long, default_value_t = 4, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=16))]
    pub factor: usize,
    /// Optimizer iterations at most.
    #[arg(long, default_value_t = 30)]
    pub iters: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder: q4.csv, report.md, q4.png.
    #[arg(long, default_value = "out/dec-study")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: bool,
}

pub fn cmd_dec_study(a: &DecStudyArgs) -> Result<()> {
    use hotmesh::study::q4::{run_q4_refinement, Q4RefinementOptions};
    if a.levels < 2 || a.base < 10 || a.factor < 2 {
        bail!("need --levels ≥ 2, --base ≥ 10 and --factor ≥ 2 (got {}, {}, {})", a.levels, a.base, a.factor);
    }
    let mut names: Vec<String> = vec!["input".into()];
    names.extend(a.method.iter().map(|m| m.trim().to_string()).filter(|m| m != "input"));
    let producers: Vec<_> = names.iter().map(|m| producers::producer(m, a.iters).map_err(anyhow::Error::msg)).collect::<Result<_>>()?;
    let opts = Q4RefinementOptions {
        domains: a.domains.clone(),
        producers,
        weights: vec![WeightUse::Weighted, WeightUse::Unweighted],
        levels: level_sizes(a.levels, a.base, a.factor)?,
        seed: a.seed,
    };
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]").expect("static template"));
    let report = run_q4_refinement(&opts, &mut |done, total, msg| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(msg.to_string());
    });
    bar.finish_and_clear();
    let domains: Vec<String> = a.domains.iter().map(|d| format!("{d:?}").to_lowercase()).collect();
    let command = format!(
        "hotmesh dec-study --domains {} --method {} --levels {} --base {} --factor {} --iters {} --seed {}",
        domains.join(","), names.join(","), a.levels, a.base, a.factor, a.iters, a.seed
    );
    std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create", a.out.display()))?;
    let mut csv = String::new();
    for (k, r) in report.reports.iter().enumerate() {
        let c = r.to_csv();
        csv += if k == 0 { &c } else { c.split_once('\n').map_or("", |x| x.1) };
    }
    std::fs::write(a.out.join("q4.csv"), csv)?;
    std::fs::write(a.out.join("report.md"), report.to_markdown(&command))?;
    refinement_plot(&a.out.join("q4.png"), "[M] §8 Q4: DEC error against h, per method", &report.reports, &command)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&json!({"report": report, "answer": report.answer(), "command": command}))?);
    } else {
        println!("{}", report.answer());
        eprintln!("wrote {}/q4.csv, report.md, q4.png", a.out.display());
    }
    Ok(())
}
