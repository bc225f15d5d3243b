//! `hotmesh grad MESH --compare`: every gradient method on the user's mesh and energy, one row
//! each (time over one energy evaluation, error against the exact gradient and its bound, the
//! shape of the triangle where the method is worst), and an accuracy-against-cost picture.

use super::commands::load_mesh;
use hotmesh::energy::EnergySpec;
use hotmesh::grad::compare::{compare, Options, Table};
use hotmesh::grad::layout::renumber_if_scrambled;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use plotters::prelude::*;
use serde_json::json;
use std::io::IsTerminal;
use std::path::Path;

pub fn cmd_grad_compare(path: &Path, spec: &EnergySpec, repeats: usize, plot: &Path, as_json: bool) -> Result<()> {
    let loaded = load_mesh(path)?;
    // A scrambled numbering makes every gather a cache miss; the table should show the methods,
    // not the file's order. Reported below either way.
    let (mesh, renumbering) = renumber_if_scrambled(&loaded.mesh)
        .with_context(|| format!("{}: renumbering the vertices", path.display()))?;
    let bar = if std::io::stderr().is_terminal() && !as_json {
        let pb = ProgressBar::new(1);
        pb.set_style(ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len}").unwrap_or_else(|_| ProgressStyle::default_bar()));
        pb
    } else {
        ProgressBar::hidden()
    };
    let opts = Options { repeats, ..Options::default() };
    let table = compare(&mesh, spec, &opts, &mut |what, step, of| {
        bar.set_length(of as u64);
        bar.set_position(step as u64);
        bar.set_message(what.to_string());
    })
    .with_context(|| format!("{}: comparing gradient methods for {spec}", path.display()))?;
    bar.finish_and_clear();
    draw(&table, plot, &loaded.source).with_context(|| format!("{}: writing the picture", plot.display()))?;
    let renumbered = if renumbering.applied {
        format!(
            "vertices renumbered in Hilbert order (index spread {:.3} -> {:.3})",
            renumbering.spread_before, renumbering.spread_after
        )
    } else {
        format!("numbering kept (index spread {:.3})", renumbering.spread_before)
    };
    if as_json {
        let obj = json!({
            "input": loaded.source,
            "hotmesh_version": env!("CARGO_PKG_VERSION"),
            "renumbering": renumbering,
            "table": table,
            "plot": plot.display().to_string(),
        });
        println!("{}", serde_json::to_string_pretty(&obj)?);
    } else {
        print!("{}", table.to_text());
        println!("{}; picture: {}", renumbered, plot.display());
    }
    Ok(())
}

/// Max relative error (log) against time over one energy evaluation (log), one labelled point per
/// method; methods whose error is exactly zero sit on the bottom edge.
fn draw(table: &Table, path: &Path, source: &str) -> Result<()> {
    hotmesh::landscape::plot::register_fonts();
    let points: Vec<(String, f64, f64)> = table
        .rows
        .iter()
        .filter_map(|r| Some((r.method.clone(), r.relative_time, r.max_relative_error?)))
        .collect();
    let floor = points.iter().map(|p| p.2).filter(|e| *e > 0.0).fold(f64::EPSILON, f64::min) / 10.0;
    let (tmin, tmax) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let emax = points.iter().fold(floor * 10.0, |m, p| m.max(p.2));
    let root = BitMapBackend::new(path, (900, 640)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{} — {} triangles ({source})", table.spec, table.n_triangles), ("sans-serif", 18))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(
            ((tmin / 1.5).max(1e-3)..tmax * 1.5).log_scale(),
            (floor..emax * 10.0).log_scale(),
        )
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("time / one energy evaluation")
        .y_desc("max relative error vs exact")
        .draw()
        .map_err(plot_error)?;
    for (name, t, e) in &points {
        let e = e.max(floor);
        chart.draw_series(std::iter::once(Circle::new((*t, e), 5, BLUE.filled()))).map_err(plot_error)?;
        chart
            .draw_series(std::iter::once(Text::new(name.clone(), (*t, e * 1.6), ("sans-serif", 15))))
            .map_err(plot_error)?;
    }
    root.present().map_err(plot_error)?;
    Ok(())
}

/// plotters' errors borrow the backend's error type, which is not `Send`.
fn plot_error(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("{e}")
}
