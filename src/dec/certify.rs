//! Rigorous bounds on a Poisson solve and on the error norms printed from it: what lets
//! `hotmesh poisson`, `convergence` and the studies vouch for their numbers as `energy` does.
//!
//! **What is bounded.** The exact DEC problem is `A* u* = b*`, with the stars `⋆0*`, `⋆1*` of
//! the mesh's f64 coordinates and weights in exact arithmetic, and the exact data `f*`, `g*` of
//! the problem as written (exact `π`, exact sines: [`super::elementary`]) at those coordinates.
//! The computed `û` differs from `u*` by libm's rounding of the data and by the solver's,
//! amplified by the conditioning; [`bound_solution`] bounds `|u*_v − û_v|` at every vertex
//! from the data's bounds ([`BoundedData`]), and [`vouched_norms`] carries those bounds, the
//! bounds on the exact `u` the error is measured against (at the vertices and the quadrature
//! points), and the rounding of the norms' own arithmetic, to each printed norm.
//!
//! **How.** With the stars in [`Bounded`] arithmetic (the same operations as the f64 ones, each
//! with a running bound on its rounding):
//!
//! 1. the residual `r* = b* − A* û` is computed with a bound, `|r*_v| ≤ R_v`, the data's
//!    bounds included (`f` at the unknowns, `g` at their boundary neighbours);
//! 2. `M̃` is a Z-matrix below the comparison matrix `⟨A*⟩` entry by entry: its diagonal a lower
//!    bound of `a*_vv = Σ ⋆1*`, its off-diagonal entries `−(upper bound of |⋆1*_e|)`;
//! 3. `z ≈ M̃⁻¹ R·(1 + θ)` comes from the solve's own Cholesky factor (`A ≈ M̃` when every
//!    `⋆1 > 0`), or from a factorization of `M̃` itself when that fails;
//! 4. the check, in rigorous arithmetic: `z > 0` and `M̃ z ≥ R` at every unknown.
//!
//! A Z-matrix with such a `z` is a nonsingular M-matrix (`M̃⁻¹ ≥ 0`), so `⟨A*⟩ ≥ M̃` is one too
//! and `A*` is a nonsingular H-matrix with `|A*⁻¹| ≤ ⟨A*⟩⁻¹ ≤ M̃⁻¹` (Ostrowski). Then
//! `|u* − û| = |A*⁻¹ r*| ≤ M̃⁻¹ R ≤ z`, componentwise: a bound per vertex, which also proves
//! the exact system nonsingular. Where the check fails (the comparison matrix is not an M-matrix:
//! many negative `⋆1` outweighing the positive ones at some vertex), nothing is vouched for and
//! [`DecError::Unvouched`] names that vertex.
//!
//! ```
//! use hotmesh::dec::{certify, finite_hodge_stars, Manufactured};
//! let mesh = hotmesh::dec::unit_square_mesh(12, 0.3, 1);
//! let vouched = certify::solve_vouched(&mesh, &Manufactured::SinSin)?;
//! // The solve is exact to far below the discretization error it measures.
//! assert!(vouched.solve_bound.max < 1e-12);
//! assert!(vouched.bounds.max <= 1e-12 * vouched.norms.max.max(1e-300) + 1e-12);
//! # let _ = finite_hodge_stars;
//! # Ok::<(), hotmesh::dec::DecError>(())
//! ```

use super::norms::{error_norms, norm_sums, ErrorNorms, Solution};
use super::poisson::{dirichlet_system, solve_system_keeping_factor, DirichletSystem, PoissonSolution};
use super::solver::{Backend, Factor, SpdMatrix};
use super::stars::{finite_hodge_stars, hodge_stars, HodgeStars};
use super::DecError;
use crate::energy::Bounded;
use crate::mesh::LabeledMesh;
use crate::scalar::{Exact, Scalar};
use serde::Serialize;

/// How the inverse of the exact system was bounded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundedBy {
    /// The solve's own Cholesky factor gave the certificate `z`.
    SolveFactor,
    /// A factorization of the comparison matrix `M̃` gave it.
    ComparisonFactor,
}

/// The data of a Dirichlet problem at every vertex, each value the f64 one the solve uses with a
/// rigorous bound on its distance from the exact one.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundedData {
    /// `f` (read at the unknowns).
    pub f: Vec<Bounded<f64>>,
    /// `g` (read on the boundary).
    pub g: Vec<Bounded<f64>>,
}

impl BoundedData {
    /// Data known exactly as f64 numbers (the user's arrays).
    pub fn exact(f: &[f64], g: &[f64]) -> BoundedData {
        let exact = |x: &[f64]| x.iter().map(|&v| Bounded::exact(v)).collect();
        BoundedData { f: exact(f), g: exact(g) }
    }

    /// A known solution's `f = −Δu` and `g = u` at every vertex: the f64 values
    /// ([`Solution::f`], [`Solution::u`]) with bounds from [`Solution::f_bounded`] and
    /// [`Solution::u_bounded`] (`f` only where a triangle uses the vertex, `g` only on the
    /// boundary; elsewhere exactly the f64 value, which nothing reads).
    pub fn of(mesh: &LabeledMesh, problem: &impl Solution) -> BoundedData {
        use rayon::prelude::*;
        let boundary = mesh.topology.boundary_vertex_mask();
        let mut used = vec![false; mesh.n_vertices()];
        for t in mesh.topology.triangles() {
            for v in t {
                used[v.index()] = true;
            }
        }
        let per_vertex: Vec<(Bounded<f64>, Bounded<f64>)> = mesh
            .labels
            .points
            .par_iter()
            .enumerate()
            .map(|(v, &p)| {
                let f = if used[v] && !boundary[v] { problem.f_bounded(p) } else { Bounded::exact(problem.f(p)) };
                let g = if boundary[v] { problem.u_bounded(p) } else { Bounded::exact(problem.u(p)) };
                (f, g)
            })
            .collect();
        let (f, g) = per_vertex.into_iter().unzip();
        BoundedData { f, g }
    }

    /// The f64 values of `f`.
    pub fn f_values(&self) -> Vec<f64> {
        self.f.iter().map(|b| b.value).collect()
    }

    /// The f64 values of `g`.
    pub fn g_values(&self) -> Vec<f64> {
        self.g.iter().map(|b| b.value).collect()
    }
}

/// A rigorous bound on `|u*_v − û_v|` at every vertex ([`bound_solution`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolveBound {
    /// One bound per vertex: on the boundary the data's (`|g* − ĝ|`), 0 at vertices no
    /// triangle uses.
    pub per_vertex: Vec<f64>,
    /// The largest.
    pub max: f64,
    /// Which factor produced the certificate.
    pub by: BoundedBy,
}

/// Rigorous bounds on the distance of each printed norm of [`ErrorNorms`] from its exact value
/// (infinite where nothing is bounded: `l2` when the sign of some interior `⋆0` is uncertain).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NormBounds {
    /// Bound on `|l2 − l2*|` (infinite when `l2` is `None` or not vouched).
    pub l2: f64,
    /// Bound on `|l2_abs − l2_abs*|`.
    pub l2_abs: f64,
    /// Bound on `|max − max*|`.
    pub max: f64,
    /// Bound on `|l2_field − l2_field*|`.
    pub l2_field: f64,
}

/// A Poisson solve with its rigorous bounds: what the commands print from.
#[derive(Clone, Debug)]
pub struct VouchedSolve {
    /// The f64 stars the system was assembled from.
    pub stars: HodgeStars<f64>,
    /// The solve.
    pub solution: PoissonSolution,
    /// Its bound per vertex.
    pub solve_bound: SolveBound,
    /// The error norms (the same f64 values [`error_norms`] gives).
    pub norms: ErrorNorms,
    /// Their bounds.
    pub bounds: NormBounds,
}

/// Stars, assembly, the checked solve, the norms, and rigorous bounds on all of it:
/// [`DecError::Unvouched`] when the solve cannot be bounded.
pub fn solve_vouched(mesh: &LabeledMesh, problem: &impl Solution) -> Result<VouchedSolve, DecError> {
    problem.check_fits(mesh)?;
    let stars = finite_hodge_stars(mesh)?;
    let data = BoundedData::of(mesh, problem);
    let sys = dirichlet_system(mesh, &stars, &data.f_values(), &data.g_values())?;
    let (solution, factor) = solve_system_keeping_factor(&sys, Backend::FaerLlt)?;
    let bounded = bounded_stars(mesh)?;
    let solve_bound = bound_solution(mesh, &bounded, &sys, &data, &solution.u, factor.as_ref())?;
    let norms = error_norms(mesh, &stars, &solution.u, problem);
    let bounds = vouched_norms(mesh, &bounded, &solution.u, &solve_bound, problem, &norms);
    Ok(VouchedSolve { stars, solution, solve_bound, norms, bounds })
}

/// The stars in [`Bounded`] f64 arithmetic (the same values as the f64 ones, with bounds).
pub fn bounded_stars(mesh: &LabeledMesh) -> Result<HodgeStars<Bounded<f64>>, DecError> {
    hodge_stars::<Bounded<f64>>(mesh)
}

/// `x` rounded up past one rounding to nearest (NaN becomes +∞: it bounds nothing).
fn up(x: f64) -> f64 {
    if x.is_nan() {
        f64::INFINITY
    } else {
        x.next_up()
    }
}

/// `x` rounded down past one rounding to nearest (NaN becomes −∞).
fn down(x: f64) -> f64 {
    if x.is_nan() {
        f64::NEG_INFINITY
    } else {
        x.next_down()
    }
}

/// An upper bound on `|exact|`.
fn magnitude_upper(b: &Bounded<f64>) -> f64 {
    up(b.value.abs() + b.bound)
}

/// A lower bound on `exact`.
fn lower(b: &Bounded<f64>) -> f64 {
    down(b.value - b.bound)
}

/// The certificate's tries: `z` solves for `R·(1 + θ)`, so the check has room `θ R` for the
/// rounding of `z` and the gap between `A` and `M̃`; a larger `θ` is tried before giving up.
const HEADROOM: [f64; 3] = [1.0 / 16.0, 1.0, 16.0];

/// A rigorous bound on `|u*_v − u_v|` at every vertex, where `u` is the computed solution of
/// `sys` (with `data.g`'s values on the boundary) and `u*` the exact DEC solution of the exact
/// data `data` bounds; `factor` is the solve's Cholesky factor when it has one. The module's
/// front page says how.
pub fn bound_solution(
    mesh: &LabeledMesh,
    stars: &HodgeStars<Bounded<f64>>,
    sys: &DirichletSystem,
    data: &BoundedData,
    u: &[f64],
    factor: Option<&Factor>,
) -> Result<SolveBound, DecError> {
    let n = mesh.n_vertices();
    let m = sys.interior.len();
    let mut index = vec![usize::MAX; n];
    for (k, &v) in sys.interior.iter().enumerate() {
        index[v] = k;
    }
    let edges = mesh.topology.edges();
    for len in [data.f.len(), data.g.len(), u.len()] {
        if len != n {
            return Err(DecError::Length { got: len, expected: n });
        }
    }
    // Data without a bound (a kink of |·| at a vertex, a point outside a function's domain)
    // bounds nothing downstream: say so, rather than blame the residual.
    for (k, &v) in sys.interior.iter().enumerate() {
        if !data.f[v].bound.is_finite() {
            return Err(unvouched(sys, k, "the exact −Δu there cannot be bounded (the problem is not smooth there, e.g. a kink of abs(), or its data is undefined)"));
        }
    }
    // û at a vertex: exact at an unknown (the number the solve returned); on the boundary the
    // exact solution is g*, within g's bound (and the gap to g's value) of û.
    let known = |v: usize| -> Bounded<f64> {
        if index[v] != usize::MAX {
            Bounded::exact(u[v])
        } else {
            let g = &data.g[v];
            Bounded { value: u[v], bound: up(up(g.bound + up((u[v] - g.value).abs()))) }
        }
    };
    // 1. The residual r* = ⋆0 f − Σ_e ⋆1_e (u_v − u_w), with its bound.
    let mut residual: Vec<Bounded<f64>> = sys.interior.iter().map(|&v| stars.star0[v].clone() * data.f[v].clone()).collect();
    // 2. The comparison matrix's diagonal (a lower bound of Σ ⋆1*) and off-diagonal magnitudes.
    let mut diagonal: Vec<Bounded<f64>> = vec![Bounded::zero(); m];
    let mut couplings: Vec<(usize, usize, f64)> = Vec::new();
    for (e, [i, j]) in edges.iter().enumerate() {
        let (i, j) = (i.index(), j.index());
        let (ki, kj) = (index[i], index[j]);
        if ki == usize::MAX && kj == usize::MAX {
            continue;
        }
        let star = &stars.star1[e];
        let flux = star.clone() * (known(i) - known(j));
        // The flux ⋆1 (u_i − u_j) leaves i and enters j.
        for (k, leaves) in [(ki, true), (kj, false)] {
            if k != usize::MAX {
                residual[k] = if leaves { residual[k].clone() - flux.clone() } else { residual[k].clone() + flux.clone() };
                diagonal[k] = diagonal[k].clone() + star.clone();
            }
        }
        if ki != usize::MAX && kj != usize::MAX {
            couplings.push((ki, kj, magnitude_upper(star)));
        }
        // A boundary neighbour whose data has no bound.
        for (k, other) in [(ki, j), (kj, i)] {
            if k != usize::MAX && index[other] == usize::MAX && !data.g[other].bound.is_finite() {
                return Err(unvouched(sys, k, &format!("the exact boundary value u at its neighbour {other} cannot be bounded")));
            }
        }
    }
    let r_bound: Vec<f64> = residual.iter().map(magnitude_upper).collect();
    let boundary = mesh.topology.boundary_vertex_mask();
    let boundary_bounds: Vec<f64> = (0..n).map(|v| if boundary[v] && index[v] == usize::MAX { known(v).bound } else { 0.0 }).collect();
    if let Some(k) = r_bound.iter().position(|r| !r.is_finite()) {
        return Err(unvouched(sys, k, "the residual there has no finite bound (the stars' rounding is unbounded)"));
    }
    let diagonal: Vec<f64> = diagonal.iter().map(lower).collect();
    let comparison = Comparison { diagonal, couplings };
    // 3–4. A certificate from the solve's factor, else from the comparison matrix's.
    let mut first_failure = None;
    if let Some(factor) = factor {
        match comparison.certify(&r_bound, |b| factor.solve(b).ok()) {
            Ok(z) => return Ok(spread(sys, n, z, &boundary_bounds, BoundedBy::SolveFactor)),
            Err(k) => first_failure = Some(k),
        }
    }
    let own = comparison.matrix(sys).factor();
    match own {
        Ok(own) => match comparison.certify(&r_bound, |b| own.solve(b).ok()) {
            Ok(z) => Ok(spread(sys, n, z, &boundary_bounds, BoundedBy::ComparisonFactor)),
            Err(k) => Err(unvouched(sys, first_failure.unwrap_or(k), "the comparison matrix of the Laplacian is not certainly an M-matrix (⋆1 ≤ 0 on edges there outweighs the positive ones)")),
        },
        Err(_) => Err(unvouched(sys, first_failure.unwrap_or(0), "the comparison matrix of the Laplacian is not positive definite (too many ⋆1 ≤ 0)")),
    }
}

fn unvouched(sys: &DirichletSystem, k: usize, why: &str) -> DecError {
    DecError::Unvouched { vertex: sys.interior.get(k).copied().unwrap_or(0), why: why.to_string() }
}

/// The bound per unknown, put back at its vertex; the boundary's from the data.
fn spread(sys: &DirichletSystem, n: usize, z: Vec<f64>, boundary: &[f64], by: BoundedBy) -> SolveBound {
    let mut per_vertex = boundary.to_vec();
    debug_assert_eq!(per_vertex.len(), n);
    for (k, &v) in sys.interior.iter().enumerate() {
        per_vertex[v] = z[k];
    }
    let max = per_vertex.iter().fold(0.0f64, |a, &b| a.max(b));
    SolveBound { per_vertex, max, by }
}

/// `M̃`: a Z-matrix entrywise below the exact system's comparison matrix.
struct Comparison {
    /// Lower bounds of the diagonal.
    diagonal: Vec<f64>,
    /// `(k, l, c)`: `M̃_kl = −c`, `c` an upper bound of `|⋆1*|` on that edge.
    couplings: Vec<(usize, usize, f64)>,
}

impl Comparison {
    /// `M̃` as a matrix the solver factors (the system's points, for its ordering).
    fn matrix(&self, sys: &DirichletSystem) -> SpdMatrix {
        let mut entries: Vec<(usize, usize, f64)> = self.couplings.iter().map(|&(k, l, c)| (k.max(l), k.min(l), -c)).collect();
        entries.extend(self.diagonal.iter().enumerate().map(|(k, &d)| (k, k, d)));
        let mut matrix = SpdMatrix::from_lower_triplets(self.diagonal.len(), &entries);
        if let Some(points) = sys.matrix.points() {
            matrix = matrix.with_points(points.to_vec());
        }
        matrix
    }

    /// A `z > 0` with `M̃ z ≥ r` proved in rigorous arithmetic, from `solve` (an approximate
    /// inverse); `Err(k)`: the unknown where the last try failed.
    fn certify(&self, r: &[f64], solve: impl Fn(&[f64]) -> Option<Vec<f64>>) -> Result<Vec<f64>, usize> {
        let mut failed = 0;
        for theta in HEADROOM {
            let rhs: Vec<f64> = r.iter().map(|x| x * (1.0 + theta)).collect();
            let Some(z) = solve(&rhs) else { return Err(0) };
            match self.first_violation(&z, r) {
                None => return Ok(z),
                Some(k) => failed = k,
            }
        }
        Err(failed)
    }

    /// The first unknown where `z_k > 0` and `(M̃ z)_k ≥ r_k` are not certain.
    fn first_violation(&self, z: &[f64], r: &[f64]) -> Option<usize> {
        if let Some(k) = z.iter().position(|x| !(*x > 0.0 && x.is_finite())) {
            return Some(k);
        }
        let exact = |x: f64| Bounded::<f64>::exact(x);
        let mut product: Vec<Bounded<f64>> = self.diagonal.iter().zip(z).map(|(&d, &x)| exact(d) * exact(x)).collect();
        for &(k, l, c) in &self.couplings {
            product[k] = product[k].clone() - exact(c) * exact(z[l]);
            product[l] = product[l].clone() - exact(c) * exact(z[k]);
        }
        product.iter().zip(r).position(|(p, &rk)| !(lower(p) >= rk))
    }
}

/// Rigorous bounds on the printed `norms` (from [`error_norms`] of `u`): the norms again in
/// [`Bounded`] arithmetic, with `u` known to within `solve` at each vertex.
pub fn vouched_norms(
    mesh: &LabeledMesh,
    stars: &HodgeStars<Bounded<f64>>,
    u: &[f64],
    solve: &SolveBound,
    problem: &impl Solution,
    norms: &ErrorNorms,
) -> NormBounds {
    let nodal: Vec<Bounded<f64>> = u.iter().zip(&solve.per_vertex).map(|(&value, &bound)| Bounded { value, bound }).collect();
    // max |e*| is within max_v (bound of e_v) of max |ê|, since | max|a| − max|b| | ≤ max |a − b|;
    // and the printed max is the same f64 maximum (any difference is added, to be sure).
    let (mut max_value, mut max_bound) = (0.0f64, 0.0f64);
    let sums = norm_sums(mesh, &stars.star0, &nodal, problem, |e: &Bounded<f64>| {
        max_value = max_value.max(e.value.abs());
        max_bound = max_bound.max(e.bound);
    });
    let max_error_bound = up(max_bound + up((norms.max - max_value).abs()));
    let root = |sum: &Bounded<f64>, printed: f64| sqrt_bound(sum, printed);
    NormBounds {
        l2: match norms.l2 {
            Some(v) if sums.nonpositive_star0_interior == 0 => root(&sums.weighted, v),
            _ => f64::INFINITY,
        },
        l2_abs: root(&sums.abs_weighted, norms.l2_abs),
        max: max_error_bound,
        l2_field: root(&sums.field, norms.l2_field),
    }
}

/// A bound on `|printed − √exact|`, where `exact` is within `sum.bound` of `sum.value` and
/// `exact ≥ 0` (a sum of squares with non-negative weights).
fn sqrt_bound(sum: &Bounded<f64>, printed: f64) -> f64 {
    let hi = up(up(sum.value + sum.bound).sqrt());
    let lo = down(down(sum.value - sum.bound).max(0.0).sqrt()).max(0.0);
    if !(hi.is_finite() && printed.is_finite()) {
        return f64::INFINITY;
    }
    up((hi - printed).max(printed - lo).max(0.0))
}

impl NormBounds {
    /// Whether every bound is finite.
    pub fn all_finite(&self) -> bool {
        [self.l2, self.l2_abs, self.max, self.l2_field].iter().all(|b| b.is_finite())
    }
}

/// The exact DEC solution of the Dirichlet problem with per-vertex `f` and `g` (only `g` on
/// boundary vertices is read): the stars in exact rationals and Gauss–Jordan elimination in
/// exact rationals, `O(m³)` in the `m` unknowns. The ground truth that [`bound_solution`]'s
/// bounds are tested against (unit tests, the command-level fuzz target); for small meshes only.
pub fn exact_dec_solution(mesh: &LabeledMesh, f: &[f64], g: &[f64]) -> Result<Vec<Exact>, DecError> {
    for len in [f.len(), g.len()] {
        if len != mesh.n_vertices() {
            return Err(DecError::Length { got: len, expected: mesh.n_vertices() });
        }
    }
    let stars = hodge_stars::<Exact>(mesh)?;
    let boundary = mesh.topology.boundary_vertex_mask();
    // The unknowns of `dirichlet_system`: interior vertices some triangle uses.
    let mut referenced = vec![false; mesh.n_vertices()];
    for tri in mesh.topology.triangles() {
        for v in tri {
            referenced[v.index()] = true;
        }
    }
    let interior: Vec<usize> = (0..mesh.n_vertices()).filter(|&v| !boundary[v] && referenced[v]).collect();
    let mut index = vec![usize::MAX; mesh.n_vertices()];
    for (k, &v) in interior.iter().enumerate() {
        index[v] = k;
    }
    let m = interior.len();
    let mut a = vec![vec![Exact::zero(); m + 1]; m];
    for (k, &v) in interior.iter().enumerate() {
        a[k][m] = stars.star0[v].clone() * Exact::from_f64(f[v]);
    }
    for (e, [i, j]) in mesh.topology.edges().iter().enumerate() {
        let (i, j) = (i.index(), j.index());
        let s = stars.star1[e].clone();
        for (p, q) in [(i, j), (j, i)] {
            if index[p] == usize::MAX {
                continue;
            }
            let k = index[p];
            a[k][k] = a[k][k].clone() + s.clone();
            if index[q] == usize::MAX {
                a[k][m] = a[k][m].clone() + s.clone() * Exact::from_f64(g[q]);
            } else {
                a[k][index[q]] = a[k][index[q]].clone() - s.clone();
            }
        }
    }
    for c in 0..m {
        // A zero column below the diagonal: the exact system is singular.
        let Some(p) = (c..m).find(|&r| !a[r][c].is_zero()) else {
            return Err(DecError::Solver(format!("the exact DEC system is singular (column {c})")));
        };
        a.swap(c, p);
        for r in 0..m {
            if r != c && !a[r][c].is_zero() {
                let factor = a[r][c].clone() / a[c][c].clone();
                for k in c..=m {
                    a[r][k] = a[r][k].clone() - factor.clone() * a[c][k].clone();
                }
            }
        }
    }
    let mut u: Vec<Exact> = g.iter().map(|&x| Exact::from_f64(x)).collect();
    for (k, &v) in interior.iter().enumerate() {
        u[v] = a[k][m].clone() / a[k][k].clone();
    }
    Ok(u)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dec::{unit_square_mesh, Manufactured};

    #[test]
    fn the_bound_covers_the_exact_dec_solution() {
        for (seed, problem) in [(1, Manufactured::SinSin), (2, Manufactured::Harmonic), (3, Manufactured::Quadratic)] {
            let mesh = unit_square_mesh(5, 0.35, seed);
            let vouched = solve_vouched(&mesh, &problem).unwrap();
            let f: Vec<f64> = mesh.labels.points.iter().map(|p| problem.f(*p)).collect();
            let g: Vec<f64> = mesh.labels.points.iter().map(|p| problem.u(*p)).collect();
            let exact = exact_dec_solution(&mesh, &f, &g).unwrap();
            for v in 0..mesh.n_vertices() {
                let err = (Exact::from_f64(vouched.solution.u[v]) - exact[v].clone()).abs_value().to_f64();
                assert!(err <= vouched.solve_bound.per_vertex[v], "vertex {v}: error {err:e} > bound {:e}", vouched.solve_bound.per_vertex[v]);
            }
            // The printed max against the exact solution's max error.
            let exact_max = (0..mesh.n_vertices())
                .map(|v| (exact[v].clone() - Exact::from_f64(problem.u(mesh.labels.points[v]))).abs_value().to_f64())
                .fold(0.0f64, f64::max);
            assert!((vouched.norms.max - exact_max).abs() <= vouched.bounds.max, "{problem:?}: max {:e} vs exact {exact_max:e}, bound {:e}", vouched.norms.max, vouched.bounds.max);
            assert!(vouched.bounds.all_finite());
        }
    }

    /// The unit-square mesh with weights `scale · h² · (uniform in [-1, 1])` at every vertex:
    /// a fixed connectivity whose ⋆1 turn negative as `scale` grows.
    fn weighted(n: usize, scale: f64, seed: u64) -> LabeledMesh {
        use rand::{RngExt, SeedableRng};
        let mut mesh = unit_square_mesh(n, 0.2, seed);
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
        let h2 = (1.0 / n as f64).powi(2);
        for w in &mut mesh.labels.weights {
            *w = scale * h2 * rng.random_range(-1.0..1.0);
        }
        mesh
    }

    #[test]
    fn weighted_meshes_are_bounded_by_either_factor_or_refused() {
        // Along growing weights: first the solve's own factor certifies, then (negative ⋆1 at
        // interior edges) only the comparison matrix's, then nothing. Every vouched bound must
        // cover the exact solution; the walk must reach every outcome.
        let problem = Manufactured::SinSin;
        let mut seen = [false; 3];
        let mut refused_by_certificate = false;
        for (i, scale) in [0.05, 0.2, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0].into_iter().enumerate() {
            let mesh = weighted(6, scale, 10 + i as u64);
            let f: Vec<f64> = mesh.labels.points.iter().map(|p| problem.f(*p)).collect();
            let g: Vec<f64> = mesh.labels.points.iter().map(|p| problem.u(*p)).collect();
            match solve_vouched(&mesh, &problem) {
                Ok(vouched) => {
                    assert_eq!(crate::study::refinement::judge(&mesh, problem, 0, 0).unvouched_at, None);
                    seen[vouched.solve_bound.by as usize] = true;
                    let exact = exact_dec_solution(&mesh, &f, &g).unwrap();
                    for v in 0..mesh.n_vertices() {
                        let err = (Exact::from_f64(vouched.solution.u[v]) - exact[v].clone()).abs_value().to_f64();
                        assert!(err <= vouched.solve_bound.per_vertex[v], "scale {scale}, vertex {v}: error {err:e} > bound {:e}", vouched.solve_bound.per_vertex[v]);
                    }
                }
                Err(DecError::Unvouched { vertex, .. }) => {
                    seen[2] = true;
                    refused_by_certificate = true;
                    // A refinement level on this mesh records the refusal as one, so that
                    // `convergence` can exit 3 when every level was refused.
                    assert_eq!(crate::study::refinement::judge(&mesh, problem, 0, 0).unvouched_at, Some(vertex));
                }
                // A system Cholesky and CG cannot solve is refused before any bound.
                Err(DecError::NotPositiveDefinite { .. } | DecError::Residual { .. }) => seen[2] = true,
                Err(e) => panic!("scale {scale}: {e}"),
            }
        }
        assert_eq!(seen, [true; 3], "[solve factor, comparison factor, refused] reached: {seen:?}");
        // Between "solved and bounded" and "not positive definite" lies "solved, not bounded":
        // found by a finer walk (×1.1) where the coarse one jumped over it.
        let mut scale = 0.5;
        while !refused_by_certificate && scale < 64.0 {
            let mesh = weighted(6, scale, 10);
            if let Err(DecError::Unvouched { vertex, .. }) = solve_vouched(&mesh, &problem) {
                refused_by_certificate = true;
                assert_eq!(crate::study::refinement::judge(&mesh, problem, 0, 0).unvouched_at, Some(vertex));
            }
            scale *= 1.1;
        }
        assert!(refused_by_certificate, "no mesh was solved but refused by the certificate");
    }

    /// The exact data of each built-in problem at a point, in MPFR at 256 bits (`f` and `u` in
    /// closed form, as SPEC §7 derives them; the truth's own error, about 2⁻²⁴⁰, is far below
    /// every bound tested).
    fn mpfr_truth(problem: Manufactured, p: [f64; 2]) -> (rug::Float, rug::Float) {
        use rug::float::Constant;
        use rug::Float;
        let w = |v: f64| Float::with_val(256, v);
        let pi = Float::with_val(256, Constant::Pi);
        let (x, y) = (w(p[0]), w(p[1]));
        let r2 = Float::with_val(256, &x * &x) + Float::with_val(256, &y * &y);
        let zero = w(0.0);
        match problem {
            Manufactured::Quadratic => (w(-4.0), r2),
            Manufactured::SinSin => {
                let u = Float::with_val(256, &pi * &x).sin() * Float::with_val(256, &pi * &y).sin();
                (Float::with_val(256, &pi * &pi) * 2u32 * &u, u)
            }
            Manufactured::Harmonic => {
                let u = Float::with_val(256, &pi * &x).sin() * Float::with_val(256, &pi * &y).sinh() / pi.clone().sinh();
                (zero, u)
            }
            Manufactured::LShapeCorner => {
                let mut theta = y.clone().atan2(&x);
                if theta < 0 {
                    theta += Float::with_val(256, &pi * 2u32);
                }
                let u = r2.clone().cbrt() * (theta * 2u32 / 3u32).sin();
                (zero, u)
            }
            Manufactured::LogRadius => (zero, r2.ln() / 2u32),
        }
    }

    #[test]
    fn the_data_bounds_cover_the_exact_data() {
        use crate::dec::{refined_domain, Domain};
        for (problem, mesh) in [
            (Manufactured::Quadratic, unit_square_mesh(9, 0.3, 1)),
            (Manufactured::SinSin, unit_square_mesh(9, 0.3, 2)),
            (Manufactured::Harmonic, unit_square_mesh(9, 0.3, 3)),
            (Manufactured::LShapeCorner, refined_domain(Domain::LShape, 2, 4)),
            (Manufactured::LogRadius, refined_domain(Domain::Holed, 2, 5)),
        ] {
            let data = BoundedData::of(&mesh, &problem);
            let boundary = mesh.topology.boundary_vertex_mask();
            let (mut widest, mut inexact) = (0.0f64, 0usize);
            for (v, &p) in mesh.labels.points.iter().enumerate() {
                let (f, u) = mpfr_truth(problem, p);
                let checks = [(&data.f[v], f, !boundary[v], "f"), (&data.g[v], u, boundary[v], "g")];
                for (b, truth, read, name) in checks {
                    if !read {
                        continue;
                    }
                    assert_eq!(b.value, if name == "f" { problem.f(p) } else { problem.u(p) }, "the bounded value is the solve's");
                    let gap = (rug::Float::with_val(256, b.value) - &truth).abs().to_f64();
                    assert!(gap <= b.bound, "{problem:?} {name} at {p:?}: |{:e} − exact| = {gap:e} > bound {:e}", b.value, b.bound);
                    widest = widest.max(b.bound / b.value.abs().max(1.0));
                    inexact += (gap > 0.0) as usize;
                }
            }
            // Tight, and needed: some values are not the exact data.
            assert!(widest < 1e-12, "{problem:?}: relative bound {widest:e}");
            assert!(inexact > 0, "{problem:?}: every f64 value was exact");
        }
    }

    #[test]
    fn a_kink_at_a_vertex_is_refused_naming_the_data() {
        // |x − 1/2| has a kink on the grid line x = 1/2: f = −Δu is not a function there, though
        // f64's second-order duals say 0. Nothing is vouched for, and the refusal says why.
        let mesh = unit_square_mesh(4, 0.0, 1);
        let problem: crate::dec::expr::Expr = "abs(x - 0.5) + y".parse().unwrap();
        match solve_vouched(&mesh, &problem) {
            Err(DecError::Unvouched { vertex, why }) => {
                assert_eq!(mesh.labels.points[vertex][0], 0.5, "{why}");
                assert!(why.contains("−Δu"), "{why}");
            }
            other => panic!("a kink was vouched for: {:?}", other.map(|v| v.bounds)),
        }
        // Away from the kink the same expression is vouched for.
        let smooth: crate::dec::expr::Expr = "abs(x + 0.5) + y".parse().unwrap();
        assert!(solve_vouched(&mesh, &smooth).unwrap().bounds.all_finite());
    }

    #[test]
    fn expressions_are_bounded_as_written() {
        use crate::dec::expr::Expr;
        // 0.1 is not an f64: the bound covers the expression with the exact tenth.
        let e: Expr = "sin(0.1 * x) * 3^y + pow(x, 0.25) - abs(y - 2.5E+0) / pi".parse().unwrap();
        for p in [[0.3, 0.7], [1.7, -0.2], [25.0, 3.0]] {
            let b = e.u_bounded(p);
            use rug::Float;
            let w = |v: f64| Float::with_val(256, v);
            let tenth = Float::with_val(256, 1) / 10u32;
            let truth = Float::with_val(256, tenth * w(p[0])).sin() * Float::with_val(256, rug::ops::Pow::pow(w(3.0), w(p[1])))
                + w(p[0]).sqrt().sqrt()
                - (w(p[1]) - w(2.5)).abs() / Float::with_val(256, rug::float::Constant::Pi);
            let gap = (w(b.value) - truth).abs().to_f64();
            assert!(gap <= b.bound && b.bound < 1e-13 * b.value.abs().max(1.0), "{p:?}: gap {gap:e}, bound {:e}", b.bound);
        }
    }

    #[test]
    fn a_perturbed_solution_is_bounded_not_vouched_as_exact() {
        // A solution moved by 1e-6 at one vertex: its bound must cover the move.
        let mesh = unit_square_mesh(6, 0.3, 4);
        let problem = Manufactured::SinSin;
        let stars = finite_hodge_stars(&mesh).unwrap();
        let f: Vec<f64> = mesh.labels.points.iter().map(|p| problem.f(*p)).collect();
        let g: Vec<f64> = mesh.labels.points.iter().map(|p| problem.u(*p)).collect();
        let sys = dirichlet_system(&mesh, &stars, &f, &g).unwrap();
        let (mut sol, factor) = solve_system_keeping_factor(&sys, Backend::FaerLlt).unwrap();
        let v = sys.interior[3];
        sol.u[v] += 1e-6;
        let bound = bound_solution(&mesh, &bounded_stars(&mesh).unwrap(), &sys, &BoundedData::exact(&f, &g), &sol.u, factor.as_ref()).unwrap();
        assert!(bound.per_vertex[v] >= 1e-6 * (1.0 - 1e-9), "bound {:e} misses the 1e-6 move", bound.per_vertex[v]);
        assert!(bound.max < 1e-3);
    }
}
