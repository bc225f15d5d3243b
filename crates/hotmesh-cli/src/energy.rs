//! `energy` and `report`: every value printed is vouched for by its bound (or refused with exit
//! code 3), and the JSON carries the bound. [`energy_report`] builds what `energy` prints, so
//! the fuzz target can drive the command and check every printed number against exact.

use super::args::EnergyArgs;
use super::commands::{Session, provenance, spec_json};
use hotmesh::energy::{evaluate_with, rounded_up, EnergySpec, Evaluated, Family, Parts, Precision, Star};
use hotmesh::io::Loaded;
use hotmesh::mesh::LabeledMesh;
use anyhow::{Context, Result};
use serde_json::{json, Value};
use std::path::Path;

/// Evaluates and vouches: a value whose bound is too wide for the precision asked is refused
/// (exit code 3), never printed. Per-triangle parts only when `parts` asks (`--per-triangle`):
/// without them the f64 pass stores nothing per triangle.
/// Evaluates on `mesh`, which is `loaded`'s mesh or the same mesh with its vertices renumbered
/// ([`hotmesh::grad::layout::by_first_use`]: the triangles, hence every number reported, are
/// the same).
fn evaluate_on(loaded: &Loaded, mesh: &LabeledMesh, spec: &EnergySpec, precision: Precision, parts: Parts, path: &Path) -> Result<Evaluated> {
    // Messages about one triangle name its file and line.
    let at = |t: Option<usize>| t.and_then(|t| loaded.locations.triangle(t)).unwrap_or_else(|| path.display().to_string());
    let e = evaluate_with(mesh, spec, precision, parts).map_err(|e| {
        let t = match e {
            hotmesh::energy::EnergyError::ZeroArea { triangle } => Some(triangle),
            _ => None,
        };
        anyhow::Error::new(e).context(format!("{}: evaluating {spec}", at(t)))
    })?;
    e.vouch(mesh, spec).map_err(|u| anyhow::Error::new(u).context(at(e.worst_triangle)))?;
    Ok(e)
}

fn energy_json(loaded: &Loaded, spec: &EnergySpec, e: &Evaluated) -> Value {
    json!({
        "value": e.value,
        "exact": e.exact,
        "decimal": e.decimal,
        "spec": spec_json(spec),
        "precision": e.precision,
        "triangles": loaded.mesh.n_triangles(),
        "condition": if e.condition.is_finite() { json!(e.condition) } else { json!(null) },
        "error_bound": e.error_bound,
        "relative_error_bound": e.relative_error_bound,
        "relative_error_estimate": e.relative_error_estimate,
        "worst_triangle": e.worst_triangle,
        "provenance": provenance(loaded),
    })
}

fn energy_text(spec: &EnergySpec, e: &Evaluated) -> String {
    let exact = e.exact.as_ref().map(|q| format!(" (= {q})")).unwrap_or_default();
    // An exact value that f64 cannot hold (beyond its range, or subnormal and so rounded far off,
    // relative) is shown in decimal; the fraction is the exact value either way.
    let value = match &e.decimal {
        Some(d) if !(e.value.is_normal() || e.error_bound == 0.0) => d.clone(),
        _ => e.value.to_string(),
    };
    let bound = if e.value.is_finite() {
        format!("error bound {} (relative {})", rounded_up(e.error_bound, 1), rounded_up(e.relative_error_bound, 1))
    } else {
        "beyond f64's range: the fraction is the value".to_string()
    };
    let condition = if e.condition.is_nan() { "f64 condition not computed".to_string() } else { format!("f64 condition {:.3e}", e.condition) };
    format!("{spec}  [{}]: {value}{exact}\n    {bound}; {condition}\n", e.precision)
}

/// The energies a report shows: the three formula stars and the theory star 1.
fn report_specs(base: &EnergyArgs) -> Vec<EnergySpec> {
    let mut v: Vec<EnergySpec> = Star::ALL
        .into_iter()
        .map(|s| EnergySpec::formula(s).normalized(base.normalize))
        .collect();
    v.push(EnergySpec::theory(Star::Star1).normalized(base.normalize));
    v
}

/// What `energy` prints: the JSON object (or `{"energies": [...]}` with `all`) and the text.
pub fn energy_report(session: &Session, path: &Path,
    args: &EnergyArgs,
    all: bool,
    per_triangle: Option<&Path>,
) -> Result<(Value, String)> {
    let loaded = session.load_mesh(path)?;
    energy_report_of(&loaded, path, args, all, per_triangle)
}

pub(super) fn cmd_energy(session: &Session, path: &Path,
    args: &EnergyArgs,
    all: bool,
    per_triangle: Option<&Path>,
    as_json: bool,
) -> Result<()> {
    super::output::distinct_outputs(path, &[("--per-triangle", per_triangle)])?;
    let (obj, text) = energy_report(session, path, args, all, per_triangle)?;
    if as_json {
        println!("{}", serde_json::to_string_pretty(&obj)?);
    } else {
        print!("{text}");
    }
    Ok(())
}

fn energy_report_of(
    loaded: &Loaded,
    path: &Path,
    args: &EnergyArgs,
    all: bool,
    per_triangle: Option<&Path>,
) -> Result<(Value, String)> {
    let specs = if all { report_specs(args) } else { vec![args.spec()] };
    let parts = if per_triangle.is_some() { Parts::PerTriangle } else { Parts::Total };
    // A scrambled vertex numbering makes the pass gather each triangle's points from far apart:
    // renumber the vertices in the order the triangles use them, which keeps every result's bits.
    let local = hotmesh::grad::layout::by_first_use(&loaded.mesh).with_context(|| format!("{}: renumbering", path.display()))?;
    let mesh = local.as_ref().map_or(&loaded.mesh, |(m, _)| m);
    let mut results = Vec::new();
    for spec in &specs {
        results.push((spec, evaluate_on(loaded, mesh, spec, args.precision, parts, path)?));
    }
    if let Some(csv) = per_triangle {
        write_per_triangle(csv, &results)?;
    }
    let objs: Vec<Value> = results.iter().map(|(s, e)| energy_json(loaded, s, e)).collect();
    let obj = if all { json!({ "energies": objs }) } else { objs.into_iter().next().unwrap_or(Value::Null) };
    let mut text = format!(
        "{} ({} vertices, {} triangles)\n",
        loaded.source,
        loaded.mesh.n_vertices(),
        loaded.mesh.n_triangles()
    );
    for (spec, e) in &results {
        text.push_str(&energy_text(spec, e));
    }
    Ok((obj, text))
}

/// Each triangle's contribution and the bound on its error, per energy, from the same run as
/// the totals printed.
fn write_per_triangle(path: &Path, results: &[(&EnergySpec, Evaluated)]) -> Result<()> {
    let header: Vec<String> = results.iter().map(|(s, _)| format!("\"{s}\",\"{s} error bound\"")).collect();
    let mut text = format!("triangle,{}\n", header.join(","));
    let n = results.first().map_or(0, |(_, e)| e.per_triangle.len());
    for t in 0..n {
        let row: Vec<String> = results
            .iter()
            .map(|(_, e)| format!("{:e},{:e}", e.per_triangle[t], e.per_triangle_bound[t]))
            .collect();
        text.push_str(&format!("{t},{}\n", row.join(",")));
    }
    super::output::write_text(path, &text)
}

/// The bundled meshes, relative to the crate root (where the README's commands run).
pub const BUNDLED: [&str; 2] = ["examples/fig51.json", "examples/hot_fig1/HOT_fig1"];

/// The bundled meshes' files, built into the binary: `report` runs wherever it is started.
const BUNDLED_FILES: [&[(&str, &str)]; 2] = [
    &[("fig51.json", include_str!("../../../examples/fig51.json"))],
    &[
        ("HOT_fig1_points.txt", include_str!("../../../examples/hot_fig1/HOT_fig1_points.txt")),
        ("HOT_fig1_weights.txt", include_str!("../../../examples/hot_fig1/HOT_fig1_weights.txt")),
        ("HOT_fig1_triangles.txt", include_str!("../../../examples/hot_fig1/HOT_fig1_triangles.txt")),
    ],
];

/// Loads bundled mesh `k`: from the repository's file when run there (messages then name it),
/// else from the copy built into the binary, written to a temporary folder for the loader.
fn load_bundled(session: &Session, k: usize) -> Result<Loaded> {
    let path = Path::new(BUNDLED[k]);
    let on_disk = path.exists() || path.with_file_name(format!("{}_points.txt", path.file_name().unwrap_or_default().to_string_lossy())).exists();
    if on_disk {
        return session.load_mesh(path);
    }
    let dir = std::env::temp_dir().join(format!("hotmesh-report-{}-{k}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let loaded = BUNDLED_FILES[k]
        .iter()
        .try_for_each(|(name, text)| std::fs::write(dir.join(name), text).with_context(|| format!("{}: cannot write", dir.join(name).display())))
        .and_then(|()| Ok(hotmesh::io::load(&dir.join(path.file_name().unwrap_or_default()), &session.load)?));
    let _ = std::fs::remove_dir_all(&dir);
    let mut loaded = loaded?;
    // Its notices name the bundled file, not the temporary folder.
    let folder = path.parent().map_or(String::new(), |p| p.display().to_string());
    for w in &loaded.warnings {
        eprintln!("warning: {}", w.replace(&dir.display().to_string(), &folder));
    }
    loaded.source = format!("{} (the copy built into hotmesh)", BUNDLED[k]);
    Ok(loaded)
}

pub(super) fn cmd_report(session: &Session, as_json: bool) -> Result<()> {
    let args = EnergyArgs {
        star: Star::Star1,
        family: Family::Formula,
        boundary: None,
        normalize: hotmesh::energy::Normalization::None,
        precision: Precision::Exact,
    };
    let mut all = Vec::new();
    for (k, path) in BUNDLED.iter().enumerate() {
        let loaded = load_bundled(session, k)?;
        let mut specs = report_specs(&args);
        specs
            .push(EnergySpec::formula(Star::Star1).normalized(hotmesh::energy::Normalization::Area2));
        if !as_json {
            println!(
                "{} ({} vertices, {} triangles)",
                loaded.source,
                loaded.mesh.n_vertices(),
                loaded.mesh.n_triangles()
            );
        }
        for spec in &specs {
            let e = evaluate_on(&loaded, &loaded.mesh, spec, Precision::Exact, Parts::Total, Path::new(path))?;
            if as_json {
                all.push(energy_json(&loaded, spec, &e));
            } else {
                print!("{}", energy_text(spec, &e));
            }
        }
    }
    if as_json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({ "energies": all }))?
        );
    }
    Ok(())
}

