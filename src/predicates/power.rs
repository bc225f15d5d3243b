//! The power test (orient3d of lifted points) and its one-dimensional restriction.
//!
//! # Error bound of the float filter
//!
//! Translate by `d` (the determinant is invariant: the paraboloid shifts by an affine function
//! of `x, y`, which is a combination of the first two columns). With `ε = 2⁻⁵³`, for each row
//! `r ∈ {a, b, c}`:
//!
//! - `rdx = fl(rx − dx)` etc. carry relative error `ε`;
//! - the lift `fl(fl(rdx² + rdy²) − fl(wr − wd))` is within `5ε · L_r` of the exact
//!   `Rdx² + Rdy² − (wr − wd)`, where `L_r = Rdx² + Rdy² + |wr − wd|`;
//! - the 2×2 minor multiplying it is within `4ε · P_r` of the exact minor, where `P_r` is the
//!   sum of the absolute values of its two products;
//! - the product adds `ε`, the two final additions `2ε` of `Σ L_r P_r`.
//!
//! In total `|computed − exact| ≤ (12ε + O(ε²)) Σ_r L_r P_r`. The filter uses `16ε` times the
//! *computed* permanent (which is within a few `ε` of the exact one), so the margin absorbs
//! the second-order terms and the rounding of the bound itself. Underflow adds absolute errors
//! of at most `2⁻¹⁰⁷⁴` per operation, each multiplied by at most one other factor; the term
//! `UNDER · (Σ |lift_r| + |minor_r| + 1)`, with `UNDER = 2⁻¹⁰⁰⁰`, covers them. Overflow produces `inf`/`NaN`; the
//! comparisons then fail and the exact path decides.

use super::orient::{orient2d, HALF_EPS};
use super::{exact, WPoint};
use std::cmp::Ordering;

const POWER_ERRBOUND: f64 = 16.0 * HALF_EPS;
/// 2⁻¹⁰⁰⁰, far above the few underflow errors (each at most 2⁻¹⁰⁷⁴ times one factor) that
/// it covers. It is deliberately a *normal* number: multiplying by a subnormal constant costs
/// a microcode assist on x86 on every call (it made the whole filter several times slower).
const UNDER: f64 = 9.332636185032189e-302;

/// Unperturbed power test. For `a, b, c` counter-clockwise: `Greater` iff the lifted `d` is
/// strictly below the plane through the lifted `a, b, c` (`d` is strictly inside their weighted
/// circle, so `d` conflicts with the triangle); `Less` iff strictly above; `Equal` on the
/// plane. For `a, b, c` clockwise the sign is reversed. Exact for all finite inputs.
#[inline]
pub fn power_test(a: WPoint, b: WPoint, c: WPoint, d: WPoint) -> Ordering {
    let (dx, dy, dw) = (d.p[0], d.p[1], d.w);
    let adx = a.p[0] - dx;
    let ady = a.p[1] - dy;
    let bdx = b.p[0] - dx;
    let bdy = b.p[1] - dy;
    let cdx = c.p[0] - dx;
    let cdy = c.p[1] - dy;
    let aw = a.w - dw;
    let bw = b.w - dw;
    let cw = c.w - dw;
    let asq = adx * adx + ady * ady;
    let bsq = bdx * bdx + bdy * bdy;
    let csq = cdx * cdx + cdy * cdy;
    let alift = asq - aw;
    let blift = bsq - bw;
    let clift = csq - cw;

    let bdxcdy = bdx * cdy;
    let cdxbdy = cdx * bdy;
    let cdxady = cdx * ady;
    let adxcdy = adx * cdy;
    let adxbdy = adx * bdy;
    let bdxady = bdx * ady;
    let ma = bdxcdy - cdxbdy;
    let mb = cdxady - adxcdy;
    let mc = adxbdy - bdxady;

    let det = alift * ma + blift * mb + clift * mc;

    let la = asq + aw.abs();
    let lb = bsq + bw.abs();
    let lc = csq + cw.abs();
    let permanent = la * (bdxcdy.abs() + cdxbdy.abs())
        + lb * (cdxady.abs() + adxcdy.abs())
        + lc * (adxbdy.abs() + bdxady.abs());
    let under = UNDER * (la + lb + lc + ma.abs() + mb.abs() + mc.abs() + 1.0);
    let bound = POWER_ERRBOUND * permanent + under;
    if det > bound {
        Ordering::Greater
    } else if det < -bound {
        Ordering::Less
    } else {
        exact::power(&a, &b, &c, &d)
    }
}

/// The power test under the symbolic perturbation of the module docs: the lifted height of
/// point `i` is `z_i − ε^(i+1)`. Never `Equal` unless all four points are collinear.
///
/// `ia..id` are the points' perturbation indices (their input indices); they must be
/// distinct.
#[allow(clippy::too_many_arguments)]
pub fn power_test_sos(
    a: WPoint,
    ia: usize,
    b: WPoint,
    ib: usize,
    c: WPoint,
    ic: usize,
    d: WPoint,
    id: usize,
) -> Ordering {
    let s = power_test(a, b, c, d);
    if s != Ordering::Equal {
        return s;
    }
    let mut order = [(ia, 0u8), (ib, 1), (ic, 2), (id, 3)];
    order.sort_unstable();
    for &(_, which) in &order {
        // Cofactor of the z entry of that row in the 4×4 determinant [x y z 1].
        let cof = match which {
            0 => orient2d(b.p, c.p, d.p),
            1 => orient2d(c.p, a.p, d.p),
            2 => orient2d(a.p, b.p, d.p),
            _ => orient2d(a.p, b.p, c.p).reverse(),
        };
        if cof != Ordering::Equal {
            // perturbed det = det − Σ ε^(i+1) cof_i, and det = 0.
            return cof.reverse();
        }
    }
    Ordering::Equal
}

/// The axis along which distinct collinear points `a != b` are parametrized.
#[inline]
fn axis_of(a: &WPoint, b: &WPoint) -> usize {
    if a.p[0] != b.p[0] {
        0
    } else {
        1
    }
}

/// One-dimensional power test for collinear points `a`, `b`, `p` with `a != b` (positions):
/// `Greater` iff the lifted `p` lies strictly below the line through the lifted `a` and `b`
/// (within the vertical plane over their common line), `Less` iff strictly above, `Equal` on
/// it. When `p` lies in the segment `[a, b]` this says whether `p` is visible (below) or
/// hidden (above) with respect to that segment; when `p` coincides with `a` it compares the
/// lifted heights of `p` and `a`. Exact for all finite inputs.
pub fn lifted_below_1d(a: WPoint, b: WPoint, p: WPoint) -> Ordering {
    let axis = axis_of(&a, &b);
    let s = a.p[axis].partial_cmp(&b.p[axis]).unwrap_or(Ordering::Equal);
    // det [ua za 1; ub zb 1; up zp 1] > 0 means p above the line when ua < ub.
    let det = exact::det_1d(axis, &a, &b, &p);
    match s {
        Ordering::Less => det.reverse(),
        Ordering::Greater => det,
        Ordering::Equal => Ordering::Equal,
    }
}

/// [`lifted_below_1d`] under the same symbolic perturbation as [`power_test_sos`], so that the
/// two agree on a point lying on an edge. Never `Equal` when `a != b`.
pub fn lifted_below_1d_sos(a: WPoint, ia: usize, b: WPoint, ib: usize, p: WPoint, ip: usize) -> Ordering {
    let s = lifted_below_1d(a, b, p);
    if s != Ordering::Equal {
        return s;
    }
    let axis = axis_of(&a, &b);
    let (ua, ub, up) = (a.p[axis], b.p[axis], p.p[axis]);
    let dir = ua.partial_cmp(&ub).unwrap_or(Ordering::Equal).reverse(); // sign(ub − ua)
    let mut order = [(ia, 0u8), (ib, 1), (ip, 2)];
    order.sort_unstable();
    for &(_, which) in &order {
        // Cofactors of the z column of [u z 1]; signs of differences of floats are exact.
        let cof = match which {
            0 => up.partial_cmp(&ub),
            1 => ua.partial_cmp(&up),
            _ => ub.partial_cmp(&ua),
        }
        .unwrap_or(Ordering::Equal);
        if cof != Ordering::Equal {
            // below ⇔ sign(cof · sign(ub − ua)) > 0
            return if cof == dir { Ordering::Greater } else { Ordering::Less };
        }
    }
    Ordering::Equal
}
