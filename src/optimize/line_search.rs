//! A line search for the strong Wolfe conditions: bracketing (Nocedal–Wright Alg. 3.5) and
//! zoom (Alg. 3.6) with safeguarded cubic interpolation.
//!
//! With `φ(α) = E(x + α d)` and `φ'(0) < 0`, a step `α` is accepted when
//!
//! - **sufficient decrease**: `φ(α) ≤ φ(0) + c1 α φ'(0)`, and
//! - **strong curvature**: `|φ'(α)| ≤ c2 |φ'(0)|`.
//!
//! A trial point whose energy is undefined (a zero-area triangle, a rejected inversion, a
//! vertex leaving the domain) is reported by the caller as `None` and treated as `φ = +∞`: the
//! search backtracks from it like from any point that fails sufficient decrease.
//!
//! If the evaluation budget runs out, or the step reaches `alpha_max`, the best point found
//! that satisfies sufficient decrease is returned with `strong_wolfe = false`. A point is
//! never returned unless sufficient decrease holds; if none is found the search fails
//! (`alpha = 0`).
//!
//! **Kinks.** `E_RT` (the energy of the re-triangulated trial point) is continuous but has
//! kinks where the connectivity flips: `φ'` jumps there, the cubic model of the zoom is wrong
//! across the jump, and the curvature condition may be unattainable near a kink. [`search`]
//! therefore falls back, when the strong Wolfe search finds no point, to Armijo backtracking
//! (Nocedal–Wright Alg. 3.1: `α ← ρ α` from the first trial until sufficient decrease, with
//! `ρ = 1/2` and at most `max_backtracks` halvings). Sufficient decrease, the condition every
//! accepted step satisfies, needs no derivative, so it is meaningful across kinks.
//!
//! ```
//! use hotmesh::optimize::line_search::{strong_wolfe, WolfeParams};
//! // φ(α) = (α − 2)², from φ(0) = 4 with φ'(0) = −4: a strong Wolfe step near the minimum.
//! let params = WolfeParams { alpha_max: 10.0, ..WolfeParams::default() };
//! let found = strong_wolfe(4.0, -4.0, 1.0, &params, |a| Some(((a - 2.0) * (a - 2.0), 2.0 * (a - 2.0), ())));
//! let point = found.point.expect("a step");
//! assert!(found.strong_wolfe && point.value < 4.0);
//! ```

use serde::Serialize;

/// The constants of the line search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WolfeParams {
    /// Sufficient-decrease constant (Armijo). Nocedal–Wright's usual 1e-4.
    pub c1: f64,
    /// Curvature constant; 0.9 is the usual choice for quasi-Newton directions.
    pub c2: f64,
    /// Largest step tried (the caller scales it so that no vertex moves too far).
    pub alpha_max: f64,
    /// Most energy+gradient evaluations per search.
    pub max_evals: usize,
    /// The backtracking factor of the Armijo fallback.
    pub rho: f64,
    /// Most halvings of the Armijo fallback.
    pub max_backtracks: usize,
}

impl Default for WolfeParams {
    fn default() -> Self {
        WolfeParams { c1: 1e-4, c2: 0.9, alpha_max: f64::INFINITY, max_evals: 40, rho: 0.5, max_backtracks: 30 }
    }
}

/// Which rule accepted a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchRule {
    /// No step.
    None,
    /// Both strong Wolfe conditions.
    StrongWolfe,
    /// Sufficient decrease only: the strong Wolfe search ran out of evaluations or hit
    /// `alpha_max`.
    SufficientDecrease,
    /// Sufficient decrease by the Armijo backtracking fallback.
    Armijo,
}

impl SearchRule {
    /// The name in logs.
    pub fn name(self) -> &'static str {
        match self {
            SearchRule::None => "none",
            SearchRule::StrongWolfe => "strong-wolfe",
            SearchRule::SufficientDecrease => "sufficient-decrease",
            SearchRule::Armijo => "armijo",
        }
    }
}

/// One evaluated point of the line: `φ(α)`, `φ'(α)` and whatever the caller wants back.
pub struct Point<T> {
    /// The step `α`.
    pub alpha: f64,
    /// `φ(α)`.
    pub value: f64,
    /// `φ'(α)`.
    pub deriv: f64,
    /// What the caller's evaluation returned with it (e.g. the trial mesh).
    pub payload: T,
}

/// What [`strong_wolfe`] found. `point` is `None` when no step with sufficient decrease was
/// found.
pub struct Outcome<T> {
    /// The accepted point.
    pub point: Option<Point<T>>,
    /// Evaluations spent.
    pub evals: usize,
    /// Both strong Wolfe conditions hold at `point`.
    pub strong_wolfe: bool,
    /// The rule that accepted the point.
    pub rule: SearchRule,
}

fn rule_of<T>(o: &Outcome<T>) -> SearchRule {
    match (&o.point, o.strong_wolfe) {
        (None, _) => SearchRule::None,
        (Some(_), true) => SearchRule::StrongWolfe,
        (Some(_), false) => SearchRule::SufficientDecrease,
    }
}

/// The strong Wolfe search, and where it finds nothing and `kinks` is set, the Armijo
/// backtracking fallback (see the module docs). `eval` as in [`strong_wolfe`].
pub fn search<T, F>(phi0: f64, dphi0: f64, alpha_init: f64, params: &WolfeParams, kinks: bool, eval: F) -> Outcome<T>
where
    F: Fn(f64) -> Option<(f64, f64, T)>,
{
    let mut o = strong_wolfe(phi0, dphi0, alpha_init, params, &eval);
    o.rule = rule_of(&o);
    if o.point.is_some() || !kinks || !(dphi0 < 0.0) || !phi0.is_finite() {
        return o;
    }
    let mut a = alpha_init.min(params.alpha_max);
    for _ in 0..params.max_backtracks {
        o.evals += 1;
        if let Some((v, d, payload)) = eval(a) {
            if v <= phi0 + params.c1 * a * dphi0 {
                o.point = Some(Point { alpha: a, value: v, deriv: d, payload });
                o.rule = SearchRule::Armijo;
                return o;
            }
        }
        a *= params.rho;
    }
    o
}

/// Searches along a line for a strong Wolfe point. `eval(α)` returns `Some((φ(α), φ'(α),
/// payload))`, or `None` for an undefined point (`φ = +∞`). `alpha_init` is the first trial.
pub fn strong_wolfe<T, F>(phi0: f64, dphi0: f64, alpha_init: f64, params: &WolfeParams, mut eval: F) -> Outcome<T>
where
    F: FnMut(f64) -> Option<(f64, f64, T)>,
{
    let WolfeParams { c1, c2, alpha_max, max_evals, .. } = *params;
    let mut evals = 0usize;
    let fail = |evals| Outcome { point: None, evals, strong_wolfe: false, rule: SearchRule::None };
    if !(dphi0 < 0.0) || !phi0.is_finite() || !(alpha_init > 0.0) {
        return fail(evals);
    }
    let sufficient = |a: f64, v: f64| v <= phi0 + c1 * a * dphi0;
    let curvature = |d: f64| d.abs() <= -c2 * dphi0;
    // The previous trial of the bracketing phase (α = 0 at first).
    let mut prev: Option<Point<T>> = None;
    let (mut a_prev, mut v_prev, mut d_prev) = (0.0, phi0, dphi0);
    let mut a = alpha_init.min(alpha_max);
    loop {
        evals += 1;
        let trial = eval(a);
        match trial {
            None => {
                return zoom(Bracket { lo: prev, lo_a: a_prev, lo_v: v_prev, lo_d: d_prev, hi_a: a, hi: None }, phi0, dphi0, params, evals, eval);
            }
            Some((v, d, payload)) => {
                let p = Point { alpha: a, value: v, deriv: d, payload };
                if !sufficient(a, v) || (evals > 1 && v >= v_prev) {
                    let hi = Some((v, d));
                    return zoom(Bracket { lo: prev, lo_a: a_prev, lo_v: v_prev, lo_d: d_prev, hi_a: a, hi }, phi0, dphi0, params, evals, eval);
                }
                if curvature(d) {
                    return Outcome { point: Some(p), evals, strong_wolfe: true, rule: SearchRule::StrongWolfe };
                }
                if d >= 0.0 {
                    let hi = prev.as_ref().map(|q| (q.value, q.deriv)).or(Some((phi0, dphi0)));
                    let (hi_a, lo_a, lo_v, lo_d) = (a_prev, a, v, d);
                    return zoom(Bracket { lo: Some(p), lo_a, lo_v, lo_d, hi_a, hi }, phi0, dphi0, params, evals, eval);
                }
                // Still descending with sufficient decrease: expand.
                if a >= alpha_max || evals >= max_evals {
                    return Outcome { point: Some(p), evals, strong_wolfe: false, rule: SearchRule::SufficientDecrease };
                }
                (a_prev, v_prev, d_prev) = (a, v, d);
                prev = Some(p);
                a = (2.0 * a).min(alpha_max);
            }
        }
    }
}

/// A bracket `[lo, hi]` (either order): `lo` has sufficient decrease and the lowest value
/// so far (`lo = None` means α = 0), `hi` is `None` for an undefined point.
struct Bracket<T> {
    lo: Option<Point<T>>,
    lo_a: f64,
    lo_v: f64,
    lo_d: f64,
    hi_a: f64,
    hi: Option<(f64, f64)>,
}

/// The minimizer of the cubic through `(a, fa, ga)` and `(b, fb, gb)` (Nocedal–Wright (3.59)),
/// or `None` when it does not exist.
fn cubic_min(a: f64, fa: f64, ga: f64, b: f64, fb: f64, gb: f64) -> Option<f64> {
    let d1 = ga + gb - 3.0 * (fa - fb) / (a - b);
    let disc = d1 * d1 - ga * gb;
    if !(disc >= 0.0) {
        return None;
    }
    let d2 = (b - a).signum() * disc.sqrt();
    let t = b - (b - a) * (gb + d2 - d1) / (gb - ga + 2.0 * d2);
    t.is_finite().then_some(t)
}

fn zoom<T, F>(mut br: Bracket<T>, phi0: f64, dphi0: f64, params: &WolfeParams, mut evals: usize, mut eval: F) -> Outcome<T>
where
    F: FnMut(f64) -> Option<(f64, f64, T)>,
{
    let WolfeParams { c1, c2, max_evals, .. } = *params;
    let done = |lo: Option<Point<T>>, evals| {
        let rule = if lo.is_some() { SearchRule::SufficientDecrease } else { SearchRule::None };
        Outcome { point: lo, evals, strong_wolfe: false, rule }
    };
    loop {
        let width = br.hi_a - br.lo_a;
        if evals >= max_evals || width.abs() <= 1e-14 * br.lo_a.abs().max(br.hi_a.abs()) || width == 0.0 {
            return done(br.lo, evals);
        }
        // Interpolate, and keep the trial away from the ends (safeguard).
        let guess = match br.hi {
            Some((hv, hd)) => cubic_min(br.lo_a, br.lo_v, br.lo_d, br.hi_a, hv, hd),
            None => None,
        };
        let (left, right) = (br.lo_a.min(br.hi_a), br.lo_a.max(br.hi_a));
        let margin = 0.1 * (right - left);
        let a = match guess {
            Some(t) if t > left + margin && t < right - margin => t,
            _ => 0.5 * (br.lo_a + br.hi_a),
        };
        evals += 1;
        match eval(a) {
            None => {
                br.hi_a = a;
                br.hi = None;
            }
            Some((v, d, payload)) => {
                if v > phi0 + c1 * a * dphi0 || v >= br.lo_v {
                    br.hi_a = a;
                    br.hi = Some((v, d));
                } else {
                    let p = Point { alpha: a, value: v, deriv: d, payload };
                    if d.abs() <= -c2 * dphi0 {
                        return Outcome { point: Some(p), evals, strong_wolfe: true, rule: SearchRule::StrongWolfe };
                    }
                    if d * (br.hi_a - br.lo_a) >= 0.0 {
                        br.hi_a = br.lo_a;
                        br.hi = Some((br.lo_v, br.lo_d));
                    }
                    (br.lo_a, br.lo_v, br.lo_d) = (a, v, d);
                    br.lo = Some(p);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn search(f: impl Fn(f64) -> Option<(f64, f64)>, a0: f64) -> Outcome<()> {
        let (v0, d0) = f(0.0).unwrap();
        strong_wolfe(v0, d0, a0, &WolfeParams::default(), |a| f(a).map(|(v, d)| (v, d, ())))
    }

    #[test]
    fn quadratic_from_far_and_near() {
        let f = |a: f64| Some(((a - 3.0).powi(2), 2.0 * (a - 3.0)));
        for a0 in [1e-3, 0.5, 3.0, 100.0] {
            let o = search(f, a0);
            let p = o.point.unwrap();
            assert!(o.strong_wolfe, "a0 = {a0}");
            assert!(p.value <= 9.0 + 1e-4 * p.alpha * -6.0);
            assert!(p.deriv.abs() <= 0.9 * 6.0);
        }
    }

    #[test]
    fn undefined_region_is_backtracked_from() {
        // Defined only for α < 1; minimum at α = 2 would be outside.
        let f = |a: f64| (a < 1.0).then(|| ((a - 2.0).powi(2), 2.0 * (a - 2.0)));
        let o = search(f, 10.0);
        let p = o.point.unwrap();
        assert!(p.alpha < 1.0 && p.alpha > 0.0);
        assert!(p.value <= 4.0 + 1e-4 * p.alpha * -4.0);
    }

    #[test]
    fn armijo_fallback_accepts_a_kink_the_wolfe_search_cannot() {
        // φ(α) = |α - 1| - α/2 ... a kink at 1 with φ' = -1.5 then +0.5; the budget of 1
        // evaluation makes the Wolfe search fail at α = 4 (no decrease), and backtracking
        // halves to α = 1 where sufficient decrease holds.
        let f = |a: f64| Some(((a - 1.0).abs() - 0.5 * a + 1.0, if a < 1.0 { -1.5 } else { 0.5 }, ()));
        let params = WolfeParams { max_evals: 1, ..WolfeParams::default() };
        let o = super::search(2.0, -1.5, 4.0, &params, true, f);
        let p = o.point.unwrap();
        assert_eq!(o.rule, SearchRule::Armijo);
        assert!(p.value <= 2.0 + 1e-4 * p.alpha * -1.5);
        let none = super::search(2.0, -1.5, 4.0, &params, false, f);
        assert!(none.point.is_none());
    }

    #[test]
    fn not_a_descent_direction_fails() {
        let o = strong_wolfe(1.0, 0.5, 1.0, &WolfeParams::default(), |_| Some((0.0, 0.0, ())));
        assert!(o.point.is_none());
    }
}
