//! First-order rounding analysis of the f64 kernel, per edge term.
//!
//! Follows the operations of [`crate::geometry::triangle_geometry`] and
//! [`super::terms::LocalTerms::new`]: for each intermediate quantity we bound its absolute
//! rounding error (in units of ε) from the magnitudes of the operands, and divide by the
//! magnitude of the result. Cancellation (a sliver's area, a height near zero, weights that
//! nearly cancel `L²`) shows up as a large ratio. The result multiplies `ε |term|` to give that
//! term's error estimate.

use super::spec::{Normalization, Star};

fn abs2(a: [f64; 2]) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

/// First-order bounds, in units of ε, on the absolute rounding error of each of the three
/// edge terms `E_p(σ_k, Δ)` (normalized as asked) of an f64 evaluation.
pub fn term_error_bounds(
    x: &[[f64; 2]; 3],
    w: &[f64; 3],
    star: Star,
    normalization: Normalization,
) -> [f64; 3] {
    let e1 = [x[1][0] - x[0][0], x[1][1] - x[0][1]];
    let e2 = [x[2][0] - x[0][0], x[2][1] - x[0][1]];
    let a = e1[0] * e2[1] - e1[1] * e2[0];
    // Coordinate differences carry one rounding each, so each product carries about three.
    let rel_a = 4.0 * ((e1[0] * e2[1]).abs() + (e1[1] * e2[0]).abs()) / a.abs() + 1.0;
    let n1 = e1[0] * e1[0] + e1[1] * e1[1];
    let n2 = e2[0] * e2[0] + e2[1] * e2[1];
    let alpha = 0.5 * (n1 + w[0] - w[1]);
    let beta = 0.5 * (n2 + w[0] - w[2]);
    let err_alpha = 0.5 * (4.0 * n1 + w[0].abs() + w[1].abs());
    let err_beta = 0.5 * (4.0 * n2 + w[0].abs() + w[2].abs());
    // r = (β e1⊥ - α e2⊥)/A.
    let num = [alpha * e2[1] - beta * e1[1], beta * e1[0] - alpha * e2[0]];
    let err_num =
        (err_alpha + 3.0 * alpha.abs()) * abs2(e2) + (err_beta + 3.0 * beta.abs()) * abs2(e1);
    let r = [num[0] / a, num[1] / a];
    let err_r = err_num / a.abs() + abs2(r) * (rel_a + 1.0);
    let rel: [[f64; 2]; 3] = [[0.0, 0.0], e1, e2];
    let (norm, rel_norm) = match normalization {
        Normalization::None => (1.0, 0.0),
        Normalization::Area => (2.0 / a.abs(), rel_a + 1.0),
        Normalization::Area2 => (4.0 / (a * a), 2.0 * rel_a + 2.0),
    };
    let (cp, cq) = star.twelfths();
    let (cp, cq) = (cp as f64 / 12.0, cq as f64 / 12.0);
    std::array::from_fn(|k| {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let u = [rel[j][0] - rel[i][0], rel[j][1] - rel[i][1]];
        let s = [r[0] - rel[i][0], r[1] - rel[i][1]];
        let h = (u[0] * s[1] - u[1] * s[0]).abs();
        let err_h = abs2(u) * (err_r + 3.0 * abs2(s)) + 2.0 * abs2(u) * abs2(s);
        let l2 = u[0] * u[0] + u[1] * u[1];
        let dw = w[i] - w[j];
        let (dij, dji) = ((l2 + dw).abs(), (l2 - dw).abs());
        let err_d = 4.0 * l2 + w[i].abs() + w[j].abs();
        let cubes = (dij.powi(3) + dji.powi(3)).abs();
        let err_cubes = 3.0 * (dij * dij + dji * dji) * err_d + 2.0 * cubes;
        let l4 = l2 * l2;
        // d³h = H · cubes / (8 L⁴) and d h³ = H³ / L², each with a few more roundings.
        let p = h * cubes / (8.0 * l4);
        let err_p = err_h * cubes / (8.0 * l4) + h * err_cubes / (8.0 * l4) + p * 12.0;
        let q = h.powi(3) / l2;
        let err_q = 3.0 * h * h * err_h / l2 + q * 8.0;
        let value = cp * p + cq * q;
        norm * (cp * err_p + cq * err_q + value * (rel_norm + 4.0))
    })
}
