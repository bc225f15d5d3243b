//! Intervals of f64 with outward rounding, and rigorous elementary functions on them: what lets
//! the Poisson problems' data (`sin`, `sinh`, `r^{2/3}`, `ln r`, ... at f64 points) be vouched
//! for without trusting libm, fast enough to run at every vertex and quadrature point.
//!
//! **Arithmetic.** Every operation rounds to nearest and then steps each end one float outward
//! (`next_down`/`next_up`): the exact result of a rounded-to-nearest operation lies between its
//! neighbours, overflow and underflow included. A NaN anywhere (∞ − ∞, 0 · ∞, a domain error)
//! makes the interval [`Interval::ENTIRE`], which bounds nothing.
//!
//! **Elementary functions** reduce the argument, sum a truncated Taylor series in interval
//! arithmetic and add an interval for the series' remainder, bounded by its Lagrange (or
//! geometric) form:
//!
//! - `exp x = 2^k e^r`, `x = k ln 2 + r`, `|r| ≤ ln 2 / 2 (1 + 2⁻⁴⁰)`;
//! - `ln x = e ln 2 + 2 atanh s`, `x = 2^e m`, `m ∈ [√½, √2]`, `s = (m − 1)/(m + 1)`, `|s| < 0.172`;
//! - `sin x`, `cos x` from `sin r`, `cos r`, `x = k π/2 + r`, `|r| ≤ π/4 (1 + 2⁻⁴⁰)`;
//! - `atan x` from two argument halvings `atan x = 2 atan(x / (1 + √(1 + x²)))` and, above 1,
//!   `atan x = π/2 − atan(1/x)`;
//! - `sinh`, `cosh`, `tanh` from `exp` (and a Taylor series below 1, where `eˣ − e⁻ˣ` cancels);
//!   `tan = sin / cos`; `x^p = exp(p ln x)`.
//!
//! The reduction `x − k c` uses `c = h + t`, `h` the f64 nearest to `c` and `t` an interval
//! around `c − h`, with `k h` split exactly into two floats (Dekker's product), so the reduced
//! argument keeps its accuracy for `|x|` up to about 2⁵⁰; beyond that (and for non-finite
//! arguments) `sin` and `cos` return `[−1, 1]`. The constants `ln 2`, `π/2` and `π` come from
//! MPFR with directed rounding, once per process; nothing numeric is typed in.
//!
//! An interval of width `w` around a point gives a result about `w |f'| + 30 ulp` wide: about
//! 1e-15 relative at a point. A sine costs about 0.2 of MPFR's correctly rounded 53-bit sine
//! (about 200 ns against 930 ns; `cargo bench -p hotmesh-bench --bench rigorous_data`).
//!
//! ```
//! use hotmesh::rug::Float;
//! use hotmesh::scalar::Interval;
//! let s = Interval::point(1.0).sin();
//! let truth = Float::with_val(200, 1).sin(); // MPFR at 200 bits
//! assert!(Float::with_val(200, s.lo) <= truth && truth <= Float::with_val(200, s.hi));
//! assert!(s.hi - s.lo < 2e-15);
//! ```

use std::ops::{Div, Mul, Neg};
use std::sync::OnceLock;

/// A closed interval `[lo, hi]` of reals with f64 ends (possibly infinite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// The lower end.
    pub lo: f64,
    /// The upper end.
    pub hi: f64,
}

/// The float before `x` (−∞ for NaN): below the exact result of a rounded-to-nearest operation
/// whose result is `x`. The mirror of [`up`] (`next_down(x) = −next_up(−x)`).
#[inline(always)]
fn down(x: f64) -> f64 {
    -up(-x)
}

/// The float after `x` (+∞ for NaN).
#[inline(always)]
fn up(x: f64) -> f64 {
    if x.is_nan() {
        f64::INFINITY
    } else {
        x.next_up()
    }
}

impl Interval {
    /// Every real: what an operation without a bound returns.
    pub const ENTIRE: Interval = Interval { lo: f64::NEG_INFINITY, hi: f64::INFINITY };

    /// `[x, x]` (ENTIRE for NaN).
    #[inline(always)]
    pub fn point(x: f64) -> Interval {
        if x.is_nan() {
            Interval::ENTIRE
        } else {
            Interval { lo: x, hi: x }
        }
    }

    /// `[lo, hi]` as given; ENTIRE when either end is NaN or `lo > hi`.
    #[inline(always)]
    pub fn new(lo: f64, hi: f64) -> Interval {
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Interval::ENTIRE
        }
    }

    /// An interval containing every real within `radius` of `center`.
    pub fn around(center: f64, radius: f64) -> Interval {
        if radius == 0.0 {
            return Interval::point(center);
        }
        Interval::new(down(center - radius), up(center + radius))
    }

    /// The rounded-to-nearest results `lo`, `hi` of two operations, each stepped outward.
    #[inline(always)]
    fn outward(lo: f64, hi: f64) -> Interval {
        Interval::new(down(lo), up(hi))
    }

    /// Whether both ends are finite.
    pub fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// Whether `x` lies in the interval.
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// The largest magnitude.
    pub fn magnitude(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// An upper bound on the distance from `x` to the interval's farther end (∞ when the
    /// interval or `x` is not finite): a bound on `|x − exact|` for any `exact` inside.
    pub fn distance_bound(&self, x: f64) -> f64 {
        if !(self.is_finite() && x.is_finite()) {
            return f64::INFINITY;
        }
        up((self.hi - x).max(x - self.lo).max(0.0))
    }

    /// The square (tighter than `x · x`: never negative).
    #[inline(always)]
    pub fn square(self) -> Interval {
        let (a, b) = (self.lo.abs(), self.hi.abs());
        let (small, large) = if self.lo <= 0.0 && 0.0 <= self.hi { (0.0, a.max(b)) } else { (a.min(b), a.max(b)) };
        Interval::new(if small == 0.0 { 0.0 } else { down(small * small).max(0.0) }, up(large * large))
    }

    /// `|x|`.
    pub fn abs(self) -> Interval {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            -self
        } else {
            Interval::new(0.0, self.magnitude())
        }
    }

    /// `√x`; ENTIRE where some of the interval is negative (the exact value may be undefined).
    pub fn sqrt(self) -> Interval {
        if !(self.lo >= 0.0) {
            return Interval::ENTIRE;
        }
        // IEEE square roots are correctly rounded.
        Interval::new(down(self.lo.sqrt()).max(0.0), up(self.hi.sqrt()))
    }

    /// `xⁿ` by repeated squaring.
    pub fn powi(self, n: i32) -> Interval {
        let power = self.power(n.unsigned_abs());
        if n < 0 {
            Interval::point(1.0) / power
        } else {
            power
        }
    }

    /// `xⁿ` for `n ≥ 0`.
    fn power(self, n: u32) -> Interval {
        let (mut result, mut base, mut e) = (Interval::point(1.0), self, n);
        let mut first = true;
        while e > 0 {
            if e & 1 == 1 {
                result = if first { base } else { result * base };
                first = false;
            }
            e >>= 1;
            if e > 0 {
                base = base.square();
            }
        }
        result
    }

    /// `x^p` for an exponent `p` known only to lie in `exponent` (`x ≥ 0`; `0^p = 0` for `p > 0`).
    pub fn pow(self, exponent: Interval) -> Interval {
        if !(self.lo >= 0.0) {
            return Interval::ENTIRE;
        }
        if self.hi == 0.0 && exponent.lo > 0.0 {
            return Interval::point(0.0);
        }
        if self.lo == 0.0 {
            if !(exponent.lo > 0.0) {
                return Interval::ENTIRE;
            }
            // x^p increases in x for p > 0: from 0 up to the upper end's power.
            let top = (exponent * Interval::point(self.hi).ln()).exp();
            return Interval::new(0.0, top.hi);
        }
        (exponent * self.ln()).exp()
    }

    /// `f` over the interval from one evaluation at its midpoint `m`: `f(m) ± ρ·slope`, where
    /// `ρ` is the half-width and `slope(f(m), ρ)` bounds `|f'|` over the interval; `None`
    /// where `slope` declines (the interval is too wide for its estimate).
    fn by_midpoint(self, at: impl Fn(f64) -> Interval, slope: impl Fn(Interval, f64) -> Option<f64>) -> Option<Interval> {
        if self.lo == self.hi {
            return Some(at(self.lo));
        }
        if !self.is_finite() {
            return None;
        }
        let mid = self.lo + 0.5 * (self.hi - self.lo);
        let radius = up((mid - self.lo).max(self.hi - mid));
        let value = at(mid);
        let spread = up(radius * slope(value, radius)?);
        Some(value + Interval::new(-spread, spread))
    }

    /// An increasing function: at the midpoint when `slope` allows, else at both ends.
    fn increasing(self, at: impl Fn(f64) -> Interval, slope: impl Fn(Interval, f64) -> Option<f64>) -> Interval {
        self.by_midpoint(&at, slope).unwrap_or_else(|| Interval::new(at(self.lo).lo, at(self.hi).hi))
    }

    /// `eˣ` (increasing; `|exp'| ≤ e^m e^ρ ≤ e^m (1 + 2ρ)` for `ρ < 1/2`).
    pub fn exp(self) -> Interval {
        let e = self.increasing(exp_point, |v, r| (r < 0.5).then(|| up(v.hi * up(1.0 + 2.0 * r))));
        Interval::new(e.lo.max(0.0), e.hi)
    }

    /// `ln x` (increasing, `|ln'| ≤ 1/lo`); ENTIRE unless `x > 0`.
    pub fn ln(self) -> Interval {
        if !(self.lo > 0.0) {
            return Interval::ENTIRE;
        }
        let lo = self.lo;
        self.increasing(ln_point, |_, _| Some(up(1.0 / lo)))
    }

    /// `sin x`: the value at the midpoint, widened by the radius (`|sin'| ≤ 1`).
    pub fn sin(self) -> Interval {
        self.sin_shifted(0)
    }

    /// `cos x = sin(x + π/2)`.
    pub fn cos(self) -> Interval {
        self.sin_shifted(1)
    }

    /// `sin(x + q π/2)`.
    fn sin_shifted(self, quarter_turns: i64) -> Interval {
        let unit = Interval::new(-1.0, 1.0);
        if !self.is_finite() || !(self.hi - self.lo < 1.0) {
            return unit;
        }
        let mid = self.lo + 0.5 * (self.hi - self.lo);
        let radius = up((mid - self.lo).max(self.hi - mid));
        let at = sin_point(mid, quarter_turns);
        (at + Interval::new(-radius, radius)).meet(unit)
    }

    /// `tan x = sin x / cos x` (ENTIRE where the cosine may vanish).
    pub fn tan(self) -> Interval {
        self.sin() / self.cos()
    }

    /// `atan x` (increasing, `|atan'| ≤ 1`).
    pub fn atan(self) -> Interval {
        self.increasing(atan_point, |_, _| Some(1.0))
    }

    /// `sinh x` (increasing; `cosh ≤ (|sinh m| + 1)(1 + 2ρ)` for `ρ < 1/2`).
    pub fn sinh(self) -> Interval {
        self.increasing(sinh_point, |v, r| (r < 0.5).then(|| up(up(v.magnitude() + 1.0) * up(1.0 + 2.0 * r))))
    }

    /// `cosh x` (even; `|sinh| ≤ cosh ≤ cosh m (1 + 2ρ)` for `ρ < 1/2`).
    pub fn cosh(self) -> Interval {
        let c = self.by_midpoint(cosh_point, |v, r| (r < 0.5).then(|| up(v.hi * up(1.0 + 2.0 * r)))).unwrap_or_else(|| {
            let a = self.abs();
            Interval::new(cosh_point(a.lo).lo, cosh_point(a.hi).hi)
        });
        Interval::new(c.lo.max(1.0), c.hi.max(1.0))
    }

    /// `tanh x` (increasing, `|tanh'| ≤ 1`).
    pub fn tanh(self) -> Interval {
        self.increasing(tanh_point, |_, _| Some(1.0)).meet(Interval::new(-1.0, 1.0))
    }

    /// The intersection (ENTIRE-free inputs assumed overlapping; otherwise the first operand).
    #[inline(always)]
    fn meet(self, other: Interval) -> Interval {
        let (lo, hi) = (self.lo.max(other.lo), self.hi.min(other.hi));
        if lo <= hi {
            Interval { lo, hi }
        } else {
            self
        }
    }

    /// The polar angle of the point `(x, y)` in `[0, 2π)` (0 at the origin, by convention).
    pub fn polar_angle(x: f64, y: f64) -> Interval {
        if !(x.is_finite() && y.is_finite()) {
            return Interval::ENTIRE;
        }
        if y == 0.0 {
            // On the axis: 0 (x ≥ 0) or π.
            return if x >= 0.0 { Interval::point(0.0) } else { constants().pi };
        }
        let c = constants();
        let (px, py) = (Interval::point(x), Interval::point(y));
        if y.abs() <= x.abs() {
            let a = (py / px).atan();
            match (x > 0.0, y > 0.0) {
                (true, true) => a,
                (true, false) => a + c.pi * Interval::point(2.0),
                (false, _) => a + c.pi,
            }
        } else {
            let a = (px / py).atan();
            let half_pi = c.half_pi();
            if y > 0.0 {
                half_pi - a
            } else {
                half_pi * Interval::point(3.0) - a
            }
        }
    }
}

operator!(Interval, Add, add, |a, b| Interval::outward(a.lo + b.lo, a.hi + b.hi));
operator!(Interval, Sub, sub, |a, b| Interval::outward(a.lo - b.hi, a.hi - b.lo));

impl Neg for Interval {
    type Output = Interval;
    #[inline(always)]
    fn neg(self) -> Interval {
        Interval { lo: -self.hi, hi: -self.lo }
    }
}

/// The smallest and largest of four rounded results, stepped outward (ENTIRE on NaN).
#[inline(always)]
fn hull4(p: [f64; 4]) -> Interval {
    if p.iter().any(|x| x.is_nan()) {
        return Interval::ENTIRE;
    }
    let lo = p.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    let hi = p.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    Interval::outward(lo, hi)
}

impl Mul for Interval {
    type Output = Interval;
    #[inline(always)]
    fn mul(self, b: Interval) -> Interval {
        // One operand of known sign (the series' usual case): two products, not four.
        let (a, b) = if self.lo >= 0.0 || self.hi <= 0.0 { (b, self) } else { (self, b) };
        if b.lo >= 0.0 {
            let lo = if a.lo >= 0.0 { a.lo * b.lo } else { a.lo * b.hi };
            let hi = if a.hi >= 0.0 { a.hi * b.hi } else { a.hi * b.lo };
            // A product of non-negative numbers is not negative, even where it underflows.
            let lo = if a.lo >= 0.0 { down(lo).max(0.0) } else { down(lo) };
            return Interval::new(lo, up(hi));
        }
        if b.hi <= 0.0 {
            // a · b = −(a · (−b)), −b non-negative.
            let (nlo, nhi) = (-b.hi, -b.lo);
            let lo = if a.lo >= 0.0 { a.lo * nlo } else { a.lo * nhi };
            let hi = if a.hi >= 0.0 { a.hi * nhi } else { a.hi * nlo };
            return Interval::new(down(-hi), up(-lo));
        }
        hull4([a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi])
    }
}

impl Div for Interval {
    type Output = Interval;
    #[inline(always)]
    fn div(self, b: Interval) -> Interval {
        if !(b.lo > 0.0 || b.hi < 0.0) {
            return Interval::ENTIRE;
        }
        hull4([self.lo / b.lo, self.lo / b.hi, self.hi / b.lo, self.hi / b.hi])
    }
}

/// A constant `c = h + t`: `h` the f64 nearest to it and `t` an interval around `c − h`.
#[derive(Clone, Copy, Debug)]
struct SplitConstant {
    head: f64,
    tail: Interval,
}

impl SplitConstant {
    fn whole(&self) -> Interval {
        Interval::point(self.head) + self.tail
    }
}

struct Constants {
    ln2: SplitConstant,
    half_pi_split: SplitConstant,
    pi: Interval,
    /// `1/k` for `k < RECIPROCALS` (index 0 unused): the series' coefficients, multiplied
    /// rather than divided by (a division costs several multiplications).
    reciprocal: Vec<Interval>,
    /// Upper bounds of `1/n!` for `n ≤ 25`.
    inverse_factorial: Vec<f64>,
}

const RECIPROCALS: u32 = 320;

impl Constants {
    /// `1/k` as an interval (`k < RECIPROCALS`).
    #[inline(always)]
    fn recip(&self, k: u32) -> Interval {
        self.reciprocal[k as usize]
    }
}

impl Constants {
    fn half_pi(&self) -> Interval {
        self.half_pi_split.whole()
    }
}

/// `ln 2`, `π/2` and `π` from MPFR at 256 bits with directed rounding, once per process.
fn constants() -> &'static Constants {
    static CONSTANTS: OnceLock<Constants> = OnceLock::new();
    CONSTANTS.get_or_init(|| {
        use rug::float::{Constant, Round};
        use rug::Float;
        const BITS: u32 = 256;
        let split = |lo: &Float, hi: &Float| {
            let head = Float::with_val(53, lo).to_f64();
            let t_lo = Float::with_val_round(BITS, lo - head, Round::Down).0.to_f64_round(Round::Down);
            let t_hi = Float::with_val_round(BITS, hi - head, Round::Up).0.to_f64_round(Round::Up);
            SplitConstant { head, tail: Interval::new(t_lo, t_hi) }
        };
        let ln2 = [Round::Down, Round::Up].map(|r| Float::with_val_round(BITS, Constant::Log2, r).0);
        let pi = [Round::Down, Round::Up].map(|r| Float::with_val_round(BITS, Constant::Pi, r).0);
        let half_pi = [&pi[0], &pi[1]].map(|p| Float::with_val(BITS, p / 2u32));
        let one = Interval::point(1.0);
        let reciprocal = (0..RECIPROCALS).map(|k| if k == 0 { Interval::ENTIRE } else { one / Interval::point(k as f64) }).collect();
        let mut factorial = one;
        let inverse_factorial = (0..=25)
            .map(|n| {
                if n > 1 {
                    factorial = factorial * Interval::point(n as f64);
                }
                (one / factorial).hi
            })
            .collect();
        Constants {
            ln2: split(&ln2[0], &ln2[1]),
            half_pi_split: split(&half_pi[0], &half_pi[1]),
            pi: Interval::new(pi[0].to_f64_round(Round::Down), pi[1].to_f64_round(Round::Up)),
            reciprocal,
            inverse_factorial,
        }
    })
}

/// Dekker's exact product without a fused multiply-add: `a b = p + q` exactly (no overflow).
fn two_product(a: f64, b: f64) -> (f64, f64) {
    fn split(x: f64) -> (f64, f64) {
        let c = 134_217_729.0 * x; // 2^27 + 1
        let hi = c - (c - x);
        (hi, x - hi)
    }
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    let q = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    (p, q)
}

/// `x = k c + r`: the nearest integer `k` to `x / c` and an interval around `r`; `None` when
/// `|x / c|` is too large (or not finite) for an exact `k c`.
fn reduce(x: f64, c: &SplitConstant) -> Option<(i64, Interval)> {
    let k = (x / c.head).round();
    if !(k.abs() < 4.0e15) {
        return None;
    }
    if k == 0.0 {
        return Some((0, Interval::point(x)));
    }
    let (p, q) = two_product(k, c.head);
    let r = Interval::point(x) - Interval::point(p) - Interval::point(q) - Interval::point(k) * c.tail;
    Some((k as i64, r))
}

/// The interval `[−b, b]` for a remainder bound `b`.
fn remainder(bound: f64) -> Interval {
    let b = up(bound);
    Interval::new(-b, b)
}

/// An upper bound on `rᵖ / n!`, `r ≥ 0`, `n ≤ 25`: binary powering with every product rounded
/// up past its rounding.
fn term_bound(r: f64, p: u32, factorial_of: usize) -> f64 {
    let (mut result, mut base, mut e) = (1.0f64, r, p);
    while e > 0 {
        if e & 1 == 1 {
            result = up(result * base);
        }
        e >>= 1;
        if e > 0 {
            base = up(base * base);
        }
    }
    up(result * constants().inverse_factorial[factorial_of])
}

/// `sin(r + q π/2)` for a reduced `r`, `|r| ≤ π/4 (1 + small)`.
fn sin_cos_reduced(r: Interval, quarter_turns: i64) -> Interval {
    let consts = constants();
    let r2 = r.square();
    let rmax = r.magnitude();
    let one = Interval::point(1.0);
    // sin r = r (1 − r²/(2·3) (1 − r²/(4·5) (… (1 − r²/(16·17))))) + R, |R| ≤ |r|¹⁹/19!.
    let sin = || {
        let mut s = one;
        for j in (1..=8).rev() {
            s = one - r2 * consts.recip((2 * j) * (2 * j + 1)) * s;
        }
        r * s + remainder(term_bound(rmax, 19, 19))
    };
    // cos r = 1 − r²/(1·2) (1 − r²/(3·4) (… (1 − r²/(17·18)))) + R, |R| ≤ r²⁰/20!.
    let cos = || {
        let mut c = one;
        for j in (1..=9).rev() {
            c = one - r2 * consts.recip((2 * j - 1) * (2 * j)) * c;
        }
        c + remainder(term_bound(rmax, 20, 20))
    };
    match quarter_turns.rem_euclid(4) {
        0 => sin(),
        1 => cos(),
        2 => -sin(),
        _ => -cos(),
    }
}

/// `sin(x + q π/2)` at a point.
fn sin_point(x: f64, quarter_turns: i64) -> Interval {
    let unit = Interval::new(-1.0, 1.0);
    match reduce(x, &constants().half_pi_split) {
        Some((k, r)) if r.magnitude() < 0.8 => sin_cos_reduced(r, k + quarter_turns).meet(unit),
        _ => unit,
    }
}

/// `eˣ` at a point.
fn exp_point(x: f64) -> Interval {
    if x.is_nan() {
        return Interval::ENTIRE;
    }
    if x > 709.79 {
        // Above ln(f64::MAX) ≈ 709.7827: beyond every float.
        return Interval::new(f64::MAX, f64::INFINITY);
    }
    if x < -745.2 {
        // e^-745.2 ≈ 2.6e-324, below the smallest subnormal.
        return Interval::new(0.0, f64::from_bits(1));
    }
    let consts = constants();
    let Some((k, r)) = reduce(x, &consts.ln2) else { return Interval::ENTIRE };
    // e^r = 1 + r (1 + r/2 (1 + r/3 (… (1 + r/15)))) + R, |R| ≤ e^|r| |r|¹⁶/16! ≤ 2 |r|¹⁶/16!.
    let one = Interval::point(1.0);
    let mut s = one;
    for j in (1..=15).rev() {
        s = one + r * consts.recip(j) * s;
    }
    let rmax = r.magnitude();
    if !(rmax < 0.4) {
        return Interval::ENTIRE;
    }
    let e_r = (s + remainder(2.0 * term_bound(rmax, 16, 16))).meet(Interval::new(0.0, f64::INFINITY));
    scale_by_power_of_two(e_r, k)
}

/// `x · 2^k`, outward (exact for normal results; the outward step covers subnormal rounding).
fn scale_by_power_of_two(x: Interval, k: i64) -> Interval {
    let mut result = x;
    let mut k = k;
    while k != 0 {
        let step = k.clamp(-1000, 1000);
        let factor = f64::from_bits(((step + 1023) as u64) << 52);
        result = Interval::outward(result.lo * factor, result.hi * factor);
        k -= step;
    }
    Interval::new(result.lo.max(0.0), result.hi)
}

/// `ln x` at a point `x > 0`.
fn ln_point(x: f64) -> Interval {
    let consts = constants();
    if !(x > 0.0) {
        return Interval::ENTIRE;
    }
    if x == f64::INFINITY {
        return Interval::new(709.78, f64::INFINITY);
    }
    // x = 2^e m with m in [√½, √2] (subnormals scaled up exactly first).
    let (mut m, mut e) = (x, 0i64);
    if m < f64::MIN_POSITIVE {
        m *= f64::from_bits((1023u64 + 54) << 52);
        e -= 54;
    }
    let bits = m.to_bits();
    e += ((bits >> 52) & 0x7ff) as i64 - 1023;
    m = f64::from_bits((bits & !(0x7ffu64 << 52)) | (1023u64 << 52));
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let one = Interval::point(1.0);
    let pm = Interval::point(m);
    let s = (pm - one) / (pm + one);
    let s2 = s.square();
    let smax = s.magnitude();
    // 2 atanh s = 2 s (1 + s²/3 + s⁴/5 + … + s²⁰/21) + R, |R| ≤ 2 |s|²³ / (23 (1 − s²)).
    let mut series = consts.recip(21);
    for j in (0..10).rev() {
        series = consts.recip(2 * j + 1) + s2 * series;
    }
    let tail = 2.0 * term_bound(smax, 23, 1) / 23.0 / (1.0 - smax * smax) * 1.01;
    let ln_m = Interval::point(2.0) * s * series + remainder(tail);
    Interval::point(e as f64) * constants().ln2.whole() + ln_m
}

/// `atan x` at a point.
fn atan_point(x: f64) -> Interval {
    if x.is_nan() {
        return Interval::ENTIRE;
    }
    if x == 0.0 {
        return Interval::point(0.0);
    }
    if x < 0.0 {
        return -atan_point(-x);
    }
    let half_pi = constants().half_pi();
    if x == f64::INFINITY {
        return half_pi;
    }
    if x > 1.0 {
        return half_pi - atan_unit(Interval::point(1.0) / Interval::point(x));
    }
    atan_unit(Interval::point(x))
}

/// `atan y` for `y ⊂ [0, 1]` (slightly beyond, from rounding).
fn atan_unit(y: Interval) -> Interval {
    let consts = constants();
    let one = Interval::point(1.0);
    // Two halvings: |y| ≤ tan(π/16) < 0.2.
    let halve = |y: Interval| y / (one + (one + y.square()).sqrt());
    let z = halve(halve(y));
    let zmax = z.magnitude();
    if !(zmax < 0.21) {
        return Interval::ENTIRE;
    }
    let z2 = z.square();
    // atan z = z (1 − z²/3 + z⁴/5 − … − z²²/23) + R, |R| ≤ |z|²⁵/25 (alternating, decreasing).
    let mut series = -consts.recip(23);
    for j in (0..11).rev() {
        let coefficient = consts.recip(2 * j + 1);
        series = if j % 2 == 0 { coefficient } else { -coefficient } + z2 * series;
    }
    let value = z * series + remainder(term_bound(zmax, 25, 1) / 25.0 * 1.01);
    Interval::point(4.0) * value
}

/// `sinh x` at a point.
fn sinh_point(x: f64) -> Interval {
    let consts = constants();
    if x.is_nan() {
        return Interval::ENTIRE;
    }
    if x.abs() < 1.0 {
        let px = Interval::point(x);
        let x2 = px.square();
        let one = Interval::point(1.0);
        // sinh x = x (1 + x²/(2·3) (1 + … (1 + x²/(16·17)))) + R, |R| ≤ cosh(1) |x|¹⁹/19!.
        let mut s = one;
        for j in (1..=8).rev() {
            s = one + x2 * consts.recip((2 * j) * (2 * j + 1)) * s;
        }
        return px * s + remainder(1.6 * term_bound(x.abs(), 19, 19));
    }
    let half = Interval::point(0.5);
    (exp_point(x) - exp_point(-x)) * half
}

/// `cosh x` at a point.
fn cosh_point(x: f64) -> Interval {
    let c = (exp_point(x) + exp_point(-x)) * Interval::point(0.5);
    Interval::new(c.lo.max(1.0), c.hi.max(1.0))
}

/// `tanh x` at a point.
fn tanh_point(x: f64) -> Interval {
    if x.is_nan() {
        return Interval::ENTIRE;
    }
    let unit = Interval::new(-1.0, 1.0);
    if x.abs() < 1.0 {
        return (sinh_point(x) / cosh_point(x)).meet(unit);
    }
    // tanh |x| = 1 − 2 / (e^{2|x|} + 1).
    let one = Interval::point(1.0);
    let t = one - Interval::point(2.0) / (exp_point(2.0 * x.abs()) + one);
    let t = if x < 0.0 { -t } else { t };
    t.meet(unit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rug::ops::Pow;
    use rug::Float;

    const BITS: u32 = 200;

    fn check(name: &str, x: f64, got: Interval, truth: Float) {
        let t = truth.to_f64();
        let (lo, hi) = (Float::with_val(BITS, got.lo), Float::with_val(BITS, got.hi));
        assert!(lo <= truth && truth <= hi, "{name}({x:e}) = {t:e} outside [{:e}, {:e}]", got.lo, got.hi);
        let width = got.hi - got.lo;
        // pow's exponent is itself an interval (1/3): its width times |ln x| is intrinsic.
        let relative = if name.starts_with("pow") { 1e-14 * (1.0 + x.ln().abs()) } else { 1e-14 };
        assert!(width <= relative * t.abs() + 1e-300 || width <= 4e-16, "{name}({x:e}): width {width:e} at {t:e}");
    }

    fn samples() -> Vec<f64> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
        let mut xs: Vec<f64> = vec![0.0, 1.0, -1.0, 0.5, 1e-300, 2.0, 3.0, 1e5, 700.0, -700.0, 1e-8, 0.3466, 0.7854];
        for _ in 0..400 {
            let scale = 10f64.powi(rng.random_range(-12..4));
            xs.push(rng.random_range(-1.0..1.0) * scale);
        }
        // Near multiples of π/2 and of ln 2, where the reduction cancels.
        for k in 1..40 {
            xs.push(k as f64 * std::f64::consts::FRAC_PI_2);
            xs.push(k as f64 * std::f64::consts::LN_2);
        }
        xs
    }

    #[test]
    fn the_functions_enclose_mpfr_and_are_tight() {
        for x in samples() {
            let px = Interval::point(x);
            let m = Float::with_val(BITS, x);
            check("sin", x, px.sin(), m.clone().sin());
            check("cos", x, px.cos(), m.clone().cos());
            check("atan", x, px.atan(), m.clone().atan());
            check("tanh", x, px.tanh(), m.clone().tanh());
            if x.abs() < 700.0 {
                check("exp", x, px.exp(), m.clone().exp());
                check("sinh", x, px.sinh(), m.clone().sinh());
                check("cosh", x, px.cosh(), m.clone().cosh());
            }
            if x > 0.0 {
                check("ln", x, px.ln(), m.clone().ln());
                check("sqrt", x, px.sqrt(), m.clone().sqrt());
                check("pow(1/3)", x, px.pow(Interval::point(1.0) / Interval::point(3.0)), m.clone().pow(Float::with_val(BITS, 1) / 3u32));
            }
            if (x / std::f64::consts::FRAC_PI_2 - (x / std::f64::consts::FRAC_PI_2).round()).abs() > 1e-3 {
                let got = px.tan();
                let truth = m.clone().tan();
                let (lo, hi) = (Float::with_val(BITS, got.lo), Float::with_val(BITS, got.hi));
                assert!(lo <= truth && truth <= hi, "tan({x:e})");
            }
        }
        for x in [1e-310, 5e-324, 1e300, f64::MAX] {
            check("ln", x, Interval::point(x).ln(), Float::with_val(BITS, x).ln());
        }
    }

    #[test]
    fn narrow_intervals_enclose_the_function_at_both_ends() {
        // The midpoint path (one evaluation widened by a slope bound) against MPFR at the ends.
        type F = fn(Interval) -> Interval;
        type M = fn(Float) -> Float;
        let cases: [(&str, F, M, f64); 7] = [
            ("exp", Interval::exp, |m| m.exp(), 600.0),
            ("ln", Interval::ln, |m| m.ln(), 0.0),
            ("atan", Interval::atan, |m| m.atan(), 50.0),
            ("sinh", Interval::sinh, |m| m.sinh(), 600.0),
            ("cosh", Interval::cosh, |m| m.cosh(), 600.0),
            ("tanh", Interval::tanh, |m| m.tanh(), 30.0),
            ("sin", Interval::sin, |m| m.sin(), 1e4),
        ];
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(11);
        for (name, f, truth, span) in cases {
            for _ in 0..300 {
                let x = if span == 0.0 { 10f64.powf(rng.random_range(-30.0..30.0)) } else { rng.random_range(-span..span) };
                let width = x.abs().max(1e-3) * 10f64.powi(rng.random_range(-16..-1));
                let got = f(Interval::new(x, x + width));
                for end in [x, x + width] {
                    let t = truth(Float::with_val(BITS, end));
                    assert!(Float::with_val(BITS, got.lo) <= t && t <= Float::with_val(BITS, got.hi), "{name}([{x:e}, +{width:e}]) misses f({end:e}) = {:e}: [{:e}, {:e}]", t.to_f64(), got.lo, got.hi);
                }
            }
        }
    }

    #[test]
    fn polar_angles_enclose_mpfr() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..500 {
            let (x, y) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let (mx, my) = (Float::with_val(BITS, x), Float::with_val(BITS, y));
            let mut t = my.atan2(&mx);
            if t < 0 {
                t += Float::with_val(BITS, rug::float::Constant::Pi) * 2u32;
            }
            check("polar", x, Interval::polar_angle(x, y), t);
        }
        assert_eq!(Interval::polar_angle(1.0, 0.0), Interval::point(0.0));
        assert!(Interval::polar_angle(-1.0, 0.0).contains(std::f64::consts::PI));
    }

    #[test]
    fn wide_and_improper_inputs_stay_rigorous() {
        let wide = Interval::new(-10.0, 10.0);
        assert_eq!(wide.sin(), Interval::new(-1.0, 1.0));
        assert_eq!(Interval::new(-1.0, 1.0).ln(), Interval::ENTIRE);
        assert_eq!(Interval::new(-1.0, 1.0).sqrt(), Interval::ENTIRE);
        assert_eq!(Interval::point(1.0) / Interval::new(-1.0, 1.0), Interval::ENTIRE);
        assert_eq!(Interval::point(f64::NAN), Interval::ENTIRE);
        let big = Interval::point(1e300) * Interval::point(1e300);
        assert_eq!(big.hi, f64::INFINITY);
        assert!(big.lo >= 1e300);
        // The most negative exponent terminates and keeps 2^(−2³¹) > 0 inside.
        let tiny = Interval::point(2.0).powi(i32::MIN);
        assert!(tiny.lo <= 0.0 && tiny.hi > 0.0);
        // An underflowing product keeps the exact (negative) value inside.
        assert!((Interval::point(1e-300) * Interval::point(-1e-300)).lo < 0.0);
        assert!(Interval::point(1e20).sin() == Interval::new(-1.0, 1.0) || Interval::point(1e20).sin().hi - Interval::point(1e20).sin().lo < 1e-10);
        // An interval of width 1e-10 around 1: sin's result is at least that wide, and encloses.
        let i = Interval::around(1.0, 1e-10).sin();
        assert!(i.contains(1f64.sin()) && i.hi - i.lo >= 2e-10 * 1f64.cos() * 0.99);
    }
}
