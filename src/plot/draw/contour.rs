//! Contour maps of grid sweeps: filled colors plus isolines, with the mesh, the kernel outline
//! and the moving vertex on top.
//!
//! Colors follow the *rank* of each value among the finite values of the map (a quantile
//! scale): landscapes with barriers span many orders of magnitude, and a linear scale would
//! show one color. The colorbar labels give the actual values at its quantiles.

use super::{render, titled, Figure};
use crate::landscape::sweep::GridSweep;
use crate::plot::{ContourOptions, Overlay, PlotError};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

fn viridis(t: f64) -> RGBColor {
    const C: [(f64, f64, f64); 9] = [
        (68.0, 1.0, 84.0),
        (72.0, 40.0, 120.0),
        (62.0, 74.0, 137.0),
        (49.0, 104.0, 142.0),
        (38.0, 130.0, 142.0),
        (31.0, 158.0, 137.0),
        (53.0, 183.0, 121.0),
        (109.0, 205.0, 89.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (C.len() - 1) as f64;
    let i = (t.floor() as usize).min(C.len() - 2);
    let f = t - i as f64;
    let mix = |a: f64, b: f64| (a + f * (b - a)).round() as u8;
    RGBColor(mix(C[i].0, C[i + 1].0), mix(C[i].1, C[i + 1].1), mix(C[i].2, C[i + 1].2))
}

/// A monotone map from values to `[0, 1]` by rank.
struct QuantileScale {
    sorted: Vec<f64>,
    clip: f64,
}

impl QuantileScale {
    fn new(values: impl Iterator<Item = f64>, clip: f64) -> Self {
        let mut sorted: Vec<f64> = values.filter(|x| x.is_finite()).collect();
        sorted.sort_by(|a, b| a.total_cmp(b));
        QuantileScale { sorted, clip: clip.clamp(0.05, 1.0) }
    }
    fn of(&self, x: f64) -> f64 {
        let n = self.sorted.len();
        if n < 2 {
            return 0.5;
        }
        let i = self.sorted.partition_point(|&s| s < x);
        ((i as f64) / ((n - 1) as f64) / self.clip).min(1.0)
    }
    fn value_at(&self, q: f64) -> f64 {
        let n = self.sorted.len();
        if n == 0 {
            return f64::NAN;
        }
        let i = ((q * self.clip).clamp(0.0, 1.0) * (n - 1) as f64).round() as usize;
        self.sorted[i.min(n - 1)]
    }
}

/// Marching squares on a `nx × ny` field (row-major, `y` outer): the segments of `{f = level}`.
fn isolines(xs: &[f64], ys: &[f64], f: &[Option<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let nx = xs.len();
    let mut segs = Vec::new();
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v: Option<Vec<f64>> = c.iter().map(|&(a, b)| f[b * nx + a]).collect();
            let Some(v) = v else { continue };
            let p = |k: usize| (xs[c[k].0], ys[c[k].1]);
            // Crossing on the side from corner k to k+1.
            let cross = |k: usize| -> Option<(f64, f64)> {
                let (a, b) = (v[k], v[(k + 1) % 4]);
                if (a < level) == (b < level) {
                    return None;
                }
                let t = (level - a) / (b - a);
                let (pa, pb) = (p(k), p((k + 1) % 4));
                Some((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)))
            };
            let pts: Vec<(f64, f64)> = (0..4).filter_map(cross).collect();
            match pts.len() {
                2 => segs.push([pts[0], pts[1]]),
                4 => {
                    segs.push([pts[0], pts[1]]);
                    segs.push([pts[2], pts[3]]);
                }
                _ => {}
            }
        }
    }
    segs
}

impl Figure for Contour<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let (sweep, spec, overlay, opts) = (self.sweep, self.spec, self.overlay, self.opts);
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (main, bar) = root.split_horizontally(opts.size.0.saturating_sub(130));
        let (main, foot) = main.split_vertically(opts.size.1.saturating_sub(28));
        let vals = &sweep.values[spec];
        let scale = QuantileScale::new(vals.iter().flatten().copied(), opts.clip_quantile);
        let (x0, x1) = super::checked_axis("x", sweep.grid.x[0], sweep.grid.x[1])?;
        let (y0, y1) = super::checked_axis("y", sweep.grid.y[0], sweep.grid.y[1])?;
        let mut chart = titled(&main, &opts.title, 8, [30, 44])
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart.configure_mesh().disable_mesh().draw().map_err(|e| e.to_string())?;
        let (nx, ny) = (sweep.xs.len(), sweep.ys.len());
        let hx = if nx > 1 { (x1 - x0) / (nx - 1) as f64 } else { 1.0 };
        let hy = if ny > 1 { (y1 - y0) / (ny - 1) as f64 } else { 1.0 };
        chart
            .draw_series((0..ny).flat_map(|j| (0..nx).map(move |i| (i, j))).map(|(i, j)| {
                let (x, y) = (sweep.xs[i], sweep.ys[j]);
                let color = match vals[j * nx + i] {
                    Some(v) if v.is_finite() => viridis(scale.of(v)),
                    _ => RGBColor(190, 190, 190),
                };
                Rectangle::new([(x - hx / 2.0, y - hy / 2.0), (x + hx / 2.0, y + hy / 2.0)], color.filled())
            }))
            .map_err(|e| e.to_string())?;
        // Isolines at evenly spaced quantiles.
        for l in 1..=opts.levels {
            let q = l as f64 / (opts.levels + 1) as f64;
            let level = scale.value_at(q);
            if !level.is_finite() {
                continue;
            }
            let segs = isolines(&sweep.xs, &sweep.ys, vals, level);
            chart
                .draw_series(segs.into_iter().map(|s| PathElement::new(vec![s[0], s[1]], WHITE.mix(0.85).stroke_width(1))))
                .map_err(|e| e.to_string())?;
        }
        chart
            .draw_series(overlay.edges.iter().map(|(a, b)| {
                PathElement::new(vec![(a[0], a[1]), (b[0], b[1])], BLACK.stroke_width(2))
            }))
            .map_err(|e| e.to_string())?;
        if overlay.kernel.len() >= 2 {
            let mut k: Vec<(f64, f64)> = overlay.kernel.iter().map(|p| (p[0], p[1])).collect();
            k.push(k[0]);
            chart.draw_series(std::iter::once(PathElement::new(k, RED.stroke_width(3)))).map_err(|e| e.to_string())?;
        }
        if let Some(p) = overlay.vertex {
            chart
                .draw_series(std::iter::once(Circle::new((p[0], p[1]), 6, RGBColor(255, 80, 0).filled())))
                .map_err(|e| e.to_string())?;
        }
        for (p, label) in &overlay.marks {
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((p[0], p[1]))
                        + Cross::new((0, 0), 6, MAGENTA.stroke_width(2))
                        + Text::new(label.clone(), (8, -8), ("sans-serif", 13).into_font().color(&BLACK)),
                ))
                .map_err(|e| e.to_string())?;
        }
        foot.draw(&Text::new(sweep.provenance.caption(), (8, 6), ("sans-serif", 11).into_font().color(&BLACK)))
            .map_err(|e| e.to_string())?;
        // Colorbar.
        let (bw, bh) = bar.dim_in_pixel();
        let top = 40i32;
        let bottom = bh as i32 - 60;
        let steps = 100;
        for s in 0..steps {
            let q0 = s as f64 / steps as f64;
            let ya = bottom - ((bottom - top) as f64 * q0) as i32;
            let yb = bottom - ((bottom - top) as f64 * (q0 + 1.0 / steps as f64)) as i32;
            bar.draw(&Rectangle::new([(10, yb), (34, ya)], viridis(q0).filled())).map_err(|e| e.to_string())?;
        }
        for k in 0..=4 {
            let q = k as f64 / 4.0;
            let y = bottom - ((bottom - top) as f64 * q) as i32;
            let v = scale.value_at(q);
            bar.draw(&Text::new(format!("{v:.4e}"), (38, y - 6), ("sans-serif", 12).into_font().color(&BLACK)))
                .map_err(|e| e.to_string())?;
        }
        bar.draw(&Text::new("quantile scale", (4, bottom + 14), ("sans-serif", 12).into_font().color(&BLACK)))
            .map_err(|e| e.to_string())?;
        let _ = bw;
        root.present().map_err(|e| e.to_string())?;
        Ok(())
    }
}

/// A contour map of energy `spec` of `sweep`, to `path` (`.png` or `.svg`).
pub fn contour_map(path: &Path, sweep: &GridSweep, spec: usize, overlay: &Overlay, opts: &ContourOptions) -> Result<(), PlotError> {
    render(path, opts.size, &Contour { sweep, spec, overlay, opts })
}

struct Contour<'a> {
    sweep: &'a GridSweep,
    spec: usize,
    overlay: &'a Overlay,
    opts: &'a ContourOptions,
}

