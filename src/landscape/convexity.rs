//! Convexity probe (\[M\] Thm 5.1): search lines through a point for a negative second
//! difference of an energy of the moved vertex, then confirm the witness in exact arithmetic.
//!
//! The sample points are chosen on a dyadic lattice (center on a 2^-30 grid, direction
//! components on a 2^-20 grid, step a power of two), so every point is an exact f64 and the three
//! points of a second difference are *exactly* equally spaced. The f64 search is then checked by
//! evaluating the same three points as exact rationals: the reported sign is a proof, not a
//! rounding artefact.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::landscape::{convexity_probe, ConvexityOptions};
//! use hotmesh::testmeshes::{fig51, FIG51_FREE};
//! // [M] Thm 5.1: the energy is not convex in the free vertex; the probe looks for a negative
//! // second difference along lines through a centre and confirms it exactly.
//! let report = convexity_probe(&fig51(), FIG51_FREE, [6.0, 0.0], &EnergySpec::formula(Star::Star1), &ConvexityOptions::default())?;
//! println!("{} negative candidates; witness: {:?}", report.negative_candidates, report.witness.is_some());
//! # Ok::<(), hotmesh::landscape::LandscapeError>(())
//! ```

use super::{moved_energies, Connectivity, LandscapeError, Provenance};
use crate::energy::EnergySpec;
use crate::mesh::{LabeledMesh, VertexId};
use crate::scalar::{Exact, Scalar};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// Which lines through the center to search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Lines {
    /// These directions (need not be unit vectors).
    Directions(Vec<[f64; 2]>),
    /// `n` directions evenly spread over a half-turn.
    Uniform(usize),
}

/// How a convexity probe samples.
#[derive(Clone, Debug)]
pub struct ConvexityOptions {
    /// Which lines through the center it samples.
    pub lines: Lines,
    /// Each line is sampled on `[-half_length, half_length]` (in units of the direction).
    pub half_length: f64,
    /// About this many samples per line (rounded so the step is a power of two).
    pub samples: usize,
    /// The connectivity each sample is evaluated with.
    pub connectivity: Connectivity,
    /// Whether the samples are evaluated in parallel (the same values either way).
    pub parallel: bool,
    /// The input's name, for the provenance.
    pub input: String,
    /// Only sample strictly inside this convex polygon (counter-clockwise), e.g. the kernel, so
    /// that a second difference never straddles a barrier.
    pub domain: Option<Vec<[f64; 2]>>,
}

impl Default for ConvexityOptions {
    fn default() -> Self {
        ConvexityOptions {
            lines: Lines::Uniform(16),
            half_length: 1.0,
            samples: 129,
            connectivity: Connectivity::Keep,
            parallel: true,
            input: "mesh".into(),
            domain: None,
        }
    }
}

/// Three equally spaced points where the second difference is negative.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ConvexityWitness {
    /// `P - h u`, `P`, `P + h u` (exact f64 values).
    pub points: [[f64; 2]; 3],
    /// `u`.
    pub direction: [f64; 2],
    /// `h`.
    pub step: f64,
    /// The energies at the three points, in f64.
    pub values_f64: [f64; 3],
    /// Their second difference in f64.
    pub second_difference_f64: f64,
    /// `E(P-hu) - 2E(P) + E(P+hu)` in exact rational arithmetic, as a fraction.
    pub second_difference_exact: String,
    /// The exact second difference rounded to f64.
    pub second_difference_exact_f64: f64,
    /// Whether the exact second difference is negative (the witness is confirmed).
    pub confirmed: bool,
}

/// The result of a probe: the samples (for plotting) and the best confirmed witness.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ConvexityReport {
    /// What produced it.
    pub provenance: Provenance,
    /// The point the lines go through.
    pub center: [f64; 2],
    /// Each line's direction.
    pub directions: Vec<[f64; 2]>,
    /// `t` values of the samples (the same on every line).
    pub t: Vec<f64>,
    /// `values[line][i]` at `center + t[i] direction`.
    pub values: Vec<Vec<Option<f64>>>,
    /// How many f64 second differences were negative beyond rounding.
    pub negative_candidates: usize,
    /// The best witness the exact check confirmed, if any.
    pub witness: Option<ConvexityWitness>,
}

fn dyadic(x: f64, bits: i32) -> f64 {
    let s = 2f64.powi(bits);
    (x * s).round() / s
}

/// `E(p0) - 2 E(p1) + E(p2)` in exact arithmetic (the caller picks equally spaced points).
pub fn exact_second_difference(
    mesh: &LabeledMesh,
    v: VertexId,
    points: &[[f64; 2]; 3],
    spec: &EnergySpec,
    connectivity: Connectivity,
) -> Result<Exact, LandscapeError> {
    let e = |p: &[f64; 2]| -> Result<Exact, LandscapeError> {
        Ok(moved_energies::<Exact>(mesh, v, &p.map(Exact::from_f64), std::slice::from_ref(spec), connectivity)?.remove(0))
    };
    Ok(e(&points[0])? - Exact::from_i64(2) * e(&points[1])? + e(&points[2])?)
}

/// Searches the lines of `opts` through `center` for a negative second difference of `spec`.
pub fn convexity_probe(
    mesh: &LabeledMesh,
    v: VertexId,
    center: [f64; 2],
    spec: &EnergySpec,
    opts: &ConvexityOptions,
) -> Result<ConvexityReport, LandscapeError> {
    if v.index() >= mesh.n_vertices() {
        return Err(LandscapeError::NoSuchVertex(v.index()));
    }
    let center = center.map(|c| dyadic(c, 30));
    let dirs: Vec<[f64; 2]> = match &opts.lines {
        Lines::Directions(d) => d.clone(),
        Lines::Uniform(n) => (0..*n)
            .map(|k| {
                let a = std::f64::consts::PI * k as f64 / *n as f64;
                [a.cos(), a.sin()]
            })
            .collect(),
    }
    .into_iter()
    .map(|d| d.map(|c| dyadic(c, 20)))
    .collect();
    let step = 2f64.powi((2.0 * opts.half_length / (opts.samples.max(3) - 1) as f64).log2().floor() as i32);
    let m = (opts.half_length / step).floor() as i64;
    let t: Vec<f64> = (-m..=m).map(|i| i as f64 * step).collect();
    let pts: Vec<[f64; 2]> =
        dirs.iter().flat_map(|d| t.iter().map(move |&t| [center[0] + t * d[0], center[1] + t * d[1]])).collect();
    let inside = |p: &[f64; 2]| match &opts.domain {
        None => true,
        Some(poly) => (0..poly.len()).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0.0
        }),
    };
    let eval = |p: &[f64; 2]| -> Option<f64> {
        if !inside(p) {
            return None;
        }
        moved_energies::<f64>(mesh, v, p, std::slice::from_ref(spec), opts.connectivity).ok().map(|v| v[0]).filter(|x| x.is_finite())
    };
    let flat: Vec<Option<f64>> = if opts.parallel { pts.par_iter().map(eval).collect() } else { pts.iter().map(eval).collect() };
    let values: Vec<Vec<Option<f64>>> = flat.chunks(t.len()).map(<[Option<f64>]>::to_vec).collect();
    // Candidates: (relative second difference, line, index).
    let mut cands: Vec<(f64, usize, usize)> = Vec::new();
    for (l, vals) in values.iter().enumerate() {
        for i in 1..t.len().saturating_sub(1) {
            if let (Some(a), Some(b), Some(c)) = (vals[i - 1], vals[i], vals[i + 1]) {
                let sd = a - 2.0 * b + c;
                let scale = a.abs() + 2.0 * b.abs() + c.abs();
                if sd < -1e-10 * scale {
                    cands.push((sd / scale, l, i));
                }
            }
        }
    }
    cands.sort_by(|x, y| x.0.partial_cmp(&y.0).unwrap_or(Ordering::Equal).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut witness = None;
    for &(_, l, i) in cands.iter().take(20) {
        let p = |k: usize| pts[l * t.len() + k];
        let points = [p(i - 1), p(i), p(i + 1)];
        let sd = exact_second_difference(mesh, v, &points, spec, opts.connectivity)?;
        let vals = [values[l][i - 1].unwrap_or(f64::NAN), values[l][i].unwrap_or(f64::NAN), values[l][i + 1].unwrap_or(f64::NAN)];
        let w = ConvexityWitness {
            points,
            direction: dirs[l],
            step,
            values_f64: vals,
            second_difference_f64: vals[0] - 2.0 * vals[1] + vals[2],
            second_difference_exact: sd.to_fraction_string(),
            second_difference_exact_f64: sd.to_f64(),
            confirmed: sd.sign() == Ordering::Less,
        };
        if w.confirmed {
            witness = Some(w);
            break;
        }
    }
    let mut provenance = Provenance::new::<f64>(&opts.input, v, std::slice::from_ref(spec), opts.connectivity);
    provenance.notes.push("witness second difference re-evaluated in exact rational arithmetic".into());
    Ok(ConvexityReport { provenance, center, directions: dirs, t, values, negative_candidates: cands.len(), witness })
}
