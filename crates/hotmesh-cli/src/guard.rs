//! `grad`'s precision guard: the gradient is computed in f64, so it is printed only where f64
//! can vouch for the energy it differentiates, and never with a non-finite component.

use hotmesh::energy::{evaluate, EnergySpec, Precision, Unvouched};
use hotmesh::mesh::LabeledMesh;
use anyhow::Result;
use std::path::Path;

/// Refuses a precision `grad` cannot honour (it computes in f64; `auto` means "f64 where it can
/// be vouched for"), and refuses (exit 3) where the f64 energy itself is not vouched for: its
/// derivatives lose at least as many digits as it does.
pub fn grad_precision(mesh: &LabeledMesh, spec: &EnergySpec, precision: Precision, method: hotmesh::grad::GradientMethod, path: &Path) -> Result<()> {
    // The exact method differentiates in rationals: nothing of f64's to vouch for.
    if method == hotmesh::grad::GradientMethod::Exact {
        return Ok(());
    }
    anyhow::ensure!(
        matches!(precision, Precision::F64 | Precision::Auto),
        "--precision {precision}: grad computes in f64 (use f64 or auto, or --method exact; `energy` takes every precision)"
    );
    let e = evaluate(mesh, spec, Precision::F64)?;
    e.vouch(mesh, spec)
        .map_err(|u| anyhow::Error::new(u).context(format!("{}: grad is computed in f64, and the f64 energy cannot be vouched for", path.display())))
}

/// Refuses (exit 3) a gradient with a non-finite component (overflow on a huge mesh).
pub fn grad_finite(grad_x: &[[f64; 2]], grad_w: &[f64], spec: &EnergySpec, path: &Path) -> Result<()> {
    let bad = grad_x.iter().position(|g| !g[0].is_finite() || !g[1].is_finite())
        .or_else(|| grad_w.iter().position(|g| !g.is_finite()));
    match bad {
        None => Ok(()),
        Some(v) => Err(anyhow::Error::new(Unvouched {
            spec: spec.to_string(),
            precision: "f64".into(),
            value: f64::NAN,
            bound: f64::INFINITY,
            relative: f64::INFINITY,
            target: hotmesh::energy::VOUCH_TARGET,
            worst: format!(", the gradient at vertex {v} is not finite (f64 overflow)"),
            advice: "rescale the mesh towards unit size".into(),
        })
        .context(path.display().to_string())),
    }
}
