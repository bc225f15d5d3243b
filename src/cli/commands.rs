//! What each subcommand does.

use super::args::{Cli, Command, EnergyArgs};
use crate::energy::{evaluate, EnergySpec, Precision, Star};
use crate::grad::{gradient, Method, Wrt};
use crate::io::{load, save, Field, LoadOptions, Loaded};
use std::sync::OnceLock;
use anyhow::{Context, Result};
use serde_json::{json, Value};
use std::path::Path;

/// How every command loads its mesh files: set once from the global flags, before any load.
static LOAD_OPTIONS: OnceLock<LoadOptions> = OnceLock::new();

pub fn run(cli: Cli) -> Result<()> {
    let _ = LOAD_OPTIONS.set(LoadOptions {
        node_weight_attribute: cli.weight_attribute,
        ..LoadOptions::default()
    });
    match cli.command {
        Command::Energy {
            mesh,
            energy,
            all,
            per_triangle,
            json,
        } => super::energy::cmd_energy(&mesh, &energy, all, per_triangle.as_deref(), json),
        Command::Grad { mesh, energy, compare: true, plot, repeats, json, .. } => {
            super::grad_compare::cmd_grad_compare(&mesh, &energy.spec(), repeats, &plot, json)
        }
        Command::Grad {
            mesh,
            energy,
            wrt,
            method,
            json,
            ..
        } => cmd_grad(&mesh, &energy, wrt, method, json),
        Command::Info { mesh, json } => cmd_info(&mesh, json),
        Command::Convert { input, output } => cmd_convert(&input, &output),
        Command::Plot {
            mesh,
            output,
            no_dual,
            size,
        } => cmd_plot(&mesh, &output, !no_dual, size),
        Command::Report { json } => super::energy::cmd_report(json),
        Command::Paper { out, quick, svg } => cmd_paper(&out, quick, svg),
        Command::Experiment { name, out } => cmd_experiment(&name, &out),
        Command::Kernel { mesh, vertex, json } => cmd_kernel(&mesh, vertex, json),
        Command::Barrier { mesh, vertex, json } => cmd_barrier(&mesh, vertex, json),
        Command::Sweep { mesh, vertex, bounds, line, approach, n, connectivity, energy, output, plot } => {
            let shape = match (line, approach) {
                (Some(l), _) => SweepShape::Line([l[0], l[1]], [l[2], l[3]]),
                (_, Some(a)) => SweepShape::Approach([a[0], a[1]], [a[2], a[3]]),
                _ => SweepShape::Grid(bounds),
            };
            cmd_sweep(&mesh, vertex, shape, n, connectivity, &energy, &output, plot.as_deref())
        }
        Command::Regular { points, output, json } => super::regular::cmd_regular(&points, &output, json),
        Command::Check { mesh, json } => super::regular::cmd_check(&mesh, json),
        Command::Generate(args) => super::generate::cmd_generate(&args),
        Command::Optimize(args) => super::optimize::cmd_optimize(&args),
        Command::OptimizeStudy(args) => super::optimize::cmd_optimize_study(&args),
        Command::Poisson(a) => super::dec::cmd_poisson(&a),
        Command::Dec(a) => super::dec::cmd_dec(&a),
        Command::Convergence(a) => super::dec::cmd_convergence(&a),
        Command::DecStudy(a) => super::dec::cmd_dec_study(&a),
        Command::RetriangulationStudy { seeds, json } => {
            let opts = crate::optimize::C14StudyOptions { seeds: (1..=seeds).collect(), ..Default::default() };
            let report = crate::optimize::run_c14_study(&opts);
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                println!("{}", report.to_markdown());
            }
            Ok(())
        }
    }
}

fn cmd_paper(out: &Path, quick: bool, svg: bool) -> Result<()> {
    let mut opts = if quick { crate::study::PaperOptions::quick() } else { crate::study::PaperOptions::default() };
    opts.progress = !quick;
    if svg {
        opts.image_ext = "svg".into();
    }
    let report = crate::study::run_paper(out, &opts)?;
    for c in &report.claims {
        println!("{:<5} {}  {}", c.id, if c.pass { "PASS" } else { "FAIL" }, c.statement);
    }
    println!("wrote {} ({:.1} s)", out.join("report.md").display(), report.seconds);
    if !report.all_pass() {
        anyhow::bail!("some claims FAILED; see {}", out.join("report.md").display());
    }
    Ok(())
}

fn cmd_experiment(name: &str, out: &Path) -> Result<()> {
    if name == "list" {
        for (n, title) in crate::study::list_experiments() {
            println!("{n:<28} {title}");
        }
        return Ok(());
    }
    let outcome = crate::study::run_experiment(name, out)?;
    println!("{}", outcome.summary);
    for f in &outcome.files {
        println!("wrote {f}");
    }
    Ok(())
}

/// `file:line` of vertex `v`, for messages about it (the boundary, the kernel).
fn vertex_at(loaded: &Loaded, v: usize) -> String {
    loaded.locations.vertex(v).unwrap_or_else(|| loaded.source.clone())
}

fn vertex_of(loaded: &Loaded, v: usize) -> Result<crate::mesh::VertexId> {
    anyhow::ensure!(v < loaded.mesh.n_vertices(), "--vertex {v}: the mesh has {} vertices", loaded.mesh.n_vertices());
    Ok(crate::mesh::VertexId::new(v))
}

fn cmd_kernel(path: &Path, v: usize, as_json: bool) -> Result<()> {
    let loaded = load_mesh(path)?;
    let vid = vertex_of(&loaded, v)?;
    let (fractions, floats) = crate::landscape::kernel_report(&loaded.mesh, vid).with_context(|| vertex_at(&loaded, v))?;
    if as_json {
        println!("{}", serde_json::to_string_pretty(&json!({ "vertex": v, "kernel_exact": fractions, "kernel": floats, "provenance": provenance(&loaded) }))?);
    } else {
        println!("kernel of vertex {v} ({} corners, counter-clockwise):", fractions.len());
        for [x, y] in fractions {
            println!("  ({x}, {y})");
        }
    }
    Ok(())
}

fn cmd_barrier(path: &Path, v: usize, as_json: bool) -> Result<()> {
    let loaded = load_mesh(path)?;
    let vid = vertex_of(&loaded, v)?;
    let mut specs: Vec<EnergySpec> = Star::ALL.into_iter().map(EnergySpec::formula).collect();
    specs.push(EnergySpec::theory(Star::Star1));
    specs.extend(Star::ALL.into_iter().map(|s| EnergySpec::formula(s).normalized(crate::energy::Normalization::Area2)));
    let opts = crate::landscape::BarrierOptions { input: loaded.source.clone(), ..Default::default() };
    let report = crate::landscape::barrier_analysis(&loaded.mesh, vid, &specs, &opts).with_context(|| vertex_at(&loaded, v))?;
    if as_json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("{}", report.to_markdown());
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
/// What `hotmesh sweep` moves the vertex over.
enum SweepShape {
    /// A grid over x0,x1,y0,y1 (default: the kernel's bounding box).
    Grid(Option<[f64; 4]>),
    Line([f64; 2], [f64; 2]),
    /// Target and direction.
    Approach([f64; 2], [f64; 2]),
}

enum SweepOutput {
    Grid(crate::landscape::GridSweep),
    Line(crate::landscape::LineSweep),
    Approach(crate::landscape::ApproachSweep),
}

/// One sweep in the number type of `--precision`.
struct SweepJob<'a> {
    mesh: &'a crate::mesh::LabeledMesh,
    vertex: crate::mesh::VertexId,
    shape: &'a SweepShape,
    grid: Option<crate::landscape::GridSpec>,
    n: usize,
    spec: EnergySpec,
    opts: crate::landscape::SweepOptions,
}

impl crate::energy::AtPrecision for SweepJob<'_> {
    type Output = Result<SweepOutput, crate::landscape::LandscapeError>;
    fn run<S: crate::scalar::Scalar>(self) -> Self::Output {
        use crate::landscape::{approach_sweep, line_sweep, sweep_grid, ApproachSpec};
        let specs = [self.spec];
        Ok(match (self.shape, &self.grid) {
            (SweepShape::Line(a, b), _) => SweepOutput::Line(line_sweep::<S>(self.mesh, self.vertex, *a, *b, self.n, &specs, &self.opts)?),
            (SweepShape::Approach(target, direction), _) => {
                let approach = ApproachSpec { target: target.map(S::from_f64), direction: direction.map(S::from_f64), start: 0.1, ratio: 0.5, steps: self.n };
                SweepOutput::Approach(approach_sweep::<S>(self.mesh, self.vertex, &approach, &specs, &self.opts)?)
            }
            (SweepShape::Grid(_), Some(grid)) => SweepOutput::Grid(sweep_grid::<S>(self.mesh, self.vertex, grid, &specs, &self.opts)?),
            (SweepShape::Grid(_), None) => unreachable!("the grid is resolved before dispatch"),
        })
    }
}

#[allow(clippy::too_many_arguments)]
fn cmd_sweep(
    path: &Path,
    v: usize,
    shape: SweepShape,
    n: usize,
    connectivity: crate::landscape::Connectivity,
    args: &EnergyArgs,
    output: &Path,
    plot: Option<&Path>,
) -> Result<()> {
    use crate::landscape::plot::{curve_plot, CurveOptions, Overlay, Series};
    use crate::landscape::{csv, plot as lplot, GridSpec, SweepOptions};
    let loaded = load_mesh(path)?;
    let vid = vertex_of(&loaded, v)?;
    anyhow::ensure!((2..=2000).contains(&n), "--n {n}: choose between 2 and 2000");
    // δ halves each step from 0.1: past ~1000 steps it leaves f64's range, where the CSV,
    // the verdict and the log-scale plot are reported.
    anyhow::ensure!(
        !matches!(shape, SweepShape::Approach(..)) || n <= 1000,
        "--n {n}: an approach takes at most 1000 halvings (δ = 0.1·2^-1000 ≈ 1e-302)"
    );
    if let SweepShape::Approach(_, d) = &shape {
        anyhow::ensure!(d[0] != 0.0 || d[1] != 0.0, "--approach: the direction dx,dy must not be zero");
    }
    let grid = match &shape {
        SweepShape::Grid(bounds) => {
            let b = match bounds {
                Some(b) => *b,
                None => {
                    let (_, k) = crate::landscape::kernel_report(&loaded.mesh, vid).with_context(|| vertex_at(&loaded, v))?;
                    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
                    for p in k {
                        (x0, x1, y0, y1) = (x0.min(p[0]), x1.max(p[0]), y0.min(p[1]), y1.max(p[1]));
                    }
                    [x0, x1, y0, y1]
                }
            };
            Some(GridSpec { x: [b[0], b[1]], y: [b[2], b[3]], nx: n, ny: n })
        }
        _ => None,
    };
    let spec = args.spec();
    let opts = SweepOptions { connectivity, parallel: true, progress: true, input: loaded.source.clone() };
    let job = SweepJob { mesh: &loaded.mesh, vertex: vid, shape: &shape, grid, n, spec, opts };
    let result = args.precision.dispatch(job).with_context(|| vertex_at(&loaded, v))?;
    let text = match &result {
        SweepOutput::Grid(s) => csv::grid_csv(s),
        SweepOutput::Line(s) => csv::line_csv(s),
        SweepOutput::Approach(s) => csv::approach_csv(s),
    };
    if let Some(p) = plot {
        super::output::picture_extension(p)?;
    }
    super::output::write_text(output, &text)?;
    eprintln!("wrote {} ({} precision)", output.display(), args.precision);
    if let SweepOutput::Approach(s) = &result {
        println!("{spec} toward ({}, {}): {}", s.target[0], s.target[1], s.verdicts[0].limit.short());
    }
    if let Some(p) = plot {
        let title = format!("{spec} over vertex {v}");
        match &result {
            SweepOutput::Grid(s) => {
                let opts = lplot::ContourOptions { title, ..Default::default() };
                super::output::write_atomic(p, |tmp| lplot::contour_map(tmp, s, 0, &Overlay::of_mesh(&loaded.mesh, vid, true), &opts))?;
            }
            SweepOutput::Line(s) => {
                let series = [Series { label: spec.to_string(), x: s.t.clone(), y: s.values[0].clone() }];
                let opts = CurveOptions { title, x_label: "t along the segment".into(), caption: lplot::caption(&s.provenance), ..Default::default() };
                super::output::write_atomic(p, |tmp| curve_plot(tmp, &series, &opts))?;
            }
            SweepOutput::Approach(s) => {
                let series = [Series { label: spec.to_string(), x: s.deltas.clone(), y: s.values[0].clone() }];
                let opts = CurveOptions { title, x_label: "δ".into(), y_label: "energy".into(), log_x: true, log_abs_y: true, caption: lplot::caption(&s.provenance), ..Default::default() };
                super::output::write_atomic(p, |tmp| curve_plot(tmp, &series, &opts))?;
            }
        }
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

/// The global load options (from `--weight-attribute`).
pub(super) fn load_options() -> LoadOptions {
    LOAD_OPTIONS.get_or_init(LoadOptions::default).clone()
}

/// Loads a mesh with the global load options, printing the loader's notices to stderr.
pub(super) fn load_mesh(path: &Path) -> Result<Loaded> {
    let loaded = load(path, LOAD_OPTIONS.get_or_init(LoadOptions::default))?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    Ok(loaded)
}

/// What produced an output: recorded in every JSON object.
pub(super) fn provenance(loaded: &Loaded) -> Value {
    json!({
        "hotmesh_version": env!("CARGO_PKG_VERSION"),
        "input": loaded.source,
        "orientation": {
            "flipped": loaded.orientation.flipped.len(),
            "inverted": loaded.orientation.inverted,
            "degenerate": loaded.orientation.degenerate,
        },
    })
}

pub(super) fn spec_json(spec: &EnergySpec) -> Value {
    serde_json::to_value(spec).unwrap_or(Value::Null)
}

fn cmd_grad(path: &Path, args: &EnergyArgs, wrt: Wrt, method: Method, as_json: bool) -> Result<()> {
    let loaded = load_mesh(path)?;
    let spec = args.spec();
    super::guard::grad_precision(&loaded.mesh, &spec, args.precision, method, path)?;
    let g = gradient(&loaded.mesh, &spec, method, wrt, None)
        .with_context(|| format!("{}: differentiating {spec}", path.display()))?;
    super::guard::grad_finite(&g.grad_x, &g.grad_w, &spec, path)?;
    if as_json {
        let mut obj = json!({
            "value": g.value,
            "spec": spec_json(&spec),
            "method": method,
            "wrt": wrt,
            "grad_x": g.grad_x,
            "provenance": provenance(&loaded),
        });
        if wrt.weights() {
            obj["grad_w"] = json!(g.grad_w);
        }
        println!("{}", serde_json::to_string_pretty(&obj)?);
    } else {
        println!("{spec}: {} (gradient by {method:?})", g.value);
        for v in 0..loaded.mesh.n_vertices() {
            let gx = g
                .grad_x
                .get(v)
                .map(|g| format!("  d/dx {:+.6e}  d/dy {:+.6e}", g[0], g[1]))
                .unwrap_or_default();
            let gw = g
                .grad_w
                .get(v)
                .map(|g| format!("  d/dw {g:+.6e}"))
                .unwrap_or_default();
            println!("vertex {v:>5}{gx}{gw}");
        }
    }
    Ok(())
}

fn cmd_info(path: &Path, as_json: bool) -> Result<()> {
    let loaded = load_mesh(path)?;
    let m = &loaded.mesh;
    let topo = &m.topology;
    let boundary = topo.boundary_edges().count();
    let unreferenced: Vec<usize> = topo
        .unreferenced_vertices()
        .iter()
        .map(|v| v.index())
        .collect();
    let weights = &m.labels.weights;
    let (wmin, wmax) = weights
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &w| {
            (a.min(w), b.max(w))
        });
    let info = json!({
        "input": loaded.source,
        "format": format!("{:?}", loaded.format),
        "vertices": m.n_vertices(),
        "triangles": m.n_triangles(),
        "edges": topo.n_edges(),
        "boundary_edges": boundary,
        "euler_characteristic": topo.euler_characteristic(),
        "orientation_components": loaded.orientation.components,
        "flipped_on_load": loaded.orientation.flipped.len(),
        "inverted_triangles": loaded.orientation.inverted,
        "zero_area_triangles": loaded.orientation.degenerate,
        "unreferenced_vertices": unreferenced,
        "weights": { "min": wmin, "max": wmax, "all_zero": weights.iter().all(|&w| w == 0.0) },
    });
    if as_json {
        println!("{}", serde_json::to_string_pretty(&info)?);
    } else {
        println!("{}", loaded.source);
        println!("  {} vertices, {} triangles, {} edges ({boundary} on the boundary), Euler characteristic {}",
            m.n_vertices(), m.n_triangles(), topo.n_edges(), topo.euler_characteristic());
        println!("  orientation: {} triangle(s) flipped to counter-clockwise on load; {} inverted; {} of zero area",
            loaded.orientation.flipped.len(), loaded.orientation.inverted.len(), loaded.orientation.degenerate.len());
        println!(
            "  weights in [{wmin}, {wmax}]; {} unreferenced vertices",
            unreferenced.len()
        );
    }
    Ok(())
}

fn cmd_convert(input: &Path, output: &Path) -> Result<()> {
    let loaded = load_mesh(input)?;
    let m = &loaded.mesh;
    // Per-triangle energies travel along where the format can hold them, evaluated with `auto`;
    // where they are undefined (a zero-area triangle) they are left out, with a warning, rather
    // than written as NaN.
    let per_triangle: Result<Vec<Vec<f64>>, _> = Star::ALL
        .into_iter()
        .map(|s| evaluate(m, &EnergySpec::formula(s), Precision::Auto).map(|e| e.per_triangle))
        .collect();
    let per_triangle = per_triangle.unwrap_or_else(|e| {
        eprintln!("warning: {}: per-triangle energies left out: {e}", input.display());
        Vec::new()
    });
    let names = ["energy_star0", "energy_star1", "energy_star2"];
    let fields: Vec<Field> = names
        .iter()
        .zip(&per_triangle)
        .map(|(n, v)| Field::cell(n, v))
        .collect();
    super::output::write_atomic(output, |tmp| Ok(save(tmp, m, &fields)?))?;
    eprintln!(
        "wrote {} ({} vertices, {} triangles)",
        output.display(),
        m.n_vertices(),
        m.n_triangles()
    );
    Ok(())
}

fn cmd_plot(path: &Path, output: &Path, dual: bool, size: u32) -> Result<()> {
    let loaded = load_mesh(path)?;
    let options = crate::plot::MeshPlotOptions {
        width: size,
        height: size,
        dual,
        ..Default::default()
    };
    super::output::picture_extension(output)?;
    super::output::write_atomic(output, |tmp| Ok(crate::plot::plot_mesh(tmp, &loaded.mesh, &options)?))?;
    eprintln!("wrote {}", output.display());
    Ok(())
}

