//! `regular` and `check`.

use super::commands::load_mesh;
use crate::io::save;
use crate::regular::{build, check};
use anyhow::{Context, Result};
use serde_json::json;
use std::path::Path;

/// `{"points": [[x, y], ...], "weights": [...]}` with no triangles: the input `regular` also
/// accepts besides any mesh file (whose triangles it ignores).
#[derive(serde::Deserialize)]
struct PointsOnly {
    points: Vec<[f64; 2]>,
    #[serde(default)]
    weights: Option<Vec<f64>>,
    #[serde(default)]
    triangles: Option<serde_json::Value>,
}

fn read_points(path: &Path) -> Result<(Vec<[f64; 2]>, Vec<f64>)> {
    let is_json = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if is_json {
        let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
        let p: PointsOnly = serde_json::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{}:{}: {e}", path.display(), e.line()))?;
        if p.triangles.is_none() {
            let n = p.points.len();
            let w = p.weights.unwrap_or_else(|| vec![0.0; n]);
            anyhow::ensure!(w.len() == n, "{}:1: {} weights for {n} points", path.display(), w.len());
            return Ok((p.points, w));
        }
    }
    let loaded = load_mesh(path)?;
    Ok((loaded.mesh.labels.points, loaded.mesh.labels.weights))
}

pub fn cmd_regular(points: &Path, output: &Path, as_json: bool) -> Result<()> {
    let (p, w) = read_points(points)?;
    let r = build(&p, &w).with_context(|| format!("{}: building the regular triangulation", points.display()))?;
    save(output, &r.mesh, &[])?;
    if as_json {
        let out = json!({
            "input": points.display().to_string(),
            "output": output.display().to_string(),
            "points": p.len(),
            "triangles": r.mesh.n_triangles(),
            "hidden": r.hidden,
            "hotmesh_version": env!("CARGO_PKG_VERSION"),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("{} points: {} triangles, {} hidden {:?}", p.len(), r.mesh.n_triangles(), r.hidden.len(), r.hidden);
        eprintln!("wrote {}", output.display());
    }
    Ok(())
}

pub fn cmd_check(path: &Path, as_json: bool) -> Result<()> {
    let loaded = load_mesh(path)?;
    let report = check(&loaded.mesh);
    if as_json {
        let mut v = serde_json::to_value(&report)?;
        v["input"] = json!(loaded.source);
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        let verdict = if report.regular {
            "regular"
        } else if report.constrained_regular {
            "constrained regular (its boundary is not the convex hull)"
        } else {
            "NOT regular"
        };
        println!("{}: {verdict}", loaded.source);
        println!("  interior edges locally regular: {}", report.interior_regular);
        println!("  non-regular edges: {:?}", report.non_regular_edges);
        println!("  inverted triangles: {:?}", report.inverted_triangles);
        println!("  exposed hidden vertices: {:?}", report.exposed_hidden);
        println!("  boundary is the convex hull: {}", report.hull_ok);
        println!("  constrained regular triangulation of its boundary: {}", report.constrained_regular);
    }
    Ok(())
}
