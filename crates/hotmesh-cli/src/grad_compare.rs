//! `hotmesh grad MESH --compare`: every gradient method on the user's mesh and energy, one row
//! each (time over one energy evaluation, error against the exact gradient and its bound, the
//! shape of the triangle where the method is worst), and an accuracy-against-cost picture.

use super::commands::Session;
use hotmesh::energy::EnergySpec;
use hotmesh::grad::compare::{compare, Options, Reference, Table};
use hotmesh::grad::layout::renumber_if_scrambled;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use hotmesh::plot::{scatter_plot, LabeledPoint, ScatterOptions};
use serde_json::json;
use std::io::IsTerminal;
use std::path::Path;

pub fn cmd_grad_compare(
    session: &Session,
    path: &Path,
    spec: &EnergySpec,
    repeats: usize,
    reference: Option<Reference>,
    plot: Option<&Path>,
    as_json: bool,
) -> Result<()> {
    if let Some(p) = plot {
        super::output::distinct_outputs(path, &[("--plot", Some(p))])?;
    }
    let loaded = session.load_mesh(path)?;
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
    let opts = Options { repeats, reference, ..Options::default() };
    let table = compare(&mesh, spec, &opts, &mut |what, step, of| {
        bar.set_length(of as u64);
        bar.set_position(step as u64);
        bar.set_message(what.to_string());
    })
    .with_context(|| format!("{}: comparing gradient methods for {spec}", path.display()))?;
    bar.finish_and_clear();
    if let Some(plot) = plot {
        draw(&table, plot, &loaded.source).with_context(|| format!("{}: writing the picture", plot.display()))?;
    }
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
            "plot": plot.map(|p| p.display().to_string()),
        });
        println!("{}", serde_json::to_string_pretty(&obj)?);
    } else {
        print!("{}", table.to_text());
        let picture = plot.map_or(String::new(), |p| format!("; picture: {}", p.display()));
        println!("{renumbered}{picture}");
    }
    Ok(())
}

/// Max relative error (log) against time over one energy evaluation (log), one labelled point per
/// method; methods whose error is exactly zero sit on the bottom edge.
fn draw(table: &Table, path: &Path, source: &str) -> Result<()> {
    let points: Vec<LabeledPoint> = table
        .rows
        .iter()
        .filter_map(|r| Some(LabeledPoint { label: r.method.clone(), x: r.relative_time, y: r.max_relative_error? }))
        .collect();
    let opts = ScatterOptions {
        title: format!("{} — {} triangles ({source})", table.spec, table.n_triangles),
        x_label: "time / one energy evaluation".into(),
        y_label: "max relative error vs exact".into(),
        ..ScatterOptions::default()
    };
    Ok(scatter_plot(path, &points, &opts)?)
}
