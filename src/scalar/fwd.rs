//! A forward-mode dual number over any [`Scalar`].
//!
//! num-dual's types need an inner type implementing `num_traits::Float`, which MPFR and exact
//! rationals cannot. This type needs only the ring operations, so the same generic energy code
//! yields gradients in MPFR or exact arithmetic: the reference that f64 gradients are measured
//! against on ill-conditioned triangles.
//!
//! Over `f64` it is also the fast forward mode of [`crate::grad::GradientMethod::Fwd`]: a plain
//! `{ re, [f64; N] }` with no `Option` and no heap, `Copy`, so a clone is a register move and the
//! 9 derivative lanes vectorize. Quotients and square roots take one reciprocal and multiply the
//! lanes by it rather than dividing each lane.

use super::{Real, Scalar};
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A forward dual number: a value and `N` derivative components, over any scalar `S`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fwd<S, const N: usize> {
    /// The value.
    pub re: S,
    /// The derivatives along the `N` seeded directions.
    pub eps: [S; N],
}

impl<S: Scalar, const N: usize> Fwd<S, N> {
    /// A constant: every derivative zero.
    #[inline(always)]
    pub fn constant(re: S) -> Self {
        Fwd {
            re,
            eps: std::array::from_fn(|_| S::zero()),
        }
    }
    /// The `index`-th independent variable with value `re`.
    pub fn variable(re: S, index: usize) -> Self {
        let mut v = Self::constant(re);
        v.eps[index] = S::one();
        v
    }
    #[inline(always)]
    fn map_eps(&self, f: impl Fn(&S) -> S) -> [S; N] {
        std::array::from_fn(|i| f(&self.eps[i]))
    }
}

/// `a[i] = f(a[i], b[i])` for every tangent, in place: a plain loop over the lanes. A macro,
/// not a function taking a closure: a closure is compiled on its own, for the baseline CPU, and
/// inside an AVX2 caller (`crate::avx2`) LLVM left the product rule's closure out of line, one
/// call per tangent (7.8% of a Hessian-vector product, perf).
macro_rules! zip_in_place {
    ($a:expr, $b:expr, |$x:ident, $y:ident| $f:expr) => {
        for ($x, $y) in $a.iter_mut().zip($b) {
            *$x = $f;
        }
    };
}

impl<S: Scalar, const N: usize> Add for Fwd<S, N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        let Fwd { re, mut eps } = self;
        zip_in_place!(eps, &r.eps, |a, b| a.clone() + b.clone());
        Fwd { re: re + r.re, eps }
    }
}
impl<S: Scalar, const N: usize> Sub for Fwd<S, N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        let Fwd { re, mut eps } = self;
        zip_in_place!(eps, &r.eps, |a, b| a.clone() - b.clone());
        Fwd { re: re - r.re, eps }
    }
}
impl<S: Scalar, const N: usize> Mul for Fwd<S, N> {
    type Output = Self;
    // The product rule needs `+` inside `Mul`.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        // (a + a'ε)(b + b'ε) = ab + (a'b + ab')ε
        let Fwd { re, mut eps } = self;
        zip_in_place!(eps, &r.eps, |a, b| a.clone() * r.re.clone() + re.clone() * b.clone());
        Fwd { re: re * r.re, eps }
    }
}
impl<S: Scalar, const N: usize> Div for Fwd<S, N> {
    type Output = Self;
    // The quotient rule needs `*` and `-` inside `Div`.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        // (a/b)' = (a' - (a/b) b') / b: one reciprocal for all lanes. The value is a/b as the
        // plain scalar computes it, so the real part has the same bits as the scalar evaluation.
        let q = self.re / r.re.clone();
        let inv = S::one() / r.re;
        let mut eps = self.eps;
        zip_in_place!(eps, &r.eps, |a, b| (a.clone() - q.clone() * b.clone()) * inv.clone());
        Fwd { re: q, eps }
    }
}
impl<S: Scalar, const N: usize> Neg for Fwd<S, N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Fwd {
            eps: self.map_eps(|e| -e.clone()),
            re: -self.re,
        }
    }
}

impl<S: Scalar, const N: usize> Scalar for Fwd<S, N> {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Self::constant(S::from_f64(x))
    }
    #[inline(always)]
    fn to_f64(&self) -> f64 {
        self.re.to_f64()
    }
    #[inline(always)]
    fn sign(&self) -> Ordering {
        self.re.sign()
    }
    fn precision_name() -> String {
        format!("fwd<{}>", S::precision_name())
    }
}

impl<S: Real, const N: usize> Real for Fwd<S, N> {
    #[inline(always)]
    fn sqrt_real(&self) -> Self {
        let r = self.re.sqrt_real();
        let inv_two_r = S::one() / (r.clone() + r.clone());
        Fwd {
            eps: self.map_eps(|e| e.clone() * inv_two_r.clone()),
            re: r,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scalar::Exact;

    #[test]
    fn derivative_of_a_rational_function_is_exact() {
        // f(x) = x³ / (1 + x), f'(x) = (3x² (1+x) - x³) / (1+x)²; at x = 2: (36 - 8)/9 = 28/9.
        let x = Fwd::<Exact, 1>::variable(Exact::from_i64(2), 0);
        let f = x.cube() / (Fwd::one() + x);
        assert_eq!(f.eps[0], Exact::ratio(28, 9));
        assert_eq!(f.re, Exact::ratio(8, 3));
    }
}
