//! \[M\] §8 Q4: do HOT-bar-optimized meshes give better DEC solutions?
//!
//! For each seeded mesh of the unit square (jittered grids and random Delaunay meshes, boundary
//! vertices on the boundary and fixed by the optimizer), the Poisson problem is solved on
//!
//! - (a) the initial mesh (Delaunay, weights 0);
//! - (b) the ★1-HOT-optimized mesh (formula `f_{1,2}`, positions and weights, re-triangulated);
//! - (c) the HOT-bar ★1-optimized mesh (the same with `Normalization::Area2`),
//!
//! and the report gives both error norms next to both energies of each mesh. Nothing here
//! decides which mesh wins: the table is the answer.
//!
//! ```no_run
//! use hotmesh::study::{run_q4_study, Q4Mesh, Q4Options};
//! let o = Q4Options { meshes: vec![Q4Mesh::JitteredGrid { n: 8, jitter: 0.25, seed: 1 }], max_iters: 10, ..Q4Options::default() };
//! println!("{}", run_q4_study(&o).to_markdown());
//! ```

use crate::dec::certify::{solve_vouched, NormBounds};
use crate::dec::norms::{unit_square_mesh, ErrorNorms, Manufactured};
use crate::dec::poisson::SolverMethod;
use crate::energy::{energy, EnergySpec, Normalization, Star};
use crate::mesh::LabeledMesh;
use crate::optimize::{hot_loop, HotLoopOptions};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::fmt::Write;

/// The initial meshes of the study.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Q4Mesh {
    /// [`unit_square_mesh`]`(n, jitter, seed)`.
    JitteredGrid {
        /// Grid cells per side.
        n: usize,
        /// How far interior points move, in grid spacings.
        jitter: f64,
        /// The seed of the jitter.
        seed: u64,
    },
    /// Delaunay of the corners, `side` evenly spaced points inside each side, and `interior`
    /// uniform points (ChaCha8, `seed`).
    RandomDelaunay {
        /// Uniform interior points.
        interior: usize,
        /// Evenly spaced points inside each side.
        side: usize,
        /// The seed of the interior points.
        seed: u64,
    },
}

impl Q4Mesh {
    /// The mesh, built (the same mesh for the same variant: every input is seeded).
    pub fn build(self) -> LabeledMesh {
        match self {
            Q4Mesh::JitteredGrid { n, jitter, seed } => unit_square_mesh(n, jitter, seed),
            Q4Mesh::RandomDelaunay {
                interior,
                side,
                seed,
            } => {
                let mut pts = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
                for k in 1..=side {
                    let t = k as f64 / (side + 1) as f64;
                    pts.extend([[t, 0.0], [1.0, t], [1.0 - t, 1.0], [0.0, 1.0 - t]]);
                }
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                // Keep interior points a little away from the boundary (no slivers on it).
                let margin = 0.3 / (side + 1) as f64;
                for _ in 0..interior {
                    pts.push([
                        rng.random_range(margin..1.0 - margin),
                        rng.random_range(margin..1.0 - margin),
                    ]);
                }
                crate::testmeshes::delaunay(&pts, None).expect("points triangulate")
            }
        }
    }
    fn label(self) -> String {
        match self {
            Q4Mesh::JitteredGrid { n, jitter, seed } => format!("grid n={n} jitter={jitter} seed={seed}"),
            Q4Mesh::RandomDelaunay { interior, side, seed } => {
                format!("random {interior}+4·{side} seed={seed}")
            }
        }
    }
}

/// What [`run_q4_study`] runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Q4Options {
    /// The initial meshes, one case each.
    pub meshes: Vec<Q4Mesh>,
    /// The manufactured Poisson problem solved on every mesh.
    pub problem: Manufactured,
    /// Optimizer iterations (each: a positions step and a weights step).
    pub max_iters: usize,
}

impl Default for Q4Options {
    /// Two jittered 16×16 grids and two random Delaunay meshes (200 interior points), seeds
    /// 1–4, `sin πx sin πy`, 100 iterations.
    fn default() -> Self {
        Q4Options {
            meshes: vec![
                Q4Mesh::JitteredGrid { n: 16, jitter: 0.25, seed: 1 },
                Q4Mesh::JitteredGrid { n: 16, jitter: 0.25, seed: 2 },
                Q4Mesh::RandomDelaunay { interior: 200, side: 12, seed: 3 },
                Q4Mesh::RandomDelaunay { interior: 200, side: 12, seed: 4 },
            ],
            problem: Manufactured::SinSin,
            max_iters: 100,
        }
    }
}

/// Which mesh of a case a row describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Q4Variant {
    /// The initial mesh, unoptimized.
    Initial,
    /// Optimized for `f_{1,2}` (★1-HOT).
    Hot1,
    /// Optimized for `f_{1,2}/a²` (HOT-bar ★1).
    HotBar1,
}

/// One mesh of one case: its energies and the DEC error on it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Q4Row {
    /// The case's initial mesh.
    pub mesh: Q4Mesh,
    /// Which of the case's meshes this is.
    pub variant: Q4Variant,
    /// Vertices.
    pub n_vertices: usize,
    /// Triangles.
    pub n_triangles: usize,
    /// Vertices the regular triangulation hides.
    pub hidden: usize,
    /// ★1-HOT (`f_{1,2}`) of this mesh.
    pub hot1: f64,
    /// HOT-bar ★1 (`f_{1,2}/a²`) of this mesh.
    pub hotbar1: f64,
    /// Rigorous bounds on `hot1` and `hotbar1` (the f64 bounded evaluation's).
    pub hot_bounds: [f64; 2],
    /// The DEC solution's error norms against the known solution.
    pub norms: ErrorNorms,
    /// Their rigorous bounds ([`crate::dec::certify`]).
    pub bounds: Option<NormBounds>,
    /// The solver that solved it.
    pub solver: SolverMethod,
    /// The solve's relative residual.
    pub residual: f64,
    /// Edges with `⋆1 ≤ 0` (or NaN).
    pub nonpositive_star1: usize,
    /// The smallest weight.
    pub min_weight: f64,
    /// The largest weight.
    pub max_weight: f64,
    /// Optimizer iterations run and whether it converged (`None` for the initial mesh).
    pub iterations: Option<usize>,
    /// Whether the optimizer converged (`None` for the initial mesh).
    pub converged: Option<bool>,
    /// Why the row has no solution (a typed solver or energy error), if it has none.
    pub error: Option<String>,
}

/// What [`run_q4_study`] found: three rows per case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Q4Report {
    /// The options it ran with.
    pub options: Q4Options,
    /// The ★1-HOT spec, as printed.
    pub hot1_spec: String,
    /// The HOT-bar ★1 spec, as printed.
    pub hotbar1_spec: String,
    /// Every row, case by case.
    pub rows: Vec<Q4Row>,
}

fn row(mesh_id: Q4Mesh, variant: Q4Variant, mesh: &LabeledMesh, problem: Manufactured, it: Option<(usize, bool)>) -> Q4Row {
    let hot = EnergySpec::formula(Star::Star1);
    let bar = hot.normalized(Normalization::Area2);
    let e = |s: &EnergySpec| energy::<f64>(mesh, s).unwrap_or(f64::NAN);
    // |printed − exact| ≤ the bounded evaluation's bound plus the gap between the two f64 values.
    let bound = |s: &EnergySpec, printed: f64| {
        crate::energy::evaluate(mesh, s, crate::energy::Precision::F64).map_or(f64::INFINITY, |v| (v.error_bound + (printed - v.value).abs()).next_up())
    };
    let w = &mesh.labels.weights;
    let mut r = Q4Row {
        mesh: mesh_id,
        variant,
        n_vertices: mesh.n_vertices(),
        n_triangles: mesh.n_triangles(),
        hidden: mesh.topology.unreferenced_vertices().len(),
        hot1: e(&hot),
        hotbar1: e(&bar),
        hot_bounds: [f64::INFINITY; 2],
        norms: ErrorNorms { l2: None, l2_abs: f64::NAN, max: f64::NAN, l2_field: f64::NAN, nonpositive_star0_interior: 0 },
        bounds: None,
        solver: SolverMethod::Cholesky,
        residual: f64::NAN,
        nonpositive_star1: 0,
        min_weight: w.iter().copied().fold(f64::INFINITY, f64::min),
        max_weight: w.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        iterations: it.map(|x| x.0),
        converged: it.map(|x| x.1),
        error: None,
    };
    r.hot_bounds = [bound(&hot, r.hot1), bound(&bar, r.hotbar1)];
    match solve_vouched(mesh, &problem) {
        Ok(v) => {
            r.norms = v.norms;
            r.bounds = Some(v.bounds);
            r.solver = v.solution.method;
            r.residual = v.solution.residual;
            r.nonpositive_star1 = v.solution.nonpositive_star1;
        }
        Err(err) => r.error = Some(err.to_string()),
    }
    r
}

/// Runs the study. Deterministic: the meshes are seeded and the optimizer is deterministic.
pub fn run_q4_study(opts: &Q4Options) -> Q4Report {
    let hot = EnergySpec::formula(Star::Star1);
    let bar = hot.normalized(Normalization::Area2);
    let mut rows = Vec::new();
    for &m in &opts.meshes {
        let mesh = m.build();
        rows.push(row(m, Q4Variant::Initial, &mesh, opts.problem, None));
        for (variant, spec) in [(Q4Variant::Hot1, hot), (Q4Variant::HotBar1, bar)] {
            let mut o = HotLoopOptions::new(spec);
            o.max_iters = opts.max_iters;
            match hot_loop(&mesh, &o) {
                Ok(res) => rows.push(row(
                    m,
                    variant,
                    &res.mesh,
                    opts.problem,
                    Some((res.history.len(), res.converged)),
                )),
                Err(err) => {
                    let mut r = row(m, variant, &mesh, opts.problem, None);
                    r.error = Some(format!("optimizer: {err}"));
                    rows.push(r);
                }
            }
        }
    }
    Q4Report {
        options: opts.clone(),
        hot1_spec: hot.to_string(),
        hotbar1_spec: bar.to_string(),
        rows,
    }
}

impl Q4Report {
    /// The report as Markdown: one table of every row.
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "## [M] §8 Q4: DEC Poisson error on initial vs optimized meshes\n\n\
             Problem: {:?}, Dirichlet on the unit square; optimizer: positions + weights, \
             boundary positions fixed, re-triangulated, {} iterations at most. \
             ★1-HOT = `{}`, HOT-bar ★1 = `{}`. `l2` is the ⋆0-weighted L2 error \
             (`—` when an interior ⋆0 ≤ 0; `l2|⋆0|` uses |⋆0|), `max` the max error at vertices.\n",
            self.options.problem, self.options.max_iters, self.hot1_spec, self.hotbar1_spec
        );
        let _ = writeln!(s, "| mesh | variant | V | T | hidden | ★1-HOT | HOT-bar ★1 | l2 | l2\\|⋆0\\| | max | ⋆1≤0 | ⋆0≤0 | w range | iters | solver |");
        let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---|");
        for r in &self.rows {
            let l2 = r.norms.l2.map_or("—".to_string(), |v| format!("{v:.3e}"));
            let solver = match (&r.error, r.solver) {
                (Some(e), _) => format!("error: {e}"),
                (None, m) => format!("{m:?} ({:.0e})", r.residual),
            };
            let _ = writeln!(
                s,
                "| {} | {:?} | {} | {} | {} | {:.4e} | {:.4e} | {} | {:.3e} | {:.3e} | {} | {} | [{:.2e}, {:.2e}] | {} | {} |",
                r.mesh.label(),
                r.variant,
                r.n_vertices,
                r.n_triangles,
                r.hidden,
                r.hot1,
                r.hotbar1,
                l2,
                r.norms.l2_abs,
                r.norms.max,
                r.nonpositive_star1,
                r.norms.nonpositive_star0_interior,
                r.min_weight,
                r.max_weight,
                r.iterations.map_or("—".into(), |i| format!("{i}{}", if r.converged == Some(true) { "" } else { "*" })),
                solver
            );
        }
        let _ = writeln!(s, "\n`*`: stopped at the iteration limit or without sufficient decrease (not converged).");
        s
    }
}
