//! Discrete Exterior Calculus on weighted meshes (SPEC §7, [G], [H]): the diagonal Hodge
//! stars, `d0`, the weighted Laplacian `L = d0ᵀ ⋆1 d0`, a Dirichlet Poisson solver, error norms
//! against known solutions, convergence orders, and the [M] §8 Q4 study (do HOT-bar-optimized
//! meshes give better DEC solutions?).
//!
//! - [`stars`]: one kernel, generic over [`crate::scalar::Scalar`] (the stars are rational:
//!   no square root), on top of [`crate::geometry::triangle_geometry`].
//! - [`operators`]: `d0`, `L`, boundary/interior vertices (f64, `nalgebra-sparse` CSC).
//! - [`poisson`]: `L_II u_I = ⋆0 f − L_IB g` by sparse Cholesky; a Jacobi-preconditioned CG with
//!   a residual check when Cholesky finds the system not positive definite (some `⋆1 < 0`);
//!   a typed error when neither gives a small residual. Never an unchecked solution.
//! - [`norms`]: manufactured solutions, the ⋆0-weighted L2 and max norms, refinement orders.
//! - [`study`]: the Q4 comparison, a serializable report with `to_markdown()`.

// `!(x > 0.0)` is deliberate: it is true for NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod norms;
pub mod operators;
pub mod poisson;
pub mod stars;
pub mod study;

pub use norms::{
    convergence, error_norms, unit_square_mesh, ConvergenceReport, ConvergenceRow, ErrorNorms,
    Manufactured,
};
pub use operators::{apply_laplacian, boundary_vertices, d0, interior_vertices, laplacian};
pub use poisson::{solve_dirichlet, solve_manufactured, PoissonSolution, SolverMethod};
pub use stars::{hodge_stars, HodgeStars};
pub use study::{run_q4_study, Q4Mesh, Q4Options, Q4Report, Q4Row, Q4Variant};

/// What can go wrong in the DEC pipeline.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DecError {
    #[error("triangle {triangle} has zero area: its Hodge stars are undefined")]
    ZeroArea { triangle: usize },
    #[error("the mesh has no interior vertex: the Dirichlet problem has no unknown")]
    NoInterior,
    #[error(
        "the Laplacian is not positive definite ({nonpositive_star1} edges with ⋆1 ≤ 0) and \
         conjugate gradients reached only a relative residual of {residual:e}"
    )]
    NotPositiveDefinite {
        nonpositive_star1: usize,
        residual: f64,
    },
    #[error("the solve finished with relative residual {residual:e} (> {tol:e})")]
    Residual { residual: f64, tol: f64 },
    #[error("input length {got}, expected {expected} (one value per vertex)")]
    Length { got: usize, expected: usize },
}
