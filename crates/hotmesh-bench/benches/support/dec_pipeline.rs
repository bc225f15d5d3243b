//! The DEC Poisson pipeline the dec bench and `examples/dec_scale.rs` time: Hodge stars,
//! assembly, factorization, solve, residual check.

use hotmesh::dec::{dirichlet_system, hodge_stars, solve_system, Backend, DirichletSystem, HodgeStars, Manufactured};
use hotmesh::mesh::LabeledMesh;
use std::time::Instant;

pub const PROBLEM: Manufactured = Manufactured::SinSin;

/// The assembled Dirichlet system of [`PROBLEM`] on `m`, from its stars.
pub fn system(m: &LabeledMesh, stars: &HodgeStars<f64>) -> DirichletSystem {
    let f: Vec<f64> = m.labels.points.iter().map(|p| PROBLEM.f(*p)).collect();
    let g: Vec<f64> = m.labels.points.iter().map(|p| PROBLEM.u(*p)).collect();
    dirichlet_system(m, stars, &f, &g).unwrap()
}

/// The whole pipeline from a mesh: stars, assembly, solve (faer unless told), residual check.
pub fn pipeline(m: &LabeledMesh, backend: Backend) -> (f64, Option<usize>) {
    let sys = system(m, &hodge_stars::<f64>(m).unwrap());
    let sol = solve_system(&sys, backend).unwrap();
    (sol.residual, sol.factor_nnz.or(sol.cg_iterations))
}

/// Where one pipeline run's time goes: stars, assembly, the AMD symbolic analysis, and the
/// rest of the solve (numeric factorization, triangular solves, residual check; the solve
/// redoes the symbolic step, so it is subtracted).
pub fn phases(m: &LabeledMesh) -> String {
    let t = Instant::now();
    let s = hodge_stars::<f64>(m).unwrap();
    let t_stars = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let sys = system(m, &s);
    let t_assembly = t.elapsed().as_secs_f64();
    let t = Instant::now();
    sys.matrix.symbolic_cholesky().unwrap();
    let t_symbolic = t.elapsed().as_secs_f64();
    let t = Instant::now();
    solve_system(&sys, Backend::FaerLlt).unwrap();
    let t_solve = t.elapsed().as_secs_f64();
    format!(
        "stars {t_stars:.3}s, assembly {t_assembly:.3}s, AMD symbolic {t_symbolic:.3}s, numeric+solve+residual {:.3}s",
        (t_solve - t_symbolic).max(0.0)
    )
}

