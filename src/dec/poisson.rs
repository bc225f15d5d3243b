//! The Dirichlet Poisson problem `-Δu = f`, `u = g` on the boundary vertices:
//! `(d0ᵀ ⋆1 d0)_{II} u_I = ⋆0_I f_I − (d0ᵀ ⋆1 d0)_{IB} g_B`.
//!
//! Assembly ([`dirichlet_system`]) is separate from the solve ([`solve_system`]) so the benches
//! and the scipy comparison see the very matrix the solver sees. The solver
//! ([`super::solver`]) is faer's sparse Cholesky, ordered by nested dissection of the unknowns'
//! points: its time does not depend on the vertex numbering. The system is SPD when every `⋆1 > 0` (and the interior connects to
//! the boundary); with negative `⋆1` it may still be, and Cholesky decides. When Cholesky finds
//! a non-positive pivot, a Jacobi-preconditioned conjugate gradient runs instead. Either way the
//! answer is returned only if the relative residual `‖A u − b‖ / ‖b‖`, recomputed from the
//! assembled matrix, is below [`RESIDUAL_TOL`]; otherwise a typed error
//! ([`DecError::NotPositiveDefinite`] or [`DecError::Residual`]). Every answer carries its
//! residual.
//!
//! ```
//! use hotmesh::dec::{finite_hodge_stars, solve_dirichlet};
//! // -Δu = 0 with u = x on the boundary: DEC reproduces the linear function.
//! let mesh = hotmesh::dec::unit_square_mesh(6, 0.2, 3);
//! let stars = finite_hodge_stars(&mesh)?;
//! let g: Vec<f64> = mesh.labels.points.iter().map(|p| p[0]).collect();
//! let sol = solve_dirichlet(&mesh, &stars, &vec![0.0; mesh.n_vertices()], &g)?;
//! assert!(sol.u.iter().zip(&g).all(|(u, x)| (u - x).abs() < 1e-10));
//! # Ok::<(), hotmesh::dec::DecError>(())
//! ```

use super::norms::Solution;
use super::stars::HodgeStars;
use super::DecError;
use crate::mesh::LabeledMesh;
use super::solver::{Backend, BackendError, Factor, FillOrdering, SpdMatrix, Stage};
use serde::Serialize;

/// The largest relative residual a returned solution may have.
pub const RESIDUAL_TOL: f64 = 1e-10;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
/// How a Poisson system was solved.
pub enum SolverMethod {
    /// A sparse Cholesky factorization (faer, nested-dissection order, by default).
    Cholesky,
    /// Jacobi-preconditioned CG, after Cholesky found the system not positive definite.
    ConjugateGradient,
}

/// A Dirichlet Poisson solve's solution and what it took.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PoissonSolution {
    /// One value per vertex: `g` on the boundary, the solve inside.
    pub u: Vec<f64>,
    /// Cholesky, or CG where Cholesky found the system not positive definite.
    pub method: SolverMethod,
    /// The back end that produced `u`.
    pub backend: Backend,
    /// `‖A u_I − b‖₂ / ‖b‖₂` (absolute when `b = 0`), recomputed after the solve.
    pub residual: f64,
    /// CG's iterations, when CG ran.
    pub cg_iterations: Option<usize>,
    /// Entries of the Cholesky factor `L`, diagonal included (its fill), when one was computed.
    pub factor_nnz: Option<usize>,
    /// The Cholesky factor's fill-reducing order.
    pub ordering: Option<FillOrdering>,
    /// Edges with `⋆1 ≤ 0`.
    pub nonpositive_star1: usize,
    /// The unknowns: interior vertices.
    pub n_interior: usize,
    /// The solve's stages and their wall times (the residual check last).
    pub stages: Vec<Stage>,
}

/// The assembled Dirichlet system `A u_I = b` on the interior vertices.
#[derive(Clone, Debug)]
pub struct DirichletSystem {
    /// `A`: the Laplacian's interior rows and columns.
    pub matrix: SpdMatrix,
    /// `b`: the source, minus the boundary values' contribution.
    pub rhs: Vec<f64>,
    /// `interior[k]`: the vertex of unknown `k` (increasing vertex ids).
    pub interior: Vec<usize>,
    /// `g` on the boundary, 0 elsewhere: the solution's known part.
    pub boundary_values: Vec<f64>,
    /// Edges with `⋆1 ≤ 0`.
    pub nonpositive_star1: usize,
}

/// Assembles the Dirichlet problem with per-vertex `f` and `g` (only `g` on boundary vertices
/// is read). Vertices no triangle uses (hidden points) are neither boundary nor unknowns.
pub fn dirichlet_system(mesh: &LabeledMesh, stars: &HodgeStars<f64>, f: &[f64], g: &[f64]) -> Result<DirichletSystem, DecError> {
    let n = mesh.n_vertices();
    for len in [f.len(), g.len()] {
        if len != n {
            return Err(DecError::Length { got: len, expected: n });
        }
    }
    let topo = &mesh.topology;
    let boundary = topo.boundary_vertex_mask();
    let mut referenced = vec![false; n];
    for tri in topo.triangles() {
        for v in tri {
            referenced[v.index()] = true;
        }
    }
    let mut index = vec![usize::MAX; n];
    let mut interior = Vec::new();
    for v in 0..n {
        if !boundary[v] && referenced[v] {
            index[v] = interior.len();
            interior.push(v);
        }
    }
    // The unknowns are numbered along a Hilbert curve of their points, whatever the input's
    // vertex order, so a shuffled mesh assembles, orders (AMD) and factors with the locality
    // of a sorted one: at 1M vertices the random order made assembly 2.5× and AMD 3.4× slower.
    let points: Vec<[f64; 2]> = interior.iter().map(|&v| mesh.labels.points[v]).collect();
    let interior: Vec<usize> = crate::grad::layout::hilbert_order(&points).into_iter().map(|k| interior[k]).collect();
    for (k, &v) in interior.iter().enumerate() {
        index[v] = k;
    }
    let m = interior.len();
    if m == 0 {
        return Err(DecError::NoInterior);
    }
    // The diagonal is summed here, in edge order (the order the triplets would have summed it
    // in, so the bits are the same), and only the off-diagonal entries go through the triplets:
    // a third of the entries to sort.
    let mut diagonal = vec![0.0f64; m];
    let mut entries = Vec::with_capacity(m + topo.n_edges());
    let mut rhs: Vec<f64> = interior.iter().map(|&v| stars.star0[v] * f[v]).collect();
    for (e, [i, j]) in topo.edges().iter().enumerate() {
        let (i, j, s) = (i.index(), j.index(), stars.star1[e]);
        match (index[i], index[j]) {
            (usize::MAX, usize::MAX) => {}
            (a, usize::MAX) => {
                diagonal[a] += s;
                rhs[a] += s * g[j];
            }
            (usize::MAX, c) => {
                diagonal[c] += s;
                rhs[c] += s * g[i];
            }
            (a, c) => {
                diagonal[a] += s;
                diagonal[c] += s;
                entries.push((a.max(c), a.min(c), -s));
            }
        }
    }
    entries.extend(diagonal.iter().enumerate().map(|(k, &d)| (k, k, d)));
    let boundary_values = (0..n).map(|v| if boundary[v] { g[v] } else { 0.0 }).collect();
    let points = interior.iter().map(|&v| mesh.labels.points[v]).collect();
    Ok(DirichletSystem {
        matrix: SpdMatrix::from_lower_triplets(m, &entries).with_points(points),
        rhs,
        interior,
        boundary_values,
        nonpositive_star1: stars.star1.iter().filter(|s| !(**s > 0.0)).count(),
    })
}

/// Solves an assembled system: `backend` first (faer's Cholesky in [`solve_dirichlet`]); a
/// Cholesky that finds the matrix indefinite hands over to Jacobi CG. The residual is checked.
pub fn solve_system(sys: &DirichletSystem, backend: Backend) -> Result<PoissonSolution, DecError> {
    Ok(solve_system_keeping_factor(sys, backend)?.0)
}

/// [`solve_system`], and the Cholesky factor when there is one (for [`super::certify`]'s
/// right-hand sides).
pub fn solve_system_keeping_factor(sys: &DirichletSystem, backend: Backend) -> Result<(PoissonSolution, Option<Factor>), DecError> {
    let (raw, factor, method) = match sys.matrix.solve_keeping_factor(&sys.rhs, backend) {
        Ok((raw, factor)) => (raw, factor, backend),
        Err(BackendError::NotPositiveDefinite) => (
            sys.matrix.solve(&sys.rhs, Backend::JacobiCg).expect("CG always returns an iterate"),
            None,
            Backend::JacobiCg,
        ),
        Err(BackendError::Other(msg)) => return Err(DecError::Solver(msg)),
    };
    let mut stages = raw.stages;
    let residual = Stage::timed(&mut stages, "residual check", || sys.matrix.relative_residual(&raw.x, &sys.rhs));
    if !(residual <= RESIDUAL_TOL) {
        return Err(match (method, backend) {
            (Backend::JacobiCg, b) if b != Backend::JacobiCg => DecError::NotPositiveDefinite {
                nonpositive_star1: sys.nonpositive_star1,
                residual,
            },
            _ => DecError::Residual { residual, tol: RESIDUAL_TOL },
        });
    }
    let mut u = sys.boundary_values.clone();
    for (k, &v) in sys.interior.iter().enumerate() {
        u[v] = raw.x[k];
    }
    let solution = PoissonSolution {
        u,
        method: match method {
            Backend::JacobiCg => SolverMethod::ConjugateGradient,
            _ => SolverMethod::Cholesky,
        },
        backend: method,
        residual,
        cg_iterations: raw.iterations,
        factor_nnz: raw.factor_nnz,
        ordering: raw.ordering,
        nonpositive_star1: sys.nonpositive_star1,
        n_interior: sys.interior.len(),
        stages,
    };
    Ok((solution, factor))
}

/// Solves the Dirichlet problem with per-vertex `f` and `g` (only `g` on boundary vertices
/// is read), with faer's Cholesky (nested dissection order) (CG when the matrix is indefinite).
pub fn solve_dirichlet(mesh: &LabeledMesh, stars: &HodgeStars<f64>, f: &[f64], g: &[f64]) -> Result<PoissonSolution, DecError> {
    solve_system(&dirichlet_system(mesh, stars, f, g)?, Backend::FaerLlt)
}

/// Solves `-Δu = f` with `u` = the manufactured solution on the boundary.
///
/// ```
/// use hotmesh::dec::{finite_hodge_stars, solve_manufactured, Manufactured};
/// // The corner singularity r^(2/3) sin(2θ/3) on the L-shape it is meant for.
/// let mesh = hotmesh::dec::refined_domain(hotmesh::generate::Domain::LShape, 500, 1);
/// let stars = finite_hodge_stars(&mesh)?;
/// let u_h = solve_manufactured(&mesh, &stars, Manufactured::LShapeCorner)?.u;
/// assert_eq!(u_h.len(), mesh.n_vertices());
/// # Ok::<(), hotmesh::Error>(())
/// ```
pub fn solve_manufactured(
    mesh: &LabeledMesh,
    stars: &HodgeStars<f64>,
    problem: impl Solution,
) -> Result<PoissonSolution, DecError> {
    problem.check_fits(mesh)?;
    let f: Vec<f64> = mesh.labels.points.iter().map(|p| problem.f(*p)).collect();
    let g: Vec<f64> = mesh.labels.points.iter().map(|p| problem.u(*p)).collect();
    solve_dirichlet(mesh, stars, &f, &g)
}
