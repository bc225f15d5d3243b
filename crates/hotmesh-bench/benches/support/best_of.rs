//! The best of repeated wall-clock timings, for the benches' and examples' one-off ratio lines
//! (criterion measures the rest): on a shared, noisy machine the minimum is the stable number.

use std::time::Instant;

/// The least wall time, in seconds, of `reps` runs of `f`.
pub fn best_of(reps: usize, mut f: impl FnMut()) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}
