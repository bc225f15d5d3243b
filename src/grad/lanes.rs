//! The hand-derived adjoint and the forward duals over it, run over lanes of triangles.
//!
//! [`super::adjoint::adjoint`] is generic over [`Scalar`], so [`Lanes<LANES>`] runs it for
//! [`LANES`] triangles at once: one vector operation where the per-triangle kernel does one scalar
//! operation, and the same bits per lane. Triangles are grouped by their sign factors (the code
//! path they select); a batch whose lanes disagree on a sign the code reads (an orientation, a
//! zero area) is redone one triangle at a time. On x86-64 with AVX2 (detected at run time) the
//! lanes run four wide.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::grad::lanes::{analytic, LANES};
//! use hotmesh::grad::local::{self, pack};
//! // Four triangles through the adjoint at once: the same values and gradients as one at a time.
//! let spec = EnergySpec::formula(Star::Star1);
//! let tris: Vec<_> = (0..LANES).map(|k| pack(&[[0.0, 0.0], [1.0, 0.1 * k as f64], [0.3, 1.0]], &[0.0, 0.01, 0.0])).collect();
//! let lanes = analytic(&std::array::from_fn(|k| &tris[k]), &spec, [1, 1, 1]).expect("no lane diverged");
//! for (k, (value, gradient)) in lanes.iter().enumerate() {
//!     let (v1, g1) = local::analytic(&tris[k], &spec, [1, 1, 1])?;
//!     assert!((value - v1).abs() <= 1e-14 * v1.abs() && gradient.iter().zip(&g1).all(|(a, b)| (a - b).abs() <= 1e-12 * (1.0 + b.abs())));
//! }
//! # Ok::<(), hotmesh::geometry::ZeroArea>(())
//! ```

use super::adjoint::adjoint;
use super::local::Inputs;
use crate::energy::EnergySpec;
use crate::geometry::ZeroArea;
use crate::avx2::with_avx2;
use crate::scalar::{Fwd, Lanes, Scalar};

/// Triangles per batch: the width of every vector operation.
pub const LANES: usize = 4;

type L = Lanes<LANES>;

/// A triangle's value, gradient and 9×9 Hessian.
pub type LocalHessian = (f64, Inputs, [[f64; 9]; 9]);

/// `kernel` over the problems, [`LANES`] at a time among those with equal sign factors (`key`),
/// `one` for the lanes of a batch that `kernel` gives up on (`None`). Results in order. (The
/// passes use [`batched_into`]; this form is the tests'.)
#[cfg(test)]
pub(super) fn batched<P, R>(
    problems: &[P],
    key: impl Fn(&P) -> [i8; 3],
    kernel: impl Fn(&[&P; LANES], [i8; 3]) -> Option<[R; LANES]>,
    one: impl Fn(&P) -> Result<R, ZeroArea>,
) -> Vec<Result<R, ZeroArea>> {
    let mut out = Vec::new();
    batched_append(
        problems.len(),
        |i| key(&problems[i]),
        |lanes, f| kernel(&lanes.map(|i| &problems[i]), f),
        |i| one(&problems[i]),
        |r| r,
        &mut out,
    );
    out
}

/// [`batched_into`] appending to `out`.
pub(super) fn batched_append<R, T>(
    n: usize,
    key: impl Fn(usize) -> [i8; 3],
    kernel: impl Fn([usize; LANES], [i8; 3]) -> Option<[R; LANES]>,
    one: impl Fn(usize) -> Result<R, ZeroArea>,
    finish: impl Fn(R) -> T,
    out: &mut Vec<Result<T, ZeroArea>>,
) {
    let base = out.len();
    // Every slot is overwritten; the placeholder is only the cheapest value to start from.
    out.resize_with(base + n, || Err(ZeroArea));
    batched_into(key, kernel, one, finish, &mut out[base..]);
}

/// [`batched`] over problems `0..out.len()` named by their index: `kernel` gets the indices of
/// a batch's lanes and gathers their inputs from wherever the caller keeps them (no array of
/// problems, whose 150-byte entries were each copied by a call to memcpy). Each result is passed
/// through `finish` and written once, into its slot of `out`.
pub(super) fn batched_into<R, T>(
    key: impl Fn(usize) -> [i8; 3],
    kernel: impl Fn([usize; LANES], [i8; 3]) -> Option<[R; LANES]>,
    one: impl Fn(usize) -> Result<R, ZeroArea>,
    finish: impl Fn(R) -> T,
    out: &mut [Result<T, ZeroArea>],
) {
    let n = out.len();
    // Each problem's group: the index of its key among those met so far.
    let mut keys: Vec<[i8; 3]> = Vec::with_capacity(8);
    let group: Vec<u32> = (0..n)
        .map(|i| {
            let k = key(i);
            let g = keys.iter().position(|g| *g == k).unwrap_or_else(|| {
                keys.push(k);
                keys.len() - 1
            });
            g as u32
        })
        .collect();
    for (g, k) in keys.iter().enumerate() {
        let mut members = (0..n).filter(|&i| group[i] as usize == g).peekable();
        while let Some(&first) = members.peek() {
            // Short batches repeat their first problem in the spare lanes.
            let mut batch = [first; LANES];
            let mut len = 0;
            for i in members.by_ref().take(LANES) {
                batch[len] = i;
                len += 1;
            }
            match kernel(batch, *k) {
                Some(results) => {
                    for (&i, r) in batch[..len].iter().zip(results) {
                        out[i] = Ok(finish(r));
                    }
                }
                None => {
                    for &i in &batch[..len] {
                        out[i] = one(i).map(&finish);
                    }
                }
            }
        }
    }
}

/// Input `i` of every lane, as a lane value.
#[inline(always)]
fn gather(lanes: &[&Inputs; LANES], i: usize) -> L {
    Lanes(std::array::from_fn(|l| lanes[l][i]))
}

/// The adjoint in lane type `S`, or `None` where the lanes diverged or the triangle has no area.
#[inline(always)]
fn adjoint_in_lanes<S: Scalar>(x: &[S; 9], spec: &EnergySpec, factors: [i8; 3]) -> Option<(S, [S; 9])> {
    let watch = L::watch();
    let r = adjoint(x, spec, factors);
    if watch.diverged() {
        return None;
    }
    r.ok()
}

with_avx2! {
    /// Value and gradient of [`LANES`] triangles: the analytic adjoint in lanes.
    pub fn analytic(lanes: &[&Inputs; LANES], spec: &EnergySpec, factors: [i8; 3]) -> Option<[(f64, Inputs); LANES]> {
        let x: [L; 9] = std::array::from_fn(|i| gather(lanes, i));
        let (value, g) = adjoint_in_lanes(&x, spec, factors)?;
        Some(std::array::from_fn(|l| (value.0[l], g.map(|gi| gi.0[l]))))
    }
}

with_avx2! {
    /// Value, gradient and `H d` of [`LANES`] triangles (their inputs and directions): forward
    /// duals over the adjoint, in lanes.
    pub fn hvp(inputs: &[&Inputs; LANES], directions: &[&Inputs; LANES], spec: &EnergySpec, factors: [i8; 3]) -> Option<[(f64, Inputs, Inputs); LANES]> {
        let x: [Fwd<L, 1>; 9] = std::array::from_fn(|i| Fwd { re: gather(inputs, i), eps: [gather(directions, i)] });
        let (value, g) = adjoint_in_lanes(&x, spec, factors)?;
        Some(std::array::from_fn(|l| (value.re.0[l], g.map(|gi| gi.re.0[l]), g.map(|gi| gi.eps[0].0[l]))))
    }
}

with_avx2! {
    /// Value, gradient and 9×9 Hessian of [`LANES`] triangles: `Fwd<Lanes, 9>` over the adjoint.
    pub fn hessian(lanes: &[&Inputs; LANES], spec: &EnergySpec, factors: [i8; 3]) -> Option<[LocalHessian; LANES]> {
        let x: [Fwd<L, 9>; 9] = std::array::from_fn(|i| {
            let mut v = Fwd::constant(gather(lanes, i));
            v.eps[i] = L::one();
            v
        });
        let (value, g) = adjoint_in_lanes(&x, spec, factors)?;
        Some(std::array::from_fn(|l| (value.re.0[l], g.map(|gi| gi.re.0[l]), g.map(|gi| gi.eps.map(|e| e.0[l])))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::{Family, Normalization, Star};
    use crate::grad::local;

    fn problems() -> Vec<([i8; 3], Inputs)> {
        crate::grad::mixed_problems(99, 203, 29)
    }

    fn bits<const N: usize>(x: &[f64; N]) -> [u64; N] {
        x.map(f64::to_bits)
    }

    #[test]
    fn lanes_have_the_bits_of_one_triangle_at_a_time() {
        let problems = problems();
        let spec_area = EnergySpec { normalization: Normalization::Area2, family: Family::Theory, ..EnergySpec::formula(Star::Star0) };
        for spec in [EnergySpec::formula(Star::Star1), spec_area] {
            let per = |p: &([i8; 3], Inputs)| local::analytic(&p.1, &spec, p.0);
            let got = batched(&problems, |p| p.0, |l, f| analytic(&l.map(|p| &p.1), &spec, f), per);
            let with_directions: Vec<([i8; 3], (Inputs, Inputs))> =
                problems.iter().enumerate().map(|(k, p)| (p.0, (p.1, std::array::from_fn(|i| ((k + i) % 5) as f64 - 2.0)))).collect();
            let hvp_one = |p: &([i8; 3], (Inputs, Inputs))| local::hvp(&p.1 .0, &p.1 .1, &spec, p.0);
            let hv = batched(&with_directions, |p| p.0, |l, f| hvp(&l.map(|p| &p.1 .0), &l.map(|p| &p.1 .1), &spec, f), hvp_one);
            let hs = batched(&problems, |p| p.0, |l, f| hessian(&l.map(|p| &p.1), &spec, f), |p| local::hessian(&p.1, &spec, p.0));
            let mut errors = 0;
            for (k, p) in problems.iter().enumerate() {
                match (&got[k], per(p)) {
                    (Ok((v, g)), Ok((wv, wg))) => assert!(v.to_bits() == wv.to_bits() && bits(g) == bits(&wg), "{spec} triangle {k}"),
                    (Err(_), Err(_)) => errors += 1,
                    (a, b) => panic!("{spec} triangle {k}: {a:?} against {b:?}"),
                }
                match (&hv[k], hvp_one(&with_directions[k])) {
                    (Ok((v, g, h)), Ok((wv, wg, wh))) => {
                        assert!(v.to_bits() == wv.to_bits() && bits(g) == bits(&wg) && bits(h) == bits(&wh), "{spec} triangle {k}: hvp");
                    }
                    (Err(_), Err(_)) => {}
                    (a, b) => panic!("{spec} triangle {k}: {:?} against {:?}", a.is_ok(), b.is_ok()),
                }
                match (&hs[k], local::hessian(&p.1, &spec, p.0)) {
                    (Ok((v, _, h)), Ok((wv, _, wh))) => {
                        assert_eq!(v.to_bits(), wv.to_bits());
                        assert!(h.iter().zip(&wh).all(|(a, b)| bits(a) == bits(b)), "{spec} triangle {k}: Hessian");
                    }
                    (Err(_), Err(_)) => {}
                    (a, b) => panic!("{spec} triangle {k}: {:?} against {:?}", a.is_ok(), b.is_ok()),
                }
            }
            assert!(errors >= 5, "zero-area triangles were exercised");
        }
    }
}
