//! Pictures: SVG and PNG through plotters.
//!
//! No text is drawn (plotters' text needs an embedded font, and none is bundled yet), so the
//! pictures never depend on system font libraries.

pub mod mesh;

pub use mesh::{plot_mesh, plot_mesh_svg, MeshPlotOptions};

/// Why a picture could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("{}: unknown picture format (expected .svg or .png)", path.display())]
    UnknownFormat { path: std::path::PathBuf },
    #[error("{}: cannot draw: {message}", path.display())]
    Draw {
        path: std::path::PathBuf,
        message: String,
    },
    #[error("{}: cannot write: {source}", path.display())]
    Io {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("nothing to draw: the mesh has no vertices")]
    Empty,
}
