//! The plotters back end of [`crate::plot`]: compiled only with the `plot` feature.

pub mod contour;
pub mod curves;
pub mod mesh;
pub mod scatter;

use super::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

/// Registers the embedded DejaVu Sans (`assets/fonts/`, Bitstream Vera license) under every
/// family name the figures use, once: plotters' own text would need system font libraries.
fn register_fonts() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
        for name in ["sans-serif", "serif", "monospace"] {
            let _ = plotters::style::register_font(name, FontStyle::Normal, bytes);
        }
    });
}

/// A picture that draws itself on any plotters back end: [`render`] picks the back end once
/// for every kind of figure.
pub trait Figure {
    fn draw_on<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static;
}

/// Draws `figure` into `path` at `size` pixels: the fonts, the parent folder, then SVG for `.svg` and the bitmap
/// back end for `.png`; any other extension is [`PlotError::UnknownFormat`] (the bitmap back end
/// would fail with its own debug text).
pub fn render(path: &Path, size: (u32, u32), figure: &impl Figure) -> Result<(), PlotError> {
    let extension = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    if !matches!(extension.as_deref(), Some("svg" | "png")) {
        return Err(PlotError::UnknownFormat { path: path.to_path_buf() });
    }
    register_fonts();
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| PlotError::Io { path: parent.to_path_buf(), source })?;
    }
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
        figure.draw_on(SVGBackend::new(path, size).into_drawing_area())
    } else {
        figure.draw_on(BitMapBackend::new(path, size).into_drawing_area())
    }
    .map_err(|message| PlotError::Draw { path: path.to_path_buf(), message })
}

pub(crate) use super::checked_axis;

/// The frame every chart shares: its title on top, a margin, and room for the axis labels
/// (`[x, y]` pixels); the caller picks the coordinates.
pub fn titled<'a, 'b, DB: DrawingBackend>(area: &'a DrawingArea<DB, Shift>, title: &'b str, margin: u32, label_areas: [u32; 2]) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder.caption(title, ("sans-serif", 18)).margin(margin).x_label_area_size(label_areas[0]).y_label_area_size(label_areas[1]);
    builder
}
