//! Least-squares fits shared by the convergence orders (`dec`) and the blow-up rates of the
//! barrier analysis (`landscape`).
//!
//! ```
//! // Errors 4, 1, 1/4 at h = 1, 1/2, 1/4: second order.
//! let order = hotmesh::fit::loglog_slope(&[1.0, 0.5, 0.25], &[4.0, 1.0, 0.25]);
//! assert!((order - 2.0).abs() < 1e-12);
//! ```

/// The least-squares slope of `ys` against `xs`; NaN with fewer than two points (or when all
/// `xs` are equal).
pub fn least_squares_slope(xs: &[f64], ys: &[f64]) -> f64 {
    if xs.len() < 2 {
        return f64::NAN;
    }
    let n = xs.len() as f64;
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// The least-squares slope of `ln y` against `ln x`: an order of convergence or a rate.
pub fn loglog_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    least_squares_slope(&lx, &ly)
}

/// A rigorous bound on `|loglog_slope(x, y) − s*|`, where `s*` is the exact least-squares slope
/// of `ln y*` against `ln x` and each `y*_i` lies within `y_bounds[i]` of `y[i]` (the `x` are
/// taken as exact data). Infinite when a bound reaches its value (the logarithm is then
/// unbounded) or with fewer than two points.
///
/// The slope is linear in `ln y` for fixed `x`: `s = Σ c_i ln y_i` with
/// `c_i = (ln x_i − mean) / Σ (ln x − mean)²`, so the data's part is `Σ |c_i| δ_i` exactly, with
/// `δ_i = −ln(1 − b_i / y_i)` bounding the change of `ln y_i`. The f64 fit's own rounding is
/// measured against the same fit in 256-bit MPFR (correctly rounded logarithms), whose own
/// error, far below `2^-200` relative at these sizes, is covered by a slack of that size.
///
/// ```
/// let (h, e) = ([0.1, 0.05, 0.025], [1e-2, 2.5e-3, 6.25e-4]);
/// let bound = hotmesh::fit::loglog_slope_bound(&h, &e, &[1e-15, 1e-15, 1e-15]);
/// assert!(bound > 0.0 && bound < 1e-9);
/// assert!(hotmesh::fit::loglog_slope_bound(&h, &e, &[1.0, 0.0, 0.0]).is_infinite());
/// ```
pub fn loglog_slope_bound(x: &[f64], y: &[f64], y_bounds: &[f64]) -> f64 {
    use rug::Float;
    const BITS: u32 = 256;
    let fitted = loglog_slope(x, y);
    if x.len() < 2 || x.len() != y.len() || y.len() != y_bounds.len() || !fitted.is_finite() {
        return f64::INFINITY;
    }
    let ln = |v: f64| Float::with_val(BITS, v).ln();
    let lx: Vec<Float> = x.iter().map(|&v| ln(v)).collect();
    let n = lx.len() as u32;
    let mean = lx.iter().fold(Float::with_val(BITS, 0), |s, v| s + v) / n;
    let centred: Vec<Float> = lx.iter().map(|v| Float::with_val(BITS, v - &mean)).collect();
    let sxx = centred.iter().fold(Float::with_val(BITS, 0), |s, v| s + Float::with_val(BITS, v * v));
    if sxx.is_zero() {
        return f64::INFINITY;
    }
    let (mut slope, mut data_part, mut scale) = (Float::with_val(BITS, 0), Float::with_val(BITS, 0), Float::with_val(BITS, 0));
    for ((c, &yi), &bi) in centred.iter().zip(y).zip(y_bounds) {
        if !(bi >= 0.0 && bi < yi) {
            return f64::INFINITY;
        }
        let c = Float::with_val(BITS, c / &sxx);
        let ly = ln(yi);
        // −ln(1 − b/y) ≥ the largest change of ln y over [y − b, y + b].
        let delta = -Float::with_val(BITS, 1 - Float::with_val(BITS, bi) / yi).ln();
        slope += Float::with_val(BITS, &c * &ly);
        scale += Float::with_val(BITS, &c * &ly).abs();
        data_part += Float::with_val(BITS, &c * &delta).abs();
    }
    let rounding = Float::with_val(BITS, fitted - &slope).abs();
    let slack = scale * Float::with_val(BITS, 2f64.powi(-200)) + Float::with_val(BITS, f64::MIN_POSITIVE);
    let total = (rounding + data_part + slack).to_f64_round(rug::float::Round::Up);
    total.next_up()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn the_slope_bound_covers_every_slope_of_data_within_the_bounds() {
        // Data anywhere in its boxes (corners included) gives a slope within the bound of the
        // f64 fit at the centres; the slope of the boxes' data is computed in 256-bit MPFR.
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
        let mpfr_slope = |x: &[f64], y: &[f64]| {
            use rug::Float;
            let lx: Vec<Float> = x.iter().map(|&v| Float::with_val(256, v).ln()).collect();
            let ly: Vec<Float> = y.iter().map(|&v| Float::with_val(256, v).ln()).collect();
            let n = x.len() as u32;
            let mx = lx.iter().fold(Float::with_val(256, 0), |s, v| s + v) / n;
            let my = ly.iter().fold(Float::with_val(256, 0), |s, v| s + v) / n;
            let (mut sxy, mut sxx) = (Float::with_val(256, 0), Float::with_val(256, 0));
            for (a, b) in lx.iter().zip(&ly) {
                let (da, db) = (Float::with_val(256, a - &mx), Float::with_val(256, b - &my));
                sxy += Float::with_val(256, &da * &db);
                sxx += Float::with_val(256, &da * &da);
            }
            (sxy / sxx).to_f64()
        };
        for case in 0..200 {
            let k = 2 + case % 5;
            let x: Vec<f64> = (0..k).map(|i| 0.3 * 0.5f64.powi(i as i32) * rng.random_range(0.9..1.1)).collect();
            let y: Vec<f64> = x.iter().map(|h| h.powf(rng.random_range(1.0..3.0)) * rng.random_range(0.5..2.0)).collect();
            let rel = 10f64.powi(-rng.random_range(3..14));
            let b: Vec<f64> = y.iter().map(|v| v * rel * rng.random_range(0.5..1.0)).collect();
            let bound = loglog_slope_bound(&x, &y, &b);
            let fitted = loglog_slope(&x, &y);
            for _ in 0..4 {
                let moved: Vec<f64> = y.iter().zip(&b).map(|(v, bi)| v + bi * [-1.0, 1.0, rng.random_range(-1.0..1.0)][rng.random_range(0..3)]).collect();
                let s = mpfr_slope(&x, &moved);
                // The test's own roundings: the moved data (half an ulp past its box) and the
                // MPFR slope's f64 conversion, a few ulps of the slope's size.
                let own = 8.0 * f64::EPSILON * (1.0 + s.abs());
                assert!((s - fitted).abs() <= bound + own, "case {case}: |{s} − {fitted}| > {bound:e}");
            }
            assert!(bound < 10.0 * rel + 1e-12, "case {case}: bound {bound:e} for relative data bounds {rel:e}");
        }
    }
}
