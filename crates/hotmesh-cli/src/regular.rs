//! `regular` and `check`.

use super::commands::Session;
use hotmesh::io::save;
use hotmesh::regular::{build, check};
use anyhow::{Context, Result};
use serde_json::json;
use std::path::Path;

/// The weighted points of any mesh file, with or without triangles (those present are ignored).
fn read_points(session: &Session, path: &Path) -> Result<(Vec<[f64; 2]>, Vec<f64>)> {
    let (points, weights, warnings) = hotmesh::io::load_points(path, &session.load)?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok((points, weights))
}

pub fn cmd_regular(session: &Session, points: &Path, output: &Path, as_json: bool) -> Result<()> {
    let (p, w) = read_points(session, points)?;
    let r = build(&p, &w).with_context(|| format!("{}: building the regular triangulation", points.display()))?;
    // A point set with no triangle (collinear or coincident points) has no triangulation to
    // write: a 0-triangle file would be rejected by every reader.
    anyhow::ensure!(
        r.mesh.n_triangles() > 0,
        "{}: the {} points span no triangle (they are collinear or coincide); nothing written",
        points.display(),
        p.len()
    );
    super::output::write_atomic(output, |tmp| Ok(save(tmp, &r.mesh, &[])?))?;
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

pub fn cmd_check(session: &Session, path: &Path, as_json: bool) -> Result<()> {
    let loaded = session.load_mesh(path)?;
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
