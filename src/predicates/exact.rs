//! Exact fallbacks in rational arithmetic. Inputs are finite (a non-finite value would be
//! read as 0 rather than panicking; the public entry points validate first).

use super::WPoint;
use rug::Rational;
use std::cmp::Ordering;

#[inline]
pub(crate) fn q(x: f64) -> Rational {
    Rational::from_f64(x).unwrap_or_default()
}

pub(crate) fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Ordering {
    let (cx, cy) = (q(c[0]), q(c[1]));
    let acx = q(a[0]) - &cx;
    let acy = q(a[1]) - &cy;
    let bcx = q(b[0]) - cx;
    let bcy = q(b[1]) - cy;
    let det = acx * bcy - acy * bcx;
    det.cmp0()
}

/// Exact lifted height `x² + y² − w`.
pub(crate) fn lift(p: &WPoint) -> Rational {
    let x = q(p.p[0]);
    let y = q(p.p[1]);
    let w = q(p.w);
    Rational::from(&x * &x) + Rational::from(&y * &y) - w
}

/// Exact sign of the power determinant (see `power::power_test`).
pub(crate) fn power(a: &WPoint, b: &WPoint, c: &WPoint, d: &WPoint) -> Ordering {
    let (dx, dy) = (q(d.p[0]), q(d.p[1]));
    let zd = lift(d);
    let row = |p: &WPoint| {
        let x = q(p.p[0]) - &dx;
        let y = q(p.p[1]) - &dy;
        let z = lift(p) - &zd;
        (x, y, z)
    };
    let (ax, ay, az) = row(a);
    let (bx, by, bz) = row(b);
    let (cx, cy, cz) = row(c);
    let m_a = Rational::from(&bx * &cy) - Rational::from(&by * &cx);
    let m_b = Rational::from(&cx * &ay) - Rational::from(&cy * &ax);
    let m_c = Rational::from(&ax * &by) - Rational::from(&ay * &bx);
    let det = az * m_a + bz * m_b + cz * m_c;
    det.cmp0()
}

/// Exact sign of `det [ua za 1; ub zb 1; up zp 1]` on the chosen axis.
pub(crate) fn det_1d(axis: usize, a: &WPoint, b: &WPoint, p: &WPoint) -> Ordering {
    let (ua, ub, up) = (q(a.p[axis]), q(b.p[axis]), q(p.p[axis]));
    let (za, zb, zp) = (lift(a), lift(b), lift(p));
    let det = (ub - &ua) * (zp - &za) - (zb - za) * (up - ua);
    det.cmp0()
}
