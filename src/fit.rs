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
