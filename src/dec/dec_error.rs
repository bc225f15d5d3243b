//! The DEC error itself as a function of the mesh, and its gradient by the adjoint method: the
//! objective of `optimize --method dec-error`, which measures how good a mesh with a given
//! vertex count can be for one problem with a known solution (the DEC-optimal limit every
//! proxy — HOT, Lloyd, ODT — is measured against).
//!
//! For the Dirichlet problem of [`super::poisson`] on interior vertices `I`,
//! `R_i(u, θ) = Σ_{e=(i,j)} ⋆1_e (u_i − u_j) − ⋆0_i f(x_i) = 0` (with `u_j = u(x_j)` on the
//! boundary), the error functional is
//!
//! `J(θ) = Σ_{v ∈ I} ⋆0_v φ(e_v)`, `e_v = u_h(v) − u(x_v)`, `φ(e) = e²` (the square of the
//! ⋆0-weighted L2 norm) or `|e|^p` (a smooth surrogate of the max norm for large `p`), or
//! `J = ∫_Ω (Π u_h − u)²` ([`ErrorNorm::Field`], the reference's default: the nodal norms can be
//! fitted nearly to zero, see there),
//!
//! and `θ` are the positions and weights. With `A = L_II` (symmetric) and the adjoint `λ` solving
//! `A λ = ∂J/∂u_I = ⋆0 φ'(e)` by the same Cholesky factor,
//!
//! `dJ/dθ = ∂J/∂θ − λᵀ ∂R/∂θ`
//!
//! which is, per triangle, the derivative of one scalar built from the triangle's star kernel
//! ([`super::stars::triangle_stars`]) with fixed coefficients,
//!
//! `Q_Δ = Σ_k ⋆1_{Δ,k} · (−(u_i − u_j)(λ_i − λ_j)) + Σ_v ⋆0_{Δ,v} · (φ(e_v) + λ_v f(x_v))`,
//!
//! differentiated in forward dual numbers over its nine inputs (the same generic code as the
//! f64 stars), plus the pointwise terms of the problem's data: `−⋆0_v φ'(e_v) ∇u(x_v) +
//! λ_v ⋆0_v ∇f(x_v)` at an interior vertex and `Σ_{e=(i,v)} ⋆1_e λ_i ∇u(x_v)` at a boundary
//! vertex (its Dirichlet value moves with it). `∇u` and `∇f` come from the problem's one
//! generic definition ([`Solution::u_at`]) in dual numbers.
//!
//! Per-triangle derivatives are computed in parallel and summed into the vertices in triangle
//! order: the same bits on any thread count.
//!
//! ```
//! use hotmesh::dec::{dec_error, dec_error_gradient, DecErrorGoal, ErrorNorm, Manufactured, Problem};
//! let mesh = hotmesh::dec::unit_square_mesh(8, 0.2, 1);
//! let goal = DecErrorGoal { problem: Problem::Builtin(Manufactured::SinSin), norm: ErrorNorm::L2 };
//! let j = dec_error(&mesh, &goal)?;
//! let g = dec_error_gradient(&mesh, &goal, Some(&mesh.topology.boundary_vertex_mask()))?;
//! assert_eq!(g.value, j); // the same J, with its adjoint gradient
//! # Ok::<(), hotmesh::dec::DecError>(())
//! ```

use super::norms::{field_derivatives, field_l2_squared, Problem, Solution};
use super::poisson::{dirichlet_system, RESIDUAL_TOL};
use super::solver::BackendError;
use super::stars::{finite_hodge_stars, triangle_stars};
use super::DecError;
use crate::mesh::LabeledMesh;
use crate::scalar::Fwd;
use rayon::prelude::*;
use serde::Serialize;

/// How the error at the vertices is summed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorNorm {
    /// `J = Σ ⋆0 e²`, the square of the ⋆0-weighted L2 norm.
    L2,
    /// `J = Σ ⋆0 |e|^p` (`p ≥ 2`): `J^{1/p}` tends to the max norm as `p` grows.
    Power(u32),
    /// `J = ∫_Ω (Π u_h − u)²`, `Π u_h` the piecewise-linear interpolant of the nodal values,
    /// by a degree-5 rule in each triangle ([`super::norms::field_l2_squared`]). Unlike the nodal
    /// norms it includes the interpolation error of `u`, which no placement of `N` vertices
    /// removes: the nodal error alone has `N` values against `2N` coordinates and can be driven
    /// to (nearly) zero, which makes the nodal "limit" a fit, not a mesh quality.
    Field,
}

impl ErrorNorm {
    /// `φ(e)` and `φ'(e)` of the nodal norms (zero for [`ErrorNorm::Field`], whose error is
    /// not a sum over the vertices).
    fn phi(self, e: f64) -> (f64, f64) {
        match self {
            ErrorNorm::Field => (0.0, 0.0),
            ErrorNorm::L2 => (e * e, 2.0 * e),
            ErrorNorm::Power(p) => {
                let a = e.abs().powi(p as i32 - 1);
                (a * e.abs(), p as f64 * a * e.signum())
            }
        }
    }
    /// The norm from `J`: `J^{1/2}` or `J^{1/p}`.
    pub fn norm_of(self, j: f64) -> f64 {
        match self {
            ErrorNorm::L2 | ErrorNorm::Field => j.sqrt(),
            ErrorNorm::Power(p) => j.powf(1.0 / p as f64),
        }
    }
    /// The name in reports and `--goal`.
    pub fn name(self) -> String {
        match self {
            ErrorNorm::L2 => "l2".into(),
            ErrorNorm::Field => "l2-field".into(),
            ErrorNorm::Power(p) => format!("p{p}"),
        }
    }
}

impl std::str::FromStr for ErrorNorm {
    type Err = crate::Failure;
    fn from_str(s: &str) -> Result<Self, crate::Failure> {
        match s {
            "l2" => Ok(ErrorNorm::L2),
            "l2-field" => Ok(ErrorNorm::Field),
            _ => match s.strip_prefix('p').and_then(|p| p.parse::<u32>().ok()) {
                Some(p) if (2..=64).contains(&p) => Ok(ErrorNorm::Power(p)),
                _ => Err(crate::Failure(format!("unknown error norm {s:?}: expected l2, l2-field or pN with 2 ≤ N ≤ 64 (e.g. p16)"))),
            },
        }
    }
}

/// The DEC error of one problem in one norm: what `dec-error` minimizes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DecErrorGoal {
    /// The problem with a known solution: a built-in one or the user's expression for `u`
    /// (`optimize --method dec-error --exact EXPR`).
    pub problem: Problem,
    /// The norm of its error.
    pub norm: ErrorNorm,
}

/// `J` and its gradient.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DecErrorGradient {
    /// `J` (see [`ErrorNorm`]).
    pub value: f64,
    /// `∂J/∂x_v` (zero at the vertices the caller fixed, and at hidden vertices).
    pub grad_x: Vec<[f64; 2]>,
    /// `∂J/∂w_v`.
    pub grad_w: Vec<f64>,
    /// The relative residuals of the primal and the adjoint solve.
    pub residuals: [f64; 2],
}

/// The primal solve and what the value and the gradient share.
struct Solved {
    /// `u_h` at every vertex (the Dirichlet data on the boundary).
    u_full: Vec<f64>,
    /// `e_v` at the unknowns, in the system's order.
    errors: Vec<f64>,
    value: f64,
    residual: f64,
}

fn solved(
    mesh: &LabeledMesh,
    goal: &DecErrorGoal,
) -> Result<(Solved, super::DirichletSystem, super::stars::HodgeStars<f64>, super::solver::Factor), DecError> {
    goal.problem.check_fits(mesh)?;
    let stars = finite_hodge_stars(mesh)?;
    let p = &mesh.labels.points;
    let f: Vec<f64> = p.iter().map(|&q| goal.problem.f(q)).collect();
    let g: Vec<f64> = p.iter().map(|&q| goal.problem.u(q)).collect();
    let sys = dirichlet_system(mesh, &stars, &f, &g)?;
    let factor = sys.matrix.factor().map_err(|e| match e {
        BackendError::NotPositiveDefinite => {
            DecError::NotPositiveDefinite { nonpositive_star1: sys.nonpositive_star1, residual: f64::NAN }
        }
        BackendError::Other(msg) => DecError::Solver(msg),
    })?;
    let x = factor.solve(&sys.rhs).map_err(|e| DecError::Solver(e.to_string()))?;
    let residual = checked_residual(&sys, &x, &sys.rhs)?;
    let mut u_full = sys.boundary_values.clone();
    let mut errors = Vec::with_capacity(x.len());
    let mut value = 0.0;
    for (k, &v) in sys.interior.iter().enumerate() {
        u_full[v] = x[k];
        let e = x[k] - g[v];
        value += stars.star0[v] * goal.norm.phi(e).0;
        errors.push(e);
    }
    if goal.norm == ErrorNorm::Field {
        value = field_l2_squared(mesh, &u_full, &goal.problem);
    }
    Ok((Solved { u_full, errors, value, residual }, sys, stars, factor))
}

fn checked_residual(sys: &super::DirichletSystem, x: &[f64], b: &[f64]) -> Result<f64, DecError> {
    let residual = sys.matrix.relative_residual(x, b);
    if residual <= RESIDUAL_TOL {
        Ok(residual)
    } else {
        Err(DecError::Residual { residual, tol: RESIDUAL_TOL })
    }
}

/// `J` alone: one solve.
pub fn dec_error(mesh: &LabeledMesh, goal: &DecErrorGoal) -> Result<f64, DecError> {
    Ok(solved(mesh, goal)?.0.value)
}

/// `J` and `dJ/d(x, w)` by the adjoint method: one factorization, two solves, one pass over
/// the triangles in dual numbers. Vertices with `fixed[v]` get a zero position gradient (their
/// data terms are not evaluated: `∇u` may be infinite at a boundary singularity).
pub fn dec_error_gradient(mesh: &LabeledMesh, goal: &DecErrorGoal, fixed: Option<&[bool]>) -> Result<DecErrorGradient, DecError> {
    let (s, sys, stars, factor) = solved(mesh, goal)?;
    let n = mesh.n_vertices();
    let points = &mesh.labels.points;
    // The field norm's explicit derivatives, per triangle: by the nodal values and by the
    // positions (the quadrature points and the area move with the vertices).
    let field = (goal.norm == ErrorNorm::Field).then(|| field_derivatives(mesh, &s.u_full, &goal.problem, &mesh.topology.boundary_vertex_mask()));
    // The adjoint: A λ = ∂J/∂u_I (⋆0 φ'(e) for the nodal norms).
    let rhs: Vec<f64> = match &field {
        None => sys.interior.iter().zip(&s.errors).map(|(&v, &e)| stars.star0[v] * goal.norm.phi(e).1).collect(),
        Some((du, _)) => sys.interior.iter().map(|&v| du[v]).collect(),
    };
    let lambda = factor.solve(&rhs).map_err(|e| DecError::Solver(e.to_string()))?;
    let adjoint_residual = checked_residual(&sys, &lambda, &rhs)?;
    let mut lambda_full = vec![0.0; n];
    let mut psi = vec![0.0; n];
    for (k, &v) in sys.interior.iter().enumerate() {
        lambda_full[v] = lambda[k];
        psi[v] = goal.norm.phi(s.errors[k]).0 + lambda[k] * goal.problem.f(points[v]);
    }
    let topo = &mesh.topology;
    let local: Vec<[f64; 9]> = (0..topo.n_triangles())
        .into_par_iter()
        .map(|t| {
            let tri = topo.triangles()[t];
            let x = std::array::from_fn(|i| {
                let q = points[tri[i].index()];
                [Fwd::<f64, 9>::variable(q[0], 2 * i), Fwd::variable(q[1], 2 * i + 1)]
            });
            let w = std::array::from_fn(|i| Fwd::variable(mesh.labels.weights[tri[i].index()], 6 + i));
            let ts = triangle_stars(&x, &w).expect("the f64 stars were finite, so no triangle is flat");
            let mut q = Fwd::constant(0.0);
            for k in 0..3 {
                let (vi, vj) = (tri[(k + 1) % 3].index(), tri[(k + 2) % 3].index());
                let c = -(s.u_full[vi] - s.u_full[vj]) * (lambda_full[vi] - lambda_full[vj]);
                q = q + ts.star1[k] * Fwd::constant(c) + ts.star0[k] * Fwd::constant(psi[tri[k].index()]);
            }
            q.eps
        })
        .collect();
    let mut grad_x = vec![[0.0; 2]; n];
    let mut grad_w = vec![0.0; n];
    for (tri, d) in topo.triangles().iter().zip(&local) {
        for i in 0..3 {
            let v = tri[i].index();
            grad_x[v][0] += d[2 * i];
            grad_x[v][1] += d[2 * i + 1];
            grad_w[v] += d[6 + i];
        }
    }
    if let Some((_, dx)) = &field {
        for (g, d) in grad_x.iter_mut().zip(dx) {
            g[0] += d[0];
            g[1] += d[1];
        }
    }
    // The problem's data moves with the vertices.
    for (k, &v) in sys.interior.iter().enumerate() {
        let (a, (_, dphi)) = (stars.star0[v], goal.norm.phi(s.errors[k]));
        let (gu, gf) = (goal.problem.grad_u(points[v]), goal.problem.grad_f(points[v]));
        for c in 0..2 {
            grad_x[v][c] += -dphi * a * gu[c] + lambda[k] * a * gf[c];
        }
    }
    let mut boundary_pull = vec![0.0; n];
    for (e, [i, j]) in topo.edges().iter().enumerate() {
        let (i, j) = (i.index(), j.index());
        boundary_pull[j] += stars.star1[e] * lambda_full[i];
        boundary_pull[i] += stars.star1[e] * lambda_full[j];
    }
    let boundary = topo.boundary_vertex_mask();
    for v in 0..n {
        if fixed.is_some_and(|m| m[v]) {
            grad_x[v] = [0.0; 2];
            continue;
        }
        if boundary[v] && boundary_pull[v] != 0.0 {
            let gu = goal.problem.grad_u(points[v]);
            for c in 0..2 {
                grad_x[v][c] += boundary_pull[v] * gu[c];
            }
        }
    }
    Ok(DecErrorGradient { value: s.value, grad_x, grad_w, residuals: [s.residual, adjoint_residual] })
}
