//! `grad`: the gradient of an energy by one method.

use super::args::EnergyArgs;
use super::commands::{Session, provenance, spec_json};
use anyhow::{Context, Result};
use hotmesh::grad::{gradient, GradientMethod, Wrt};
use serde_json::json;
use std::io::Write;
use std::path::Path;

pub(super) fn cmd_grad(session: &Session, path: &Path, args: &EnergyArgs, wrt: Wrt, method: GradientMethod, as_json: bool) -> Result<()> {
    let loaded = session.load_mesh(path)?;
    let spec = args.spec();
    super::guard::grad_precision(&loaded.mesh, &spec, args.precision, method, path)?;
    // As `energy` does: a scrambled vertex numbering is renumbered in the order the triangles use
    // the vertices, which keeps every number's bits (each vertex's sum runs over its triangles in
    // triangle order either way), and the gradient is mapped back to the file's numbering.
    let local = hotmesh::grad::layout::by_first_use(&loaded.mesh).with_context(|| format!("{}: renumbering", path.display()))?;
    let g = match &local {
        None => gradient(&loaded.mesh, &spec, method, wrt, None),
        Some((mesh, order)) => gradient(mesh, &spec, method, wrt, None).map(|g| g.in_numbering(order)),
    }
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
        // One buffered write for the whole table, not one per vertex.
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        writeln!(out, "{spec}: {} (gradient by {method:?})", g.value)?;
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
            writeln!(out, "vertex {v:>5}{gx}{gw}")?;
        }
        out.flush()?;
    }
    Ok(())
}
