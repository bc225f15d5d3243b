//! The DEC Poisson pipeline the dec bench and `examples/dec_scale.rs` time: Hodge stars,
//! assembly, factorization, solve, residual check.

use hotmesh::dec::{dirichlet_system, hodge_stars, solve_system, Backend, DirichletSystem, FillOrdering, HodgeStars, Manufactured};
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

/// Where one pipeline run's time goes: stars, assembly, and the solver's own stages (graph,
/// ordering, symbolic analysis, nnz(L) count, numeric factorization, triangular solves, residual
/// check), with the order used and the factor's exact entry count.
pub fn phases(m: &LabeledMesh) -> String {
    let t = Instant::now();
    let s = hodge_stars::<f64>(m).unwrap();
    let t_stars = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let sys = system(m, &s);
    let t_assembly = t.elapsed().as_secs_f64();
    let sol = solve_system(&sys, Backend::FaerLlt).unwrap();
    let stages: Vec<String> = sol.stages.iter().map(|s| format!("{} {:.3}s", s.name, s.seconds)).collect();
    format!(
        "stars {t_stars:.3}s, assembly {t_assembly:.3}s, {} ({:?} order, nnz(L) {})",
        stages.join(", "),
        sol.ordering,
        sol.factor_nnz.unwrap_or(0)
    )
}

/// The same system solved under each fill-reducing order (the solver part alone: ordering,
/// symbolic analysis, numeric factorization, triangular solves), best of `reps`: seconds and
/// the exact nnz(L) of each.
pub fn orderings(sys: &DirichletSystem, reps: usize) -> String {
    [FillOrdering::NestedDissection, FillOrdering::Amd]
        .into_iter()
        .map(|o| {
            let matrix = sys.matrix.clone().ordered_by(o);
            let mut best = f64::INFINITY;
            let mut nnz = 0;
            for _ in 0..reps.max(1) {
                let t = Instant::now();
                let raw = matrix.solve(&sys.rhs, Backend::FaerLlt).unwrap();
                best = best.min(t.elapsed().as_secs_f64());
                nnz = raw.factor_nnz.unwrap_or(0);
            }
            format!("{o:?}: solver {best:.3}s, nnz(L) {nnz}")
        })
        .collect::<Vec<_>>()
        .join("; ")
}
