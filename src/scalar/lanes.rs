//! [`Lanes<L>`]: `L` f64 values, one per triangle, that run through the generic code together.
//!
//! Every operation is lanewise, the same IEEE operation on each lane as on a plain `f64`, so a
//! lane's result has exactly the bits the scalar code gives for that triangle. What lanes cannot
//! share is a branch: [`Scalar::sign`] answers for lane 0, and where the lanes' signs differ it
//! marks the run as diverged (as does any [`Scalar::to_f64`], which code could branch on). The
//! caller asks [`Lanes::watch`] and redoes a diverged batch one triangle at a time. The
//! generic kernels branch only on a triangle's orientation, so on a mesh with one orientation no
//! batch diverges.

use super::Scalar;
use std::cell::Cell;
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

thread_local! {
    static DIVERGED: Cell<bool> = const { Cell::new(false) };
}

/// `L` values, one per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut out = self.0;
        for x in out.iter_mut() {
            *x = f(*x);
        }
        Lanes(out)
    }
    #[inline(always)]
    fn zip(self, r: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = self.0;
        for (x, y) in out.iter_mut().zip(r.0) {
            *x = f(*x, y);
        }
        Lanes(out)
    }

    /// Clears the divergence mark and returns what it was (for `Watch::diverged`): call it
    /// before running the generic code in lanes. Not a closure-taking wrapper, so that the code
    /// between the two calls is compiled inline with its caller (and its vector width).
    #[inline(always)]
    pub fn watch() -> Watch {
        Watch { outer: DIVERGED.with(|d| d.replace(false)) }
    }
}

/// An open [`Lanes::watch`].
#[must_use = "ask `diverged` whether the lanes took one path"]
pub struct Watch {
    outer: bool,
}

impl Watch {
    /// Whether a sign the code asked for since [`Lanes::watch`] differed between lanes (or a
    /// value was read as an `f64`): then the lanes' results mean nothing and the caller redoes
    /// them one at a time. Restores the mark of an enclosing watch.
    #[inline(always)]
    pub fn diverged(self) -> bool {
        DIVERGED.with(|d| d.replace(self.outer))
    }
}

/// Marks the current run as diverged (for lane types other than [`Lanes`] that share the mark).
pub(super) fn diverge() {
    DIVERGED.with(|d| d.set(true));
}

impl<const L: usize> Add for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        self.zip(r, |a, b| a + b)
    }
}
impl<const L: usize> Sub for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        self.zip(r, |a, b| a - b)
    }
}
impl<const L: usize> Mul for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        self.zip(r, |a, b| a * b)
    }
}
impl<const L: usize> Div for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        self.zip(r, |a, b| a / b)
    }
}
impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

impl<const L: usize> Scalar for Lanes<L> {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Lanes([x; L])
    }
    /// Lane 0's value; marks the run diverged (code may branch on what it read).
    fn to_f64(&self) -> f64 {
        diverge();
        self.0[0]
    }
    /// Lane 0's sign; marks the run diverged where another lane's differs.
    #[inline(always)]
    fn sign(&self) -> Ordering {
        let first = f64::sign(&self.0[0]);
        if self.0[1..].iter().any(|x| f64::sign(x) != first) {
            diverge();
        }
        first
    }
    fn precision_name() -> String {
        format!("f64x{L}")
    }
    #[inline(always)]
    fn square(&self) -> Self {
        self.map(|a| a * a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_what_f64_computes_and_report_divergent_signs() {
        let f = |x: Lanes<4>| if x.sign() == Ordering::Less { -x.square() } else { x.cube() / (x + Lanes::one()) };
        let x = Lanes([0.3, 1.7, 2.5, 1e-300]);
        let run = |g: &dyn Fn() -> Lanes<4>| {
            let watch = Lanes::<4>::watch();
            let y = g();
            (!watch.diverged()).then_some(y)
        };
        let y = run(&|| f(x)).expect("one sign in every lane");
        for (lane, &xi) in x.0.iter().enumerate() {
            assert_eq!(y.0[lane].to_bits(), (xi.cube() / (xi + 1.0)).to_bits());
        }
        assert!(run(&|| f(Lanes([0.3, -1.0, 2.0, 4.0]))).is_none());
        assert!(run(&|| Lanes::from_f64(Lanes([1.0; 4]).to_f64())).is_none());
        assert!(run(&|| f(x)).is_some(), "the mark is cleared for the next run");
    }
}
