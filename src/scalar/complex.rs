//! Complex numbers over `f64`, for the complex-step derivative
//! `f'(x) ≈ Im f(x + i h) / h` ([`crate::grad::GradientMethod::Complex`]).
//!
//! With `h = 1e-200` the step is far below any rounding of the real part, and no difference is
//! taken, so there is no subtractive cancellation: on a smooth branch the derivative is as
//! accurate as the f64 evaluation of the function itself. The energy's branches are decided on
//! the real part only ([`Scalar::sign`]): `|A|`, the signs in `sgn(A)·cross(...)` and the
//! theory family's factors are analytic continuations of the branch the real point is on, so
//! the complex step differentiates that branch. Where the real point sits on a branch boundary
//! (a zero of `A`, of `H_k`, of `H_k + H_l`) there is no derivative and the step gives the one
//! of the branch f64 rounding picked.
//!
//! `Im` stays about `h |f'|`: a derivative below ~1e-108 in size underflows to subnormal or zero
//! and loses digits, a documented limit of the fixed step.

use super::{Real, Scalar};
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A complex number for the complex-step derivative: `re + i im`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Complex {
    /// The real part.
    pub re: f64,
    /// The imaginary part.
    pub im: f64,
}

impl Complex {
    /// The complex step used by [`crate::grad::GradientMethod::Complex`].
    pub const STEP: f64 = 1e-200;

    /// `re + i im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
}

impl Add for Complex {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        Complex::new(self.re + r.re, self.im + r.im)
    }
}
impl Sub for Complex {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        Complex::new(self.re - r.re, self.im - r.im)
    }
}
impl Mul for Complex {
    type Output = Self;
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        Complex::new(self.re * r.re - self.im * r.im, self.re * r.im + self.im * r.re)
    }
}
impl Div for Complex {
    type Output = Self;
    // Smith's algorithm would guard against overflow of |r|²; here `r.im` is a step-sized
    // perturbation, so the textbook formula with the larger-part scaling is enough.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        if r.im.abs() <= r.re.abs() {
            let t = r.im / r.re;
            let d = r.re + r.im * t;
            Complex::new((self.re + self.im * t) / d, (self.im - self.re * t) / d)
        } else {
            let t = r.re / r.im;
            let d = r.re * t + r.im;
            Complex::new((self.re * t + self.im) / d, (self.im * t - self.re) / d)
        }
    }
}
impl Neg for Complex {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Complex::new(-self.re, -self.im)
    }
}

impl Scalar for Complex {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Complex::new(x, 0.0)
    }
    #[inline(always)]
    fn to_f64(&self) -> f64 {
        self.re
    }
    /// The branch is the real part's (module documentation).
    #[inline(always)]
    fn sign(&self) -> Ordering {
        self.re.partial_cmp(&0.0).unwrap_or(Ordering::Equal)
    }
    fn precision_name() -> String {
        "complex".into()
    }
}

impl Real for Complex {
    /// The principal root: `√(re + i im) = (s, im / 2s)` with `s = √((|z| + re)/2)`, written
    /// without `|z|` cancelling for a small imaginary part.
    fn sqrt_real(&self) -> Self {
        if self.im == 0.0 && self.re >= 0.0 {
            return Complex::new(self.re.sqrt(), 0.0);
        }
        let m = self.re.hypot(self.im);
        if self.re >= 0.0 {
            let s = (0.5 * (m + self.re)).sqrt();
            Complex::new(s, self.im / (2.0 * s))
        } else {
            let t = (0.5 * (m - self.re)).sqrt();
            Complex::new(self.im.abs() / (2.0 * t), t.copysign(self.im))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complex_step_derivative_of_a_rational_function() {
        // f(x) = x³ / (1 + x), f'(2) = 28/9, with no cancellation.
        let h = Complex::STEP;
        let x = Complex::new(2.0, h);
        let f = x.cube() / (Complex::one() + x);
        assert_eq!(f.re, 8.0 / 3.0);
        assert!((f.im / h - 28.0 / 9.0).abs() <= 2.0 * f64::EPSILON * 28.0 / 9.0);
    }

    #[test]
    fn field_operations_and_sqrt() {
        let a = Complex::new(3.0, 4.0);
        let b = Complex::new(-1.0, 2.0);
        let q = (a * b) / b;
        assert!((q.re - 3.0).abs() < 1e-15 && (q.im - 4.0).abs() < 1e-15);
        let s = a.sqrt_real();
        assert_eq!((s.re, s.im), (2.0, 1.0));
        let s = Complex::new(-4.0, 0.0).sqrt_real();
        assert_eq!((s.re, s.im), (0.0, 2.0));
    }
}
