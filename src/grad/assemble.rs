//! The one deterministic scatter: per-triangle, per-slot local results into per-vertex sums,
//! fused with the local kernels, in parallel, with no atomics.
//!
//! Triangles are cut into the energy's fixed chunks ([`crate::energy::CHUNK`] triangles). Each
//! chunk runs its kernels and sums them, in triangle order, into a private window over the
//! vertex numbers it touches (for a mesh in a local order, such as Hilbert order or a grid's
//! rows, a window a few times the chunk's size: it stays in cache). The windows are then added
//! into the global sums in chunk order. Each sum is therefore a fixed function of the chunking,
//! never of the thread count: the same bits on 1 thread or many.
//!
//! A chunk whose vertices are too spread out for a window (a scrambled numbering) keeps its
//! local results instead, and they are added one triangle after another at merge time: correct
//! and deterministic, just slower (renumber such meshes with [`super::layout`]).

use crate::energy::{EnergyError, CHUNK};
use crate::geometry::ZeroArea;
use crate::mesh::{LabeledMesh, TriangleId};
use crate::scalar::Scalar;
use rayon::prelude::*;

/// What a chunk hands to the merge.
enum Part<S, const K: usize> {
    /// Sums over vertices `lo..lo + sums.len()`.
    Window { lo: usize, sums: Vec<[S; K]> },
    /// Each triangle's per-slot results, in triangle order from `start`.
    Raw { start: usize, locals: Vec<[[S; K]; 3]> },
}

/// How much wider than its 3·len slots a chunk's vertex window may be.
const WINDOW_SLACK: usize = 4;

#[inline(always)]
fn add_into<S: Scalar, const K: usize>(acc: &mut [S; K], v: &[S; K]) {
    for (a, x) in acc.iter_mut().zip(v) {
        *a = a.clone() + x.clone();
    }
}

/// How many triangles one call of a batch kernel gets: enough for a batched method to fill its
/// lanes, few enough that the results stay in cache until they are summed.
pub(super) const BATCH: usize = 256;

/// One triangle's value and, for each of its 3 slots, `K` numbers.
pub(super) type LocalResult<S, const K: usize> = Result<(S, [[S; K]; 3]), ZeroArea>;

/// A per-triangle kernel as a batch kernel.
pub(super) fn per_triangle<S, const K: usize>(
    kernel: impl Fn(TriangleId) -> LocalResult<S, K> + Sync,
) -> impl Fn(std::ops::Range<usize>, &mut Vec<LocalResult<S, K>>) + Sync {
    move |range, out| out.extend(range.map(|t| kernel(TriangleId::new(t))))
}

/// The energy value (summed per chunk, chunks in order) and, per vertex, the sum of the `K`
/// numbers every incident triangle's kernel gives for it. `kernel(range, out)` appends the
/// results of triangles `range` (at most [`BATCH`] of them) to `out`, in order ([`per_triangle`]
/// makes one from a per-triangle kernel). Vertices with `fixed[v]` get zeros.
pub(super) fn assemble<S, const K: usize>(
    mesh: &LabeledMesh,
    fixed: Option<&[bool]>,
    kernel: impl Fn(std::ops::Range<usize>, &mut Vec<LocalResult<S, K>>) + Sync,
) -> Result<(S, Vec<[S; K]>), EnergyError>
where
    S: Scalar,
{
    let topo = &mesh.topology;
    let n_tri = topo.n_triangles();
    let zero = || -> [S; K] { std::array::from_fn(|_| S::zero()) };
    let parts: Vec<Result<(S, Part<S, K>), EnergyError>> = (0..n_tri.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let range = c * CHUNK..((c + 1) * CHUNK).min(n_tri);
            let tris = &topo.triangles()[range.clone()];
            let lo = tris.iter().flatten().map(|v| v.index()).min().unwrap_or(0);
            let hi = tris.iter().flatten().map(|v| v.index()).max().unwrap_or(0);
            let windowed = hi - lo < WINDOW_SLACK * 3 * range.len();
            let mut value = S::zero();
            let mut sums = if windowed { vec![zero(); hi + 1 - lo] } else { Vec::new() };
            let mut locals = Vec::with_capacity(if windowed { 0 } else { range.len() });
            let mut batch = Vec::with_capacity(BATCH);
            for start in range.clone().step_by(BATCH) {
                let sub = start..(start + BATCH).min(range.end);
                batch.clear();
                kernel(sub.clone(), &mut batch);
                for (t, result) in sub.zip(batch.drain(..)) {
                    let (v, slots) = result.map_err(|_| EnergyError::ZeroArea { triangle: t })?;
                    value = value + v;
                    if windowed {
                        for (vertex, s) in tris[t - range.start].iter().zip(&slots) {
                            add_into(&mut sums[vertex.index() - lo], s);
                        }
                    } else {
                        locals.push(slots);
                    }
                }
            }
            let part = if windowed { Part::Window { lo, sums } } else { Part::Raw { start: range.start, locals } };
            Ok((value, part))
        })
        .collect();
    let mut value = S::zero();
    let mut sums = vec![zero(); mesh.n_vertices()];
    for part in parts {
        let (v, part) = part?;
        value = value + v;
        match part {
            Part::Window { lo, sums: w } => {
                for (acc, s) in sums[lo..].iter_mut().zip(&w) {
                    add_into(acc, s);
                }
            }
            Part::Raw { start, locals } => {
                for (t, slots) in (start..).zip(&locals) {
                    for (vertex, s) in topo.triangle(TriangleId::new(t)).iter().zip(slots) {
                        add_into(&mut sums[vertex.index()], s);
                    }
                }
            }
        }
    }
    if let Some(fixed) = fixed {
        for (acc, _) in sums.iter_mut().zip(fixed).filter(|(_, &f)| f) {
            *acc = zero();
        }
    }
    Ok((value, sums))
}

/// A triangle's 9 partials `[x0, y0, x1, y1, x2, y2, w0, w1, w2]` as 3 slots of `(x, y, w)`.
#[inline(always)]
pub(super) fn slots<S: Clone>(p: &[S; 9]) -> [[S; 3]; 3] {
    std::array::from_fn(|s| [p[2 * s].clone(), p[2 * s + 1].clone(), p[6 + s].clone()])
}

/// Per-vertex `(x, y, w)` sums as a [`super::GradientOf`] restricted to `wrt`.
pub(super) fn into_gradient<S: Scalar>(value: S, sums: &[[S; 3]], wrt: super::Wrt) -> super::GradientOf<S> {
    super::GradientOf {
        value,
        grad_x: if wrt.positions() { sums.iter().map(|s| [s[0].clone(), s[1].clone()]).collect() } else { Vec::new() },
        grad_w: if wrt.weights() { sums.iter().map(|s| s[2].clone()).collect() } else { Vec::new() },
    }
}
