//! What an approach sequence `E(δ_n)`, `δ_n → 0`, tends to: a finite limit, `±∞` with its
//! log-log rate, or unclear, from the measurements alone.
//!
//! ```
//! use hotmesh::landscape::classify_approach;
//! // E(δ) = 1/δ: a blow-up to +∞ at rate 1.
//! let deltas: Vec<f64> = (0..20).map(|n| 0.5f64.powi(n)).collect();
//! let values: Vec<Option<f64>> = deltas.iter().map(|d| Some(1.0 / d)).collect();
//! let verdict = classify_approach(&deltas, &values, None);
//! assert!(verdict.limit.is_plus_infinity(), "{}", verdict.short());
//! ```

use serde::{Deserialize, Serialize};

/// What an approach sequence tends to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Limit {
    /// Converges; `value` is the last value, `tail` an estimate of `|value - limit|`.
    Finite {
        /// The last value.
        value: f64,
        /// The estimate of its distance from the limit (an estimate, not a bound).
        tail: f64,
    },
    /// `|E| ~ δ^-rate → ∞` with a fixed sign.
    PlusInfinity {
        /// The fitted rate.
        rate: f64,
    },
    /// `E ~ −δ^-rate → −∞`.
    MinusInfinity {
        /// The fitted rate.
        rate: f64,
    },
    /// Neither test was conclusive (e.g. a logarithmic divergence, or too few defined values).
    Unclear,
}

impl Limit {
    /// Whether the verdict is a finite limit.
    pub fn is_finite(&self) -> bool {
        matches!(self, Limit::Finite { .. })
    }
    /// Whether it is +∞.
    pub fn is_plus_infinity(&self) -> bool {
        matches!(self, Limit::PlusInfinity { .. })
    }
    /// Whether it is −∞.
    pub fn is_minus_infinity(&self) -> bool {
        matches!(self, Limit::MinusInfinity { .. })
    }
    /// One line for reports.
    pub fn short(&self) -> String {
        match self {
            Limit::Finite { value, tail } => format!("finite → {value:.10e} (extrapolated tail {tail:.1e})"),
            Limit::PlusInfinity { rate } => format!("+∞, ~δ^-{rate:.3}"),
            Limit::MinusInfinity { rate } => format!("−∞, ~δ^-{rate:.3}"),
            Limit::Unclear => "unclear".into(),
        }
    }
}

/// The verdict on one approach sequence, with the measurements it rests on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ApproachVerdict {
    /// The verdict.
    pub limit: Limit,
    /// Least-squares slope of `ln|E|` against `ln δ` over the tail.
    pub value_slope: f64,
    /// Least-squares slope of `ln|E_n - E_{n-1}|` against `ln δ_n` over the tail: positive when
    /// the sequence converges (geometrically in δ).
    pub difference_slope: f64,
    /// How many of the last points the slopes use.
    pub tail_points: usize,
    /// Whether every value the verdict rests on is vouched for (its bound within
    /// [`VOUCH_TARGET`] of it). When not, the limit is [`Limit::Unclear`]: the precision used
    /// cannot separate the cases.
    #[serde(default = "yes")]
    pub vouched: bool,
}

fn yes() -> bool {
    true
}

impl ApproachVerdict {
    /// The verdict in words, saying when the precision could not decide it.
    pub fn short(&self) -> String {
        if self.vouched {
            self.limit.short()
        } else {
            "cannot tell at this precision (the values it would rest on are not vouched for)".into()
        }
    }
}

use crate::energy::VOUCH_TARGET;
use crate::fit::least_squares_slope as lsq_slope;

/// Classifies a sequence `E(δ_n)` with `δ_n → 0` (decreasing), given each value's error bound
/// (`bounds`; `None`: the values are taken as exact). Uses the last 10 defined values:
///
/// - if one of them is not vouched for (bound above [`VOUCH_TARGET`] of it, or a value that
///   could not be computed), unclear, with [`ApproachVerdict::vouched`] false;
/// - `ln|E|` against `ln δ` with slope `< -0.5` and a fixed sign: `±∞`, rate `= -slope`;
/// - otherwise successive differences with log-log slope `> 0.25`, or all of them within the
///   values' bounds (a difference the precision cannot tell from 0 counts as 0): finite;
/// - otherwise unclear.
pub fn classify_approach(deltas: &[f64], values: &[Option<f64>], bounds: Option<&[Option<f64>]>) -> ApproachVerdict {
    let bound_of = |i: usize| bounds.map_or(Some(0.0), |b| b.get(i).copied().flatten());
    // (δ, value, bound) of every point with a value; a point without one is skipped when the
    // energy is undefined there, and makes the verdict unvouched when it could not be computed.
    let mut uncomputed = Vec::new();
    let mut pts: Vec<(f64, f64, f64)> = Vec::new();
    for (i, (&d, v)) in deltas.iter().zip(values).enumerate() {
        match (v, bound_of(i)) {
            (Some(v), b) => pts.push((d, *v, b.unwrap_or(f64::INFINITY))),
            (None, Some(_)) => uncomputed.push(d),
            (None, None) => {}
        }
    }
    let k = pts.len().min(10);
    let tail = &pts[pts.len() - k..];
    let vouched = tail.iter().all(|&(_, v, b)| super::sweep::is_vouched(Some(v), Some(b), VOUCH_TARGET))
        && tail.first().is_none_or(|first| uncomputed.iter().all(|&d| d > first.0));
    let unclear = |vs, ds, vouched| ApproachVerdict { limit: Limit::Unclear, value_slope: vs, difference_slope: ds, tail_points: k, vouched };
    if !vouched {
        return unclear(f64::NAN, f64::NAN, false);
    }
    if k < 4 {
        return unclear(f64::NAN, f64::NAN, true);
    }
    let lx: Vec<f64> = tail.iter().map(|p| p.0.ln()).collect();
    let nonzero = tail.iter().all(|p| p.1 != 0.0);
    let value_slope = if nonzero { lsq_slope(&lx, &tail.iter().map(|p| p.1.abs().ln()).collect::<Vec<_>>()) } else { f64::NAN };
    // A difference within the two values' bounds (2× for the subtraction's own rounding) is one
    // the precision cannot tell from 0.
    let diffs: Vec<(f64, f64)> = tail
        .windows(2)
        .map(|w| {
            let d = (w[1].1 - w[0].1).abs();
            (w[1].0.ln(), if d > 2.0 * (w[0].2 + w[1].2) { d } else { 0.0 })
        })
        .collect();
    let all_zero = diffs.iter().all(|d| d.1 == 0.0);
    let pos: Vec<&(f64, f64)> = diffs.iter().filter(|d| d.1 > 0.0).collect();
    let difference_slope = if pos.len() >= 2 {
        lsq_slope(&pos.iter().map(|d| d.0).collect::<Vec<_>>(), &pos.iter().map(|d| d.1.ln()).collect::<Vec<_>>())
    } else {
        f64::INFINITY
    };
    let same_sign = tail.iter().all(|p| p.1 > 0.0) || tail.iter().all(|p| p.1 < 0.0);
    let last = tail[k - 1].1;
    let limit = if value_slope < -0.5 && same_sign {
        if last > 0.0 {
            Limit::PlusInfinity { rate: -value_slope }
        } else {
            Limit::MinusInfinity { rate: -value_slope }
        }
    } else if all_zero || difference_slope > 0.25 {
        let (dl, ratio) = (diffs.last().map_or(0.0, |d| d.1), tail[k - 1].0 / tail[k - 2].0);
        let r = ratio.powf(difference_slope.min(50.0));
        // Where the differences vanish within the bounds, the limit is known to about them.
        let tail_err = if all_zero { tail[k - 1].2 } else { dl * r / (1.0 - r) };
        Limit::Finite { value: last, tail: tail_err }
    } else {
        Limit::Unclear
    };
    ApproachVerdict { limit, value_slope, difference_slope, tail_points: k, vouched: true }
}
