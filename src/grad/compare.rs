//! One accuracy-and-cost table for a mesh and an energy: every gradient method's time relative
//! to one energy evaluation, its error against the exact gradient, the bound that error must
//! stay within, and the shape of the triangle where the method is least accurate. The CLI's
//! `hotmesh grad MESH --compare` prints it; tests/suite/gradient_methods.rs asserts the bounds.
//!
//! Errors are measured against [`super::exact_gradient`] (exact sign factors, exact sums, one
//! rounding), normwise: `‖g − g_exact‖∞ / ‖g_exact‖∞` over positions and weights together. The
//! exact reference is computed once. On a large mesh it is the slowest part by far (about a
//! millisecond a triangle), so [`Reference::auto`] samples it there: the local errors of every
//! method are then measured on the sampled triangles, and no global error is claimed.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::grad::compare::{compare, Options};
//! use hotmesh::grad::GradientMethod;
//! let mesh = hotmesh::testmeshes::random_delaunay(2, 60, 1e-3)?;
//! let opts = Options { methods: vec![GradientMethod::Analytic, GradientMethod::Reverse], repeats: 1, ..Options::default() };
//! let table = compare(&mesh, &EnergySpec::formula(Star::Star1), &opts, &mut |_, _, _| {})?;
//! println!("{}", table.to_text());
//! # Ok::<(), hotmesh::Error>(())
//! ```

use super::{assemble, local, local_results_at, GradientMethod, Wrt};
use rayon::prelude::*;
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
pub fn local_budget(method: GradientMethod, shape: f64) -> f64 {
    let rounding = 256.0 * f64::EPSILON * shape * shape;
    match method {
        GradientMethod::Exact => 0.5 * f64::EPSILON,
        GradientMethod::Fd => 1e-6 + rounding / f64::EPSILON.powf(0.2),
        _ => rounding,
    }
}

/// One method's row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The method's name ([`GradientMethod::name`], or `hvp` / `hessian`).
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
    /// The largest local relative error over the reference's triangles, and that triangle's
    /// shape factor.
    pub worst_local_error: Option<f64>,
    /// See `worst_local_error`.
    pub worst_triangle_shape: Option<f64>,
    /// The largest ratio of a triangle's local error to its local budget ([`local_budget`]) over
    /// the reference's triangles: at most 1 when every one is within its budget. The local budget
    /// is the documented accuracy, not a proven bound: on a generated 59k-triangle square the
    /// analytic and forward kernels reach 1.03 and 1.01 on one near-equilateral triangle.
    pub worst_budget_ratio: Option<f64>,
}

impl Row {
    fn timing_only(method: &str, seconds: f64, energy_seconds: f64) -> Self {
        Row {
            method: method.into(),
            seconds,
            relative_time: seconds / energy_seconds,
            max_relative_error: None,
            error_budget: None,
            worst_local_error: None,
            worst_triangle_shape: None,
            worst_budget_ratio: None,
        }
    }
}

/// What the errors are measured against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reference {
    /// The exact gradient of the whole mesh: global errors and every triangle's local one.
    Full,
    /// The exact local gradients of this many triangles, evenly spread over the mesh (all of them
    /// if the mesh has fewer): local errors on those, no global error. [`GradientMethod::Exact`]'s row is
    /// left out (timing it would be the full exact pass this avoids).
    Sample(usize),
    /// No exact reference: timings only, and no exact row.
    None,
}

impl Reference {
    /// Up to this many triangles, [`Reference::auto`] computes the full exact gradient (about
    /// 20 s on two cores).
    pub const FULL_UP_TO: usize = 20_000;
    /// How many triangles [`Reference::auto`] samples above [`Reference::FULL_UP_TO`].
    pub const SAMPLE: usize = 10_000;

    /// The full reference up to [`Reference::FULL_UP_TO`] triangles, else a sample of
    /// [`Reference::SAMPLE`].
    pub fn auto(n_triangles: usize) -> Self {
        if n_triangles <= Self::FULL_UP_TO {
            Reference::Full
        } else {
            Reference::Sample(Self::SAMPLE)
        }
    }

    /// The triangles the reference is computed on.
    fn triangles(self, n_triangles: usize) -> Vec<usize> {
        match self {
            Reference::Sample(k) if k < n_triangles => (0..k).map(|i| i * n_triangles / k).collect(),
            Reference::Full | Reference::Sample(_) => (0..n_triangles).collect(),
            Reference::None => Vec::new(),
        }
    }
}

/// The table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table {
    /// The energy differentiated.
    pub spec: String,
    /// The mesh's vertices.
    pub n_vertices: usize,
    /// Its triangles.
    pub n_triangles: usize,
    /// One energy evaluation (f64, parallel), best of the repeats, seconds.
    pub energy_seconds: f64,
    /// The largest shape factor over the mesh.
    pub max_shape: f64,
    /// rayon's threads during the timings.
    pub threads: usize,
    /// Timing repeats per method.
    pub repeats: usize,
    /// What the errors were measured against, and on how many triangles.
    pub reference: Reference,
    /// See `reference`.
    pub reference_triangles: usize,
    /// The exact reference's wall time, seconds (once).
    pub reference_seconds: f64,
    /// One row per method.
    pub rows: Vec<Row>,
}

/// What to compare.
#[derive(Clone, Debug)]
pub struct Options {
    /// The methods compared, in the table's order.
    pub methods: Vec<GradientMethod>,
    /// Timing repeats per method (the best is reported).
    pub repeats: usize,
    /// Also time a Hessian-vector product and the full Hessian assembly.
    pub second_derivatives: bool,
    /// The exact reference; `None` here picks [`Reference::auto`] for the mesh.
    pub reference: Option<Reference>,
}

impl Default for Options {
    fn default() -> Self {
        Options { methods: GradientMethod::ALL.to_vec(), repeats: 3, second_derivatives: true, reference: None }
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
    let reference = opts.reference.unwrap_or_else(|| Reference::auto(mesh.n_triangles()));
    let sample = reference.triangles(mesh.n_triangles());
    let full = reference == Reference::Full || sample.len() == mesh.n_triangles();
    // The exact row is the reference itself: it is timed by computing the reference, once.
    let methods: Vec<GradientMethod> = opts.methods.iter().copied().filter(|&m| m != GradientMethod::Exact || full).collect();
    let steps = 2 + methods.len() + if opts.second_derivatives { 2 } else { 0 };
    let mut step = 0;
    let mut tell = |what: &str| {
        progress(what, step, steps);
        step += 1;
    };
    tell("exact reference");
    let start = Instant::now();
    let exact_locals = local_results_at::<crate::scalar::Exact, _>(mesh, spec, sample.par_iter().copied(), |_, v, f| {
        let (value, g) = local::exact(v, spec, f)?;
        Ok((value, g, shape_factor(v)))
    })?;
    let rounded: Vec<(f64, local::Inputs)> =
        exact_locals.iter().map(|(_, g, s)| (*s, g.each_ref().map(Scalar::to_f64))).collect();
    // Summed exactly, rounded once: `exact_gradient`, from the locals already computed.
    let exact = if full {
        let (value, sums) = assemble::assemble(mesh, None, assemble::per_triangle(|t| {
            let (value, g, _) = &exact_locals[t.index()];
            Ok((value.clone(), assemble::slots(g)))
        }))?;
        Some(assemble::into_gradient(value, &sums, Wrt::All).to_f64().flat())
    } else {
        None
    };
    let reference_seconds = start.elapsed().as_secs_f64();
    drop(exact_locals);
    let exact_norm = exact.as_deref().map_or(0.0, inf_norm).max(f64::MIN_POSITIVE);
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
    for &method in &methods {
        tell(method.name());
        if method == GradientMethod::Exact {
            // The reference itself: its time is the reference pass's, and its error against
            // itself is not a measurement.
            rows.push(Row::timing_only(method.name(), reference_seconds, energy_seconds));
            continue;
        }
        let (seconds, g) = best_time(opts.repeats, || super::gradient(mesh, spec, method, Wrt::All, None))?;
        // Local errors and budgets, from the same kernel on each reference triangle.
        let kernel = method.kernel();
        let locals = local_results_at::<f64, _>(mesh, spec, sample.par_iter().copied(), |_, v, f| kernel(v, spec, f))?;
        let mut worst = (0.0f64, f64::NAN);
        let mut worst_ratio = 0.0f64;
        let budgets: Vec<f64> = locals
            .iter()
            .zip(&rounded)
            .map(|((_, got), (shape, want))| {
                let scale = inf_norm(want);
                let e = got.iter().zip(want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale.max(f64::MIN_POSITIVE);
                if scale > 0.0 && e >= worst.0 {
                    worst = (e, *shape);
                }
                if scale > 0.0 {
                    worst_ratio = worst_ratio.max(e / local_budget(method, *shape));
                }
                (local_budget(method, *shape) + valence * f64::EPSILON) * scale
            })
            .collect();
        let (err, budget) = match &exact {
            Some(exact) => {
                let err = g.flat().iter().zip(exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / exact_norm;
                let (_, bound) =
                    assemble::assemble(mesh, None, assemble::per_triangle(|t| Ok((0.0, [[budgets[t.index()]; 3]; 3]))))?;
                let bound: Vec<f64> = bound.into_iter().flatten().collect();
                (Some(err), Some((inf_norm(&bound) + f64::EPSILON * exact_norm) / exact_norm))
            }
            None => (None, None),
        };
        let measured = !sample.is_empty();
        rows.push(Row {
            method: method.name().into(),
            seconds,
            relative_time: seconds / energy_seconds,
            max_relative_error: err,
            error_budget: budget,
            worst_local_error: measured.then_some(worst.0),
            worst_triangle_shape: measured.then_some(worst.1),
            worst_budget_ratio: measured.then_some(worst_ratio),
        });
    }
    if opts.second_derivatives {
        let direction: Vec<f64> = (0..3 * mesh.n_vertices()).map(|i| ((i % 7) as f64 - 3.0) / 3.0).collect();
        tell("hvp");
        let (hvp_seconds, _) = best_time(opts.repeats, || super::hvp(mesh, spec, &direction, Wrt::All, None))?;
        tell("hessian");
        let (hessian_seconds, _) = best_time(opts.repeats, || super::hessian(mesh, spec))?;
        for (name, seconds) in [("hvp", hvp_seconds), ("hessian", hessian_seconds)] {
            rows.push(Row::timing_only(name, seconds, energy_seconds));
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
        reference,
        reference_triangles: sample.len(),
        reference_seconds,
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
        out += &match self.reference {
            Reference::None => "no exact reference: timings only\n".to_string(),
            _ if self.reference_triangles == self.n_triangles => {
                format!("errors against the exact gradient (computed once, {:.3e} s; the exact row's time)\n", self.reference_seconds)
            }
            _ => format!(
                "local errors against the exact gradients of {} of the {} triangles, evenly spread ({:.3e} s); no global error, no exact row\n",
                self.reference_triangles, self.n_triangles, self.reference_seconds
            ),
        };
        out += &format!(
            "{:<9} {:>11} {:>10} {:>12} {:>12} {:>12} {:>12} {:>12}\n",
            "method", "seconds", "× energy", "max rel err", "budget", "worst local", "its shape", "local/budget"
        );
        let opt = |x: Option<f64>| x.map_or_else(|| "—".to_string(), |v| format!("{v:.2e}"));
        for r in &self.rows {
            out += &format!(
                "{:<9} {:>11.3e} {:>10.2} {:>12} {:>12} {:>12} {:>12} {:>12}\n",
                r.method,
                r.seconds,
                r.relative_time,
                opt(r.max_relative_error),
                opt(r.error_budget),
                opt(r.worst_local_error),
                opt(r.worst_triangle_shape),
                opt(r.worst_budget_ratio)
            );
        }
        out
    }
}
