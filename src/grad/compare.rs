//! One accuracy-and-cost table for a mesh and an energy: every gradient method's time relative
//! to one energy evaluation, its error against the exact gradient, the bound that error must
//! stay within, and the shape of the triangle where the method is least accurate. The CLI's
//! `hotmesh grad MESH --compare` prints it; tests/suite/gradient_methods.rs asserts the bounds.
//!
//! Errors are measured against [`super::exact_gradient`] (exact sign factors, exact sums, one
//! rounding), normwise: `‖g − g_exact‖∞ / ‖g_exact‖∞` over positions and weights together.

use super::{assemble, local, local_results, Method, Wrt};
use crate::energy::{energy_par, EnergyError, EnergySpec};
use crate::scalar::Scalar;
use serde::Serialize;
use std::time::Instant;

/// `ℓ² / 2|A|` of a triangle's inputs (longest edge squared over twice the area): about the
/// reciprocal of its smallest angle; 1/√3·2 ≈ 1.15 for an equilateral triangle.
pub fn shape_factor(v: &local::Inputs) -> f64 {
    let len2 = |a: usize, b: usize| (v[2 * a] - v[2 * b]).powi(2) + (v[2 * a + 1] - v[2 * b + 1]).powi(2);
    let longest2 = len2(0, 1).max(len2(1, 2)).max(len2(2, 0));
    let twice_area = ((v[2] - v[0]) * (v[5] - v[1]) - (v[3] - v[1]) * (v[4] - v[0])).abs();
    longest2 / twice_area
}

/// The documented accuracy of a method on one triangle of shape factor `shape`, relative to the
/// largest exact partial of that triangle.
///
/// - Every method that evaluates the energy's own formulas in f64 (analytic, the forward duals,
///   reverse mode, complex step) loses about `shape²` in relative accuracy: the area and the
///   heights of a thin triangle cancel (measured in tests/suite/thin_triangles.rs): `256 ε shape²`.
/// - Finite differences add their truncation, and divide the rounding of the values by a step
///   `ε^{1/5}` times the smallest altitude: `1e-6 + 256 ε shape² / ε^{1/5}`.
/// - Exact: correctly rounded, `ε/2`.
pub fn local_budget(method: Method, shape: f64) -> f64 {
    let rounding = 256.0 * f64::EPSILON * shape * shape;
    match method {
        Method::Exact => 0.5 * f64::EPSILON,
        Method::Fd => 1e-6 + rounding / f64::EPSILON.powf(0.2),
        _ => rounding,
    }
}

/// One method's row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The method's name ([`Method::name`], or `hvp` / `hessian`).
    pub method: String,
    /// Best wall time of the repeats, seconds.
    pub seconds: f64,
    /// `seconds` over one energy evaluation's.
    pub relative_time: f64,
    /// `‖g − g_exact‖∞ / ‖g_exact‖∞`, or `None` where not measured (second derivatives).
    pub max_relative_error: Option<f64>,
    /// What `max_relative_error` must stay within: the local budgets ([`local_budget`]) times
    /// each triangle's largest partial, plus the f64 summation, scattered like the gradient.
    pub error_budget: Option<f64>,
    /// The largest local relative error over triangles, and that triangle's shape factor.
    pub worst_local_error: Option<f64>,
    pub worst_triangle_shape: Option<f64>,
}

/// The table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table {
    pub spec: String,
    pub n_vertices: usize,
    pub n_triangles: usize,
    /// One energy evaluation (f64, parallel), best of the repeats, seconds.
    pub energy_seconds: f64,
    /// The largest shape factor over the mesh.
    pub max_shape: f64,
    pub threads: usize,
    pub repeats: usize,
    pub rows: Vec<Row>,
}

/// What to compare.
#[derive(Clone, Debug)]
pub struct Options {
    pub methods: Vec<Method>,
    /// Timing repeats per method (the best is reported).
    pub repeats: usize,
    /// Also time a Hessian-vector product and the full Hessian assembly.
    pub second_derivatives: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { methods: Method::ALL.to_vec(), repeats: 3, second_derivatives: true }
    }
}

fn best_time<T>(repeats: usize, mut f: impl FnMut() -> Result<T, EnergyError>) -> Result<(f64, T), EnergyError> {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let r = f()?;
        best = best.min(start.elapsed().as_secs_f64());
        last = Some(r);
    }
    Ok((best, last.expect("at least one repeat")))
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The table for `mesh` and `spec`. `progress(step, of)` is told before each step.
pub fn compare(
    mesh: &crate::mesh::LabeledMesh,
    spec: &EnergySpec,
    opts: &Options,
    progress: &mut dyn FnMut(&str, usize, usize),
) -> Result<Table, EnergyError> {
    let steps = 2 + opts.methods.len() + if opts.second_derivatives { 2 } else { 0 };
    let mut step = 0;
    let mut tell = |what: &str| {
        progress(what, step, steps);
        step += 1;
    };
    tell("exact gradient");
    let exact_locals = local_results::<crate::scalar::Exact, _>(mesh, spec, |_, v, f| {
        let (value, g) = local::exact(v, spec, f)?;
        Ok((value, g, shape_factor(v)))
    })?;
    let rounded: Vec<(f64, local::Inputs)> =
        exact_locals.iter().map(|(_, g, s)| (*s, g.each_ref().map(Scalar::to_f64))).collect();
    // Summed exactly, rounded once: `exact_gradient`, from the locals already computed.
    let (value, sums) = assemble::assemble(mesh, None, |t| {
        let (value, g, _) = &exact_locals[t.index()];
        Ok((value.clone(), assemble::slots(g)))
    })?;
    let exact = assemble::into_gradient(value, &sums, Wrt::All).to_f64().flat();
    drop(exact_locals);
    let exact_norm = inf_norm(&exact).max(f64::MIN_POSITIVE);
    let valence = {
        let mut count = vec![0usize; mesh.n_vertices()];
        for tri in mesh.topology.triangles() {
            for v in tri {
                count[v.index()] += 1;
            }
        }
        count.into_iter().max().unwrap_or(0) as f64
    };
    tell("energy");
    let (energy_seconds, _) = best_time(opts.repeats, || energy_par::<f64>(mesh, spec))?;
    let mut rows = Vec::new();
    for &method in &opts.methods {
        tell(method.name());
        let (seconds, g) = best_time(opts.repeats, || super::gradient(mesh, spec, method, Wrt::All, None))?;
        let err = g.flat().iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / exact_norm;
        // Local errors and budgets, from the same kernel on each triangle.
        let kernel = method.kernel();
        let locals = local_results::<f64, _>(mesh, spec, |_, v, f| kernel(v, spec, f))?;
        let mut worst = (0.0f64, f64::NAN);
        let budgets = locals.iter().zip(&rounded).map(|((_, got), (shape, want))| {
            let scale = inf_norm(want);
            let e = got.iter().zip(want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale.max(f64::MIN_POSITIVE);
            if scale > 0.0 && e >= worst.0 {
                worst = (e, *shape);
            }
            (local_budget(method, *shape) + valence * f64::EPSILON) * scale
        });
        let budgets: Vec<f64> = budgets.collect();
        let (_, bound) = assemble::assemble(mesh, None, |t| Ok((0.0, [[budgets[t.index()]; 3]; 3])))?;
        let bound: Vec<f64> = bound.into_iter().flatten().collect();
        let budget = (inf_norm(&bound) + f64::EPSILON * exact_norm) / exact_norm;
        rows.push(Row {
            method: method.name().into(),
            seconds,
            relative_time: seconds / energy_seconds,
            max_relative_error: Some(err),
            error_budget: Some(budget),
            worst_local_error: Some(worst.0),
            worst_triangle_shape: Some(worst.1),
        });
    }
    if opts.second_derivatives {
        let direction: Vec<f64> = (0..3 * mesh.n_vertices()).map(|i| ((i % 7) as f64 - 3.0) / 3.0).collect();
        tell("hvp");
        let (hvp_seconds, _) = best_time(opts.repeats, || super::hvp(mesh, spec, &direction, Wrt::All, None))?;
        tell("hessian");
        let (hessian_seconds, _) = best_time(opts.repeats, || super::hessian(mesh, spec))?;
        for (name, seconds) in [("hvp", hvp_seconds), ("hessian", hessian_seconds)] {
            rows.push(Row {
                method: name.into(),
                seconds,
                relative_time: seconds / energy_seconds,
                max_relative_error: None,
                error_budget: None,
                worst_local_error: None,
                worst_triangle_shape: None,
            });
        }
    }
    let max_shape = rounded.iter().map(|(s, _)| *s).fold(0.0, f64::max);
    Ok(Table {
        spec: spec.to_string(),
        n_vertices: mesh.n_vertices(),
        n_triangles: mesh.n_triangles(),
        energy_seconds,
        max_shape,
        threads: rayon::current_num_threads(),
        repeats: opts.repeats,
        rows,
    })
}

impl Table {
    /// The table as aligned text.
    pub fn to_text(&self) -> String {
        let mut out = format!(
            "{}: {} vertices, {} triangles, worst shape ℓ²/2A {:.3e}; one energy evaluation {:.3e} s (best of {}, {} threads)\n",
            self.spec, self.n_vertices, self.n_triangles, self.max_shape, self.energy_seconds, self.repeats, self.threads
        );
        out += &format!(
            "{:<9} {:>11} {:>10} {:>12} {:>12} {:>12} {:>12}\n",
            "method", "seconds", "× energy", "max rel err", "budget", "worst local", "its shape"
        );
        let opt = |x: Option<f64>| x.map_or_else(|| "—".to_string(), |v| format!("{v:.2e}"));
        for r in &self.rows {
            out += &format!(
                "{:<9} {:>11.3e} {:>10.2} {:>12} {:>12} {:>12} {:>12}\n",
                r.method,
                r.seconds,
                r.relative_time,
                opt(r.max_relative_error),
                opt(r.error_budget),
                opt(r.worst_local_error),
                opt(r.worst_triangle_shape)
            );
        }
        out
    }
}
