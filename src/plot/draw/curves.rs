//! Curve plots: `y(x)` series with a legend, optional log axes and marked points.

use super::{render, titled, Figure};
use crate::plot::{CurveOptions, PlotError, Series};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const PALETTE: [RGBColor; 6] =
    [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(148, 103, 189), RGBColor(255, 127, 14), RGBColor(23, 190, 207)];

impl Figure for Curves<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let (series, opts) = (self.series, self.opts);
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (main, foot) = root.split_vertically(opts.size.1.saturating_sub(24));
        let tx = |x: f64| if opts.log_x { x.log10() } else { x };
        let ty = |y: f64| if opts.log_abs_y { y.abs().log10() } else { y };
        let pts: Vec<Vec<(f64, f64)>> = series
            .iter()
            .map(|s| {
                s.x.iter()
                    .zip(&s.y)
                    .filter_map(|(&x, y)| y.map(|y| (tx(x), ty(y))))
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect()
            })
            .collect();
        let all: Vec<&(f64, f64)> = pts.iter().flatten().collect();
        let (mut xmin, mut xmax, mut ymin, mut ymax) = all.iter().fold(
            (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY),
            |a, p| (a.0.min(p.0), a.1.max(p.0), a.2.min(p.1), a.3.max(p.1)),
        );
        if !xmin.is_finite() {
            (xmin, xmax, ymin, ymax) = (0.0, 1.0, 0.0, 1.0);
        }
        let pad = |lo: f64, hi: f64| {
            let d = if hi > lo { (hi - lo) * 0.04 } else { 1.0 };
            (lo - d, hi + d)
        };
        let (xmin, xmax) = pad(xmin, xmax);
        let (ymin, ymax) = pad(ymin, ymax);
        let (xmin, xmax) = super::checked_axis("x", xmin, xmax)?;
        let (ymin, ymax) = super::checked_axis("y", ymin, ymax)?;
        let xl = if opts.log_x { format!("log10 {}", opts.x_label) } else { opts.x_label.clone() };
        let yl = if opts.log_abs_y { format!("log10 |{}|", opts.y_label) } else { opts.y_label.clone() };
        let mut chart = titled(&main, &opts.title, 10, [40, 80])
            .build_cartesian_2d(xmin..xmax, ymin..ymax)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(xl)
            .y_desc(yl)
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, (s, p)) in series.iter().zip(&pts).enumerate() {
            let c = PALETTE[k % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(p.clone(), c.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        }
        for (p, label) in &opts.marks {
            let q = (tx(p[0]), ty(p[1]));
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(q)
                        + Circle::new((0, 0), 5, BLACK.filled())
                        + Text::new(label.clone(), (8, -14), ("sans-serif", 13).into_font().color(&BLACK)),
                ))
                .map_err(|e| e.to_string())?;
        }
        if series.len() > 1 || !series.is_empty() && !series[0].label.is_empty() {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(|e| e.to_string())?;
        }
        foot.draw(&Text::new(opts.caption.clone(), (8, 4), ("sans-serif", 11).into_font().color(&BLACK)))
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
        Ok(())
    }
}

/// Curves `y(x)` to `path` (`.png` or `.svg`).
pub fn curve_plot(path: &Path, series: &[Series], opts: &CurveOptions) -> Result<(), PlotError> {
    render(path, opts.size, &Curves { series, opts })
}

struct Curves<'a> {
    series: &'a [Series],
    opts: &'a CurveOptions,
}

