//! Known solutions, error norms and convergence orders (SPEC §7, "judging a mesh").

use super::poisson::solve_manufactured;
use super::stars::{hodge_stars, HodgeStars};
use super::DecError;
use crate::mesh::LabeledMesh;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::f64::consts::PI;

/// Known solutions of `-Δu = f`; the Dirichlet data is `u` itself, so any domain works, and
/// each names the domain it is meant for ([`super::meshes::Domain`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Manufactured {
    /// `u = x² + y²`, `f = -4`. Reproduced exactly by the unweighted DEC Laplacian on any
    /// mesh (the flux of `∇u` through a circumcentric dual edge is exact, since the dual edge
    /// crosses the primal edge at its midpoint); with weights it is not.
    Quadratic,
    /// `u = sin(πx) sin(πy)`, `f = 2π² u`.
    SinSin,
    /// `u = sin(πx) sinh(πy) / sinh(π)`, harmonic (`f = 0`).
    Harmonic,
    /// `u = r^{2/3} sin(2θ/3)`, `θ ∈ [0, 2π)`, harmonic: the corner singularity of the
    /// L-shape (re-entrant corner at the origin, the cut-out quadrant `θ ∈ (3π/2, 2π)`).
    /// `∇u ~ r^{-1/3}` is not square-integrable to second order, and on quasi-uniform meshes
    /// the L2 error converges at order `2·(2/3) = 4/3` in `h`, not 2.
    LshapeCorner,
    /// `u = ln r`, harmonic away from the origin: for the square with a hole around it.
    LogRadius,
}

impl Manufactured {
    pub fn u(self, p: [f64; 2]) -> f64 {
        let [x, y] = p;
        match self {
            Manufactured::Quadratic => x * x + y * y,
            Manufactured::SinSin => (PI * x).sin() * (PI * y).sin(),
            Manufactured::Harmonic => (PI * x).sin() * (PI * y).sinh() / PI.sinh(),
            Manufactured::LshapeCorner => {
                let t = y.atan2(x);
                let t = if t < 0.0 { t + 2.0 * PI } else { t };
                (x * x + y * y).powf(1.0 / 3.0) * (2.0 * t / 3.0).sin()
            }
            Manufactured::LogRadius => 0.5 * (x * x + y * y).ln(),
        }
    }
    /// The L2 order the theory predicts on quasi-uniform meshes of the intended domain.
    pub fn expected_l2_order(self) -> f64 {
        match self {
            Manufactured::LshapeCorner => 4.0 / 3.0,
            _ => 2.0,
        }
    }
    /// `-Δu`.
    pub fn f(self, p: [f64; 2]) -> f64 {
        match self {
            Manufactured::Quadratic => -4.0,
            Manufactured::SinSin => 2.0 * PI * PI * self.u(p),
            Manufactured::Harmonic | Manufactured::LshapeCorner | Manufactured::LogRadius => 0.0,
        }
    }
}

/// The error `u_h − u` at the vertices of the mesh (vertices no triangle uses, e.g. hidden
/// points of a regular triangulation, are skipped).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ErrorNorms {
    /// `sqrt(Σ_v ⋆0(v) e_v²)`; `None` when some interior vertex has `⋆0 ≤ 0` (the weighted sum
    /// is then not a norm).
    pub l2: Option<f64>,
    /// `sqrt(Σ_v |⋆0(v)| e_v²)`, always defined.
    pub l2_abs: f64,
    /// `max_v |e_v|`.
    pub max: f64,
    /// Interior vertices with `⋆0 ≤ 0`.
    pub nonpositive_star0_interior: usize,
}

pub fn error_norms(mesh: &LabeledMesh, stars: &HodgeStars<f64>, u_h: &[f64], problem: Manufactured) -> ErrorNorms {
    let boundary = mesh.topology.boundary_vertex_mask();
    let mut referenced = vec![false; mesh.n_vertices()];
    for tri in mesh.topology.triangles() {
        for v in tri {
            referenced[v.index()] = true;
        }
    }
    let (mut s, mut s_abs, mut max, mut bad) = (0.0, 0.0, 0.0f64, 0usize);
    for (v, p) in mesh.labels.points.iter().enumerate() {
        if !referenced[v] {
            continue; // a hidden vertex carries no value
        }
        let e = u_h[v] - problem.u(*p);
        let a = stars.star0[v];
        if !boundary[v] && !(a > 0.0) {
            bad += 1;
        }
        s += a * e * e;
        s_abs += a.abs() * e * e;
        max = max.max(e.abs());
    }
    ErrorNorms {
        l2: (bad == 0 && s >= 0.0).then(|| s.sqrt()),
        l2_abs: s_abs.sqrt(),
        max,
        nonpositive_star0_interior: bad,
    }
}

/// The Delaunay mesh of the `(n+1)²` grid points of the unit square, interior points moved by
/// up to `jitter` spacings (uniform, ChaCha8 seeded); boundary points stay on the boundary.
pub fn unit_square_mesh(n: usize, jitter: f64, seed: u64) -> LabeledMesh {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let h = 1.0 / n as f64;
    let mut pts = Vec::with_capacity((n + 1) * (n + 1));
    for j in 0..=n {
        for i in 0..=n {
            let mut p = [i as f64 * h, j as f64 * h];
            if i > 0 && i < n && j > 0 && j < n && jitter > 0.0 {
                p[0] += rng.random_range(-jitter..jitter) * h;
                p[1] += rng.random_range(-jitter..jitter) * h;
            }
            pts.push(p);
        }
    }
    crate::testmeshes::delaunay(&pts, None).expect("grid points triangulate")
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ConvergenceRow {
    pub n: usize,
    /// `1/n`.
    pub h: f64,
    pub n_vertices: usize,
    pub norms: ErrorNorms,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConvergenceReport {
    pub problem: Manufactured,
    pub jitter: f64,
    pub seed: u64,
    pub rows: Vec<ConvergenceRow>,
    /// Least-squares slope of `log(error)` against `log(h)`.
    pub order_l2: f64,
    pub order_max: f64,
}

pub use crate::fit::loglog_slope;

/// Solves `problem` on [`unit_square_mesh`]`(n, jitter, seed)` for each `n` and fits orders.
pub fn convergence(ns: &[usize], jitter: f64, seed: u64, problem: Manufactured) -> Result<ConvergenceReport, DecError> {
    let mut rows = Vec::new();
    for &n in ns {
        let mesh = unit_square_mesh(n, jitter, seed);
        let stars = hodge_stars::<f64>(&mesh)?;
        let sol = solve_manufactured(&mesh, &stars, problem)?;
        rows.push(ConvergenceRow {
            n,
            h: 1.0 / n as f64,
            n_vertices: mesh.n_vertices(),
            norms: error_norms(&mesh, &stars, &sol.u, problem),
        });
    }
    let h: Vec<f64> = rows.iter().map(|r| r.h).collect();
    let l2: Vec<f64> = rows.iter().map(|r| r.norms.l2_abs).collect();
    let mx: Vec<f64> = rows.iter().map(|r| r.norms.max).collect();
    Ok(ConvergenceReport {
        problem,
        jitter,
        seed,
        order_l2: loglog_slope(&h, &l2),
        order_max: loglog_slope(&h, &mx),
        rows,
    })
}
