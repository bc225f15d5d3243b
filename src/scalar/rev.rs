//! Reverse mode: a small tape over `f64`, one recording per call of [`Rev::gradient`].
//!
//! The cheap-gradient principle: one forward sweep records every elementary operation with its
//! two local partials, one backward sweep over the record accumulates the adjoints, and the
//! whole gradient costs a small constant times one evaluation, whatever the number of inputs.
//! For a triangle (9 inputs, 1 output) that beats carrying 9 forward lanes.
//!
//! The tape lives in a thread-local buffer, so [`Rev`] is a plain `Copy` pair `(value, node)`
//! that satisfies [`Scalar`] and runs through the same generic energy code as every other
//! backend. A recording starts at the tape's current end and truncates back to it, so
//! recordings nest and each thread of a parallel pass has its own tape: the result is a function
//! of the inputs only, with the same bits on any number of threads.
//!
//! A [`Rev`] value means something only inside the closure that [`Rev::gradient`] runs, on that
//! thread; it must not escape it (the energy code never stores one).

use super::{Real, Scalar};
use std::cell::RefCell;
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The node index of a constant: it has no adjoint and records nothing.
const CONST: u32 = u32::MAX;

/// One recorded operation: up to two parents and `∂(this)/∂(parent)`.
#[derive(Clone, Copy)]
struct Node {
    parents: [u32; 2],
    partials: [f64; 2],
}

#[derive(Default)]
struct Tape {
    nodes: Vec<Node>,
    adjoints: Vec<f64>,
}

thread_local! {
    static TAPE: RefCell<Tape> = const { RefCell::new(Tape { nodes: Vec::new(), adjoints: Vec::new() }) };
}

/// A value on the current thread's tape (or a constant).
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

    /// Records `value` with parents `a`, `b` (either may be a constant, which is dropped).
    #[inline(always)]
    fn record(value: f64, a: (u32, f64), b: (u32, f64)) -> Self {
        let node = match (a.0 == CONST, b.0 == CONST) {
            (true, true) => return Rev::constant(value),
            (false, true) => push(Node { parents: [a.0, CONST], partials: [a.1, 0.0] }),
            (true, false) => push(Node { parents: [b.0, CONST], partials: [b.1, 0.0] }),
            (false, false) => push(Node { parents: [a.0, b.0], partials: [a.1, b.1] }),
        };
        Rev { value, node }
    }

    pub fn value(&self) -> f64 {
        self.value
    }

    /// `f(x)` and `∇f(x)` by one recording and one backward sweep. `f` may fail (a zero-area
    /// triangle); the tape is restored either way.
    pub fn gradient<const N: usize, E>(
        x: &[f64; N],
        f: impl FnOnce(&[Rev; N]) -> Result<Rev, E>,
    ) -> Result<(f64, [f64; N]), E> {
        let start = TAPE.with(|t| t.borrow().nodes.len());
        let vars: [Rev; N] = std::array::from_fn(|i| Rev {
            value: x[i],
            node: push(Node { parents: [CONST; 2], partials: [0.0; 2] }),
        });
        let out = f(&vars);
        TAPE.with(|t| {
            let tape = &mut *t.borrow_mut();
            let result = out.map(|y| {
                let mut grad = [0.0; N];
                if y.node != CONST {
                    backward(tape, start, y.node as usize);
                    for (g, v) in grad.iter_mut().zip(&vars) {
                        *g = tape.adjoints[v.node as usize - start];
                    }
                }
                (y.value, grad)
            });
            tape.nodes.truncate(start);
            result
        })
    }
}

#[inline(always)]
fn push(node: Node) -> u32 {
    TAPE.with(|t| {
        let nodes = &mut t.borrow_mut().nodes;
        let i = nodes.len();
        assert!(i < CONST as usize, "reverse-mode tape overflow");
        nodes.push(node);
        i as u32
    })
}

/// Adjoints of nodes `start..=out` for output `out`, in `tape.adjoints[node - start]`.
fn backward(tape: &mut Tape, start: usize, out: usize) {
    let Tape { nodes, adjoints } = tape;
    adjoints.clear();
    adjoints.resize(out + 1 - start, 0.0);
    adjoints[out - start] = 1.0;
    for i in (start..=out).rev() {
        let a = adjoints[i - start];
        if a == 0.0 {
            continue;
        }
        let n = nodes[i];
        for (p, d) in n.parents.into_iter().zip(n.partials) {
            if p != CONST {
                adjoints[p as usize - start] += d * a;
            }
        }
    }
}

impl Add for Rev {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        Rev::record(self.value + r.value, (self.node, 1.0), (r.node, 1.0))
    }
}
impl Sub for Rev {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        Rev::record(self.value - r.value, (self.node, 1.0), (r.node, -1.0))
    }
}
impl Mul for Rev {
    type Output = Self;
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        Rev::record(self.value * r.value, (self.node, r.value), (r.node, self.value))
    }
}
impl Div for Rev {
    type Output = Self;
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        let q = self.value / r.value;
        let inv = 1.0 / r.value;
        Rev::record(q, (self.node, inv), (r.node, -q * inv))
    }
}
impl Neg for Rev {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Rev::record(-self.value, (self.node, -1.0), (CONST, 0.0))
    }
}

impl Scalar for Rev {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Rev::constant(x)
    }
    #[inline(always)]
    fn to_f64(&self) -> f64 {
        self.value
    }
    #[inline(always)]
    fn sign(&self) -> Ordering {
        self.value.partial_cmp(&0.0).unwrap_or(Ordering::Equal)
    }
    fn precision_name() -> String {
        "reverse".into()
    }
    /// One node instead of a product of two equal parents.
    #[inline(always)]
    fn square(&self) -> Self {
        Rev::record(self.value * self.value, (self.node, 2.0 * self.value), (CONST, 0.0))
    }
}

impl Real for Rev {
    #[inline(always)]
    fn sqrt_real(&self) -> Self {
        let r = self.value.sqrt();
        Rev::record(r, (self.node, 0.5 / r), (CONST, 0.0))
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
        assert_eq!(TAPE.with(|t| t.borrow().nodes.len()), 0);
        let failed: Result<(f64, [f64; 1]), &str> = Rev::gradient(&[1.0], |[x]| {
            let _ = *x * *x;
            Err("no")
        });
        assert!(failed.is_err());
        assert_eq!(TAPE.with(|t| t.borrow().nodes.len()), 0);
    }

    #[test]
    fn constant_output_has_zero_gradient() {
        let (v, g) = Rev::gradient(&[1.0, 2.0], |_| Ok::<_, ()>(Rev::from_f64(7.0))).unwrap();
        assert_eq!((v, g), (7.0, [0.0, 0.0]));
    }
}
