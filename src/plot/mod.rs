//! Pictures: SVG and PNG through plotters, behind the `plot` feature (on by default).
//!
//! [`options`] holds what a picture shows (series, overlays, sizes) as plain data, compiled
//! either way. The drawing itself (`draw/`) is compiled only with `plot`; without it every entry
//! point here refuses with [`PlotError::NotBuilt`] rather than writing nothing silently, so a
//! build for fuzzing or for a headless library user skips plotters and its image encoders.
//!
//! Text uses an embedded font, so no picture depends on system font libraries.
//!
//! ```
//! use hotmesh::plot::{plot_mesh_svg, MeshPlotOptions};
//! let svg = plot_mesh_svg(&hotmesh::testmeshes::fig51(), &MeshPlotOptions::default())?;
//! assert!(svg.starts_with("<svg") || svg.contains("<svg"));
//! # Ok::<(), hotmesh::plot::PlotError>(())
//! ```

pub mod options;

#[cfg(feature = "plot")]
mod draw;

pub use options::{caption, ContourOptions, CurveOptions, LabeledPoint, MeshPlotOptions, Overlay, ScatterOptions, Series};

use crate::landscape::sweep::GridSweep;
use crate::mesh::LabeledMesh;
use std::path::Path;

/// Whether a contour map of a sweep over `grid` can be drawn at `path`: its axes are checked as
/// the drawing checks them, so a command can refuse before it computes the sweep.
pub fn check_contour_axes(path: &Path, grid: &crate::landscape::GridSpec) -> Result<(), PlotError> {
    let draw = |message| PlotError::Draw { path: path.to_path_buf(), message };
    checked_axis("x", grid.x[0], grid.x[1]).map_err(draw)?;
    checked_axis("y", grid.y[0], grid.y[1]).map_err(draw)?;
    Ok(())
}

// Here, not in `draw`: the check needs no plotters, and commands run it without the feature.
/// Checks an axis range before plotters sees it: both ends finite, the upper above the lower,
/// and the width a finite number. A range such as
/// ±1e308, whose width overflows, made plotters' tick search spin for ever.
pub(crate) fn checked_axis(axis: &str, lo: f64, hi: f64) -> Result<(f64, f64), String> {
    let width = hi - lo;
    if !(lo.is_finite() && hi.is_finite() && width.is_finite() && width > 0.0) {
        return Err(format!(
            "the {axis} axis cannot be drawn from {lo:e} to {hi:e}: its ends must be finite, in order, and no wider than f64 can hold"
        ));
    }
    Ok((lo, hi))
}

/// Why a picture could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// An extension other than .svg or .png.
    #[error("{}: unknown picture format (expected .svg or .png)", path.display())]
    UnknownFormat {
        /// The picture's path.
        path: std::path::PathBuf,
    },
    /// The drawing library failed.
    #[error("{}: cannot draw: {message}", path.display())]
    Draw {
        /// The picture's path.
        path: std::path::PathBuf,
        /// Its message.
        message: String,
    },
    /// The picture could not be written.
    #[error("{}: cannot write: {source}", path.display())]
    Io {
        /// The picture's path.
        path: std::path::PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A mesh without vertices.
    #[error("nothing to draw: the mesh has no vertices")]
    Empty,
    /// The crate was built without the `plot` feature.
    #[error("{}: hotmesh was built without its `plot` feature, so it draws no pictures", path.display())]
    NotBuilt {
        /// The picture's path.
        path: std::path::PathBuf,
    },
}

/// Whether this build draws pictures (the `plot` feature).
pub const AVAILABLE: bool = cfg!(feature = "plot");

/// Runs the drawing call with the `plot` feature, and refuses naming `path` without it.
macro_rules! drawn {
    ($path:expr, $call:expr) => {{
        #[cfg(feature = "plot")]
        {
            $call
        }
        #[cfg(not(feature = "plot"))]
        {
            Err(PlotError::NotBuilt { path: std::path::PathBuf::from($path) })
        }
    }};
}

/// Curves `y(x)` to `path` (`.png` or `.svg`).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn curve_plot(path: &Path, series: &[Series], opts: &CurveOptions) -> Result<(), PlotError> {
    drawn!(path, draw::curves::curve_plot(path, series, opts))
}

/// A contour map of energy `spec` of `sweep`, with `overlay` on top, to `path` (`.png` or `.svg`).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn contour_map(path: &Path, sweep: &GridSweep, spec: usize, overlay: &Overlay, opts: &ContourOptions) -> Result<(), PlotError> {
    drawn!(path, draw::contour::contour_map(path, sweep, spec, overlay, opts))
}

/// Labelled points on log-log axes to `path` (`.png` or `.svg`).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn scatter_plot(path: &Path, points: &[LabeledPoint], opts: &ScatterOptions) -> Result<(), PlotError> {
    drawn!(path, draw::scatter::scatter_plot(path, points, opts))
}

/// A mesh and its power dual to `path`; the extension picks SVG (`.svg`) or PNG (`.png`).
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_mesh(path: impl AsRef<Path>, mesh: &LabeledMesh, options: &MeshPlotOptions) -> Result<(), PlotError> {
    let path = path.as_ref();
    drawn!(path, draw::mesh::plot_mesh(path, mesh, options))
}

/// A mesh and its power dual as an SVG document.
#[cfg_attr(not(feature = "plot"), allow(unused_variables))]
pub fn plot_mesh_svg(mesh: &LabeledMesh, options: &MeshPlotOptions) -> Result<String, PlotError> {
    drawn!("<svg>", draw::mesh::plot_mesh_svg(mesh, options))
}

/// An optimizer's objective against iteration (`E(M'')` after each iteration and the
/// extrapolated `f(M')`), PNG or SVG by the extension.
pub fn energy_history(path: &Path, rows: &[crate::optimize::log::IterRow], title: &str, caption: &str) -> Result<(), PlotError> {
    let x: Vec<f64> = rows.iter().map(|r| r.iter as f64).collect();
    let series = vec![
        Series { label: "E(M'') after the iteration".into(), x: x.clone(), y: rows.iter().map(|r| r.after.is_finite().then_some(r.after)).collect() },
        Series { label: "f(M') (extrapolated)".into(), x, y: rows.iter().map(|r| r.trial.is_finite().then_some(r.trial)).collect() },
    ];
    let opts = CurveOptions { title: title.into(), x_label: "iteration".into(), caption: caption.into(), ..CurveOptions::default() };
    curve_plot(path, &series, &opts)
}
