//! Refinement studies: a known solution solved on a sequence of meshes of one domain, each
//! mesh optionally transformed by a named mesh producer (an optimizer, a smoother), errors per
//! level and least-squares orders.
//!
//! Mesh producers are values ([`Producer`]): a name and a closure from the generated mesh to
//! the mesh to judge. The study neither knows nor cares what a producer does, so new methods
//! plug in by adding to a list (`hotmesh convergence --method`, `dec-study`).
//!
//! `h = sqrt(area / V)` (`V` the vertices a triangle uses): at equal vertex count an optimized
//! mesh has the same `h` as its input, so methods compare at equal cost.
//!
//! ```
//! use hotmesh::dec::Manufactured;
//! use hotmesh::generate::Domain;
//! use hotmesh::study::{refinement_study, Producer, RefinementOptions, WeightUse};
//! // sin(πx) sin(πy) on generated meshes of the square: second order in h.
//! let opts = RefinementOptions { domain: Domain::Square, problem: Manufactured::SinSin, levels: vec![200, 800, 3200], seed: 1, weights: vec![WeightUse::Weighted] };
//! let reports = refinement_study(&opts, &Producer::input(), &mut |_, _| {});
//! let order = reports[0].order_l2.expect("three levels solved");
//! assert!((order - 2.0).abs() < 0.3, "order {order}");
//! ```

use crate::dec::meshes::{refined_domain, Domain};
use crate::dec::certify::{solve_vouched, NormBounds};
use crate::dec::norms::{loglog_slope, ErrorNorms, Manufactured};
use crate::dec::poisson::SolverMethod;
use crate::fit::loglog_slope_bound;
use crate::dec::stars::hodge_stars;
use crate::dec::summary::StarSummary;
use crate::mesh::LabeledMesh;
use serde::Serialize;
use std::fmt::Write as _;
use std::sync::Arc;

/// A named mesh transformation: `Ok(mesh)` to judge, `Err(why)` when it cannot run.
pub type ProducerFn = dyn Fn(&LabeledMesh) -> Result<LabeledMesh, crate::Error> + Send + Sync;

/// A mesh producer: a name, and the transformation from a generated mesh to the mesh a
/// refinement study judges.
///
/// ```
/// use hotmesh::study::Producer;
/// use hotmesh::Failure;
/// // A producer that refuses large meshes, and otherwise judges the mesh as generated.
/// let small_only = Producer::new("small-only", |m| {
///     if m.n_vertices() > 10 {
///         return Err(Failure(format!("{} vertices: at most 10", m.n_vertices())));
///     }
///     Ok(m.clone())
/// });
/// assert!((small_only.run)(&hotmesh::testmeshes::fig51()).is_ok());
/// assert!((small_only.run)(&hotmesh::dec::unit_square_mesh(8, 0.0, 1)).is_err());
/// ```
#[derive(Clone)]
pub struct Producer {
    /// The name the reports print.
    pub name: String,
    /// The transformation.
    pub run: Arc<ProducerFn>,
}

impl std::fmt::Debug for Producer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Producer({})", self.name)
    }
}

impl Producer {
    /// The producer `name` running `run`, whose error is any of the crate's (or a
    /// [`crate::Failure`] worded by the caller).
    pub fn new<E: Into<crate::Error>>(name: &str, run: impl Fn(&LabeledMesh) -> Result<LabeledMesh, E> + Send + Sync + 'static) -> Self {
        Producer {
            name: name.to_string(),
            run: Arc::new(move |m| run(m).map_err(Into::into)),
        }
    }
    /// The generated mesh itself.
    pub fn input() -> Self {
        Producer::new("input", |m| Ok::<_, crate::Error>(m.clone()))
    }
}

/// Whether the DEC solve uses the mesh's weights or sets them to zero (same triangulation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WeightUse {
    /// The mesh's own weights.
    Weighted,
    /// Every weight set to zero.
    Unweighted,
}

/// One level of a refinement study: the mesh's size and the DEC error on it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LevelRow {
    /// The level, from 0 (coarsest).
    pub level: usize,
    /// Vertices asked of the generator.
    pub target_vertices: usize,
    /// Vertices a triangle uses.
    pub vertices: usize,
    /// `sqrt(area / vertices)`.
    pub h: f64,
    /// The error norms (`None` when the level did not solve, or its solve could not be vouched
    /// for).
    pub norms: Option<ErrorNorms>,
    /// Rigorous bounds on the norms ([`crate::dec::certify`]).
    pub bounds: Option<NormBounds>,
    /// The solver that solved it.
    pub solver: Option<SolverMethod>,
    /// The solve's relative residual.
    pub residual: Option<f64>,
    /// Edges with `⋆1 ≤ 0` (or NaN).
    pub nonpositive_star1: usize,
    /// `Σ|⋆0| / area` (1 when every cell is positive).
    pub star0_abs_over_area: f64,
    /// Why this level has no errors (producer or solver failure), if it has none.
    pub error: Option<String>,
    /// The vertex where the solve's certificate failed, when that is why the level has no
    /// errors: a refusal to vouch ([`crate::dec::DecError::Unvouched`]), not a failure.
    pub unvouched_at: Option<usize>,
}

/// One refinement study: every level's row and the fitted orders, for one producer and one weight use.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RefinementReport {
    /// The domain refined.
    pub domain: Domain,
    /// The manufactured problem solved.
    pub problem: Manufactured,
    /// The producer's name.
    pub method: String,
    /// Whether the solves used the mesh's weights.
    pub weights: WeightUse,
    /// The seed of the first level's mesh (level `k` uses `seed + k`).
    pub seed: u64,
    /// The levels, coarse to fine.
    pub rows: Vec<LevelRow>,
    /// Least-squares slopes of `log error` against `log h` over the levels that solved (at
    /// least two), `|⋆0|`-weighted L2 and max.
    pub order_l2: Option<f64>,
    /// The same slope of the max error.
    pub order_max: Option<f64>,
    /// Rigorous bounds on the two orders ([`crate::fit::loglog_slope_bound`]: the norms' bounds
    /// carried through the fit, at the rows' `h` as printed).
    pub order_bounds: Option<[f64; 2]>,
    /// What the theory predicts for the L2 order on quasi-uniform meshes.
    pub expected_l2_order: f64,
}

/// Judges one mesh: stars, solve, error norms, residual.
pub fn judge(mesh: &LabeledMesh, problem: Manufactured, level: usize, target: usize) -> LevelRow {
    let used = mesh.n_vertices() - mesh.topology.unreferenced_vertices().len();
    let mut row = LevelRow {
        level,
        target_vertices: target,
        vertices: used,
        h: f64::NAN,
        norms: None,
        bounds: None,
        solver: None,
        residual: None,
        nonpositive_star1: 0,
        star0_abs_over_area: f64::NAN,
        error: None,
        unvouched_at: None,
    };
    let stars = match hodge_stars::<f64>(mesh) {
        Ok(s) => s,
        Err(e) => {
            row.error = Some(e.to_string());
            return row;
        }
    };
    let summary = StarSummary::new(mesh, &stars);
    row.h = (summary.mesh_area / used.max(1) as f64).sqrt();
    row.star0_abs_over_area = summary.star0_abs_sum / summary.mesh_area;
    row.nonpositive_star1 = summary.nonpositive_star1.len();
    // The norms come with their rigorous bounds, or not at all.
    match solve_vouched(mesh, &problem) {
        Ok(v) => {
            row.norms = Some(v.norms);
            row.bounds = Some(v.bounds);
            row.solver = Some(v.solution.method);
            row.residual = Some(v.solution.residual);
        }
        Err(e) => {
            if let crate::dec::DecError::Unvouched { vertex, .. } = &e {
                row.unvouched_at = Some(*vertex);
            }
            row.error = Some(e.to_string());
        }
    }
    row
}

/// The options of a refinement study.
#[derive(Clone, Debug)]
pub struct RefinementOptions {
    /// The domain refined.
    pub domain: Domain,
    /// The manufactured problem solved.
    pub problem: Manufactured,
    /// Target vertex counts, coarse to fine.
    pub levels: Vec<usize>,
    /// The seed of the first level's mesh (level `k` uses `seed + k`).
    pub seed: u64,
    /// The weight uses to judge each produced mesh with (one report each).
    pub weights: Vec<WeightUse>,
}

/// Generates each level ([`refined_domain`]), runs `producer` on it, judges it with each of
/// `opts.weights`, fits orders: one report per weight use, in that order. The producer runs
/// once per level, whatever the weight uses, because an optimizer's run costs far more than a
/// solve. `progress(level, total)` is called before each level.
pub fn refinement_study(opts: &RefinementOptions, producer: &Producer, progress: &mut dyn FnMut(usize, usize)) -> Vec<RefinementReport> {
    let weights = &opts.weights;
    let mut rows: Vec<Vec<LevelRow>> = vec![Vec::new(); weights.len()];
    for (k, &n) in opts.levels.iter().enumerate() {
        progress(k, opts.levels.len());
        let base = refined_domain(opts.domain, n, opts.seed + k as u64);
        let produced = (producer.run)(&base);
        for (w, out) in weights.iter().zip(rows.iter_mut()) {
            out.push(match &produced {
                Ok(m) => {
                    let mut m = m.clone();
                    if *w == WeightUse::Unweighted {
                        m.labels.weights.iter_mut().for_each(|w| *w = 0.0);
                    }
                    judge(&m, opts.problem, k, n)
                }
                Err(e) => {
                    let mut r = judge(&base, opts.problem, k, n);
                    r.norms = None;
                    r.error = Some(format!("{}: {e}", producer.name));
                    r
                }
            });
        }
    }
    progress(opts.levels.len(), opts.levels.len());
    weights
        .iter()
        .zip(rows)
        .map(|(&w, rows)| {
            let (order_l2, order_max) = fit_orders(&rows);
            let order_bounds = order_bounds(&rows);
            RefinementReport {
                domain: opts.domain,
                problem: opts.problem,
                method: producer.name.clone(),
                weights: w,
                seed: opts.seed,
                rows,
                order_l2,
                order_max,
                order_bounds,
                expected_l2_order: opts.problem.expected_l2_order(),
            }
        })
        .collect()
}

/// Orders from the rows that solved: `(L2 with |⋆0|, max)`.
pub fn fit_orders(rows: &[LevelRow]) -> (Option<f64>, Option<f64>) {
    let ok: Vec<(&LevelRow, &ErrorNorms)> = rows.iter().filter_map(|r| r.norms.as_ref().map(|n| (r, n))).collect();
    if ok.len() < 2 {
        return (None, None);
    }
    let h: Vec<f64> = ok.iter().map(|(r, _)| r.h).collect();
    let l2: Vec<f64> = ok.iter().map(|(_, n)| n.l2_abs).collect();
    let mx: Vec<f64> = ok.iter().map(|(_, n)| n.max).collect();
    (Some(loglog_slope(&h, &l2)), Some(loglog_slope(&h, &mx)))
}

/// Rigorous bounds on [`fit_orders`]'s two orders, from the rows' norm bounds.
pub fn order_bounds(rows: &[LevelRow]) -> Option<[f64; 2]> {
    let ok: Vec<(&LevelRow, &ErrorNorms, &NormBounds)> = rows.iter().filter_map(|r| Some((r, r.norms.as_ref()?, r.bounds.as_ref()?))).collect();
    if ok.len() < 2 {
        return None;
    }
    let h: Vec<f64> = ok.iter().map(|(r, _, _)| r.h).collect();
    let bound = |value: fn(&ErrorNorms) -> f64, bound: fn(&NormBounds) -> f64| {
        let y: Vec<f64> = ok.iter().map(|(_, n, _)| value(n)).collect();
        let b: Vec<f64> = ok.iter().map(|(_, _, b)| bound(b)).collect();
        loglog_slope_bound(&h, &y, &b)
    };
    Some([bound(|n| n.l2_abs, |b| b.l2_abs), bound(|n| n.max, |b| b.max)])
}

impl RefinementReport {
    /// One CSV row per level (header included).
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "domain,problem,method,weights,seed,level,target_vertices,vertices,h,l2,l2_abs,max,nonpositive_star0_interior,nonpositive_star1,star0_abs_over_area,solver,residual,error,l2_abs_bound,max_bound\n",
        );
        for r in &self.rows {
            s += &self.csv_row(r);
        }
        s
    }

    /// Level `r` as one CSV row, in [`RefinementReport::to_csv`]'s columns.
    pub fn csv_row(&self, r: &LevelRow) -> String {
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:e}"));
        format!(
            "{:?},{:?},{},{:?},{},{},{},{},{:e},{},{},{},{},{},{:e},{},{},{},{},{}\n",
            self.domain,
            self.problem,
            self.method,
            self.weights,
            self.seed,
            r.level,
            r.target_vertices,
            r.vertices,
            r.h,
            opt(r.norms.and_then(|n| n.l2)),
            opt(r.norms.map(|n| n.l2_abs)),
            opt(r.norms.map(|n| n.max)),
            r.norms.map_or(String::new(), |n| n.nonpositive_star0_interior.to_string()),
            r.nonpositive_star1,
            r.star0_abs_over_area,
            r.solver.map_or(String::new(), |m| format!("{m:?}")),
            opt(r.residual),
            r.error.as_deref().unwrap_or("").replace([',', '\n'], ";"),
            opt(r.bounds.map(|b| b.l2_abs)),
            opt(r.bounds.map(|b| b.max)),
        )
    }
}

/// report.md of a list of refinement reports (one table, one line of orders per report).
pub fn reports_markdown(title: &str, reports: &[RefinementReport], command: &str) -> String {
    let mut s = format!("# {title}\n\nMade by `{command}` (hotmesh {}).\n\n", env!("CARGO_PKG_VERSION"));
    s += "`h = sqrt(area / V)`. `l2` is `sqrt(Σ|⋆0| e²)` at the vertices, `max` the max error at vertices; \
          orders are least-squares slopes of `log error` against `log h`.\n\n";
    s += "| domain | problem | method | weights | V | h | l2 | max | ⋆1≤0 | Σ\\|⋆0\\|/area | solver | note |\n|---|---|---|---|---:|---:|---:|---:|---:|---:|---|---|\n";
    for r in reports {
        for row in &r.rows {
            let (l2, mx) = match (row.norms, row.bounds) {
                (Some(n), Some(b)) => (with_bound(n.l2_abs, b.l2_abs), with_bound(n.max, b.max)),
                _ => ("—".into(), "—".into()),
            };
            let _ = writeln!(
                s,
                "| {:?} | {:?} | {} | {:?} | {} | {:.4} | {} | {} | {} | {:.4} | {} | {} |",
                r.domain,
                r.problem,
                r.method,
                r.weights,
                row.vertices,
                row.h,
                l2,
                mx,
                row.nonpositive_star1,
                row.star0_abs_over_area,
                row.solver.map_or("—".into(), |m| format!("{m:?} ({:.0e})", row.residual.unwrap_or(f64::NAN))),
                row.error.as_deref().unwrap_or("")
            );
        }
    }
    s += "\n| domain | problem | method | weights | order l2 | order max | theory l2 |\n|---|---|---|---|---:|---:|---:|\n";
    for r in reports {
        let [l2, mx] = r.order_strings();
        let _ = writeln!(s, "| {:?} | {:?} | {} | {:?} | {l2} | {mx} | {:.3} |", r.domain, r.problem, r.method, r.weights, r.expected_l2_order);
    }
    s
}

/// A norm with its bound, `3.993e-4 ±2e-13`.
fn with_bound(value: f64, bound: f64) -> String {
    format!("{value:.3e} ±{}", crate::energy::rounded_up(bound, 0))
}

impl RefinementReport {
    /// The two orders as printed, each with its rigorous bound (`1.983 ±3e-12`); "—" where no
    /// order was fitted, "not vouched" where it has no finite bound.
    pub fn order_strings(&self) -> [String; 2] {
        let bounds = self.order_bounds.unwrap_or([f64::INFINITY; 2]);
        [(self.order_l2, bounds[0]), (self.order_max, bounds[1])].map(|(order, bound)| match order {
            None => "—".to_string(),
            Some(v) if bound.is_finite() => format!("{v:.3} ±{}", crate::energy::rounded_up(bound, 0)),
            Some(v) => format!("{v:.3} (not vouched)"),
        })
    }
}

