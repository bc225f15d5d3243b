//! `plot`: the mesh and its power dual as a picture.

use super::commands::Session;
use anyhow::Result;
use std::path::Path;

pub(super) fn cmd_plot(session: &Session, path: &Path, output: &Path, dual: bool, size: u32) -> Result<()> {
    let loaded = session.load_mesh(path)?;
    let options = hotmesh::plot::MeshPlotOptions {
        width: size,
        height: size,
        dual,
        ..Default::default()
    };
    super::output::picture_extension(output)?;
    super::output::write_atomic(output, |tmp| Ok(hotmesh::plot::plot_mesh(tmp, &loaded.mesh, &options)?))?;
    eprintln!("wrote {}", output.display());
    Ok(())
}
