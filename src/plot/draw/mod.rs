//! The plotters back end of [`crate::plot`]: compiled only with the `plot` feature.

pub mod contour;
pub mod curves;
pub mod mesh;
pub mod scatter;

use super::PlotError;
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

/// Which plotters back end a file gets.
pub enum Backend {
    Svg,
    /// The bitmap back end, which encodes by the extension (PNG for `.png`).
    Png,
}

/// Prepares to draw into `path`: the fonts, the parent folder, and the back end its extension
/// asks for.
pub fn backend_for(path: &Path) -> Result<Backend, PlotError> {
    register_fonts();
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| PlotError::Io { path: parent.to_path_buf(), source })?;
    }
    Ok(if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) { Backend::Svg } else { Backend::Png })
}
