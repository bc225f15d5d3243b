//! `info`: counts, boundary, orientation and degeneracies of a mesh ([`hotmesh::io::MeshInfo`]).

use super::commands::Session;
use anyhow::Result;
use std::path::Path;

pub(super) fn cmd_info(session: &Session, path: &Path, as_json: bool) -> Result<()> {
    let loaded = session.load_mesh(path)?;
    let info = loaded.info();
    if as_json {
        println!("{}", serde_json::to_string_pretty(&info)?);
    } else {
        println!("{}", info.input);
        println!(
            "  {} vertices, {} triangles, {} edges ({} on the boundary), Euler characteristic {}",
            info.vertices, info.triangles, info.edges, info.boundary_edges, info.euler_characteristic
        );
        println!(
            "  orientation: {} triangle(s) flipped to counter-clockwise on load; {:?} inverted; {:?} of zero area",
            info.flipped_on_load, info.inverted_triangles, info.zero_area_triangles
        );
        println!(
            "  weights in [{}, {}]; {} unreferenced vertices",
            info.weights.min,
            info.weights.max,
            info.unreferenced_vertices.len()
        );
    }
    Ok(())
}
