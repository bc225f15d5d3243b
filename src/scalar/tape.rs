//! A recorded straight-line program and its replay over lanes: the "trace once, run vectorized"
//! design of array AD systems, for the generic energy code.
//!
//! [`super::Rev`] records every elementary operation of one run of a generic function as an
//! [`Instr`]. Compiled ([`Trace::compile`]) the record becomes a [`Trace`]: dead operations
//! dropped, constants deduplicated and hoisted in front, and the sign decisions the code made
//! kept as guards. The code branches only through [`super::Scalar::sign`] (the energy code's
//! orientation test and its `abs`), so the same program is the function's program at every input
//! where those signs come out the same. [`Replay`] runs a trace forward and backward over `L`
//! inputs at once, one lane each, as loops over `[f64; L]` that the compiler vectorizes: one
//! dispatch per operation for `L` triangles instead of a tape push per operation per triangle.
//!
//! A lane whose guards fail is reported, not wrong: the caller re-records from that input. Code
//! that reads a value by [`super::Scalar::to_f64`] while recording may branch on it invisibly,
//! so such a trace is marked not replayable at other inputs.
//!
//! Every lane runs the same operations in the same order as a one-lane replay at the point it
//! was recorded, so a result has the same bits whichever batch it was computed in.

use std::cmp::Ordering;
use std::collections::HashMap;

/// One elementary operation. `a`, `b` index earlier nodes (unused operands are 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Op {
    Input,
    /// A constant; its value is in the recording's values (or the trace's constants).
    Const,
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Square,
    Sqrt,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct Instr {
    pub op: Op,
    pub a: u32,
    pub b: u32,
}

/// A compiled program with `N` inputs and one output.
///
/// Nodes `0..N` are the inputs, then come the constants, then the operations in order.
#[derive(Clone, Debug)]
pub struct Trace<const N: usize> {
    consts: Vec<f64>,
    ops: Vec<Instr>,
    /// `(node, sign)`: the program is valid only where node's value has this sign.
    guards: Vec<(u32, Ordering)>,
    output: u32,
    replayable: bool,
}

/// The sign as [`super::Scalar::sign`] gives it for `f64` (NaN as `Equal`).
#[inline(always)]
pub(crate) fn sign_of(x: f64) -> Ordering {
    x.partial_cmp(&0.0).unwrap_or(Ordering::Equal)
}

impl<const N: usize> Trace<N> {
    /// Compiles a recording: `instrs[i]` computed `values[i]` (inputs first, `N` of them), the
    /// program's result is node `output`, and it asked for the signs in `guards`. Node numbers
    /// in the operands, `guards` and `output` start at `base` (a recording nested in another
    /// starts where the outer one stands). `replayable` says whether the program is valid at
    /// other inputs with the same guards.
    pub(crate) fn compile(
        instrs: &[Instr],
        values: &[f64],
        base: u32,
        guards: &[(u32, Ordering)],
        output: u32,
        replayable: bool,
    ) -> Self {
        let local = |k: u32| (k - base) as usize;
        // Live: what the output or a guard depends on.
        let mut live = vec![false; instrs.len()];
        live[local(output)] = true;
        for &(g, _) in guards {
            live[local(g)] = true;
        }
        for i in (0..instrs.len()).rev() {
            if live[i] {
                let ins = instrs[i];
                match arity(ins.op) {
                    2 => {
                        live[local(ins.a)] = true;
                        live[local(ins.b)] = true;
                    }
                    1 => live[local(ins.a)] = true,
                    _ => {}
                }
            }
        }
        let mut remap = vec![u32::MAX; instrs.len()];
        for (i, r) in remap.iter_mut().enumerate().take(N) {
            *r = i as u32;
        }
        let mut consts = Vec::new();
        let mut by_bits: HashMap<u64, u32> = HashMap::new();
        for (i, ins) in instrs.iter().enumerate() {
            if live[i] && ins.op == Op::Const {
                remap[i] = *by_bits.entry(values[i].to_bits()).or_insert_with(|| {
                    consts.push(values[i]);
                    (N + consts.len() - 1) as u32
                });
            }
        }
        let mut ops = Vec::new();
        for (i, ins) in instrs.iter().enumerate().skip(N) {
            if live[i] && !matches!(ins.op, Op::Const | Op::Input) {
                remap[i] = (N + consts.len() + ops.len()) as u32;
                let operand = |k: u32, used: bool| if used { remap[local(k)] } else { 0 };
                ops.push(Instr { op: ins.op, a: operand(ins.a, arity(ins.op) >= 1), b: operand(ins.b, arity(ins.op) == 2) });
            }
        }
        Trace {
            consts,
            ops,
            guards: guards.iter().map(|&(g, s)| (remap[local(g)], s)).collect(),
            output: remap[local(output)],
            replayable,
        }
    }

    /// Whether the trace may be replayed at inputs other than the one it was recorded at.
    pub fn replayable(&self) -> bool {
        self.replayable
    }

    /// The number of operations a replay runs (inputs and constants not counted).
    pub fn n_operations(&self) -> usize {
        self.ops.len()
    }

    fn n_nodes(&self) -> usize {
        N + self.consts.len() + self.ops.len()
    }
}

fn arity(op: Op) -> usize {
    match op {
        Op::Input | Op::Const => 0,
        Op::Neg | Op::Square | Op::Sqrt => 1,
        Op::Add | Op::Sub | Op::Mul | Op::Div => 2,
    }
}

/// Work space for replaying traces over `L` lanes: the values and adjoints of every node.
pub struct Replay<const L: usize> {
    values: Vec<[f64; L]>,
    adjoints: Vec<[f64; L]>,
}

impl<const L: usize> Default for Replay<L> {
    fn default() -> Self {
        Replay { values: Vec::new(), adjoints: Vec::new() }
    }
}

/// One replay's results, per lane, borrowed from the work space.
pub struct LaneResults<'a, const L: usize, const N: usize> {
    replay: &'a Replay<L>,
    trace: &'a Trace<N>,
}

impl<const L: usize, const N: usize> LaneResults<'_, L, N> {
    /// The output's value in `lane`.
    pub fn value(&self, lane: usize) -> f64 {
        self.replay.values[self.trace.output as usize][lane]
    }
    /// The gradient of the output with respect to the `N` inputs, in `lane`.
    pub fn gradient(&self, lane: usize) -> [f64; N] {
        std::array::from_fn(|i| self.replay.adjoints[i][lane])
    }
    /// Whether the lane's guards held: where false, the lane's numbers mean nothing.
    pub fn valid(&self, lane: usize) -> bool {
        self.trace.guards.iter().all(|&(g, s)| sign_of(self.replay.values[g as usize][lane]) == s)
    }
}

/// `out[l] = f(l)` for every lane.
#[inline(always)]
fn set<const L: usize>(out: &mut [f64; L], f: impl Fn(usize) -> f64) {
    for (l, o) in out.iter_mut().enumerate() {
        *o = f(l);
    }
}

/// `acc[l] += f(l)` for every lane.
#[inline(always)]
fn accumulate<const L: usize>(acc: &mut [f64; L], f: impl Fn(usize) -> f64) {
    for (l, a) in acc.iter_mut().enumerate() {
        *a += f(l);
    }
}

/// `adj[a][l] += f(l).0` and then `adj[b][l] += f(l).1` for every lane, in one loop where `a` and
/// `b` differ (`x * x` has them equal).
#[inline(always)]
fn accumulate_both<const L: usize>(adj: &mut [[f64; L]], a: usize, b: usize, f: impl Fn(usize) -> (f64, f64)) {
    match adj.get_disjoint_mut([a, b]) {
        Ok([da, db]) => {
            for l in 0..L {
                let (x, y) = f(l);
                da[l] += x;
                db[l] += y;
            }
        }
        Err(_) => {
            accumulate(&mut adj[a], |l| f(l).0);
            accumulate(&mut adj[a], |l| f(l).1);
        }
    }
}

impl<const L: usize> Replay<L> {
    /// Runs `trace` at the inputs `inputs` writes (`x[i][lane]`, input `i` of lane `lane`): the
    /// value and the gradient of every lane, by one forward and one backward sweep. On x86-64
    /// with AVX2 (detected at run time) the lane loops run four wide, else in the baseline's two
    /// lanes: the same operations in the same order either way, so the same bits (Rust never
    /// fuses `a * b + c`).
    pub fn gradient<'a, const N: usize>(
        &'a mut self,
        trace: &'a Trace<N>,
        inputs: impl FnOnce(&mut [[f64; L]]),
    ) -> LaneResults<'a, L, N> {
        self.values.resize(trace.n_nodes(), [0.0; L]);
        inputs(&mut self.values[..N]);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `sweeps_avx2` needs only AVX2, which the CPU has (checked just above).
            unsafe { self.sweeps_avx2(trace) };
            return LaneResults { replay: self, trace };
        }
        self.sweeps(trace);
        LaneResults { replay: self, trace }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn sweeps_avx2<const N: usize>(&mut self, trace: &Trace<N>) {
        self.sweeps(trace)
    }

    #[inline(always)]
    fn sweeps<const N: usize>(&mut self, trace: &Trace<N>) {
        self.forward(trace);
        self.backward(trace);
    }

    #[inline(always)]
    fn forward<const N: usize>(&mut self, trace: &Trace<N>) {
        let values = &mut self.values;
        for (v, &c) in values[N..].iter_mut().zip(&trace.consts) {
            *v = [c; L];
        }
        let first = N + trace.consts.len();
        for (k, ins) in trace.ops.iter().enumerate() {
            // Operands come before the result: read below `first + k`, write at it, no copies.
            let (done, rest) = values.split_at_mut(first + k);
            let out = &mut rest[0];
            let a = &done[ins.a as usize];
            let b = &done[ins.b as usize];
            match ins.op {
                Op::Add => set(out, |l| a[l] + b[l]),
                Op::Sub => set(out, |l| a[l] - b[l]),
                Op::Mul => set(out, |l| a[l] * b[l]),
                Op::Div => set(out, |l| a[l] / b[l]),
                Op::Neg => set(out, |l| -a[l]),
                Op::Square => set(out, |l| a[l] * a[l]),
                Op::Sqrt => set(out, |l| a[l].sqrt()),
                Op::Input | Op::Const => unreachable!("inputs and constants precede the operations"),
            }
        }
    }

    /// Adjoints of every node for the output, after [`Replay::forward`]. The partials are
    /// recomputed from the stored values, so the forward sweep stores one number per node.
    #[inline(always)]
    fn backward<const N: usize>(&mut self, trace: &Trace<N>) {
        let (values, adjoints) = (&self.values, &mut self.adjoints);
        adjoints.clear();
        adjoints.resize(trace.n_nodes(), [0.0; L]);
        adjoints[trace.output as usize] = [1.0; L];
        let first = N + trace.consts.len();
        for (k, ins) in trace.ops.iter().enumerate().rev() {
            let i = first + k;
            let (lower, upper) = adjoints.split_at_mut(i);
            let g = &upper[0];
            let (a, b) = (ins.a as usize, ins.b as usize);
            match ins.op {
                Op::Add => accumulate_both(lower, a, b, |l| (g[l], g[l])),
                Op::Sub => accumulate_both(lower, a, b, |l| (g[l], -g[l])),
                Op::Mul => {
                    let (va, vb) = (&values[a], &values[b]);
                    accumulate_both(lower, a, b, |l| (vb[l] * g[l], va[l] * g[l]));
                }
                Op::Div => {
                    let (q, vb) = (&values[i], &values[b]);
                    accumulate_both(lower, a, b, |l| {
                        let inv = 1.0 / vb[l];
                        (inv * g[l], -q[l] * inv * g[l])
                    });
                }
                Op::Neg => accumulate(&mut lower[a], |l| -g[l]),
                Op::Square => {
                    let va = &values[a];
                    accumulate(&mut lower[a], |l| 2.0 * va[l] * g[l]);
                }
                Op::Sqrt => {
                    // √ at 0 has an infinite slope; a zero adjoint contributes nothing there
                    // (not 0·∞ = NaN).
                    let r = &values[i];
                    accumulate(&mut lower[a], |l| if g[l] == 0.0 { 0.0 } else { 0.5 / r[l] * g[l] });
                }
                Op::Input | Op::Const => unreachable!("inputs and constants precede the operations"),
            }
        }
    }
}
