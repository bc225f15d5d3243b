//! Complex numbers over `f64`, for the complex-step derivative
//! `f'(x) ≈ Im f(x + i h) / h` ([`crate::grad::GradientMethod::Complex`]).
//!
//! With `h` far below the input's own scale ([`Complex::step`]: `2^-300` of it) the step is far
//! below any rounding of the real part, and no difference is taken, so there is no subtractive
//! cancellation: on a smooth branch the derivative is as accurate as the f64 evaluation of the
//! function itself. The energy's branches are decided on
//! the real part only ([`Scalar::sign`]): `|A|`, the signs in `sgn(A)·cross(...)` and the
//! theory family's factors are analytic continuations of the branch the real point is on, so
//! the complex step differentiates that branch. Where the real point sits on a branch boundary
//! (a zero of `A`, of `H_k`, of `H_k + H_l`) there is no derivative and the step gives the one
//! of the branch f64 rounding picked.
//!
//! Why the step scales with the input, and not smaller: `Im` stays about `h |f'|`, and a product
//! of two imaginary parts about `h²` times the product of the real parts. The fixed step
//! `h = 1e-200` this code used before put those products near `1e-400`, in underflow, where x86
//! cores take a microcode assist on every such operation: one complex evaluation of a triangle's
//! ★1-HOT took 232 ns with a moved input against 66 ns with `h = 1e-150` and 62 ns with none
//! (`examples/complex_step_cost.rs`). It also lost the digits of every derivative below about
//! `1e-108`; with the relative step a derivative keeps them down to about `1e-218 / scale`.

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
    /// The fixed step [`Complex::step`] falls back to where the input's scale is zero or not a
    /// normal number (a degenerate triangle, which the energy refuses anyway).
    pub const STEP: f64 = 1e-200;

    /// The complex step for an input whose natural scale is `scale` (a length for a coordinate,
    /// a length² for a weight): the power of two at or below `scale · 2^-300`. The truncation
    /// error, relative `(h/scale)² ≈ 2^-600`, is far below rounding; products of two imaginary
    /// parts stay normal numbers (module documentation); `Im / h` divides by a power of two,
    /// exactly.
    #[inline(always)]
    pub fn step(scale: f64) -> f64 {
        // 2^⌊log2 scale⌋: the exponent bits alone.
        let power_of_two = f64::from_bits(scale.abs().to_bits() & (0x7ff << 52));
        let h = power_of_two * f64::from_bits((1023 - 300) << 52);
        if h.is_normal() { h } else { Self::STEP }
    }

    /// `re + i im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
}

operator!(Complex, Add, add, |a, b| Complex::new(a.re + b.re, a.im + b.im));
operator!(Complex, Sub, sub, |a, b| Complex::new(a.re - b.re, a.im - b.im));
operator!(Complex, Mul, mul, |a, b| Complex::new(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re));
impl Complex {
    /// `self / r` for `|r.im| ≤ |r.re|`: the textbook quotient scaled by the larger part.
    #[inline(always)]
    fn div_by_real_dominant(self, r: Self) -> Self {
        let t = r.im / r.re;
        let d = r.re + r.im * t;
        Complex::new((self.re + self.im * t) / d, (self.im - self.re * t) / d)
    }
    /// `self / r` for `|r.im| > |r.re|`.
    #[inline(always)]
    fn div_by_imag_dominant(self, r: Self) -> Self {
        let t = r.re / r.im;
        let d = r.re * t + r.im;
        Complex::new((self.re * t + self.im) / d, (self.im * t - self.re) / d)
    }
    /// Which of the two quotients applies.
    #[inline(always)]
    fn real_dominant(self) -> bool {
        self.im.abs() <= self.re.abs()
    }
}

impl Div for Complex {
    type Output = Self;
    // Smith's algorithm would guard against overflow of |r|²; here `r.im` is a step-sized
    // perturbation, so the textbook formula with the larger-part scaling is enough.
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        if r.real_dominant() {
            self.div_by_real_dominant(r)
        } else {
            self.div_by_imag_dominant(r)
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

/// `L` complex numbers, one per lane, that run through the generic code together: the
/// complex step's 9 input directions in one evaluation ([`crate::grad::local::complex_step`]).
///
/// Every operation is [`Complex`]'s own, lane by lane, so each lane has exactly the bits the
/// scalar [`Complex`] gives. Branches are shared: [`Scalar::sign`] answers for lane 0 and marks
/// the run diverged ([`super::Lanes::watch`]) where another lane's real part has another sign;
/// the complex step's lanes share their real parts, so they never diverge there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplexLanes<const L: usize> {
    /// The real parts.
    pub re: [f64; L],
    /// The imaginary parts.
    pub im: [f64; L],
}

impl<const L: usize> ComplexLanes<L> {
    /// Lane `l`.
    #[inline(always)]
    fn lane(&self, l: usize) -> Complex {
        Complex::new(self.re[l], self.im[l])
    }
    /// `op` lane by lane.
    #[inline(always)]
    fn zip(self, r: Self, op: impl Fn(Complex, Complex) -> Complex) -> Self {
        let mut out = self;
        for l in 0..L {
            let z = op(self.lane(l), r.lane(l));
            out.re[l] = z.re;
            out.im[l] = z.im;
        }
        out
    }
}

/// `impl Op for ComplexLanes<L>` as [`Complex`]'s `Op` in every lane.
macro_rules! lanewise {
    ($($tr:ident $f:ident),*) => {$(
        impl<const L: usize> $tr for ComplexLanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, r: Self) -> Self {
                self.zip(r, Complex::$f)
            }
        }
    )*};
}
lanewise!(Add add, Sub sub, Mul mul);

impl<const L: usize> Div for ComplexLanes<L> {
    type Output = Self;
    /// [`Complex`]'s quotient in every lane, both of its cases computed and one selected, so
    /// that the lanes stay one vector operation (the case not taken may divide by zero; it is
    /// discarded).
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        self.zip(r, |a, b| {
            let (real, imag) = (a.div_by_real_dominant(b), a.div_by_imag_dominant(b));
            if b.real_dominant() { real } else { imag }
        })
    }
}
impl<const L: usize> Neg for ComplexLanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        ComplexLanes { re: self.re.map(|x| -x), im: self.im.map(|x| -x) }
    }
}

impl<const L: usize> Scalar for ComplexLanes<L> {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        ComplexLanes { re: [x; L], im: [0.0; L] }
    }
    /// Lane 0's real part; marks the run diverged (code may branch on what it read).
    fn to_f64(&self) -> f64 {
        super::lanes::diverge();
        self.re[0]
    }
    /// Lane 0's real part's sign; marks the run diverged where another lane's differs.
    #[inline(always)]
    fn sign(&self) -> Ordering {
        let first = self.lane(0).sign();
        if (1..L).any(|l| self.lane(l).sign() != first) {
            super::lanes::diverge();
        }
        first
    }
    fn precision_name() -> String {
        format!("complex x{L}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_is_a_power_of_two_far_below_the_scale() {
        for scale in [1.0, 3.0, 1e-3, 7.5e12, 1e-5, 1e-7] {
            let h = Complex::step(scale);
            assert_eq!(h.to_bits() & ((1u64 << 52) - 1), 0, "a power of two");
            assert!(h <= scale * 2f64.powi(-300) && h > scale * 2f64.powi(-301), "scale {scale}: {h:e}");
        }
        assert_eq!(Complex::step(0.0), Complex::STEP);
        assert_eq!(Complex::step(1e-300), Complex::STEP, "below the normal range the fixed step");
    }

    #[test]
    fn complex_step_derivative_of_a_rational_function() {
        // f(x) = x³ / (1 + x), f'(2) = 28/9, with no cancellation.
        let h = Complex::step(2.0);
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
