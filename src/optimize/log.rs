//! The per-iteration log every method writes: one [`IterRow`] per iteration, as CSV and JSON,
//! mesh-quality columns, and the energy-against-iteration picture.
//!
//! ```
//! use hotmesh::optimize::log::{angles, to_csv, CSV_HEADER};
//! let mesh = hotmesh::dec::unit_square_mesh(4, 0.0, 1);
//! let a = angles(&mesh);
//! assert_eq!(a.inverted, 0);
//! assert!((a.min_deg - 45.0).abs() < 1e-9 && (a.max_deg - 90.0).abs() < 1e-9); // right isosceles triangles
//! assert!(a.min_bound < 1e-12 && a.max_bound < 1e-12); // rigorous: |min_deg − θ*| ≤ min_bound
//! assert!(to_csv(&[]).starts_with(CSV_HEADER));
//! ```

use crate::mesh::LabeledMesh;
use crate::predicates::orient2d;
use serde::Serialize;
use std::cmp::Ordering;
use std::fmt::Write;

/// One iteration of any method. Energies are the method's objective (★-HOT of its spec);
/// `trial` is `f(M')`, the objective of the moved labels on the old connectivity (the
/// extrapolation \[H\]'s loop sees), `after` is `E(M'')` on the re-triangulated mesh.
///
/// Two kinds of column: **claims about a mesh** (`energy`, `trial`, `after`, the angles, the
/// counts), each exact or with a rigorous bound (`*_bound`), and **traces of the optimizer**
/// (`step_x`, `step_w`, `grad_norm`, `max_move`, `wall_s`): the f64 numbers that steered the
/// step, exact as a record of what it did, not approximations of a property of the mesh.
#[derive(Clone, Debug, Default, Serialize)]
pub struct IterRow {
    /// The stage that made the row: "hot", "nsh", "lloyd", "odt" (nsh's warm start is logged
    /// under the smoother's name).
    pub stage: String,
    /// The iteration within its stage, from 0.
    pub iter: usize,
    /// `E(M)`: the objective at the start of the iteration.
    pub energy: f64,
    /// `f(M')` of the last step of the iteration.
    pub trial: f64,
    /// `E(M'')`: the objective at the end of the iteration.
    pub after: f64,
    /// Edge flips of the re-triangulation.
    pub flips: usize,
    /// nsh's collapse moves accepted (a vertex removed and re-inserted elsewhere).
    pub collapses: usize,
    /// Vertices removed (only when the count may change).
    pub removals: usize,
    /// Vertices inserted.
    pub insertions: usize,
    /// Accepted step lengths of the position and weight line searches (0: no step).
    pub step_x: f64,
    /// See `step_x`.
    pub step_w: f64,
    /// Which line-search rule accepted the position step: "strong-wolfe", "armijo", "none",
    /// or "smoother" (Lloyd/ODT take no line search).
    pub search: String,
    /// `‖∇E‖₂` of the f64 gradient the iteration stepped along (free variables, positions and
    /// weights, at its start): a trace, not a bound on the exact gradient.
    pub grad_norm: f64,
    /// Largest vertex move of the iteration, in mean edge lengths (a trace: the f64 step's).
    pub max_move: f64,
    /// The smallest angle of the mesh after the iteration, in degrees.
    pub min_angle_deg: f64,
    /// The largest.
    pub max_angle_deg: f64,
    /// A rigorous bound on `min_angle_deg` against the exact smallest angle ([`Angles`]).
    pub min_angle_bound: f64,
    /// Likewise for `max_angle_deg`.
    pub max_angle_bound: f64,
    /// Clockwise or flat triangles after it.
    pub inverted: usize,
    /// Hidden (unreferenced) vertices after it.
    pub hidden: usize,
    /// The vertex count after it.
    pub vertices: usize,
    /// Seconds since the method started.
    pub wall_s: f64,
    /// A rigorous bound on `|after − E*(M'')|`, `E*` the exact energy of the iteration's mesh
    /// ([`energy_bound`]); `None` where the objective has no bounded evaluation (a sizing-weighted
    /// energy, the DEC error). `energy` is the previous row's `after`, so it has that row's bound.
    pub after_bound: Option<f64>,
    /// A rigorous bound on `trial` against the exact value of what it evaluates (the objective,
    /// or the plain energy for `E_RT`'s `f(M')`), where that has a bounded evaluation.
    pub trial_bound: Option<f64>,
}

impl IterRow {
    /// Sets the angle columns (values and bounds) and the inverted count from [`angles`].
    pub fn with_angles(mut self, a: Angles) -> IterRow {
        self.min_angle_deg = a.min_deg;
        self.max_angle_deg = a.max_deg;
        self.min_angle_bound = a.min_bound;
        self.max_angle_bound = a.max_bound;
        self.inverted = a.inverted;
        self
    }
}

/// A rigorous bound on `|value − E*(mesh)|`: `value` is what the optimizer computed (its
/// gradient pass's sum), `E*` the exact objective: the energy `spec`, or with `density` the
/// sizing-weighted `Σ_Δ ρ(c_Δ) E_Δ`, `ρ` taken as the f64 data it is at the f64 centroid
/// `c_Δ`. The objective is summed again in [`Bounded`](crate::energy::Bounded) arithmetic from
/// the f64 bounded evaluation's per-triangle values and bounds; the bound is that sum's bound
/// plus the distance between the two f64 values. `None` when the evaluation fails or bounds
/// nothing.
pub fn energy_bound(mesh: &LabeledMesh, spec: &crate::energy::EnergySpec, density: Option<&dyn Fn([f64; 2]) -> f64>, value: f64) -> Option<f64> {
    use crate::energy::Bounded;
    use crate::scalar::Scalar;
    let (computed, bound) = match density {
        None => bounded_energy(mesh, spec)?,
        Some(rho) => {
            let evaluated = crate::energy::evaluate(mesh, spec, crate::energy::Precision::F64).ok()?;
            if evaluated.per_triangle.len() != mesh.topology.n_triangles() {
                return None;
            }
            let sum = mesh.topology.triangle_ids().zip(evaluated.per_triangle.iter().zip(&evaluated.per_triangle_bound)).fold(
                Bounded::<f64>::zero(),
                |sum, (t, (&value, &bound))| {
                    let p = mesh.topology.triangle(t).map(|v| mesh.point(v));
                    let centroid = [0, 1].map(|c| (p[0][c] + p[1][c] + p[2][c]) / 3.0);
                    sum + Bounded::from_f64(rho(centroid)) * Bounded { value, bound }
                },
            );
            (sum.value, sum.f64_error_bound())
        }
    };
    let bound = (bound + (value - computed).abs()).next_up();
    bound.is_finite().then_some(bound)
}

/// How many iterations `rows` stand for ([`iterations_since`] summed).
pub fn iterations_run(rows: &[IterRow]) -> usize {
    let mut before: Option<(&str, usize)> = None;
    rows.iter()
        .map(|r| {
            let since = iterations_since(before, r);
            before = Some((&r.stage, r.iter));
            since
        })
        .sum()
}

/// How many iterations `row` stands for, after the row `before` (its stage and iteration). A
/// row says which iteration of its stage it is, and a smoother run with `log_every` above 1
/// makes no row for the others: a row counts the iterations since its stage's row before it,
/// or all of them up to it, from 0, where its stage starts (again).
pub fn iterations_since(before: Option<(&str, usize)>, row: &IterRow) -> usize {
    match before {
        Some((stage, iter)) if stage == row.stage && row.iter > iter => row.iter - iter,
        _ => row.iter + 1,
    }
}

/// The extreme interior angles of a mesh, with rigorous bounds ([`angles`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Angles {
    /// The smallest angle of the counter-clockwise triangles, in degrees (180 when there are none).
    pub min_deg: f64,
    /// The largest (0 when there are none).
    pub max_deg: f64,
    /// A rigorous bound on `|min_deg − θ*|`, `θ*` the exact smallest angle of the mesh's f64
    /// coordinates (about `1e-13` degrees: see [`angles`] for why it holds).
    pub min_bound: f64,
    /// Likewise for `max_deg`.
    pub max_bound: f64,
    /// Clockwise or flat triangles (exact orientation), left out of the extremes.
    pub inverted: usize,
}

/// The energy `spec` of `mesh` in f64 with its rigorous bound (the bounded f64 pass, one pass for
/// both), or `None` where that evaluation fails or its bound is not finite.
pub fn bounded_energy(mesh: &LabeledMesh, spec: &crate::energy::EnergySpec) -> Option<(f64, f64)> {
    let e = crate::energy::evaluate_with(mesh, spec, crate::energy::Precision::F64, crate::energy::Parts::Total).ok()?;
    e.error_bound.is_finite().then_some((e.value, e.error_bound))
}

/// Smallest and largest interior angle, with rigorous bounds, and the number of clockwise or
/// flat triangles.
///
/// **Why the bound holds.** At a corner with f64 edge vectors `u`, `v` (rounded differences of
/// the f64 points, scaled by a power of two into a safe range, [`scaled_edges`]), the f64
/// `(cross, dot)` is within `√2 (3ε + O(ε²)) |U||V|` of the exact `(X, D)` (each of `X`, `D` is
/// within `(3ε + O(ε²))` of `|U₀V₁| + |U₁V₀| ≤ |U||V|`, Cauchy–Schwarz), and `|(X, D)| = |U||V|`
/// exactly (Lagrange's identity). So the angle `θ̃ = atan2(cross, dot)` of the f64 pair is within
/// `asin(4.25ε) < 5ε` radians of the exact angle: a bound in angle space that does not depend
/// on the corner's shape. The extremes are found by comparing f64 cotangents `dot/cross` (one
/// division per corner, no atan2); the winner's `θ̃` is within `ε` of the smallest `θ̃` (a
/// relative rounding of the cotangent moves its angle by at most `ε/2`). So the exact smallest
/// angle lies in `[θ̃_w − 6ε, θ̃_w + 5ε]`, with `θ̃_w` from MPFR's correctly rounded `atan2` of
/// the winner's f64 pair; likewise the largest. Corners outside the argument's range (an
/// f64 `cross ≤ 0` in a counter-clockwise triangle, i.e. flat within rounding, or edge lengths
/// far outside f64's comfortable range) take their exact cotangent in rationals instead
/// ([`exact_cot_interval`]). The printed value is the winner's libm `atan2`; its bound is its
/// distance to the far end of the interval, so libm's own accuracy is not trusted.
///
/// `min`/`max` and the tie-breaking (by the corner's own numbers) are exact, so the values and
/// bounds are the same on any number of threads.
pub fn angles(mesh: &LabeledMesh) -> Angles {
    use rayon::prelude::*;
    /// The winners over a set of corners, and the exact cotangent intervals' extremes over
    /// those of its corners that the f64 argument does not cover.
    #[derive(Clone, Copy)]
    struct Extremes {
        sharpest: Option<Corner>,
        bluntest: Option<Corner>,
        /// `max lo`, `max hi` over the exceptional corners' cotangent intervals.
        max_cot: [f64; 2],
        /// `min lo`, `min hi`.
        min_cot: [f64; 2],
        /// How many corners are exceptional.
        exceptional: usize,
        inverted: usize,
    }
    let none = Extremes { sharpest: None, bluntest: None, max_cot: [f64::NEG_INFINITY; 2], min_cot: [f64::INFINITY; 2], exceptional: 0, inverted: 0 };
    let merge = |x: Extremes, y: Extremes| Extremes {
        sharpest: keep(x.sharpest, y.sharpest, Ordering::Greater),
        bluntest: keep(x.bluntest, y.bluntest, Ordering::Less),
        max_cot: [x.max_cot[0].max(y.max_cot[0]), x.max_cot[1].max(y.max_cot[1])],
        min_cot: [x.min_cot[0].min(y.min_cot[0]), x.min_cot[1].min(y.min_cot[1])],
        exceptional: x.exceptional + y.exceptional,
        inverted: x.inverted + y.inverted,
    };
    // Each thread folds its triangles into one running `Extremes` (merging a whole record
    // per triangle cost as much as the corners themselves).
    let add = |mut e: Extremes, tri: &[crate::mesh::VertexId; 3]| {
        let p = tri.map(|v| mesh.point(v));
        if orient2d(p[0], p[1], p[2]) != Ordering::Greater {
            e.inverted += 1;
            return e;
        }
        for k in 0..3 {
            let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            if let Some((u, v)) = scaled_edges([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]) {
                let (cross, dot) = (u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]);
                if cross > 0.0 {
                    let c = Some(Corner { cot: dot / cross, cross, dot });
                    e.sharpest = keep(e.sharpest, c, Ordering::Greater);
                    e.bluntest = keep(e.bluntest, c, Ordering::Less);
                    continue;
                }
            }
            let [lo, hi] = exact_cot_interval(a, b, c);
            e.max_cot = [e.max_cot[0].max(lo), e.max_cot[1].max(hi)];
            e.min_cot = [e.min_cot[0].min(lo), e.min_cot[1].min(hi)];
            e.exceptional += 1;
        }
        e
    };
    let all = mesh.topology.triangles().par_iter().with_min_len(4096).fold(|| none, add).reduce(|| none, merge);
    // The smallest angle: from the sharpest f64 corner's interval and, read backwards (the
    // angle decreases in the cotangent), the exceptional corners' largest cotangent.
    let others = |cot: [f64; 2]| (all.exceptional > 0).then(|| [angle_of_cot_deg(cot[1], Round::Down), angle_of_cot_deg(cot[0], Round::Up)]);
    let min = extreme_angle(all.sharpest, others(all.max_cot), f64::min, 180.0);
    let max = extreme_angle(all.bluntest, others(all.min_cot), f64::max, 0.0);
    Angles { min_deg: min.0, max_deg: max.0, min_bound: min.1, max_bound: max.1, inverted: all.inverted }
}

use rug::float::Round;
use rug::Float;

/// An angle for people: two decimals, with its bound where that reaches a tenth of the last
/// digit, and a plain statement where there is none (a triangle flat within rounding).
pub fn degrees_text(value: f64, bound: f64) -> String {
    if bound <= 1e-3 {
        format!("{value:.2}°")
    } else if bound.is_finite() {
        format!("{value:.2}° (±{}°)", crate::energy::rounded_up(bound, 1))
    } else {
        format!("{value:.2}° (not vouched for)")
    }
}

/// A corner of a counter-clockwise triangle as [`angles`] compares them.
#[derive(Clone, Copy)]
struct Corner {
    /// `dot / cross`, in f64.
    cot: f64,
    /// The f64 cross product of the corner's (scaled) edge vectors, `> 0`.
    cross: f64,
    /// Their f64 dot product.
    dot: f64,
}

/// Of two corners, `x` unless `y` is strictly further in direction `wins` of [`Corner::order`]
/// (`Greater`: the sharper corner, `Less`: the blunter), so ties keep the first and the winner
/// does not depend on how the corners were split between threads.
#[inline(always)]
fn keep(x: Option<Corner>, y: Option<Corner>, wins: Ordering) -> Option<Corner> {
    match (x, y) {
        (Some(a), Some(b)) => {
            // Distinct cotangents decide with one comparison; the full order only on a tie.
            let beats = if a.cot != b.cot { b.cot.partial_cmp(&a.cot) == Some(wins) } else { b.order(&a) == wins };
            Some(if beats { b } else { a })
        }
        (x, None) => x,
        (None, y) => y,
    }
}

impl Corner {
    /// The total order the extremes are taken in: by cotangent, then by the f64 pair itself.
    fn order(&self, other: &Corner) -> Ordering {
        self.cot.total_cmp(&other.cot).then(self.cross.total_cmp(&other.cross)).then(self.dot.total_cmp(&other.dot))
    }
}

/// One extreme angle in degrees and its bound: the f64 winner's interval `[θ̃ − 6ε, θ̃ + 5ε]`
/// (radians, see [`angles`]) joined end by end by `join` (`min` for the smallest angle, `max`
/// for the largest) with the exceptional corners' interval `others`, if any. `empty` when there
/// is no counter-clockwise corner at all (a convention, bound 0).
fn extreme_angle(winner: Option<Corner>, others: Option<[f64; 2]>, join: fn(f64, f64) -> f64, empty: f64) -> (f64, f64) {
    let (value, interval) = match (winner, others) {
        (Some(w), _) => {
            let theta = Float::with_val(128, w.cross).atan2(&Float::with_val(128, w.dot));
            let eps = f64::EPSILON / 2.0;
            let lo = radians_to_deg(Float::with_val(128, &theta - 6.0 * eps), Round::Down);
            let hi = radians_to_deg(Float::with_val(128, &theta + 5.0 * eps), Round::Up);
            let interval = others.map_or([lo, hi], |o| [join(lo, o[0]), join(hi, o[1])]);
            (w.cross.atan2(w.dot).to_degrees(), interval)
        }
        (None, Some(o)) => (o[0], o),
        (None, None) => return (empty, 0.0),
    };
    let bound = (value - interval[0]).max(interval[1] - value).next_up();
    (value, if bound.is_nan() { f64::INFINITY } else { bound })
}

/// The edge vectors of a corner, scaled by a power of two (exactly: the scaled components stay
/// normal or are the exact subnormal ones they were, up to `2⁻¹⁰⁷⁵` where `2⁻⁶⁰⁰` pushes one
/// below the normal range) so that their largest component is in `[2⁻³⁰⁰, 2³⁰⁰]`; `None`
/// unless each vector's largest component then lies in `[2⁻⁴⁰⁰, 2⁴⁰⁰]`. In that range no product
/// overflows, and underflow in a product or a scaled component is below `2⁻²⁰⁰ ε` of `|u||v|`,
/// which the spare in [`angles`]' `5ε` covers. The angle does not depend on the scale.
fn scaled_edges(u: [f64; 2], v: [f64; 2]) -> Option<([f64; 2], [f64; 2])> {
    let big = |w: [f64; 2]| w[0].abs().max(w[1].abs());
    let m = big(u).max(big(v));
    let (u, v) = if m < 2f64.powi(-300) {
        let s = 2f64.powi(600);
        (u.map(|x| x * s), v.map(|x| x * s))
    } else if m > 2f64.powi(300) {
        let s = 2f64.powi(-600);
        (u.map(|x| x * s), v.map(|x| x * s))
    } else {
        (u, v)
    };
    let safe = |w: [f64; 2]| (2f64.powi(-400)..=2f64.powi(400)).contains(&big(w));
    (safe(u) && safe(v)).then_some((u, v))
}

/// The exact cotangent of the corner `a` of `(a, b, c)`, in rationals from the f64 points;
/// `None` where the corner is clockwise or flat (exactly).
fn exact_cot(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<rug::Rational> {
    use rug::Rational;
    let q = |x: f64| Rational::from_f64(x).unwrap_or_default(); // finite: the mesh's labels are
    let (u, v) = ([q(b[0]) - q(a[0]), q(b[1]) - q(a[1])], [q(c[0]) - q(a[0]), q(c[1]) - q(a[1])]);
    let cross = Rational::from(&u[0] * &v[1]) - Rational::from(&u[1] * &v[0]);
    let dot = Rational::from(&u[0] * &v[0]) + Rational::from(&u[1] * &v[1]);
    (cross > 0).then(|| dot / cross)
}

/// [`exact_cot`] rounded outward to f64: the rare corners outside the f64 argument of [`angles`].
fn exact_cot_interval(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 2] {
    // `None` is not reached: the triangle passed the exact orientation test.
    let Some(cot) = exact_cot(a, b, c) else { return [f64::NEG_INFINITY, f64::INFINITY] };
    let round = |r: Round| Float::with_val_round(64, &cot, r).0.to_f64_round(r);
    [round(Round::Down), round(Round::Up)]
}

/// The exact smallest and largest angle of the counter-clockwise triangles, in degrees to 200
/// bits (`None` when there are none): every corner's cotangent in exact rationals, the extremes
/// through MPFR's `atan2`. Slow; the ground truth that the tests and the command-level fuzz
/// target check [`angles`] against.
pub fn exact_extreme_angles(mesh: &LabeledMesh) -> Option<[Float; 2]> {
    let cots: Vec<rug::Rational> = mesh
        .topology
        .triangles()
        .iter()
        .flat_map(|tri| {
            let p = tri.map(|v| mesh.point(v));
            (0..3).filter_map(move |k| exact_cot(p[k], p[(k + 1) % 3], p[(k + 2) % 3]))
        })
        .collect();
    let deg = |c: &rug::Rational| {
        let rad = Float::with_val(200, 1).atan2(&Float::with_val(200, c));
        rad * 180u32 / Float::with_val(200, rug::float::Constant::Pi)
    };
    Some([deg(cots.iter().max()?), deg(cots.iter().min()?)])
}

/// `atan2(1, cot)` in degrees (the angle of cotangent `cot`, in `[0°, 180°]`), rounded in the
/// direction `round` ([`radians_to_deg`]).
fn angle_of_cot_deg(cot: f64, round: Round) -> f64 {
    radians_to_deg(Float::with_val(128, 1).atan2(&Float::with_val(128, cot)), round)
}

/// `radians` (a 128-bit MPFR value, correctly rounded) in degrees, rounded in the direction
/// `round`: times `180/π` at 128 bits, then one f64 step further that way for the 128-bit
/// roundings; clamped to `[0°, 180°]`, where every interior angle lies.
fn radians_to_deg(radians: Float, round: Round) -> f64 {
    let degrees = radians * 180u32 / Float::with_val(128, rug::float::Constant::Pi);
    let d = degrees.to_f64_round(round);
    match round {
        Round::Down => d.next_down().max(0.0),
        _ => d.next_up().min(180.0),
    }
}

/// The columns of [`to_csv`].
pub const CSV_HEADER: &str = "stage,iter,energy,trial,after,flips,collapses,removals,insertions,step_x,step_w,search,grad_norm,max_move,min_angle_deg,max_angle_deg,inverted,hidden,vertices,wall_s,after_bound,trial_bound,min_angle_bound,max_angle_bound";

/// The rows as CSV with [`CSV_HEADER`], numbers in full precision.
pub fn to_csv(rows: &[IterRow]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{:e},{:e},{:e},{},{},{},{},{:e},{:e},{},{:e},{:e},{},{},{},{},{},{},{},{},{:e},{:e}",
            r.stage,
            r.iter,
            r.energy,
            r.trial,
            r.after,
            r.flips,
            r.collapses,
            r.removals,
            r.insertions,
            r.step_x,
            r.step_w,
            r.search,
            r.grad_norm,
            r.max_move,
            r.min_angle_deg,
            r.max_angle_deg,
            r.inverted,
            r.hidden,
            r.vertices,
            r.wall_s,
            r.after_bound.map_or(String::new(), |b| format!("{b:e}")),
            r.trial_bound.map_or(String::new(), |b| format!("{b:e}")),
            r.min_angle_bound,
            r.max_angle_bound
        );
    }
    s
}

/// Equality of everything but the wall time: the same run on another machine or thread count
/// is the same result.
impl PartialEq for IterRow {
    fn eq(&self, o: &Self) -> bool {
        let mut a = self.clone();
        a.wall_s = o.wall_s;
        let key = |r: &IterRow| serde_json::to_string(r).unwrap_or_default();
        key(&a) == key(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};
    use rug::Float;

    fn covers(value: f64, bound: f64, exact: &Float) -> bool {
        if bound == f64::INFINITY {
            return true;
        }
        let gap = Float::with_val(200, exact - value).abs();
        gap <= bound
    }

    /// Jittered grids at every scale the input allows (products that underflow at 1e-160 and
    /// 1e-310, that overflow at 1e160), and needles and caps down to relative heights of 1e-15:
    /// the exact extremes are always within the bounds, and the bounds are tight.
    #[test]
    fn the_bounds_cover_the_exact_extreme_angles() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut tight = 0;
        for case in 0..60 {
            let base = crate::dec::unit_square_mesh(4 + case % 5, 0.45, case as u64);
            let scale = [1.0, 1e-160, 1e160, 3.7e-5, 1e10, 1e-310][case % 6];
            let offset = [0.0, 0.0, 0.0, 1e3, -2.5e7, 0.0][case % 6];
            let mut points: Vec<[f64; 2]> = base.labels.points.iter().map(|p| p.map(|c| c * scale + offset)).collect();
            let triangles: Vec<[usize; 3]> = base.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect();
            if case % 3 == 0 {
                // A needle or cap: one vertex pushed almost onto the line of its neighbours.
                let t = triangles[rng.random_range(0..triangles.len())];
                let h = 10f64.powi(-rng.random_range(3..16)) * scale;
                let [a, b] = [points[t[0]], points[t[1]]];
                let s: f64 = if case % 2 == 0 { rng.random_range(0.2..0.8) } else { rng.random_range(1.2..3.0) };
                points[t[2]] = [a[0] + s * (b[0] - a[0]) - h * (b[1] - a[1]) / scale, a[1] + s * (b[1] - a[1]) + h * (b[0] - a[0]) / scale];
            }
            let mesh = LabeledMesh::from_arrays(&points, None, &triangles).expect("mesh");
            let got = angles(&mesh);
            let Some([min, max]) = exact_extreme_angles(&mesh) else { continue };
            assert!(covers(got.min_deg, got.min_bound, &min), "case {case}: min {} ± {} against {min}", got.min_deg, got.min_bound);
            assert!(covers(got.max_deg, got.max_bound, &max), "case {case}: max {} ± {} against {max}", got.max_deg, got.max_bound);
            if got.min_bound < 1e-9 && got.max_bound < 1e-9 {
                tight += 1;
            }
        }
        // Tight everywhere: corners the f64 bound cannot resolve go through exact rationals.
        assert_eq!(tight, 60, "the bounds should be tight on every mesh");
    }
}
