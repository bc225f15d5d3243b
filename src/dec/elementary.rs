//! The numbers a known solution `u(x, y)` is written in ([`Elementary`]): every num-dual type
//! over f64 (f64 itself included), for the values and derivatives the solve uses, and
//! [`Bounded<f64>`], for rigorous bounds on how far those values are from the exact ones.
//!
//! A problem is written once ([`super::norms::Solution::u_at`]); `f = −Δu` comes from it in a
//! second-order jet of the same type ([`Elementary::Jet2`]: num-dual's `Dual2` for the dual
//! numbers, [`Jet`] for `Bounded`). In `Bounded<f64>` the value of every operation is the f64
//! one (libm's, for the elementary functions), and its bound comes from a rigorous enclosure of
//! the exact result ([`Interval`]), so libm's accuracy is never assumed.
//!
//! ```
//! use hotmesh::dec::{Manufactured, Solution};
//! // sin(πx) sin(πy) at (0.3, 0.7): libm's value, and a rigorous bound on its distance from the
//! // exact one (exact π, exact sines).
//! let u = Manufactured::SinSin.u_bounded([0.3, 0.7]);
//! assert_eq!(u.value, Manufactured::SinSin.u([0.3, 0.7]));
//! assert!(u.bound > 0.0 && u.bound < 1e-14);
//! ```

use crate::energy::Bounded;
use crate::scalar::Interval;
use num_dual::{Dual2, DualNum};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number type with the arithmetic and the elementary functions that known solutions are
/// written in. Constants enter through [`Elementary::constant`] (exact) or
/// [`Elementary::approx_constant`] (`π`, `1/3`, a decimal literal: within one ulp of the f64),
/// so that the rigorous type bounds the problem as written, not its f64 rounding.
pub trait Elementary: Clone + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    /// The second-order jet over this type that `−Δu` is computed in.
    type Jet2: Elementary;
    /// The exact value `v`.
    fn constant(v: f64) -> Self;
    /// A constant known to lie within one ulp of `v` (the f64 rounding of `π`, of `1/3`, ...).
    fn approx_constant(v: f64) -> Self;
    /// The f64 value (the real part of a dual number): what branches are decided on.
    fn re(&self) -> f64;
    /// Whether the value is certainly not zero (where `|x|` is differentiable).
    fn is_certainly_nonzero(&self) -> bool;
    /// `sin x`.
    fn sin(self) -> Self;
    /// `cos x`.
    fn cos(self) -> Self;
    /// `tan x`.
    fn tan(self) -> Self;
    /// `eˣ`.
    fn exp(self) -> Self;
    /// `ln x`.
    fn ln(self) -> Self;
    /// `√x`.
    fn sqrt(self) -> Self;
    /// `sinh x`.
    fn sinh(self) -> Self;
    /// `cosh x`.
    fn cosh(self) -> Self;
    /// `tanh x`.
    fn tanh(self) -> Self;
    /// `atan x`.
    fn atan(self) -> Self;
    /// `|x|`.
    fn abs(self) -> Self;
    /// `xⁿ`.
    fn powi(self, n: i32) -> Self;
    /// `x^p` for an exponent within one ulp of `p` (such as the f64 `1/3`).
    fn powf(self, p: f64) -> Self;
    /// The polar angle of the point `(x, y)` in `[0, 2π)` (0 at the origin), as a constant.
    fn polar_angle_of(x: f64, y: f64) -> Self;
    /// `r = √(x² + y²)`. A separate operation because a sum of squares is never negative, which
    /// the rigorous type needs at the origin (there its bound on `x² + y²` reaches below 0).
    fn radius(x: Self, y: Self) -> Self {
        (x.clone() * x + y.clone() * y).sqrt()
    }
    /// `(x² + y²)^p` for an exponent within one ulp of `p` (the same reason as [`Self::radius`]).
    fn radius_squared_powf(x: Self, y: Self, p: f64) -> Self {
        (x.clone() * x + y.clone() * y).powf(p)
    }
    /// `v + slope·t` in the jet (a variable when `slope` is 1, a constant when 0).
    fn jet2(v: Self, slope: f64) -> Self::Jet2;
    /// The jet's second derivative.
    fn second_derivative(jet: &Self::Jet2) -> Self;
}

/// The polar angle in `[0, 2π)` as f64 computes it (libm's `atan2`, shifted by f64 `2π`): the
/// value every f64 path uses, so that the rigorous one bounds exactly that value.
pub fn f64_polar_angle(x: f64, y: f64) -> f64 {
    let t = y.atan2(x);
    if t < 0.0 {
        t + 2.0 * std::f64::consts::PI
    } else {
        t
    }
}

/// The elementary functions of a num-dual type: num-dual's own.
macro_rules! forward_to_dual_num {
    ($($name:ident)*) => {$(
        fn $name(self) -> Self {
            DualNum::$name(&self)
        }
    )*};
}

/// The elementary functions of `Bounded<f64>`: libm's value, bounded by the interval function.
macro_rules! libm_value_with_interval_bound {
    ($($name:ident)*) => {$(
        fn $name(self) -> Self {
            ball(self.value.$name(), interval(&self).$name())
        }
    )*};
}

impl<D: DualNum<Primitive = f64> + Copy> Elementary for D {
    type Jet2 = Dual2<D>;
    fn constant(v: f64) -> Self {
        D::from(v)
    }
    fn approx_constant(v: f64) -> Self {
        D::from(v)
    }
    fn re(&self) -> f64 {
        num_dual::DualStruct::re(self)
    }
    fn is_certainly_nonzero(&self) -> bool {
        Elementary::re(self) != 0.0
    }
    forward_to_dual_num!(sin cos tan exp ln sqrt sinh cosh tanh atan);
    fn abs(self) -> Self {
        if Elementary::re(&self) < 0.0 {
            -self
        } else {
            self
        }
    }
    fn powi(self, n: i32) -> Self {
        DualNum::powi(&self, n)
    }
    fn powf(self, p: f64) -> Self {
        DualNum::powf(&self, p)
    }
    fn polar_angle_of(x: f64, y: f64) -> Self {
        D::from(f64_polar_angle(x, y))
    }
    fn jet2(v: Self, slope: f64) -> Dual2<D> {
        Dual2::new(v, D::from(slope), D::zero())
    }
    fn second_derivative(jet: &Dual2<D>) -> Self {
        // Dual2's v2 is the second derivative itself (not half of it).
        jet.v2
    }
}

/// A ball with the f64 `value` the f64 path computes and a bound reaching every point of
/// `exact`, an enclosure of the exact result.
fn ball(value: f64, exact: Interval) -> Bounded<f64> {
    Bounded { value, bound: exact.distance_bound(value) }
}

/// The interval a ball covers.
fn interval(x: &Bounded<f64>) -> Interval {
    Interval::around(x.value, x.bound)
}

/// `x² + y²` over the balls, never below 0 (a sum of squares is not).
fn sum_of_squares(x: &Bounded<f64>, y: &Bounded<f64>) -> Interval {
    let s = interval(x).square() + interval(y).square();
    Interval::new(s.lo.max(0.0), s.hi)
}

impl Elementary for Bounded<f64> {
    type Jet2 = Jet<Bounded<f64>>;
    fn constant(v: f64) -> Self {
        Bounded::exact(v)
    }
    fn approx_constant(v: f64) -> Self {
        let ulp = (v.next_up() - v).max(v - v.next_down());
        Bounded { value: v, bound: if v.is_finite() { ulp } else { f64::INFINITY } }
    }
    fn re(&self) -> f64 {
        self.value
    }
    fn is_certainly_nonzero(&self) -> bool {
        self.value.abs() > self.bound
    }
    libm_value_with_interval_bound!(sin cos tan exp ln sqrt sinh cosh tanh atan);
    fn abs(self) -> Self {
        // ||a| − |b|| ≤ |a − b|: the bound carries over.
        Bounded { value: self.value.abs(), bound: self.bound }
    }
    fn powi(self, n: i32) -> Self {
        ball(self.value.powi(n), interval(&self).powi(n))
    }
    fn powf(self, p: f64) -> Self {
        let exponent = interval(&Bounded::<f64>::approx_constant(p));
        ball(self.value.powf(p), interval(&self).pow(exponent))
    }
    fn polar_angle_of(x: f64, y: f64) -> Self {
        ball(f64_polar_angle(x, y), Interval::polar_angle(x, y))
    }
    fn radius(x: Self, y: Self) -> Self {
        let value = (x.value * x.value + y.value * y.value).sqrt();
        ball(value, sum_of_squares(&x, &y).sqrt())
    }
    fn radius_squared_powf(x: Self, y: Self, p: f64) -> Self {
        let value = (x.value * x.value + y.value * y.value).powf(p);
        let exponent = interval(&Bounded::<f64>::approx_constant(p));
        ball(value, sum_of_squares(&x, &y).pow(exponent))
    }
    fn jet2(v: Self, slope: f64) -> Jet<Bounded<f64>> {
        Jet::variable(v, slope)
    }
    fn second_derivative(jet: &Jet<Bounded<f64>>) -> Self {
        jet.dd.clone()
    }
}

/// A univariate second-order jet `(f, f', f'')` over any [`Elementary`] type: the Laplacian's
/// second derivatives for types num-dual's `Dual2` does not take (it needs a `DualNum`).
#[derive(Clone, Debug, PartialEq)]
pub struct Jet<T> {
    /// The value.
    pub v: T,
    /// The first derivative.
    pub d: T,
    /// The second derivative.
    pub dd: T,
}

impl<T: Elementary> Jet<T> {
    /// `v + slope·t`.
    pub fn variable(v: T, slope: f64) -> Self {
        Jet { v, d: T::constant(slope), dd: T::constant(0.0) }
    }

    fn constant_jet(v: T) -> Self {
        Jet::variable(v, 0.0)
    }

    /// `g(self)` from `g`, `g'` and `g''` at the value: `(g, g' d, g'' d² + g' dd)`.
    fn chain(self, g0: T, g1: T, g2: T) -> Self {
        let d2 = self.d.clone() * self.d.clone();
        Jet { v: g0, d: g1.clone() * self.d, dd: g2 * d2 + g1 * self.dd }
    }
}

impl<T: Elementary> Add for Jet<T> {
    type Output = Self;
    fn add(self, b: Self) -> Self {
        Jet { v: self.v + b.v, d: self.d + b.d, dd: self.dd + b.dd }
    }
}

impl<T: Elementary> Sub for Jet<T> {
    type Output = Self;
    fn sub(self, b: Self) -> Self {
        Jet { v: self.v - b.v, d: self.d - b.d, dd: self.dd - b.dd }
    }
}

impl<T: Elementary> Neg for Jet<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Jet { v: -self.v, d: -self.d, dd: -self.dd }
    }
}

impl<T: Elementary> Mul for Jet<T> {
    type Output = Self;
    fn mul(self, b: Self) -> Self {
        let two = T::constant(2.0);
        Jet {
            v: self.v.clone() * b.v.clone(),
            d: self.d.clone() * b.v.clone() + self.v.clone() * b.d.clone(),
            dd: self.dd * b.v + two * self.d * b.d + self.v * b.dd,
        }
    }
}

impl<T: Elementary> Div for Jet<T> {
    type Output = Self;
    fn div(self, b: Self) -> Self {
        // From a = q b: a' = q' b + q b', a'' = q'' b + 2 q' b' + q b''.
        let q = self.v / b.v.clone();
        let q1 = (self.d - q.clone() * b.d.clone()) / b.v.clone();
        let q2 = (self.dd - T::constant(2.0) * q1.clone() * b.d - q.clone() * b.dd) / b.v;
        Jet { v: q, d: q1, dd: q2 }
    }
}

impl<T: Elementary> Elementary for Jet<T> {
    type Jet2 = Jet<Jet<T>>;
    fn constant(v: f64) -> Self {
        Jet::constant_jet(T::constant(v))
    }
    fn approx_constant(v: f64) -> Self {
        Jet::constant_jet(T::approx_constant(v))
    }
    fn re(&self) -> f64 {
        self.v.re()
    }
    fn is_certainly_nonzero(&self) -> bool {
        self.v.is_certainly_nonzero()
    }
    fn sin(self) -> Self {
        let (s, c) = (self.v.clone().sin(), self.v.clone().cos());
        self.chain(s.clone(), c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = (self.v.clone().sin(), self.v.clone().cos());
        self.chain(c.clone(), -s, -c)
    }
    fn tan(self) -> Self {
        let t = self.v.clone().tan();
        let t1 = T::constant(1.0) + t.clone() * t.clone();
        let t2 = T::constant(2.0) * t.clone() * t1.clone();
        self.chain(t, t1, t2)
    }
    fn exp(self) -> Self {
        let e = self.v.clone().exp();
        self.chain(e.clone(), e.clone(), e)
    }
    fn ln(self) -> Self {
        let inv = T::constant(1.0) / self.v.clone();
        let l = self.v.clone().ln();
        self.chain(l, inv.clone(), -(inv.clone() * inv))
    }
    fn sqrt(self) -> Self {
        let s = self.v.clone().sqrt();
        let s1 = T::constant(0.5) / s.clone();
        let s2 = -(s1.clone() / (T::constant(2.0) * self.v.clone()));
        self.chain(s, s1, s2)
    }
    fn sinh(self) -> Self {
        let (s, c) = (self.v.clone().sinh(), self.v.clone().cosh());
        self.chain(s.clone(), c, s)
    }
    fn cosh(self) -> Self {
        let (s, c) = (self.v.clone().sinh(), self.v.clone().cosh());
        self.chain(c.clone(), s, c)
    }
    fn tanh(self) -> Self {
        let t = self.v.clone().tanh();
        let t1 = T::constant(1.0) - t.clone() * t.clone();
        let t2 = -(T::constant(2.0) * t.clone() * t1.clone());
        self.chain(t, t1, t2)
    }
    fn atan(self) -> Self {
        let q = T::constant(1.0) / (T::constant(1.0) + self.v.clone() * self.v.clone());
        let a = self.v.clone().atan();
        let a2 = -(T::constant(2.0) * self.v.clone() * q.clone() * q.clone());
        self.chain(a, q, a2)
    }
    fn abs(self) -> Self {
        // Differentiable only where the sign is certain; elsewhere the derivatives bound nothing.
        let sign = if !self.v.is_certainly_nonzero() {
            f64::NAN
        } else if self.v.re() < 0.0 {
            -1.0
        } else {
            1.0
        };
        let a = self.v.clone().abs();
        self.chain(a, T::constant(sign), T::constant(0.0))
    }
    fn powi(self, n: i32) -> Self {
        match n {
            0 => Self::constant(1.0),
            1 => self,
            _ => {
                let p1 = self.v.clone().powi(n - 1);
                let p2 = self.v.clone().powi(n - 2);
                let p = self.v.clone().powi(n);
                let (k, k1) = (T::constant(n as f64), T::constant((n as f64) * (n as f64 - 1.0)));
                self.chain(p, k * p1, k1 * p2)
            }
        }
    }
    fn powf(self, p: f64) -> Self {
        // x^p, p x^p / x, p (p − 1) x^p / x²: the exponent is never rounded again.
        let e = T::approx_constant(p);
        let value = self.v.clone().powf(p);
        let first = e.clone() * value.clone() / self.v.clone();
        let second = e.clone() * (e - T::constant(1.0)) * value.clone() / (self.v.clone() * self.v.clone());
        self.chain(value, first, second)
    }
    fn polar_angle_of(x: f64, y: f64) -> Self {
        Jet::constant_jet(T::polar_angle_of(x, y))
    }
    fn jet2(v: Self, slope: f64) -> Jet<Jet<T>> {
        Jet::variable(v, slope)
    }
    fn second_derivative(jet: &Jet<Jet<T>>) -> Self {
        jet.dd.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jets_match_num_dual_second_derivatives() {
        // The same function in Dual2 (num-dual) and in Jet<f64 ball>: equal values, bounds covering.
        fn g<D: Elementary>(x: D) -> D {
            let pi = D::approx_constant(std::f64::consts::PI);
            (x.clone() * pi).sin() * x.clone().exp() / (D::constant(1.0) + x.clone() * x.clone()).sqrt() + x.clone().powf(1.0 / 3.0) * x.clone().atan()
                - x.clone().ln().tanh()
                + x.clone().sinh() / x.clone().cosh()
                + x.clone().tan().abs()
                + x.powi(3)
        }
        for x in [0.3, 0.7, 1.9, 2.6] {
            let reference: Dual2<f64> = g(Dual2::new(x, 1.0, 0.0));
            let jet = g(Jet::<Bounded<f64>>::variable(Bounded::exact(x), 1.0));
            for (got, want) in [(&jet.v, reference.re), (&jet.d, reference.v1), (&jet.dd, reference.v2)] {
                assert!((got.value - want).abs() <= got.bound + 1e-13 * want.abs().max(1.0), "x {x}: {got:?} against {want}");
                assert!(got.bound < 1e-12 * want.abs().max(1.0), "x {x}: bound {:e}", got.bound);
            }
        }
    }

    #[test]
    fn a_kink_is_not_differentiated() {
        let j = Jet::<Bounded<f64>>::variable(Bounded::exact(0.0), 1.0).abs();
        assert!(!j.d.bound.is_finite());
        let j = Jet::<Bounded<f64>>::variable(Bounded::exact(-2.0), 1.0).abs();
        assert_eq!((j.v.value, j.d.value, j.dd.value), (2.0, -1.0, 0.0));
    }
}
