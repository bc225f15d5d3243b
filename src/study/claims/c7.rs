//! C7 (\[M\] Thm 5.1): `h ↦ ★1-HOT(M_D(h, 0))` on `h ∈ (4, 8)` is not convex, and neither is
//! `f_{1,2}(M(x, y))` inside the kernel; witnesses found by search and confirmed exactly.
//!
//! ```
//! use hotmesh::study::claims::{c7, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c7::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C7");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict, F1};
use crate::landscape::{convexity_probe, Connectivity, ConvexityOptions, ConvexityReport, ConvexityWitness, Lines};
use crate::testmeshes::{fig51, FIG51_FREE};
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "[M] Thm 5.1: on the Figure 5.1 mesh, h ↦ ★1-HOT(M_D(h, 0)) for h in (4, 8) is not convex (and \
                             f_{1,2}(M(x,y)) is not convex). ★1-HOT of a Delaunay mesh is evaluated with [H]'s signed formulas \
                             (f_{1,2}, boundary signed).";

/// The centre of the lines probed inside the kernel.
pub const KEEP_CENTER: [f64; 2] = [5.75, 0.0];

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// `h ↦ ★1-HOT(M_D(h, 0))`.
    pub md: ConvexityReport,
    /// `f_{1,2}(M(x, y))` along lines through [`KEEP_CENTER`], restricted to the kernel.
    pub keep: ConvexityReport,
    /// The kernel (f64, counter-clockwise), to check the second witness lies inside it.
    pub kernel: Vec<[f64; 2]>,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C7", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(_: &Options) -> Evidence {
    probes(513, 24, 129)
}

/// Both probes: `md_samples` along the axis, `lines` lines of `samples` inside the kernel.
pub fn probes(md_samples: usize, lines: usize, samples: usize) -> Evidence {
    let kernel = crate::landscape::kernel::<f64>(&fig51(), FIG51_FREE).expect("kernel").vertices;
    Evidence { md: md_line(md_samples), keep: keep(KEEP_CENTER, lines, samples), kernel }
}

/// The witness search for `h ↦ ★1-HOT(M_D(h, 0))` on `h ∈ (4, 8)`.
pub fn md_line(samples: usize) -> ConvexityReport {
    let m = fig51();
    let opts = ConvexityOptions {
        lines: Lines::Directions(vec![[1.0, 0.0]]),
        half_length: 2.0 - 1.0 / 64.0,
        samples,
        connectivity: Connectivity::Delaunay,
        parallel: true,
        input: "[M] Figure 5.1 mesh".into(),
        domain: None,
    };
    convexity_probe(&m, FIG51_FREE, [6.0, 0.0], &F1, &opts).expect("probe runs")
}

/// The convexity probe of `f_{1,2}(M(x, y))` through `center`, restricted to the kernel.
pub fn keep(center: [f64; 2], lines: usize, samples: usize) -> ConvexityReport {
    let m = fig51();
    let kernel = crate::landscape::kernel::<f64>(&m, FIG51_FREE).expect("kernel").vertices;
    let opts = ConvexityOptions {
        lines: Lines::Uniform(lines),
        half_length: 2.0,
        samples,
        connectivity: Connectivity::Keep,
        parallel: true,
        input: "[M] Figure 5.1 mesh".into(),
        domain: Some(kernel),
    };
    convexity_probe(&m, FIG51_FREE, center, &F1, &opts).expect("probe runs")
}

/// Strictly inside the counter-clockwise polygon `k`.
fn inside(k: &[[f64; 2]], p: [f64; 2]) -> bool {
    (0..k.len()).all(|i| {
        let (a, b) = (k[i], k[(i + 1) % k.len()]);
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0.0
    })
}

/// A witness: confirmed exactly, three equally spaced points.
fn witness<'a>(v: &mut Verdict, name: &str, r: &'a ConvexityReport) -> Option<&'a ConvexityWitness> {
    let Some(w) = &r.witness else {
        v.fail(format!("{name}: no confirmed witness ({} negative f64 candidates)", r.negative_candidates));
        return None;
    };
    v.require(w.confirmed, || format!("{name}: the exact second difference {} is not negative", w.second_difference_exact));
    let p = &w.points;
    v.require(
        (0..2).all(|c| p[1][c] - p[0][c] == p[2][c] - p[1][c]),
        || format!("{name}: witness points {p:?} are not equally spaced"),
    );
    Some(w)
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    if let Some(w) = witness(&mut v, "★1-HOT(M_D(h, 0))", &e.md) {
        v.require(w.points.iter().all(|p| p[0] > 4.0 && p[0] < 8.0 && p[1] == 0.0), || format!("witness {:?} is not in (4, 8) × {{0}}", w.points));
    }
    if let Some(w) = witness(&mut v, "f_{1,2}(M(x, y))", &e.keep) {
        v.require(w.points.iter().all(|&p| inside(&e.kernel, p)), || format!("witness {:?} leaves the kernel", w.points));
    }
    v
}

fn describe(r: &ConvexityReport) -> String {
    match &r.witness {
        Some(w) => format!(
            "points ({}, {}), ({}, {}), ({}, {}) (step {} along {:?}); values {:.10}, {:.10}, {:.10}; second difference \
             exact = {} ≈ {:.6e} (f64: {:.6e}); {} negative f64 candidates in all",
            w.points[0][0], w.points[0][1], w.points[1][0], w.points[1][1], w.points[2][0], w.points[2][1], w.step,
            w.direction, w.values_f64[0], w.values_f64[1], w.values_f64[2], w.second_difference_exact,
            w.second_difference_exact_f64, w.second_difference_f64, r.negative_candidates
        ),
        None => "no confirmed witness".into(),
    }
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    format!(
        "Witness found by searching second differences on a dyadic grid of h in (4, 8), confirmed in exact \
         arithmetic: {}.\n\nInside the kernel, f_{{1,2}}(M(x,y)) along {} lines through ({}, {}): {}.",
        describe(&e.md),
        e.keep.directions.len(),
        KEEP_CENTER[0],
        KEEP_CENTER[1],
        describe(&e.keep)
    )
}
