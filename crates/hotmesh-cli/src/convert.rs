//! `convert`: between mesh formats; with `--energies`, per-triangle energies as cell data.

use super::commands::Session;
use anyhow::Result;
use hotmesh::energy::{evaluate, EnergySpec, Precision, Star};
use hotmesh::io::{save, write_msh41_binary, Field};
use std::path::Path;

pub(super) fn cmd_convert(session: &Session, input: &Path, output: &Path, energies: bool, binary: bool) -> Result<()> {
    super::output::distinct_outputs(input, &[("the output", Some(output))])?;
    let is_msh = output.extension().is_some_and(|e| e.eq_ignore_ascii_case("msh"));
    if binary && !is_msh {
        anyhow::bail!("--binary writes Gmsh .msh files only, not {}", output.display());
    }
    let loaded = session.load_mesh(input)?;
    let m = &loaded.mesh;
    // Per-triangle energies only when asked (at 1M triangles the `auto` ladder takes minutes),
    // evaluated with `auto`; where they are undefined (a zero-area triangle) they are left out,
    // with a warning, rather than written as NaN.
    let stars = if energies { Star::ALL.to_vec() } else { Vec::new() };
    let per_triangle: Result<Vec<Vec<f64>>, _> = stars
        .into_iter()
        .map(|s| evaluate(m, &EnergySpec::formula(s), Precision::Auto).map(|e| e.per_triangle))
        .collect();
    let per_triangle = per_triangle.unwrap_or_else(|e| {
        eprintln!("warning: {}: per-triangle energies left out: {e}", input.display());
        Vec::new()
    });
    let names = ["energy_star0", "energy_star1", "energy_star2"];
    let fields: Vec<Field> = names
        .iter()
        .zip(&per_triangle)
        .map(|(n, v)| Field::cell(n, v))
        .collect();
    super::output::write_atomic(output, |tmp| {
        if binary {
            Ok(write_msh41_binary(tmp, m, &fields)?)
        } else {
            Ok(save(tmp, m, &fields)?)
        }
    })?;
    eprintln!(
        "wrote {} ({} vertices, {} triangles)",
        output.display(),
        m.n_vertices(),
        m.n_triangles()
    );
    Ok(())
}
