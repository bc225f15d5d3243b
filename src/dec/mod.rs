//! Discrete Exterior Calculus on weighted meshes ([SPEC §7](crate::docs::spec), \[G\], \[H\]): the diagonal Hodge
//! stars, `d0`, the weighted Laplacian `L = d0ᵀ ⋆1 d0`, a Dirichlet Poisson solver, error norms
//! against known solutions and convergence orders. The studies that run optimizers on the
//! meshes (refinement over mesh producers, \[M\] §8 Q4) are in [`crate::study`], above both.
//!
//! - [`stars`]: one kernel, generic over [`crate::scalar::Scalar`] (the stars are rational:
//!   no square root), on top of [`crate::geometry::triangle_geometry`].
//! - [`operators`]: `d0`, `L`, boundary/interior vertices (f64, `nalgebra-sparse` CSC).
//! - [`ordering`]: geometric nested dissection (the fill-reducing order of a system that knows
//!   its points) and the exact entry count of a Cholesky factor under an order.
//! - [`solver`]: the SPD system (lower CSC) and its back ends: faer's sparse Cholesky, ordered
//!   by nested dissection or AMD (default), nalgebra-sparse's natural-order Cholesky (the yardstick), Jacobi CG.
//! - [`poisson`]: `L_II u_I = ⋆0 f − L_IB g`, assembled, solved by faer's Cholesky; a
//!   Jacobi-preconditioned CG when Cholesky finds the system not positive definite (some
//!   `⋆1 < 0`); a typed error when the recomputed residual is not small. Never an unchecked
//!   solution.
//! - [`meshes`]: renumberings (shuffled, Z-order) and seeded quality meshes of the square, disk,
//!   L-shape and holed square (spade's constrained refinement).
//! - [`summary`]: where stars are ≤ 0, `Σ⋆0` against the area, and what hull slivers do.
//! - [`dec_error`](mod@dec_error): the DEC error of a problem with a known solution as a function of the
//!   positions and weights, and its adjoint gradient (one factorization, two solves).
//! - [`expr`]: a small expression language for exact solutions `u(x, y)`, evaluated in dual
//!   numbers (`poisson --exact`).
//! - [`norms`]: manufactured solutions, the ⋆0-weighted L2 and max norms, refinement orders.
//!
//! ```
//! use hotmesh::dec::{finite_hodge_stars, solve_manufactured, error_norms, Manufactured};
//! use hotmesh::generate::{generate, Domain};
//!
//! // A quality mesh of the unit square; the DEC Poisson solve of sin(πx) sin(πy) on it.
//! let mesh = generate(&Domain::Square.into(), 400, 0.0, 1)?;
//! let stars = finite_hodge_stars(&mesh)?;
//! let solution = solve_manufactured(&mesh, &stars, Manufactured::SinSin)?;
//! let norms = error_norms(&mesh, &stars, &solution.u, Manufactured::SinSin);
//! assert!(norms.max < 1e-2 && solution.residual < 1e-10);
//! # Ok::<(), hotmesh::Error>(())
//! ```

// `!(x > 0.0)` is deliberate: it is true for NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "solver")]
pub mod certify;
#[cfg(feature = "solver")]
pub mod dec_error;
pub mod elementary;
#[cfg(feature = "solver")]
pub mod expr;
pub mod meshes;
#[cfg(feature = "solver")]
pub mod norms;
#[cfg(feature = "solver")]
pub mod operators;
#[cfg(feature = "solver")]
pub mod ordering;
#[cfg(feature = "solver")]
pub mod poisson;
#[cfg(feature = "solver")]
pub mod solver;
pub mod stars;
pub mod summary;

#[cfg(feature = "solver")]
pub use norms::{
    convergence, error_norms, hessian_graded_spacing, manufactured_error, unit_square_mesh, Problem, Solution, ConvergenceReport, ConvergenceRow, ErrorNorms,
    Manufactured,
};
#[cfg(feature = "solver")]
pub use dec_error::{dec_error, dec_error_gradient, DecErrorGoal, DecErrorGradient, ErrorNorm};
#[cfg(feature = "solver")]
pub use operators::{apply_laplacian, d0, interior_vertices, laplacian};
#[cfg(feature = "solver")]
pub use poisson::{
    dirichlet_system, solve_dirichlet, solve_manufactured, solve_system, solve_system_keeping_factor, DirichletSystem, PoissonSolution,
    SolverMethod,
};
#[cfg(feature = "solver")]
pub use solver::{Backend, Factor, FillOrdering, SpdMatrix, Stage};
pub use stars::{finite_hodge_stars, hodge_stars, triangle_stars, HodgeStars, TriangleStars};
pub use meshes::{random_square, refined_domain, renumbered, shuffled, spatially_sorted, Domain};
pub use summary::StarSummary;

/// What can go wrong in the DEC pipeline.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DecError {
    /// A triangle of zero area (its circumcenter, and so its stars, undefined).
    #[error("triangle {triangle} has zero area: its Hodge stars are undefined")]
    ZeroArea {
        /// The triangle.
        triangle: usize,
    },
    /// A star that is not finite in f64 (coordinates far from unit size).
    #[error(
        "⋆{star} of {} {index} is {value} in f64: the coordinates are too large or too small for \
         f64 (rescale the mesh towards unit size)",
        match star { 0 => "vertex", 1 => "edge", _ => "triangle" }
    )]
    NotFinite {
        /// 0, 1 or 2.
        star: u8,
        /// The vertex, edge or triangle.
        index: usize,
        /// The value computed.
        value: f64,
    },
    /// A Dirichlet problem without unknowns.
    #[error("the mesh has no interior vertex: the Dirichlet problem has no unknown")]
    NoInterior,
    /// A Laplacian with non-positive ⋆1 on which conjugate gradients did not converge.
    #[error(
        "the Laplacian is not positive definite ({nonpositive_star1} edges with ⋆1 ≤ 0) and \
         conjugate gradients reached only a relative residual of {residual:e}"
    )]
    NotPositiveDefinite {
        /// Edges with ⋆1 ≤ 0.
        nonpositive_star1: usize,
        /// The relative residual CG reached.
        residual: f64,
    },
    /// A solve whose recomputed residual is above the tolerance.
    #[error("the solve finished with relative residual {residual:e} (> {tol:e})")]
    Residual {
        /// `‖A u − b‖ / ‖b‖`.
        residual: f64,
        /// The tolerance.
        tol: f64,
    },
    /// The sparse solver's own failure (its message).
    #[error("the sparse solver failed: {0}")]
    Solver(String),
    /// A known solution that cannot be evaluated on this mesh (e.g. a singularity at a vertex).
    #[error("the problem {problem} does not fit this mesh: triangle {triangle}: {why}")]
    ProblemDoesNotFit {
        /// The problem's name.
        problem: String,
        /// A triangle where it fails.
        triangle: usize,
        /// Why.
        why: String,
    },
    /// A number that cannot be vouched for: the solve's rigorous bound failed at a vertex
    /// ([`certify`]).
    #[error("cannot vouch for the solution at vertex {vertex}: {why}")]
    Unvouched {
        /// The vertex where the certificate failed.
        vertex: usize,
        /// Why.
        why: String,
    },
    /// A per-vertex input of the wrong length.
    #[error("input length {got}, expected {expected} (one value per vertex)")]
    Length {
        /// Its length.
        got: usize,
        /// The number of vertices.
        expected: usize,
    },
}
