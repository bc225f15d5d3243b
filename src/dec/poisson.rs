//! The Dirichlet Poisson problem `-Δu = f`, `u = g` on the boundary vertices:
//! `(d0ᵀ ⋆1 d0)_{II} u_I = ⋆0_I f_I − (d0ᵀ ⋆1 d0)_{IB} g_B`.
//!
//! Solver: `nalgebra-sparse`'s CSC Cholesky (no fill-reducing ordering; fine up to ~10⁴
//! unknowns on grid-like meshes). The system is SPD when every `⋆1 > 0` (and the interior
//! connects to the boundary); with negative `⋆1` it may still be, and Cholesky decides. When
//! Cholesky finds a non-positive pivot, a Jacobi-preconditioned conjugate gradient runs instead;
//! its answer is returned only if the relative residual `‖A u − b‖ / ‖b‖` is below
//! [`RESIDUAL_TOL`], else [`DecError::NotPositiveDefinite`]. Every answer carries its residual.

use super::norms::Manufactured;
use super::operators::boundary_vertices;
use super::stars::HodgeStars;
use super::DecError;
use crate::mesh::LabeledMesh;
use nalgebra::DVector;
use nalgebra_sparse::factorization::CscCholesky;
use nalgebra_sparse::{CooMatrix, CscMatrix};
use serde::Serialize;

/// The largest relative residual a returned solution may have.
pub const RESIDUAL_TOL: f64 = 1e-10;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolverMethod {
    Cholesky,
    /// Jacobi-preconditioned CG, after Cholesky found the system not positive definite.
    ConjugateGradient,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PoissonSolution {
    /// One value per vertex: `g` on the boundary, the solve inside.
    pub u: Vec<f64>,
    pub method: SolverMethod,
    /// `‖A u_I − b‖₂ / ‖b‖₂` (absolute when `b = 0`).
    pub residual: f64,
    pub cg_iterations: Option<usize>,
    /// Edges with `⋆1 ≤ 0`.
    pub nonpositive_star1: usize,
    pub n_interior: usize,
}

/// Solves the Dirichlet problem with per-vertex `f` and `g` (only `g` on boundary vertices
/// is read).
pub fn solve_dirichlet(
    mesh: &LabeledMesh,
    stars: &HodgeStars<f64>,
    f: &[f64],
    g: &[f64],
) -> Result<PoissonSolution, DecError> {
    let n = mesh.n_vertices();
    for len in [f.len(), g.len()] {
        if len != n {
            return Err(DecError::Length {
                got: len,
                expected: n,
            });
        }
    }
    let topo = &mesh.topology;
    let boundary = boundary_vertices(topo);
    let mut referenced = vec![false; n];
    for tri in topo.triangles() {
        for v in tri {
            referenced[v.index()] = true;
        }
    }
    let mut index = vec![usize::MAX; n];
    let mut interior = Vec::new();
    for v in 0..n {
        // Unreferenced vertices are neither boundary nor unknowns.
        if !boundary[v] && referenced[v] {
            index[v] = interior.len();
            interior.push(v);
        }
    }
    let m = interior.len();
    if m == 0 {
        return Err(DecError::NoInterior);
    }
    let mut coo = CooMatrix::new(m, m);
    let mut b: Vec<f64> = interior.iter().map(|&v| stars.star0[v] * f[v]).collect();
    for (e, [i, j]) in topo.edges().iter().enumerate() {
        let (i, j, s) = (i.index(), j.index(), stars.star1[e]);
        match (index[i], index[j]) {
            (usize::MAX, usize::MAX) => {}
            (a, usize::MAX) => {
                coo.push(a, a, s);
                b[a] += s * g[j];
            }
            (usize::MAX, c) => {
                coo.push(c, c, s);
                b[c] += s * g[i];
            }
            (a, c) => {
                coo.push(a, a, s);
                coo.push(c, c, s);
                coo.push(a, c, -s);
                coo.push(c, a, -s);
            }
        }
    }
    let a = CscMatrix::from(&coo);
    let nonpositive_star1 = stars.star1.iter().filter(|s| !(**s > 0.0)).count();
    let (ui, method, cg_iterations) = match CscCholesky::factor(&a) {
        Ok(chol) => {
            let x = chol.solve(&DVector::from_column_slice(&b));
            (x.column(0).iter().copied().collect::<Vec<_>>(), SolverMethod::Cholesky, None)
        }
        Err(_) => {
            let (x, it) = pcg(&a, &b, 20 * m + 100);
            (x, SolverMethod::ConjugateGradient, Some(it))
        }
    };
    let residual = relative_residual(&a, &ui, &b);
    if !(residual <= RESIDUAL_TOL) {
        return Err(match method {
            SolverMethod::ConjugateGradient => DecError::NotPositiveDefinite {
                nonpositive_star1,
                residual,
            },
            SolverMethod::Cholesky => DecError::Residual {
                residual,
                tol: RESIDUAL_TOL,
            },
        });
    }
    let mut u: Vec<f64> = (0..n).map(|v| if boundary[v] { g[v] } else { 0.0 }).collect();
    for (k, &v) in interior.iter().enumerate() {
        u[v] = ui[k];
    }
    Ok(PoissonSolution {
        u,
        method,
        residual,
        cg_iterations,
        nonpositive_star1,
        n_interior: m,
    })
}

/// Solves `-Δu = f` with `u` = the manufactured solution on the boundary.
pub fn solve_manufactured(
    mesh: &LabeledMesh,
    stars: &HodgeStars<f64>,
    problem: Manufactured,
) -> Result<PoissonSolution, DecError> {
    let f: Vec<f64> = mesh.labels.points.iter().map(|p| problem.f(*p)).collect();
    let g: Vec<f64> = mesh.labels.points.iter().map(|p| problem.u(*p)).collect();
    solve_dirichlet(mesh, stars, &f, &g)
}

fn matvec(a: &CscMatrix<f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    for (col, lane) in a.col_iter().enumerate() {
        for (&row, &v) in lane.row_indices().iter().zip(lane.values()) {
            y[row] += v * x[col];
        }
    }
    y
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn relative_residual(a: &CscMatrix<f64>, x: &[f64], b: &[f64]) -> f64 {
    let ax = matvec(a, x);
    let r: f64 = ax.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum::<f64>().sqrt();
    let nb = dot(b, b).sqrt();
    if nb > 0.0 {
        r / nb
    } else {
        r
    }
}

/// Jacobi-preconditioned CG from zero. Stops at relative residual `RESIDUAL_TOL / 10`, after
/// `max_iter` iterations, or at a breakdown (`pᵀAp ≤ 0`: the system is indefinite).
fn pcg(a: &CscMatrix<f64>, b: &[f64], max_iter: usize) -> (Vec<f64>, usize) {
    let n = b.len();
    let mut diag = vec![1.0; n];
    for (col, lane) in a.col_iter().enumerate() {
        for (&row, &v) in lane.row_indices().iter().zip(lane.values()) {
            if row == col && v.abs() > 0.0 {
                diag[col] = v.abs();
            }
        }
    }
    let nb = dot(b, b).sqrt().max(f64::MIN_POSITIVE);
    let mut x = vec![0.0; n];
    let mut r = b.to_vec();
    let mut z: Vec<f64> = r.iter().zip(&diag).map(|(r, d)| r / d).collect();
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    for it in 0..max_iter {
        if dot(&r, &r).sqrt() / nb < RESIDUAL_TOL * 0.1 {
            return (x, it);
        }
        let ap = matvec(a, &p);
        let pap = dot(&p, &ap);
        if !(pap > 0.0) {
            return (x, it);
        }
        let alpha = rz / pap;
        for k in 0..n {
            x[k] += alpha * p[k];
            r[k] -= alpha * ap[k];
        }
        for k in 0..n {
            z[k] = r[k] / diag[k];
        }
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for k in 0..n {
            p[k] = z[k] + beta * p[k];
        }
    }
    (x, max_iter)
}
