//! `orient2d`: the sign of twice the signed area of a triangle.

use super::exact;
use std::cmp::Ordering;

/// Shewchuk's first-stage error bound for orient2d, `(3 + 16ε)ε` with `ε = 2⁻⁵³`.
const CCW_ERRBOUND: f64 = (3.0 + 16.0 * HALF_EPS) * HALF_EPS;
pub(crate) const HALF_EPS: f64 = f64::EPSILON * 0.5;

/// Sign of `(b − a) × (c − a)`: `Greater` when `a, b, c` turn counter-clockwise, `Less` when
/// clockwise, `Equal` when collinear (or when two points coincide). Exact for all finite
/// inputs.
#[inline]
pub fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Ordering {
    let detleft = (a[0] - c[0]) * (b[1] - c[1]);
    let detright = (a[1] - c[1]) * (b[0] - c[0]);
    let det = detleft - detright;
    // Absolute slack: when a product underflows, its error is at most half the smallest
    // subnormal, not relative; `MIN_POSITIVE` dominates the few such terms. Overflow makes
    // `bound` infinite or NaN, both comparisons fail, and the exact path decides.
    let bound = CCW_ERRBOUND * (detleft.abs() + detright.abs()) + f64::MIN_POSITIVE;
    if det > bound {
        Ordering::Greater
    } else if det < -bound {
        Ordering::Less
    } else {
        exact::orient2d(a, b, c)
    }
}
