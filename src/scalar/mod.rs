//! Number types the energies are evaluated in.
//!
//! Every formula in the crate is written once, generic over [`Scalar`]. The four backends are:
//!
//! - `f64` and every num-dual type (`Dual64`, `DualSVec64<N>`, `Dual2SVec64<N>`, ...), through
//!   one blanket impl over `DualNum<Primitive = f64>`;
//! - [`Mpfr<BITS>`]: an MPFR float whose precision is part of its type, so a temporary can never
//!   silently fall back to a lower precision;
//! - [`Exact`]: an exact rational. The energies are rational functions of the inputs
//!   ([SPEC §2](crate::docs::spec)), so this backend is the ground truth.
//! - [`Fwd<S, N>`]: a forward-mode dual number over *any* scalar, for gradients in MPFR or exact
//!   arithmetic (num-dual's types need a `num_traits::Float` inner type), and over `f64` the
//!   project's own fast forward mode (`Copy`, no `Option`, no heap);
//! - [`Rev`]: reverse mode, a value on a thread-local tape (one recording per triangle);
//! - [`Complex`]: complex numbers over `f64`, for the complex-step derivative.
//!
//! Only ring operations, division, conversion from `f64` and an exact sign are required; square
//! roots live in the [`Real`] extension, which `Exact` does not implement.
//!
//! # Example: a user's own generic quantity, with its derivative from a dual number
//!
//! Written once over [`Scalar`], the same function runs in f64, exactly, and in num-dual's
//! `Dual64`, whose `eps` part is the exact derivative (re-exported as `hotmesh::num_dual`, so
//! no version has to be pinned):
//!
//! ```
//! use hotmesh::mesh::LabeledMesh;
//! use hotmesh::num_dual::{Dual64, DualNum};
//! use hotmesh::scalar::{Exact, Scalar};
//!
//! /// The sum of squared edge lengths with vertex 0 shifted by `t` along x.
//! fn stretched<S: Scalar>(mesh: &LabeledMesh, t: &S) -> S {
//!     let coordinate = |v: usize, axis: usize| {
//!         let c = S::from_f64(mesh.labels.points[v][axis]);
//!         if v == 0 && axis == 0 { c + t.clone() } else { c }
//!     };
//!     mesh.topology.edge_ids().fold(S::zero(), |sum, e| {
//!         let [a, b] = mesh.topology.edge(e).map(|v| v.index());
//!         let dx = coordinate(a, 0) - coordinate(b, 0);
//!         let dy = coordinate(a, 1) - coordinate(b, 1);
//!         sum + dx.square() + dy.square()
//!     })
//! }
//!
//! let mesh = hotmesh::testmeshes::fig51();
//! let in_f64: f64 = stretched(&mesh, &0.0);
//! let exact: Exact = stretched(&mesh, &Exact::zero());
//! let dual = stretched(&mesh, &Dual64::from(0.0).derivative());
//! assert_eq!(dual.re, in_f64);
//! assert!((exact.to_f64() - in_f64).abs() <= 1e-14 * in_f64);
//! // The derivative by hand: 2 (x_0 − x_b) summed over the edges at vertex 0.
//! let x0 = mesh.labels.points[0][0];
//! let by_hand: f64 = mesh.topology.edge_ids().map(|e| mesh.topology.edge(e).map(|v| v.index())).filter_map(|[a, b]| match (a, b) {
//!     (0, b) | (b, 0) => Some(2.0 * (x0 - mesh.labels.points[b][0])),
//!     _ => None,
//! }).sum();
//! assert!((dual.eps - by_hand).abs() <= 1e-12);
//! ```

/// `impl Op for Type` from the formula alone: `operator!(Complex, Add, add, |a, b| ...)`. The
/// value types here (`Complex`, `Interval`) differ in their formulas, not in the trait
/// scaffolding around them, so that is written once. Before the modules, which use it.
macro_rules! operator {
    ($ty:ty, $tr:ident, $f:ident, |$a:ident, $b:ident| $body:expr) => {
        impl std::ops::$tr for $ty {
            type Output = Self;
            #[inline(always)]
            fn $f(self, $b: Self) -> Self {
                let $a = self;
                $body
            }
        }
    };
}

mod complex;
mod exact;
mod fwd;
mod interval;
mod lanes;
mod mpfr;
mod rev;
mod tape;

pub use complex::{Complex, ComplexLanes};
pub use exact::Exact;
pub use fwd::Fwd;
pub use interval::Interval;
pub use lanes::Lanes;
pub use mpfr::{Mpfr, Mpfr256};
pub use rev::Rev;
pub use tape::{LaneResults, Replay, Trace};

use num_dual::DualNum;
use std::cmp::Ordering;
use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic every energy needs. See the module documentation for the implementations.
pub trait Scalar:
    Clone
    + Debug
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Converts an `f64` exactly where the backend can (MPFR with ≥ 53 bits, rationals); as a
    /// constant (zero derivative part) for dual numbers.
    fn from_f64(x: f64) -> Self;
    /// The value (the real part, for dual numbers), rounded to the nearest `f64`.
    fn to_f64(&self) -> f64;
    /// The sign of the value (of the real part, for dual numbers). Exact for the exact and MPFR
    /// backends. NaN compares as `Equal`, which callers treat like a zero (no contribution).
    fn sign(&self) -> Ordering;
    /// A short name for reports: `f64`, `mpfr:256`, `exact`, `dual`.
    fn precision_name() -> String;

    /// `0`.
    fn zero() -> Self {
        Self::from_f64(0.0)
    }
    /// `1`.
    fn one() -> Self {
        Self::from_f64(1.0)
    }
    /// A small integer (the formulas' coefficients), exactly.
    fn from_i64(n: i64) -> Self {
        // Every integer we use (small coefficients) is exact in f64.
        Self::from_f64(n as f64)
    }
    /// Whether [`Scalar::sign`] says zero.
    fn is_zero(&self) -> bool {
        self.sign() == Ordering::Equal
    }
    /// Whether [`Scalar::sign`] is the sign of the exact result of the same expression. True for
    /// every backend that carries no error bound (their sign is what they computed); a
    /// running-error type (`energy::Bounded`) says false where its bound reaches zero.
    fn sign_is_certain(&self) -> bool {
        true
    }
    /// `self` is a term whose sign (+, − or not counted) was chosen from an uncertain sign, and
    /// the exact term may be `+term`, `−term` or 0: a bounded type widens its bound to cover all
    /// three. The identity elsewhere.
    fn or_any_sign_of(self, _term: &Self) -> Self {
        self
    }
    /// `x * x`, written once so the generic code reads like the formulas.
    fn square(&self) -> Self {
        self.clone() * self.clone()
    }
    /// `x * x * x`.
    fn cube(&self) -> Self {
        self.square() * self.clone()
    }
    /// `-1`, `0` or `1` as a scalar, from [`Scalar::sign`].
    fn signum_scalar(&self) -> Self {
        match self.sign() {
            Ordering::Less => Self::from_f64(-1.0),
            Ordering::Equal => Self::zero(),
            Ordering::Greater => Self::one(),
        }
    }
    /// Whether the value is a finite number (not an overflow or a NaN), in this type's own
    /// range: MPFR's exponent range and the rationals reach far beyond f64's.
    fn is_finite_scalar(&self) -> bool {
        self.to_f64().is_finite()
    }
    /// `|x|`, through [`Scalar::sign`] (so exact types stay exact).
    fn abs_value(&self) -> Self {
        if self.sign() == Ordering::Less {
            -self.clone()
        } else {
            self.clone()
        }
    }
    /// Integer power by repeated squaring; negative exponents invert.
    fn powi_scalar(&self, n: i32) -> Self {
        let mut base = if n < 0 {
            Self::one() / self.clone()
        } else {
            self.clone()
        };
        let mut e = n.unsigned_abs();
        let mut acc = Self::one();
        while e > 0 {
            if e & 1 == 1 {
                acc = acc * base.clone();
            }
            e >>= 1;
            if e > 0 {
                base = base.square();
            }
        }
        acc
    }
}

/// Scalars with a square root (everything but [`Exact`]).
pub trait Real: Scalar {
    /// `√x`, rounded as the type rounds.
    fn sqrt_real(&self) -> Self;
}

/// `f64` and every num-dual type over `f64`.
impl<T> Scalar for T
where
    T: DualNum<Primitive = f64> + Send + Sync,
{
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        T::from(x)
    }
    #[inline(always)]
    fn to_f64(&self) -> f64 {
        self.re()
    }
    #[inline(always)]
    fn sign(&self) -> Ordering {
        self.re().partial_cmp(&0.0).unwrap_or(Ordering::Equal)
    }
    fn precision_name() -> String {
        if std::any::TypeId::of::<T>() == std::any::TypeId::of::<f64>() {
            "f64".into()
        } else {
            "dual".into()
        }
    }
    #[inline(always)]
    fn square(&self) -> Self {
        self.clone() * self.clone()
    }
}

impl<T> Real for T
where
    T: DualNum<Primitive = f64> + Send + Sync,
{
    #[inline(always)]
    fn sqrt_real(&self) -> Self {
        DualNum::sqrt(self)
    }
}

/// Implements `Add`, `Sub`, `Mul`, `Div` (owned and by reference) and `Neg` for a newtype
/// around a rug number, so the wrappers stay one line each.
macro_rules! newtype_ops {
    ($ty:ident $(<const $p:ident: u32>)?) => {
        newtype_ops!(@bin $ty $(<const $p: u32>)?, Add, add);
        newtype_ops!(@bin $ty $(<const $p: u32>)?, Sub, sub);
        newtype_ops!(@bin $ty $(<const $p: u32>)?, Mul, mul);
        newtype_ops!(@bin $ty $(<const $p: u32>)?, Div, div);
        impl$(<const $p: u32>)? std::ops::Neg for $ty$(<$p>)? {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                Self(-self.0)
            }
        }
    };
    (@bin $ty:ident $(<const $p:ident: u32>)?, $tr:ident, $f:ident) => {
        impl$(<const $p: u32>)? std::ops::$tr for $ty$(<$p>)? {
            type Output = Self;
            #[inline]
            fn $f(self, rhs: Self) -> Self {
                Self(std::ops::$tr::$f(self.0, rhs.0))
            }
        }
        impl<'a $(, const $p: u32)?> std::ops::$tr<&'a $ty$(<$p>)?> for $ty$(<$p>)? {
            type Output = Self;
            #[inline]
            fn $f(self, rhs: &'a Self) -> Self {
                Self(std::ops::$tr::$f(self.0, &rhs.0))
            }
        }
    };
}
pub(crate) use newtype_ops;

#[cfg(test)]
mod tests {
    use super::*;

    fn field_identity<S: Scalar>() -> f64 {
        let a = S::from_f64(0.1);
        let b = S::from_f64(3.0);
        // (a + b)(a - b) - (a² - b²) vanishes in a field; its size tells the rounding.
        let lhs = (a.clone() + b.clone()) * (a.clone() - b.clone());
        let rhs = a.square() - b.square();
        (lhs - rhs).to_f64().abs()
    }

    #[test]
    fn exact_backend_satisfies_identities_exactly() {
        assert_eq!(field_identity::<Exact>(), 0.0);
        assert!(field_identity::<Mpfr256>() < 1e-70);
        assert!(field_identity::<f64>() < 1e-15);
    }

    #[test]
    fn powi_matches_repeated_multiplication() {
        let x = Exact::from_f64(1.5);
        assert_eq!(
            x.powi_scalar(5),
            x.clone() * x.clone() * x.clone() * x.clone() * x.clone()
        );
        assert_eq!(x.powi_scalar(-2) * x.square(), Exact::one());
        assert_eq!(x.powi_scalar(0), Exact::one());
    }

    #[test]
    fn sign_is_exact_below_f64_resolution() {
        // 1 + 2^-60 - 1 is positive in exact and MPFR-256 arithmetic, zero in f64.
        let tiny = 2f64.powi(-60);
        let e = Exact::one() + Exact::from_f64(tiny) - Exact::one();
        let m = Mpfr256::one() + Mpfr256::from_f64(tiny) - Mpfr256::one();
        let f = 1.0 + tiny - 1.0;
        assert_eq!(e.sign(), Ordering::Greater);
        assert_eq!(m.sign(), Ordering::Greater);
        assert_eq!(Scalar::sign(&f), Ordering::Equal);
    }
}
