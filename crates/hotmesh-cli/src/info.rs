//! `info`: counts, boundary, orientation and degeneracies of a mesh.

use super::commands::load_mesh;
use anyhow::Result;
use serde_json::json;
use std::path::Path;

pub(super) fn cmd_info(path: &Path, as_json: bool) -> Result<()> {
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
