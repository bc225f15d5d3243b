//! A running-error number: a value and a rigorous bound on its distance from the exact result.
//!
//! [`Bounded<S>`] implements [`Scalar`], so the energy's one generic path evaluated in
//! `Bounded<f64>` or `Bounded<Mpfr<BITS>>` returns the value that `f64` or `Mpfr<BITS>` alone
//! would (the same operations in the same order) *and* a bound on its error: no separate
//! rounding analysis that could drift from the kernel (the filter idea of CGAL's kernels).
//!
//! Each operation `z = x ∘ y` on values with bounds `ex`, `ey` propagates the operands' error
//! (`ex + ey` for a sum, `|x| ey + |y| ex + ex ey` for a product, `(|x| ey + |y| ex) / (|y| (|y| -
//! ey))` for a quotient, infinite when `ey ≥ |y|`) and adds its own rounding, `u |z|`, plus an
//! absolute floor (f64 only: it covers what underflow can lose). The bound's own arithmetic
//! rounds too; every new bound is inflated by `1 + 16u`, more than the `(1 + u)^k` of the at
//! most 8 operations a bound takes. A non-finite value or bound makes the bound infinite.
//!
//! A sign read from a value whose bound reaches zero is not certain ([`Scalar::sign_is_certain`]):
//! the energy then widens the term that sign chose (see `assemble::visit`), so a wrong branch can
//! only make the bound larger, never the value wrong beyond it.

use super::assemble::{EnergyError, Generic};
use super::breakdown::triangle_parts;
use super::filter::{signed_formula_parts, StaticFilter};
use super::spec::EnergySpec;
use crate::mesh::LabeledMesh;
use crate::scalar::{Mpfr, Scalar};
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A floating-point type whose rounding [`Bounded`] can bound.
pub trait Rounding: Scalar + PartialOrd {
    /// The unit roundoff `u`: a correctly rounded operation errs by at most `u |result|`.
    fn unit_roundoff() -> Self;
    /// An absolute error every operation may add on top of `u |result|`: for f64 a floor well
    /// above the smallest subnormal, so that what underflow loses in the bound's own arithmetic
    /// stays covered; zero for MPFR (its exponent range is beyond any input's reach).
    fn floor() -> Self;
    /// `+∞` in this type (the bound of what cannot be bounded).
    fn infinity() -> Self;
    /// Whether the value is finite (neither infinite nor NaN).
    fn is_finite_value(&self) -> bool;
    /// `|self|`.
    fn magnitude(&self) -> Self;
    /// The total of `spec` over `mesh` in `Bounded<Self>` and the triangle whose part carries the
    /// largest bound, with every triangle's part when `keep_per_triangle`, on rayon's pool: the
    /// generic kernel with its running bound, unless the type has a cheaper route to the same
    /// values and a rigorous bound (f64: the static filter).
    fn bounded_parts(mesh: &LabeledMesh, spec: &EnergySpec, keep_per_triangle: bool) -> Result<BoundedParts<Self>, EnergyError> {
        let _ = keep_per_triangle;
        Ok(BoundedParts::of(triangle_parts(&Generic, &mesh.topology, &mesh.labels, spec, true)?))
    }
}

/// A bounded evaluation's total, its worst triangle, and (when asked for) each triangle's part.
#[derive(Clone, Debug)]
pub struct BoundedParts<S> {
    /// The total and a rigorous bound on its error.
    pub total: Bounded<S>,
    /// Each triangle's part, in triangle order; empty when not asked for.
    pub per_triangle: Vec<Bounded<S>>,
    /// The first triangle whose part carries the largest bound (`None` for an empty mesh).
    pub worst_triangle: Option<usize>,
}

impl<S: Rounding> BoundedParts<S> {
    /// From a total and every triangle's part.
    pub(crate) fn of((total, per_triangle): (Bounded<S>, Vec<Bounded<S>>)) -> Self {
        let mut worst: Option<(usize, &S)> = None;
        for (t, p) in per_triangle.iter().enumerate() {
            if worst.is_none_or(|(_, b)| p.bound > *b) {
                worst = Some((t, &p.bound));
            }
        }
        let worst_triangle = worst.map(|(t, _)| t);
        BoundedParts { total, per_triangle, worst_triangle }
    }
}

impl Rounding for f64 {
    #[inline(always)]
    fn unit_roundoff() -> f64 {
        f64::EPSILON / 2.0
    }
    #[inline(always)]
    fn floor() -> f64 {
        // 2^-1000: values this small lose their relative accuracy to it, which makes them
        // unvouched in f64 (and `auto` escalates to MPFR, which has no underflow).
        f64::from_bits(((1023 - 1000) as u64) << 52)
    }
    #[inline(always)]
    fn infinity() -> f64 {
        f64::INFINITY
    }
    #[inline(always)]
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn magnitude(&self) -> f64 {
        self.abs()
    }
    fn bounded_parts(mesh: &LabeledMesh, spec: &EnergySpec, keep_per_triangle: bool) -> Result<BoundedParts<f64>, EnergyError> {
        let (topo, labels) = (&mesh.topology, &mesh.labels);
        if spec.every_term_counts() {
            return signed_formula_parts(topo, labels, spec, true, keep_per_triangle);
        }
        Ok(BoundedParts::of(triangle_parts(&StaticFilter, topo, labels, spec, true)?))
    }
}

impl<const BITS: u32> Rounding for Mpfr<BITS> {
    fn unit_roundoff() -> Self {
        Mpfr(rug::Float::with_val(BITS, rug::Float::u_exp(1, -(BITS as i32))))
    }
    fn floor() -> Self {
        Self::zero()
    }
    fn infinity() -> Self {
        Mpfr(rug::Float::with_val(BITS, rug::float::Special::Infinity))
    }
    fn is_finite_value(&self) -> bool {
        self.0.is_finite()
    }
    fn magnitude(&self) -> Self {
        Mpfr(self.0.clone().abs())
    }
}

/// A value and a bound on `|value − exact|`, where `exact` is what the same expression gives
/// in exact arithmetic on the same inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounded<S> {
    /// The computed value.
    pub value: S,
    /// A bound on `|value − exact|`.
    pub bound: S,
}

impl<S: Rounding> Bounded<S> {
    /// An exactly known value.
    pub fn exact(value: S) -> Self {
        let bound = if value.is_finite_value() { S::zero() } else { S::infinity() };
        Bounded { value, bound }
    }

    /// The new value with the operands' propagated error, plus this operation's own rounding,
    /// inflated for the rounding of the bound's arithmetic.
    ///
    /// No branch: a non-finite value or operand bound makes this bound infinite or NaN by
    /// itself (`|∞| u = ∞`, `∞ + x = ∞`, NaN spreads), and every reader of a bound treats
    /// "not finite" as "bounds nothing" (`f64_error_bound`, `sign_is_certain` and the divisor
    /// test all compare, and NaN compares false). A branch per operation cost more than the
    /// bound's arithmetic and kept the compiler from interleaving it with the value's.
    #[inline(always)]
    fn rounded(value: S, propagated: S) -> Self {
        let u = S::unit_roundoff();
        let own = value.magnitude() * u.clone() + S::floor();
        let bound = (propagated + own) * (S::one() + S::from_i64(16) * u) + S::floor();
        Bounded { value, bound }
    }

    /// `bound` rounded up to f64, plus the rounding of `value` to the f64 that reports print:
    /// a bound on `|value.to_f64() − exact|`.
    pub fn f64_error_bound(&self) -> f64 {
        let printed = self.value.to_f64();
        if !printed.is_finite() || !self.bound.is_finite_value() {
            return f64::INFINITY;
        }
        let gap = (S::from_f64(printed) - self.value.clone()).magnitude();
        up(up(self.bound.to_f64()) + up(gap.to_f64()))
    }
}

/// A number that knows how far its f64 rounding may be from the exact value of the expression
/// that produced it: what a command needs to print only what it can vouch for, one evaluation at
/// a time (sweeps, landscapes). [`Bounded`] and [`Exact`](crate::scalar::Exact) are.
pub trait Vouching: Scalar {
    /// Whether every value of this type is exact (then a computed zero area is an exact one).
    const EXACT: bool;
    /// The value rounded to f64, and a rigorous bound on its distance from the exact value
    /// (infinite where nothing is bounded).
    fn vouched_f64(&self) -> (f64, f64);
    /// The value, when it is exactly an f64 (a point that exact predicates may then test).
    fn as_exact_f64(&self) -> Option<f64>;
}

impl<S: Rounding> Vouching for Bounded<S> {
    const EXACT: bool = false;
    fn vouched_f64(&self) -> (f64, f64) {
        (self.value.to_f64(), self.f64_error_bound())
    }
    fn as_exact_f64(&self) -> Option<f64> {
        let f = self.value.to_f64();
        (self.bound.is_zero() && (S::from_f64(f) - self.value.clone()).is_zero()).then_some(f)
    }
}

/// `x` nudged up past the rounding of one conversion or addition.
fn up(x: f64) -> f64 {
    if x.is_nan() {
        f64::INFINITY
    } else {
        x * (1.0 + 2.0 * f64::EPSILON) + f64::from_bits(1)
    }
}

impl<S: Rounding> Add for Bounded<S> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: Self) -> Self {
        Self::rounded(self.value + rhs.value, self.bound + rhs.bound)
    }
}

impl<S: Rounding> Sub for Bounded<S> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: Self) -> Self {
        Self::rounded(self.value - rhs.value, self.bound + rhs.bound)
    }
}

impl<S: Rounding> Mul for Bounded<S> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, rhs: Self) -> Self {
        // |x| ey + |y| ex + ex ey, with one product fewer.
        let propagated = (self.value.magnitude() + self.bound.clone()) * rhs.bound + rhs.value.magnitude() * self.bound;
        Self::rounded(self.value * rhs.value, propagated)
    }
}

impl<S: Rounding> Div for Bounded<S> {
    type Output = Self;
    #[inline(always)]
    fn div(self, rhs: Self) -> Self {
        let ay = rhs.value.magnitude();
        // Rounded subtraction of two floats errs by u relative to the exact difference: the
        // final inflation covers it. A divisor whose bound reaches zero bounds nothing.
        if !(rhs.bound < ay) {
            return Bounded { value: self.value / rhs.value, bound: S::infinity() };
        }
        let margin = ay.clone() - rhs.bound.clone();
        let propagated = (self.value.magnitude() * rhs.bound + ay.clone() * self.bound) / (ay * margin);
        Self::rounded(self.value / rhs.value, propagated)
    }
}

impl<S: Rounding> Neg for Bounded<S> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Bounded { value: -self.value, bound: self.bound }
    }
}

impl<S: Rounding> Scalar for Bounded<S> {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        // Exact: f64 into f64, or into MPFR with at least 53 bits.
        Self::exact(S::from_f64(x))
    }
    #[inline(always)]
    fn from_i64(n: i64) -> Self {
        Self::exact(S::from_i64(n))
    }
    #[inline(always)]
    fn to_f64(&self) -> f64 {
        self.value.to_f64()
    }
    #[inline(always)]
    fn sign(&self) -> Ordering {
        self.value.sign()
    }
    fn precision_name() -> String {
        S::precision_name()
    }
    fn is_finite_scalar(&self) -> bool {
        self.value.is_finite_value()
    }
    #[inline(always)]
    fn sign_is_certain(&self) -> bool {
        // Finiteness first: `is_zero` reads a NaN as zero (its sign compares Equal), and a NaN
        // bound, which the branch-free operations produce, bounds nothing.
        let (v, b) = (&self.value, &self.bound);
        v.is_finite_value() && b.is_finite_value() && (b.is_zero() || *b < v.magnitude())
    }
    fn or_any_sign_of(self, term: &Self) -> Self {
        // The exact term is +T, −T or 0 where T is within `term.bound` of `term.value`; the
        // chosen one is within |chosen| + |term| + term.bound of each.
        let propagated = self.value.magnitude() + term.value.magnitude() + term.bound.clone();
        Self::rounded(self.value, propagated)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scalar::Exact;

    fn b(x: f64) -> Bounded<f64> {
        Bounded::from_f64(x)
    }

    #[test]
    fn cancellation_is_caught() {
        // (1 + 2^-60) - 1: f64 says 0, the bound must cover the true 2^-60.
        let z = (b(1.0) + b(2f64.powi(-60))) - b(1.0);
        assert_eq!(z.value, 0.0);
        assert!(z.bound >= 2f64.powi(-60));
        assert!(!z.sign_is_certain());
    }

    #[test]
    fn bound_covers_a_rational_expression() {
        // ((a/b - c) * d)² against exact, for awkward f64 inputs.
        let (a, bb, c, d) = (0.1, 3.0, 1.0 / 30.0 - 1e-17, 7e10);
        let v = ((b(a) / b(bb) - b(c)) * b(d)).square();
        let e = |x: f64| Exact::from_f64(x);
        let exact = ((e(a) / e(bb) - e(c)) * e(d)).square();
        let err = (Exact::from_f64(v.value) - exact).abs_value().to_f64();
        assert!(err <= v.bound, "error {err:e} > bound {:e}", v.bound);
        assert!(v.bound.is_finite());
    }

    #[test]
    fn an_overflow_is_never_a_certain_sign_or_a_finite_bound() {
        // ∞ − ∞ = NaN, and NaN · 0 has a NaN bound: the operations do not branch, so only the
        // readers stand between it and a sign read as certain or a bound read as 0.
        let big = b(1e300) * b(1e300);
        let nan = (big.clone() - big) * b(0.0);
        assert!(nan.bound.is_nan());
        assert!(!nan.sign_is_certain());
        assert!(!(nan.clone() + b(1.0)).sign_is_certain());
        assert!(nan.f64_error_bound().is_infinite());
    }

    #[test]
    fn division_by_an_uncertain_value_bounds_nothing() {
        let zeroish = (b(1.0) + b(1e-20)) - b(1.0);
        assert!(((b(1.0) / zeroish).bound).is_infinite());
    }

    #[test]
    fn mpfr_bounds_shrink_with_precision() {
        let third = |one: Bounded<Mpfr<64>>| one.clone() / (one.clone() + one.clone() + one);
        let t64 = third(Bounded::from_f64(1.0));
        let t256 = Bounded::<Mpfr<256>>::from_f64(1.0) / Bounded::<Mpfr<256>>::from_f64(3.0);
        assert!(t64.bound.to_f64() > 0.0 && t64.bound.to_f64() < 1e-18);
        assert!(t256.bound.to_f64() < 1e-75);
    }
}
