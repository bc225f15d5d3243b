//! The mesh producers the refinement studies know by name: the generated mesh itself and the
//! optimizers of [`crate::optimize`]. A producer's output is checked before it is judged: it
//! must cover the same area as its input (an optimizer that re-triangulates the convex hull of
//! a non-convex domain fills it in, and that mesh is refused, not judged).

use super::refinement::Producer;
use crate::energy::{EnergySpec, Normalization, Star};
use crate::mesh::LabeledMesh;
use crate::optimize::{optimize, OptimizeOptions};

/// The names [`producer`] accepts.
pub const METHODS: &[&str] = &["input", "hot", "hot-bar"];

fn area(m: &LabeledMesh) -> f64 {
    m.topology.triangle_ids().map(|t| m.doubled_signed_area(t).abs() / 2.0).sum()
}

/// Runs the optimizer for `spec` (positions and weights, boundary fixed, re-triangulated,
/// `iters` iterations at most) and checks that the domain kept its area.
fn optimizer(name: &str, spec: EnergySpec, iters: usize) -> Producer {
    Producer::new(name, move |m| {
        let mut o = OptimizeOptions::new(spec);
        o.max_iters = iters;
        let r = optimize(m, &o).map_err(|e| e.to_string())?;
        let (a0, a1) = (area(m), area(&r.mesh));
        if (a1 - a0).abs() > 1e-9 * a0 {
            return Err(format!(
                "the optimized mesh covers area {a1} instead of {a0} (re-triangulating the convex hull changed the domain)"
            ));
        }
        Ok(r.mesh)
    })
}

/// The producer called `name` (one of [`METHODS`]); `iters` bounds an optimizer's iterations.
pub fn producer(name: &str, iters: usize) -> Result<Producer, String> {
    let hot = EnergySpec::formula(Star::Star1);
    match name {
        "input" => Ok(Producer::input()),
        "hot" => Ok(optimizer(name, hot, iters)),
        "hot-bar" => Ok(optimizer(name, hot.normalized(Normalization::Area2), iters)),
        other => Err(format!("unknown method {other:?}; known: {}", METHODS.join(", "))),
    }
}
