//! `kernel`: the kernel of a vertex's patch.

use super::commands::{Session, provenance, vertex_at, vertex_of};
use anyhow::{Context, Result};
use serde_json::json;
use std::path::Path;

pub(super) fn cmd_kernel(session: &Session, path: &Path, v: usize, as_json: bool) -> Result<()> {
    let loaded = session.load_mesh(path)?;
    let vid = vertex_of(&loaded, v)?;
    let (fractions, floats) = hotmesh::landscape::kernel_report(&loaded.mesh, vid).with_context(|| vertex_at(&loaded, v))?;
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
