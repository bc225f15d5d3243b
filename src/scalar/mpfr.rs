//! MPFR floats with the precision in the type.

use super::{newtype_ops, Real, Scalar};
use rug::Float;
use std::cmp::Ordering;

/// An MPFR float of `BITS` bits. rug's owned operations keep the precision of the left operand,
/// and every value of this type is created with `BITS`, so no temporary can lose precision.
#[derive(Clone, Debug, PartialEq, PartialOrd)]
pub struct Mpfr<const BITS: u32>(pub Float);

/// The common choice: 256 bits, about 77 decimal digits.
pub type Mpfr256 = Mpfr<256>;

newtype_ops!(Mpfr<const BITS: u32>);

impl<const BITS: u32> Mpfr<BITS> {
    /// The MPFR float itself.
    pub fn inner(&self) -> &Float {
        &self.0
    }
}

/// The decimal expansion rug gives for the full `BITS` (enough digits to read back the same
/// value at this precision).
impl<const BITS: u32> std::fmt::Display for Mpfr<BITS> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl<const BITS: u32> Scalar for Mpfr<BITS> {
    fn from_f64(x: f64) -> Self {
        Mpfr(Float::with_val(BITS, x))
    }
    fn to_f64(&self) -> f64 {
        self.0.to_f64()
    }
    fn sign(&self) -> Ordering {
        self.0.cmp0().unwrap_or(Ordering::Equal)
    }
    fn precision_name() -> String {
        format!("mpfr:{BITS}")
    }
    fn is_finite_scalar(&self) -> bool {
        self.0.is_finite()
    }
}

impl<const BITS: u32> Real for Mpfr<BITS> {
    fn sqrt_real(&self) -> Self {
        Mpfr(self.0.clone().sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporaries_keep_the_type_precision() {
        let a = Mpfr::<300>::from_f64(1.0);
        let b = Mpfr::<300>::from_f64(3.0);
        let q = a / b;
        assert_eq!(q.0.prec(), 300);
        assert_eq!((q.clone() * q).0.prec(), 300);
    }
}
