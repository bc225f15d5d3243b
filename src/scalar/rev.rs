//! Reverse mode: a recording of one run of a generic function, compiled into a
//! [`Trace`] and replayed forward and backward ([`super::tape`]).
//!
//! The cheap-gradient principle: one forward sweep records every elementary operation, one
//! backward sweep accumulates the adjoints, and the whole gradient costs a small constant times
//! one evaluation, whatever the number of inputs. For a triangle (9 inputs, 1 output) that beats
//! carrying 9 forward lanes.
//!
//! The record lives in a thread-local buffer, so [`Rev`] is a plain `Copy` pair `(value, node)`
//! that satisfies [`Scalar`] and runs through the same generic energy code as every other
//! backend. A recording starts at the buffer's current end and truncates back to it, so
//! recordings nest and each thread of a parallel pass has its own: the result is a function of
//! the inputs only, with the same bits on any number of threads.
//!
//! [`Rev::gradient`] records and replays at one point. [`Rev::trace`] hands out the compiled
//! trace, which [`super::Replay`] runs at many points with the same sign decisions, `L` at a
//! time: that is how [`crate::grad::GradientMethod::Reverse`] differentiates a mesh, recording once per
//! sign pattern, not once per triangle.
//!
//! A [`Rev`] value means something only inside the closure that [`Rev::gradient`] runs, on that
//! thread; it must not escape it (the energy code never stores one).

use super::tape::{sign_of, Instr, Op, Replay, Trace};
use super::{Real, Scalar};
use std::cell::RefCell;
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The node index of a constant that is not recorded (yet): it has no adjoint.
const CONST: u32 = u32::MAX;

#[derive(Default)]
struct Recorder {
    instrs: Vec<Instr>,
    values: Vec<f64>,
    /// Every sign the code asked for: `(node, sign)`.
    guards: Vec<(u32, Ordering)>,
    /// How many times a value was read as an `f64`: code may branch on what it read.
    value_reads: usize,
}

thread_local! {
    static RECORDER: RefCell<Recorder> = RefCell::new(Recorder::default());
    static REPLAY: RefCell<Replay<1>> = RefCell::new(Replay::default());
}

fn push(op: Op, a: u32, b: u32, value: f64) -> u32 {
    RECORDER.with(|r| {
        let r = &mut *r.borrow_mut();
        let i = r.instrs.len();
        assert!(i < CONST as usize, "reverse-mode tape overflow");
        r.instrs.push(Instr { op, a, b });
        r.values.push(value);
        i as u32
    })
}

/// A value on the current thread's record (or a constant).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rev {
    value: f64,
    node: u32,
}

impl Rev {
    #[inline(always)]
    fn constant(value: f64) -> Self {
        Rev { value, node: CONST }
    }

    /// The node of this value, recording a constant where it meets a variable.
    fn node(self) -> u32 {
        if self.node == CONST {
            push(Op::Const, 0, 0, self.value)
        } else {
            self.node
        }
    }

    /// `op(self)` with value `value`; constants fold.
    #[inline(always)]
    fn unary(self, op: Op, value: f64) -> Self {
        if self.node == CONST {
            return Rev::constant(value);
        }
        Rev { value, node: push(op, self.node, 0, value) }
    }

    /// `op(self, r)` with value `value`; constants fold.
    #[inline(always)]
    fn binary(self, op: Op, r: Self, value: f64) -> Self {
        if self.node == CONST && r.node == CONST {
            return Rev::constant(value);
        }
        Rev { value, node: push(op, self.node(), r.node(), value) }
    }

    /// The value of this node (counted: reading values inside a recording is what the tape's statistics report).
    pub fn value(&self) -> f64 {
        RECORDER.with(|r| r.borrow_mut().value_reads += 1);
        self.value
    }

    /// `f(x)` and the compiled trace of that run, which [`Replay`] evaluates and differentiates
    /// at `x` and, if [`Trace::replayable`], wherever the guards hold. `f` may fail (a zero-area
    /// triangle); the record is restored either way.
    pub fn trace<const N: usize, E>(
        x: &[f64; N],
        f: impl FnOnce(&[Rev; N]) -> Result<Rev, E>,
    ) -> Result<(f64, Trace<N>), E> {
        let (start, reads, first_guard) =
            RECORDER.with(|r| {
                let r = r.borrow();
                (r.instrs.len(), r.value_reads, r.guards.len())
            });
        let vars: [Rev; N] = std::array::from_fn(|i| Rev { value: x[i], node: push(Op::Input, 0, 0, x[i]) });
        let out = f(&vars).map(|y| (y.value, y.node()));
        RECORDER.with(|r| {
            let r = &mut *r.borrow_mut();
            let result = out.map(|(value, output)| {
                let trace = Trace::compile(
                    &r.instrs[start..],
                    &r.values[start..],
                    start as u32,
                    &r.guards[first_guard..],
                    output,
                    r.value_reads == reads,
                );
                (value, trace)
            });
            r.instrs.truncate(start);
            r.values.truncate(start);
            r.guards.truncate(first_guard);
            result
        })
    }

    /// `f(x)` and `∇f(x)` by one recording and one replay (forward and backward sweep).
    pub fn gradient<const N: usize, E>(
        x: &[f64; N],
        f: impl FnOnce(&[Rev; N]) -> Result<Rev, E>,
    ) -> Result<(f64, [f64; N]), E> {
        let (_, trace) = Self::trace(x, f)?;
        Ok(REPLAY.with(|replay| {
            let replay = &mut *replay.borrow_mut();
            let r = replay.gradient(&trace, |inputs| {
                for (lane, xi) in inputs.iter_mut().zip(x) {
                    *lane = [*xi];
                }
            });
            debug_assert!(r.valid(0), "a trace holds where it was recorded");
            (r.value(0), r.gradient(0))
        }))
    }
}

impl Add for Rev {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        self.binary(Op::Add, r, self.value + r.value)
    }
}
impl Sub for Rev {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        self.binary(Op::Sub, r, self.value - r.value)
    }
}
impl Mul for Rev {
    type Output = Self;
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        self.binary(Op::Mul, r, self.value * r.value)
    }
}
impl Div for Rev {
    type Output = Self;
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        self.binary(Op::Div, r, self.value / r.value)
    }
}
impl Neg for Rev {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.unary(Op::Neg, -self.value)
    }
}

impl Scalar for Rev {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Rev::constant(x)
    }
    #[inline(always)]
    fn to_f64(&self) -> f64 {
        self.value()
    }
    /// Recorded as a guard of the trace: the code may branch on it.
    #[inline(always)]
    fn sign(&self) -> Ordering {
        let s = sign_of(self.value);
        if self.node != CONST {
            RECORDER.with(|r| r.borrow_mut().guards.push((self.node, s)));
        }
        s
    }
    fn precision_name() -> String {
        "reverse".into()
    }
    /// One node instead of a product of two equal parents.
    #[inline(always)]
    fn square(&self) -> Self {
        self.unary(Op::Square, self.value * self.value)
    }
}

impl Real for Rev {
    #[inline(always)]
    fn sqrt_real(&self) -> Self {
        self.unary(Op::Sqrt, self.value.sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_of_a_rational_function() {
        // f(x, y) = x² y / (x + y): ∂f/∂x = (x² y + 2 x y²)/(x+y)², ∂f/∂y = x³/(x+y)².
        let (v, g) = Rev::gradient(&[2.0, 3.0], |[x, y]| {
            Ok::<_, ()>(x.square() * *y / (*x + *y))
        })
        .unwrap();
        assert_eq!(v, 12.0 / 5.0);
        assert!((g[0] - (12.0 + 36.0) / 25.0).abs() < 1e-15);
        assert!((g[1] - 8.0 / 25.0).abs() < 1e-15);
    }

    #[test]
    fn recordings_nest_and_restore_the_tape() {
        let (_, outer) = Rev::gradient(&[1.5], |[x]| {
            let (_, inner) = Rev::gradient(&[4.0], |[y]| Ok::<_, ()>(y.cube())).unwrap();
            assert_eq!(inner, [48.0]);
            Ok::<_, ()>(*x * *x * Rev::from_f64(inner[0]))
        })
        .unwrap();
        assert_eq!(outer, [2.0 * 1.5 * 48.0]);
        assert_eq!(RECORDER.with(|r| r.borrow().instrs.len()), 0);
        let failed: Result<(f64, [f64; 1]), &str> = Rev::gradient(&[1.0], |[x]| {
            let _ = *x * *x;
            Err("no")
        });
        assert!(failed.is_err());
        assert_eq!(RECORDER.with(|r| r.borrow().instrs.len()), 0);
    }

    #[test]
    fn constant_output_has_zero_gradient() {
        let (v, g) = Rev::gradient(&[1.0, 2.0], |_| Ok::<_, ()>(Rev::from_f64(7.0))).unwrap();
        assert_eq!((v, g), (7.0, [0.0, 0.0]));
    }
}
