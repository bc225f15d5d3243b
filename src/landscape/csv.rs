//! CSV output of sweeps. Each file starts with `# ` lines naming what produced it (the
//! [`Provenance`](super::Provenance)). Each energy column `energy_i` is followed by
//! `error_bound_i`, a rigorous bound on its distance from the exact energy there. An undefined
//! value (a triangle of exactly zero area) is written as two empty fields, never as NaN; a
//! value the precision could not compute as an empty value with bound `inf`.
//!
//! ```
//! use hotmesh::energy::{EnergySpec, Star};
//! use hotmesh::landscape::{csv::line_csv, line_sweep, SweepOptions};
//! use hotmesh::testmeshes::{fig51, FIG51_FREE};
//! let sweep = line_sweep::<hotmesh::energy::Bounded<f64>>(&fig51(), FIG51_FREE, [5.5, 0.0], [6.5, 0.0], 3, &[EnergySpec::formula(Star::Star1)], &SweepOptions::default())?;
//! let csv = line_csv(&sweep);
//! assert!(csv.starts_with('#')); // the provenance first, as comments
//! assert_eq!(csv.lines().filter(|l| !l.starts_with('#')).count(), 1 + 3); // a header and 3 rows
//! # Ok::<(), hotmesh::landscape::LandscapeError>(())
//! ```

use super::sweep::{ApproachSweep, GridSweep, LineSweep};
use std::fmt::Write as _;
use std::path::Path;

fn cell(v: Option<f64>) -> String {
    v.map_or_else(String::new, |x| format!("{x:.17e}"))
}

fn header(specs: &[String]) -> String {
    specs.iter().enumerate().map(|(i, _)| format!(",energy_{i},error_bound_{i}")).collect()
}

/// `,value,bound` of spec `s` at point `k` (a sweep without bounds writes empty bounds).
fn cells(values: &[Vec<Option<f64>>], bounds: &[Vec<Option<f64>>], s: usize, k: usize) -> String {
    // In full (the shortest text that reads back as the same f64): a bound shortened by rounding
    // to nearest could print smaller than it is.
    let bound = bounds.get(s).and_then(|b| b[k]).map_or_else(String::new, |b| format!("{b:e}"));
    format!(",{},{bound}", cell(values[s][k]))
}

/// A grid sweep as CSV: its provenance as `#` comments, then one row per grid point (`x,y`, then each energy's value and bound; an empty cell where it is undefined).
pub fn grid_csv(s: &GridSweep) -> String {
    let mut out = s.provenance.lines("# ");
    let _ = writeln!(out, "x,y{}", header(&s.provenance.specs));
    for (j, &y) in s.ys.iter().enumerate() {
        for (i, &x) in s.xs.iter().enumerate() {
            let _ = write!(out, "{x:.17e},{y:.17e}");
            for sp in 0..s.values.len() {
                out += &cells(&s.values, &s.bounds, sp, j * s.grid.nx + i);
            }
            out.push('\n');
        }
    }
    out
}

/// A line sweep as CSV: provenance comments, then one row per parameter `t` with the point and each energy's value and bound.
pub fn line_csv(s: &LineSweep) -> String {
    let mut out = s.provenance.lines("# ");
    let _ = writeln!(out, "# segment: ({}, {}) -> ({}, {})", s.from[0], s.from[1], s.to[0], s.to[1]);
    let _ = writeln!(out, "t,x,y{}", header(&s.provenance.specs));
    for (k, (&t, p)) in s.t.iter().zip(&s.points).enumerate() {
        let _ = write!(out, "{t:.17e},{:.17e},{:.17e}", p[0], p[1]);
        for sp in 0..s.values.len() {
            out += &cells(&s.values, &s.bounds, sp, k);
        }
        out.push('\n');
    }
    out
}

/// An approach sweep as CSV: provenance comments, then one row per distance `δ` with the point and each energy's value and bound.
pub fn approach_csv(s: &ApproachSweep) -> String {
    let mut out = s.provenance.lines("# ");
    let _ = writeln!(
        out,
        "# approach: target ({:.17e}, {:.17e}) + delta * ({:.17e}, {:.17e})",
        s.target[0], s.target[1], s.direction[0], s.direction[1]
    );
    for (i, v) in s.verdicts.iter().enumerate() {
        let _ = writeln!(
            out,
            "# verdict energy_{i}: {} (log-log slope of |E|: {:.4}, of |ΔE|: {:.4})",
            v.short(),
            v.value_slope,
            v.difference_slope
        );
    }
    let _ = writeln!(out, "delta{}", header(&s.provenance.specs));
    for (k, d) in s.deltas.iter().enumerate() {
        let _ = write!(out, "{d:.17e}");
        for sp in 0..s.values.len() {
            out += &cells(&s.values, &s.bounds, sp, k);
        }
        out.push('\n');
    }
    out
}

/// Writes `contents` to `path`, creating parent directories.
pub fn write(path: &Path, contents: &str) -> std::io::Result<()> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)?;
    }
    std::fs::write(path, contents)
}
