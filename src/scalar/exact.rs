//! Exact rational arithmetic (GMP through rug).

use super::{newtype_ops, Scalar};
use rug::Rational;
use std::cmp::Ordering;

/// An exact rational. Every finite `f64` converts exactly; division by zero is the caller's to
/// avoid (the geometry layer reports zero-area triangles before dividing).
#[derive(Clone, Debug, PartialEq, PartialOrd, Default)]
pub struct Exact(pub Rational);

newtype_ops!(Exact);

impl Exact {
    /// `num/den`, for reference values written as fractions.
    pub fn ratio(num: i64, den: i64) -> Self {
        Exact(Rational::from((num, den)))
    }
    /// `"p/q"` (or `"p"` for an integer), the form the CLI prints.
    pub fn to_fraction_string(&self) -> String {
        self.0.to_string()
    }
    /// The rational itself.
    pub fn as_rational(&self) -> &Rational {
        &self.0
    }
}

/// `p/q`, or `p` for an integer (exactly; the form the CLI prints).
impl std::fmt::Display for Exact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl Scalar for Exact {
    fn from_f64(x: f64) -> Self {
        // Non-finite inputs are rejected by mesh validation; NaN maps to 0 here rather than
        // panicking so that a stray value cannot crash an exact evaluation.
        Exact(Rational::from_f64(x).unwrap_or_default())
    }
    fn to_f64(&self) -> f64 {
        // Correctly rounded (GMP's own conversion truncates): round to 53 bits with MPFR, then
        // redo the rounding at the subnormal grid where the result lands there.
        let (mut f, dir) = rug::Float::with_val_round(53, &self.0, rug::float::Round::Nearest);
        f.subnormalize_ieee_round(dir, rug::float::Round::Nearest);
        f.to_f64()
    }
    fn sign(&self) -> Ordering {
        self.0.cmp0()
    }
    fn precision_name() -> String {
        "exact".into()
    }
    fn is_finite_scalar(&self) -> bool {
        true
    }
    fn from_i64(n: i64) -> Self {
        Exact(Rational::from(n))
    }
}
