//! Exact geometric predicates: orientation and the power (weighted in-circle) test.
//!
//! Every predicate returns a sign ([`Ordering`]), never a raw float, and the sign is *exact*
//! for every finite `f64` input:
//!
//! 1. **Float filter.** The determinant is evaluated in `f64` together with a rigorous bound on
//!    its rounding error (Shewchuk's bound for [`orient2d`]; the bound derived in `power.rs`
//!    for the power test), widened by an absolute term that covers underflow. When the
//!    computed value is farther from zero than the bound, its sign is the exact sign. When
//!    anything overflows, the comparison involves `inf`/`NaN`, fails, and we fall through.
//! 2. **Exact fallback.** Otherwise the determinant is recomputed in rational arithmetic
//!    (`rug::Rational`, GMP); every finite `f64` converts exactly. In particular the lifted
//!    height `x² + y² − w` is computed exactly, never rounded first.
//!
//! # The power test
//!
//! A weighted point `(p, w)` lifts to `(x, y, z)` with `z = x² + y² − w`. For a
//! counter-clockwise triangle `a, b, c`, [`power_test`]`(a, b, c, d)` is the sign of
//!
//! ```text
//!        | ax ay az 1 |
//!  det = | bx by bz 1 |  =  orient3d of the lifted points (up to the usual sign convention)
//!        | cx cy cz 1 |
//!        | dx dy dz 1 |
//! ```
//!
//! and it is `Greater` exactly when the lifted `d` lies strictly *below* the plane through the
//! lifted `a, b, c`, i.e. `d` is strictly inside the weighted (orthogonal) circle of `a, b, c`:
//! the edge between `abc` and a triangle with apex `d` is then **not** locally regular.
//! (With zero weights this is Shewchuk's `incircle`.)
//!
//! # Tie-break: symbolic perturbation (simulation of simplicity)
//!
//! Degenerate inputs (cocircular points, equal powers, duplicate positions) make the
//! determinant zero. The `_sos` variants resolve every such tie by perturbing the lifted
//! heights of the points symbolically:
//!
//! > **the lifted height of the point with index `i` is `z_i − ε^(i+1)`**, for an infinitesimal
//! > `ε > 0`,
//!
//! where the index is the point's position in the *input* (so the rule does not depend on the
//! insertion order). A smaller index therefore means a (symbolically) lower lifted point, which
//! is a (symbolically) larger weight. Because the determinant is linear in the `z` column, the
//! perturbed determinant is `det − Σ ε^(i+1) · cof_i`, where `cof_i` is the cofactor of `z_i`
//! (± an `orient2d` of the other three points). When `det = 0`, the sign is `−sign(cof_i)`
//! for the smallest index `i` whose cofactor is non-zero. That cofactor exists unless all four
//! points are collinear, which the triangulation code never asks about.
//!
//! Consequences, which are the documented rules of [`crate::regular`]:
//!
//! - *Cocircular points* (integer grids, points on one circle): the result is the regular
//!   triangulation of the perturbed points, a consistent choice among the tied ones.
//! - *Duplicate positions*: the point with the lowest lifted height wins, i.e. the **largest
//!   weight**; among equal weights the **smallest input index** is kept. The others are hidden.
//! - *A point exactly on the lower hull* (zero-area power cell): it is kept iff its index is
//!   smaller than those of the points it is tied with, in the sense above.
//!
//! Orientation itself ([`orient2d`]) is *not* perturbed: collinear points are handled
//! explicitly by the triangulation (collinear hull points, and the one-dimensional test
//! [`lifted_below_1d_sos`], which uses the same perturbation of the lifted heights, so that both
//! tests agree on points that lie on an edge).

mod exact;
mod orient;
mod power;

pub use orient::orient2d;
pub use power::{lifted_below_1d, lifted_below_1d_sos, power_test, power_test_sos};

use std::cmp::Ordering;

/// A weighted point: position and weight. Its lifted height is `x² + y² − w`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WPoint {
    /// The position.
    pub p: [f64; 2],
    /// The weight.
    pub w: f64,
}

impl WPoint {
    /// The weighted point `(p, w)`.
    pub fn new(p: [f64; 2], w: f64) -> Self {
        WPoint { p, w }
    }
}

/// `Ordering` as a sign: `Less` = negative, `Equal` = zero, `Greater` = positive.
pub type Sign = Ordering;

#[cfg(test)]
mod tests;
