//! Known solutions, error norms and convergence orders ([SPEC §7](crate::docs::spec), "judging a mesh").
//!
//! ```
//! use hotmesh::dec::{manufactured_error, Manufactured};
//! // The quadratic is reproduced exactly by the unweighted DEC Laplacian on any mesh.
//! let mesh = hotmesh::dec::unit_square_mesh(6, 0.3, 2);
//! let e = manufactured_error(&mesh, Manufactured::Quadratic)?;
//! assert!(e.max < 1e-10);
//! assert_eq!(Manufactured::LShapeCorner.expected_l2_order(), 4.0 / 3.0);
//! # Ok::<(), hotmesh::dec::DecError>(())
//! ```

use super::poisson::solve_manufactured;
use super::stars::{hodge_stars, HodgeStars};
use super::DecError;
use crate::mesh::LabeledMesh;
use crate::scalar::Scalar;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use super::elementary::Elementary;
use crate::energy::Bounded;
use num_dual::Dual64;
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
    #[serde(rename = "lshape-corner")]
    #[cfg_attr(feature = "clap", value(name = "lshape-corner"))]
    LShapeCorner,
    /// `u = ln r`, harmonic away from the origin: for the square with a hole around it.
    LogRadius,
}

impl Manufactured {
    /// `u(x, y)`, in any [`Elementary`] type (f64 and every dual number over it, and
    /// `Bounded<f64>` for rigorous bounds): the one definition every derivative below comes from.
    /// `π`, `1/3` and `2/3` enter as constants within one ulp of their f64 roundings, so the
    /// bounds are on the problem as written.
    pub fn u_at<D: Elementary>(self, x: D, y: D) -> D {
        let pi = || D::approx_constant(PI);
        let r2 = || x.clone() * x.clone() + y.clone() * y.clone();
        match self {
            Manufactured::Quadratic => r2(),
            Manufactured::SinSin => (x * pi()).sin() * (y * pi()).sin(),
            Manufactured::Harmonic => (x * pi()).sin() * (y * pi()).sinh() / pi().sinh(),
            Manufactured::LShapeCorner => D::radius_squared_powf(x.clone(), y.clone(), 1.0 / 3.0) * (polar_angle(x, y) * D::approx_constant(2.0 / 3.0)).sin(),
            Manufactured::LogRadius => r2().ln() * D::constant(0.5),
        }
    }

    /// `f = −Δu`, from [`Manufactured::u_at`] in second-order jets ([`Solution::f_at`]).
    pub fn f_at<D: Elementary>(self, x: D, y: D) -> D {
        Solution::f_at(&self, x, y)
    }

    /// Whether the solution is smooth on the mesh's domain, where DEC's error against it means
    /// something: `lshape-corner`'s angle jumps across the positive x-axis (its branch cut,
    /// which the L-shape's cut-out quadrant keeps outside the domain), and `log-radius` is
    /// infinite at the origin. A triangle that crosses the cut, or that contains the origin
    /// (for `log-radius`, closed: a vertex there too), is [`DecError::ProblemDoesNotFit`].
    pub fn check_fits(self, mesh: &LabeledMesh) -> Result<(), DecError> {
        let refuse = |t: usize, why: &str| {
            Err(DecError::ProblemDoesNotFit { problem: Solution::describe(&self), triangle: t, why: why.to_string() })
        };
        for (t, tri) in mesh.topology.triangles().iter().enumerate() {
            let p = tri.map(|v| mesh.labels.points[v.index()]);
            match self {
                Manufactured::LShapeCorner => {
                    for k in 0..3 {
                        let (a, b) = (p[k], p[(k + 1) % 3]);
                        if (a[1] < 0.0 && b[1] > 0.0) || (a[1] > 0.0 && b[1] < 0.0) {
                            let x = a[0] + (b[0] - a[0]) * (0.0 - a[1]) / (b[1] - a[1]);
                            if x > 0.0 {
                                return refuse(t, "it crosses the positive x-axis, where the solution's angle jumps from 2π to 0 (the problem is meant for the L-shape (-1,1)² minus [0,1]×[-1,0], re-entrant corner at the origin)");
                            }
                        }
                    }
                }
                Manufactured::LogRadius => {
                    let o = [0.0, 0.0];
                    let side = |a: [f64; 2], b: [f64; 2]| crate::predicates::orient2d(a, b, o);
                    let s = [side(p[0], p[1]), side(p[1], p[2]), side(p[2], p[0])];
                    let ccw = crate::predicates::orient2d(p[0], p[1], p[2]);
                    if s.iter().all(|x| *x != ccw.reverse()) {
                        return refuse(t, "it contains the origin, where ln r is infinite (the problem is meant for a domain around a hole at the origin)");
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The solution at `p`.
    pub fn u(self, p: [f64; 2]) -> f64 {
        self.u_at(p[0], p[1])
    }
    /// `∇u` (forward dual numbers).
    pub fn grad_u(self, p: [f64; 2]) -> [f64; 2] {
        Solution::grad_u(&self, p)
    }
    /// The L2 order the theory predicts on quasi-uniform meshes of the intended domain.
    pub fn expected_l2_order(self) -> f64 {
        match self {
            Manufactured::LShapeCorner => 4.0 / 3.0,
            _ => 2.0,
        }
    }
    /// `-Δu`.
    pub fn f(self, p: [f64; 2]) -> f64 {
        Solution::f(&self, p)
    }
    /// `∇f` (third derivatives of `u`).
    pub fn grad_f(self, p: [f64; 2]) -> [f64; 2] {
        Solution::grad_f(&self, p)
    }
}

/// The polar angle of `(x, y)` in `[0, 2π)`, in any [`Elementary`] type. num-dual's `atan2`
/// divides by `x` in its derivatives (NaN on the axis `x = 0`); here the point is first rotated
/// by its own real part, `(x', y') = (x₀x + y₀y, x₀y − y₀x)`, so that `x' = r₀² > 0` and
/// `θ = θ₀ + atan(y'/x')` with every derivative finite away from the origin (`θ₀` the exact
/// angle of `(x₀, y₀)` in the rigorous type, libm's in f64).
pub fn polar_angle<D: Elementary>(x: D, y: D) -> D {
    let (x0, y0) = (x.re(), y.re());
    let t0 = D::polar_angle_of(x0, y0);
    if x0 == 0.0 && y0 == 0.0 {
        // The angle is undefined at the origin; its value is taken as 0 (u's factor r^{2/3}
        // vanishes there anyway) and its derivatives are left to the caller's factors.
        return t0;
    }
    let (cx, cy) = (D::constant(x0), D::constant(y0));
    let (xr, yr) = (x.clone() * cx.clone() + y.clone() * cy.clone(), y * cx - x * cy);
    (yr / xr).atan() + t0
}

/// A known solution `u` of `-Δu = f`, written once for every dual number over f64
/// ([`Solution::u_at`]); `f` and the gradients come from it by dual numbers. The built-in
/// problems ([`Manufactured`]) and the user's expressions ([`super::expr::Expr`]) are both.
pub trait Solution: Sync {
    /// `u(x, y)` in any [`Elementary`] type (so its derivatives and its rigorous bounds come
    /// for free).
    fn u_at<D: Elementary>(&self, x: D, y: D) -> D;
    /// A name for messages.
    fn describe(&self) -> String;
    /// `f = −Δu = −(u_xx + u_yy)` in second-order jets (never typed in by hand).
    fn f_at<D: Elementary>(&self, x: D, y: D) -> D {
        let uxx = D::second_derivative(&self.u_at(D::jet2(x.clone(), 1.0), D::jet2(y.clone(), 0.0)));
        let uyy = D::second_derivative(&self.u_at(D::jet2(x, 0.0), D::jet2(y, 1.0)));
        -(uxx + uyy)
    }
    /// `u` at `p`, in f64.
    fn u(&self, p: [f64; 2]) -> f64 {
        self.u_at(p[0], p[1])
    }
    /// `f = −Δu` at `p`, in f64.
    fn f(&self, p: [f64; 2]) -> f64 {
        self.f_at(p[0], p[1])
    }
    /// [`Solution::u`]'s f64 value with a rigorous bound on its distance from the exact `u(p)`.
    fn u_bounded(&self, p: [f64; 2]) -> Bounded<f64> {
        vouch(self.u(p), self.u_at(Bounded::exact(p[0]), Bounded::exact(p[1])))
    }
    /// [`Solution::f`]'s f64 value with a rigorous bound on its distance from the exact `−Δu(p)`.
    fn f_bounded(&self, p: [f64; 2]) -> Bounded<f64> {
        vouch(self.f(p), self.f_at(Bounded::exact(p[0]), Bounded::exact(p[1])))
    }
    /// `∇u` (forward dual numbers).
    fn grad_u(&self, p: [f64; 2]) -> [f64; 2] {
        gradient_of(|x, y| self.u_at(x, y), p)
    }
    /// `∇f` (forward dual numbers over the second-order ones: third derivatives of `u`).
    fn grad_f(&self, p: [f64; 2]) -> [f64; 2] {
        gradient_of(|x, y| self.f_at(x, y), p)
    }
    /// The Frobenius norm of `u`'s Hessian at `p`, from second-order jets along `x`, `y` and
    /// `x + y` (`u_xy` is half of the last less the first two).
    fn hessian_norm(&self, p: [f64; 2]) -> f64 {
        let along = |a: f64, b: f64| f64::second_derivative(&self.u_at(f64::jet2(p[0], a), f64::jet2(p[1], b)));
        let (uxx, uyy) = (along(1.0, 0.0), along(0.0, 1.0));
        let uxy = 0.5 * (along(1.0, 1.0) - uxx - uyy);
        (uxx * uxx + 2.0 * uxy * uxy + uyy * uyy).sqrt()
    }
    /// Whether the solution is smooth where the mesh needs it: by default, `u` finite at every
    /// vertex and `f` at every vertex a triangle uses ([`DecError::ProblemDoesNotFit`]).
    fn check_fits(&self, mesh: &LabeledMesh) -> Result<(), DecError> {
        for (t, tri) in mesh.topology.triangles().iter().enumerate() {
            for v in tri {
                let p = mesh.labels.points[v.index()];
                if !(self.u(p).is_finite() && self.f(p).is_finite()) {
                    return Err(DecError::ProblemDoesNotFit {
                        problem: self.describe(),
                        triangle: t,
                        why: format!("u or −Δu is not finite at its vertex ({}, {})", p[0], p[1]),
                    });
                }
            }
        }
        Ok(())
    }
}

/// `printed` with a bound reaching every value `rigorous` admits.
fn vouch(printed: f64, rigorous: Bounded<f64>) -> Bounded<f64> {
    let gap = (printed - rigorous.value).abs();
    let bound = (gap + rigorous.bound) * (1.0 + 4.0 * f64::EPSILON);
    Bounded { value: printed, bound: if bound.is_finite() && printed.is_finite() { bound.next_up() } else { f64::INFINITY } }
}

impl<T: Solution> Solution for &T {
    fn u_at<D: Elementary>(&self, x: D, y: D) -> D {
        (**self).u_at(x, y)
    }
    fn describe(&self) -> String {
        (**self).describe()
    }
    fn check_fits(&self, mesh: &LabeledMesh) -> Result<(), DecError> {
        (**self).check_fits(mesh)
    }
}

impl Solution for Manufactured {
    fn u_at<D: Elementary>(&self, x: D, y: D) -> D {
        Manufactured::u_at(*self, x, y)
    }
    fn describe(&self) -> String {
        serde_json::to_value(self).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_else(|| format!("{self:?}"))
    }
    fn check_fits(&self, mesh: &LabeledMesh) -> Result<(), DecError> {
        Manufactured::check_fits(*self, mesh)
    }
}

impl Solution for super::expr::Expr {
    fn u_at<D: Elementary>(&self, x: D, y: D) -> D {
        self.at(x, y)
    }
    fn describe(&self) -> String {
        format!("u = {self}")
    }
}

/// A built-in problem or the user's expression: what `poisson` solves.
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// One of the built-in manufactured solutions.
    Builtin(Manufactured),
    /// The user's expression for `u`.
    Expr(super::expr::Expr),
}

/// A built-in problem by its name (`"sin-sin"`), an expression as `"u = EXPR"`: the strings
/// the CLI prints, so a JSON report says which problem it measured.
impl Serialize for Problem {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.describe())
    }
}

impl Solution for Problem {
    fn u_at<D: Elementary>(&self, x: D, y: D) -> D {
        match self {
            Problem::Builtin(m) => m.u_at(x, y),
            Problem::Expr(e) => e.at(x, y),
        }
    }
    fn describe(&self) -> String {
        match self {
            Problem::Builtin(m) => Solution::describe(m),
            Problem::Expr(e) => Solution::describe(e),
        }
    }
    fn check_fits(&self, mesh: &LabeledMesh) -> Result<(), DecError> {
        match self {
            Problem::Builtin(m) => Solution::check_fits(m, mesh),
            Problem::Expr(e) => Solution::check_fits(e, mesh),
        }
    }
}

/// The spacing `h ∝ |∇²u|^{−γ}` at each vertex. `γ = 1/3` equidistributes the
/// piecewise-linear interpolation error of `u` in L2: a triangle of size `h` where the Hessian
/// is `H` contributes about `|H|² h⁶` to `∫ (Πu − u)²`, and minimizing `∫ |H|² h⁴` at a
/// fixed vertex count `∫ h⁻² ∝ N` gives `h ∝ |H|^{−1/3}` (Lagrange: `4|H|²h³ = 2λh⁻³`; the
/// isotropic a-priori spacing of mesh adaptation). Clamped to a factor 4 either side of the
/// median, so that a vanishing Hessian (a saddle of `sin x sin y`) or a singular one (the
/// L's corner) does not empty or crowd a region; a non-finite Hessian counts as the largest.
/// The spacing is relative: its scale does not matter to a density-weighted smoother.
pub fn hessian_graded_spacing(mesh: &LabeledMesh, problem: &impl Solution, gamma: f64) -> Vec<f64> {
    let raw: Vec<f64> = mesh
        .labels
        .points
        .iter()
        .map(|&p| {
            let h = problem.hessian_norm(p);
            if h.is_finite() { h.powf(-gamma) } else { 0.0 }
        })
        .collect();
    let mut sorted: Vec<f64> = raw.iter().copied().filter(|h| h.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().filter(|m| *m > 0.0).unwrap_or(1.0);
    raw.iter().map(|&h| if h.is_finite() { h.clamp(median / 4.0, 4.0 * median) } else { 4.0 * median }).collect()
}

/// `∇g(p)` of a function written once for every dual number, by two forward passes.
fn gradient_of(g: impl Fn(Dual64, Dual64) -> Dual64, p: [f64; 2]) -> [f64; 2] {
    let (x, y) = (Dual64::from_re(p[0]), Dual64::from_re(p[1]));
    [g(x.derivative(), y).eps, g(x, y.derivative()).eps]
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
    /// `sqrt(∫_Ω (Π u_h − u)²)`: the error of the piecewise-linear interpolant of the nodal
    /// values over the whole domain ([`field_l2_squared`]), interpolation error included.
    pub l2_field: f64,
    /// Interior vertices with `⋆0 ≤ 0`.
    pub nonpositive_star0_interior: usize,
}

/// The error `e_v = u_h(v) − u(v)` of the DEC solution `u_h` against `problem`'s `u`, in the
/// norms of [`ErrorNorms`].
pub fn error_norms(mesh: &LabeledMesh, stars: &HodgeStars<f64>, u_h: &[f64], problem: impl Solution) -> ErrorNorms {
    let mut max = 0.0f64;
    let sums = norm_sums(mesh, &stars.star0, u_h, &problem, |e: &f64| max = max.max(e.abs()));
    ErrorNorms {
        l2: (sums.nonpositive_star0_interior == 0 && sums.weighted >= 0.0).then(|| sums.weighted.sqrt()),
        l2_abs: sums.abs_weighted.sqrt(),
        max,
        l2_field: sums.field.sqrt(),
        nonpositive_star0_interior: sums.nonpositive_star0_interior,
    }
}

/// The sums whose square roots are the [`ErrorNorms`], in any scalar: `f64` for the norms,
/// [`Bounded`](crate::energy::Bounded) for their rigorous bounds ([`super::certify`]), by the
/// same operations in the same order (so the same values).
pub(crate) struct NormSums<S> {
    /// `Σ_v ⋆0(v) e_v²`.
    pub weighted: S,
    /// `Σ_v |⋆0(v)| e_v²`.
    pub abs_weighted: S,
    /// `∫_Ω (Π u_h − u)²` by [`field_l2_squared`]'s rule.
    pub field: S,
    /// Interior vertices whose `⋆0 > 0` is not certain.
    pub nonpositive_star0_interior: usize,
}

/// A scalar the error norms are summed in, with the known solution's value in it: `f64` as the
/// f64 path evaluates `u`, [`Bounded`] with a rigorous bound on the distance to the exact `u`.
pub(crate) trait NormScalar: Scalar + Send + Sync {
    /// `u(p)`.
    fn solution_at(problem: &impl Solution, p: [f64; 2]) -> Self;
}

impl NormScalar for f64 {
    fn solution_at(problem: &impl Solution, p: [f64; 2]) -> f64 {
        problem.u(p)
    }
}

impl NormScalar for Bounded<f64> {
    fn solution_at(problem: &impl Solution, p: [f64; 2]) -> Bounded<f64> {
        problem.u_bounded(p)
    }
}

/// [`NormSums`] of `u_h` (one value per vertex), calling `each_error` with every `e_v`.
pub(crate) fn norm_sums<S: NormScalar>(mesh: &LabeledMesh, star0: &[S], u_h: &[S], problem: &impl Solution, mut each_error: impl FnMut(&S)) -> NormSums<S> {
    let boundary = mesh.topology.boundary_vertex_mask();
    let mut referenced = vec![false; mesh.n_vertices()];
    for tri in mesh.topology.triangles() {
        for v in tri {
            referenced[v.index()] = true;
        }
    }
    use rayon::prelude::*;
    // The exact solution at the vertices in parallel (in the rigorous type it is the costly
    // part); the sums below stay sequential, in vertex order, so the bits do not depend on the
    // thread count.
    let reference: Vec<Option<S>> = mesh.labels.points.par_iter().enumerate().map(|(v, p)| referenced[v].then(|| S::solution_at(problem, *p))).collect();
    let (mut weighted, mut abs_weighted, mut bad) = (S::zero(), S::zero(), 0usize);
    for (v, u) in reference.into_iter().enumerate() {
        let Some(u) = u else {
            continue; // a hidden vertex carries no value
        };
        let e = u_h[v].clone() - u;
        let a = &star0[v];
        if !boundary[v] && !(a.sign() == std::cmp::Ordering::Greater && a.sign_is_certain()) {
            bad += 1;
        }
        weighted = weighted + a.clone() * e.clone() * e.clone();
        abs_weighted = abs_weighted + a.abs_value() * e.clone() * e.clone();
        each_error(&e);
    }
    NormSums { weighted, abs_weighted, field: field_sum(mesh, u_h, problem), nonpositive_star0_interior: bad }
}

/// Radon's 7-point rule, exact for degree 5 on a triangle: barycentric coordinates and weights
/// (summing to 1; multiply by the area).
pub fn radon7() -> [([f64; 3], f64); 7] {
    let s = 15f64.sqrt();
    let (a, b) = ((6.0 - s) / 21.0, (6.0 + s) / 21.0);
    let (wa, wb) = ((155.0 - s) / 1200.0, (155.0 + s) / 1200.0);
    [
        ([1.0 / 3.0; 3], 9.0 / 40.0),
        ([a, a, 1.0 - 2.0 * a], wa),
        ([a, 1.0 - 2.0 * a, a], wa),
        ([1.0 - 2.0 * a, a, a], wa),
        ([b, b, 1.0 - 2.0 * b], wb),
        ([b, 1.0 - 2.0 * b, b], wb),
        ([1.0 - 2.0 * b, b, b], wb),
    ]
}

/// One triangle's `∫ (Π u_h − u)²` and its derivatives by the three nodal values and the
/// three positions (nodal values held; a boundary vertex's value is `u(x)` and moves with it).
fn field_triangle(p: [[f64; 2]; 3], u: [f64; 3], problem: &impl Solution, boundary: [bool; 3]) -> (f64, [f64; 3], [[f64; 2]; 3]) {
    let a2 = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    let area = 0.5 * a2.abs();
    let (mut e, mut du, mut dx) = (0.0, [0.0; 3], [[0.0; 2]; 3]);
    for (l, w) in radon7() {
        let y = [0, 1].map(|c| l[0] * p[0][c] + l[1] * p[1][c] + l[2] * p[2][c]);
        let r = l[0] * u[0] + l[1] * u[1] + l[2] * u[2] - problem.u(y);
        let gu = problem.grad_u(y);
        e += w * r * r;
        for k in 0..3 {
            du[k] += area * w * 2.0 * r * l[k];
            for c in 0..2 {
                dx[k][c] -= area * w * 2.0 * r * gu[c] * l[k];
            }
        }
    }
    // ∂|A|/∂x_k: half of ∂(2A)/∂x_k = (y_{k+1} − y_{k+2}, x_{k+2} − x_{k+1}), with A's sign.
    let sign = a2.signum();
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        dx[k][0] += 0.5 * sign * (p[i][1] - p[j][1]) * e;
        dx[k][1] += 0.5 * sign * (p[j][0] - p[i][0]) * e;
        if boundary[k] {
            let g = problem.grad_u(p[k]);
            dx[k][0] += du[k] * g[0];
            dx[k][1] += du[k] * g[1];
        }
    }
    (area * e, du, dx)
}

/// `∫_Ω (Π u_h − u)²`: the squared L2 norm of the piecewise-linear interpolant's error, Radon's
/// degree-5 rule in each triangle (its f64 nodes and weights, `u` at the f64 quadrature
/// points), summed in triangle order.
pub fn field_l2_squared(mesh: &LabeledMesh, u_nodal: &[f64], problem: impl Solution) -> f64 {
    field_sum(mesh, u_nodal, &problem)
}

/// [`field_l2_squared`] in any [`NormScalar`] (the nodal values and `u` in it; the quadrature
/// points are f64 data). The same operations as [`field_triangle`]'s value.
fn field_sum<S: NormScalar>(mesh: &LabeledMesh, u_nodal: &[S], problem: &impl Solution) -> S {
    use rayon::prelude::*;
    let rule = radon7();
    // Each triangle's part in parallel, summed in triangle order: the same bits on any thread count.
    let parts: Vec<S> = mesh.topology.triangles().par_iter().map(|t| {
        let p = t.map(|v| mesh.labels.points[v.index()]);
        let c = |k: usize, axis: usize| S::from_f64(p[k][axis]);
        let a2 = (c(1, 0) - c(0, 0)) * (c(2, 1) - c(0, 1)) - (c(1, 1) - c(0, 1)) * (c(2, 0) - c(0, 0));
        let area = S::from_f64(0.5) * a2.abs_value();
        let u = t.map(|v| &u_nodal[v.index()]);
        let e = rule.iter().fold(S::zero(), |e, (l, w)| {
            let y = [0, 1].map(|c| l[0] * p[0][c] + l[1] * p[1][c] + l[2] * p[2][c]);
            let r = S::from_f64(l[0]) * u[0].clone() + S::from_f64(l[1]) * u[1].clone() + S::from_f64(l[2]) * u[2].clone() - S::solution_at(problem, y);
            e + S::from_f64(*w) * r.clone() * r
        });
        area * e
    }).collect();
    parts.into_iter().fold(S::zero(), |sum, part| sum + part)
}

/// The derivatives of [`field_l2_squared`] by every nodal value and (explicitly) every
/// position: per triangle in parallel, summed into the vertices in triangle order.
pub fn field_derivatives(mesh: &LabeledMesh, u_nodal: &[f64], problem: impl Solution, boundary: &[bool]) -> (Vec<f64>, Vec<[f64; 2]>) {
    use rayon::prelude::*;
    let tris = mesh.topology.triangles();
    let local: Vec<_> = tris
        .par_iter()
        .map(|t| {
            let p = t.map(|v| mesh.labels.points[v.index()]);
            field_triangle(p, t.map(|v| u_nodal[v.index()]), &problem, t.map(|v| boundary[v.index()]))
        })
        .collect();
    let n = mesh.n_vertices();
    let (mut du, mut dx) = (vec![0.0; n], vec![[0.0; 2]; n]);
    for (t, (_, a, b)) in tris.iter().zip(&local) {
        for k in 0..3 {
            let v = t[k].index();
            du[v] += a[k];
            dx[v][0] += b[k][0];
            dx[v][1] += b[k][1];
        }
    }
    (du, dx)
}

/// The error of DEC's Poisson solve of `problem` on `mesh`: the stars (refused when not finite),
/// the checked solve ([`solve_manufactured`]), the norms.
pub fn manufactured_error(mesh: &LabeledMesh, problem: impl Solution) -> Result<ErrorNorms, DecError> {
    problem.check_fits(mesh)?;
    let stars = super::stars::finite_hodge_stars(mesh)?;
    let sol = solve_manufactured(mesh, &stars, &problem)?;
    Ok(error_norms(mesh, &stars, &sol.u, &problem))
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

/// One level of a convergence study.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ConvergenceRow {
    /// Grid cells per side.
    pub n: usize,
    /// `1/n`.
    pub h: f64,
    /// The mesh's vertices.
    pub n_vertices: usize,
    /// The errors at this level.
    pub norms: ErrorNorms,
}

/// A convergence study: the errors level by level and the fitted orders.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConvergenceReport {
    /// The problem solved.
    pub problem: Manufactured,
    /// The grids' jitter.
    pub jitter: f64,
    /// The jitter's seed.
    pub seed: u64,
    /// Every level.
    pub rows: Vec<ConvergenceRow>,
    /// Least-squares slope of `log(error)` against `log(h)`.
    pub order_l2: f64,
    /// The same for the max error.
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
