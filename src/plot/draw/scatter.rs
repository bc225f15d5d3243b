//! Scatter plots on log-log axes, one labelled dot per point (the gradient methods' accuracy
//! against cost).

use super::{render, titled, Figure};
use crate::plot::{LabeledPoint, PlotError, ScatterOptions};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

impl Figure for Scatter<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let (points, opts) = (self.points, self.opts);
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        // Points at y = 0 (an exact method) sit on the bottom edge, a decade below the smallest
        // positive y, so the log axis can show them.
        let floor = points.iter().map(|p| p.y).filter(|y| *y > 0.0).fold(f64::EPSILON, f64::min) / 10.0;
        let (xmin, xmax) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.x), b.max(p.x)));
        let (xmin, xmax) = if xmin.is_finite() && xmax > 0.0 { ((xmin / 1.5).max(1e-3), xmax * 1.5) } else { (1e-3, 1.0) };
        let ymax = points.iter().fold(floor * 10.0, |m, p| m.max(p.y));
        let mut chart = titled(&root, &opts.title, 16, [44, 70])
            .build_cartesian_2d((xmin..xmax).log_scale(), (floor..ymax * 10.0).log_scale())
            .map_err(err)?;
        chart.configure_mesh().x_desc(opts.x_label.as_str()).y_desc(opts.y_label.as_str()).draw().map_err(err)?;
        for p in points {
            let y = p.y.max(floor);
            chart.draw_series(std::iter::once(Circle::new((p.x, y), 5, BLUE.filled()))).map_err(err)?;
            chart.draw_series(std::iter::once(Text::new(p.label.clone(), (p.x, y * 1.6), ("sans-serif", 15)))).map_err(err)?;
        }
        root.present().map_err(err)?;
        Ok(())
    }
}

/// The points to `path` (`.png` or `.svg`).
pub fn scatter_plot(path: &Path, points: &[LabeledPoint], opts: &ScatterOptions) -> Result<(), PlotError> {
    render(path, opts.size, &Scatter { points, opts })
}

struct Scatter<'a> {
    points: &'a [LabeledPoint],
    opts: &'a ScatterOptions,
}

