//! C9 (\[M\] Thm 6.1): `f_{1,2}` has no barrier on the Figure 5.1 mesh: finite limits toward
//! (4,0) and (8,0), +∞ toward every other probed point of the kernel boundary.
//!
//! ```
//! use hotmesh::study::claims::{c9, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c9::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C9");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{hot_bar, rates, target, Entry, Options, Verdict, F1, T1};
use crate::energy::Star;
use crate::landscape::{barrier_analysis, BarrierOptions, BarrierProbe, BarrierReport, Limit};
use crate::testmeshes::{fig51, FIG51_FREE};

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "[M] Thm 6.1: from inside the kernel, f_{1,2}(M(x,y)) tends to a finite value toward (4,0) or (8,0), \
                             and to +∞ toward every other boundary point of the kernel.";

/// Column of `f_{1,2}` in [`fig51_barriers`].
pub const F_COLUMN: usize = 0;
/// The link vertices on the kernel boundary, where the limit is finite.
pub const LINK_VERTICES: [[&str; 2]; 2] = [["4", "0"], ["8", "0"]];
/// Approach directions per kernel vertex (`barrier_analysis` probes each corner straight and
/// skewed both ways), so the finite limits number `2 × 3`.
pub const DIRECTIONS_PER_VERTEX: usize = 3;
/// A finite limit's estimated error, relative to its value.
pub const FINITE_TAIL: f64 = 1e-6;
/// The slowest blow-up accepted as +∞ ([proofs/C9.md](crate::docs::proofs::c9): rate 1 at least).
pub const MIN_RATE: f64 = 0.9;

/// The barrier analysis of the Figure 5.1 mesh.
pub type Evidence = BarrierReport;

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C9", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(opts: &Options) -> Evidence {
    fig51_barriers(opts.approach_steps)
}

/// Barrier analysis of the Figure 5.1 free vertex for `f_{1,2}`, `t_{1,2}` and HOT-bar ★0, ★1, ★2
/// (C9's evidence, and C11's on this mesh).
pub fn fig51_barriers(steps: usize) -> BarrierReport {
    let specs = [F1, T1, hot_bar(Star::Star0), hot_bar(Star::Star1), hot_bar(Star::Star2)];
    let opts = BarrierOptions { steps, input: "[M] Figure 5.1 mesh".into(), ..BarrierOptions::default() };
    barrier_analysis(&fig51(), FIG51_FREE, &specs, &opts).expect("interior vertex")
}

fn at(p: &BarrierProbe, q: &[String; 2]) -> bool {
    p.target_exact.as_ref() == Some(q)
}

fn at_link_vertex(p: &BarrierProbe) -> bool {
    p.target_exact.as_ref().is_some_and(|e| LINK_VERTICES.iter().any(|l| e[0] == l[0] && e[1] == l[1]))
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(r: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    let mut finite = 0;
    for p in &r.probes {
        v.require(p.target_exact.is_some(), || format!("{} {}: target not rational", p.kind, target(p)));
        let link = at_link_vertex(p);
        match p.approach.verdicts[F_COLUMN].limit {
            Limit::Finite { value, tail } => {
                finite += 1;
                v.require(link, || format!("finite limit {value} at {} [{}], not a link vertex", target(p), p.kind));
                v.require(tail < FINITE_TAIL * value.abs(), || format!("finite limit {value} at {} not converged (tail {tail:e})", target(p)));
            }
            Limit::PlusInfinity { rate } => {
                v.require(!link, || format!("+∞ at the link vertex {}", target(p)));
                v.require(rate > MIN_RATE, || format!("+∞ at {} [{}] with rate {rate:.3} ≤ {MIN_RATE}", target(p), p.kind));
            }
            ref other => v.fail(format!("f_{{1,2}} → {other:?} at {} [{}]", target(p), p.kind)),
        }
    }
    let expected = LINK_VERTICES.len() * DIRECTIONS_PER_VERTEX;
    v.require(finite == expected, || format!("{finite} finite limits, expected {expected} (two link vertices × {DIRECTIONS_PER_VERTEX} directions)"));
    v.require(r.probes.len() > expected, || format!("only {} probes: nothing but the link vertices was approached", r.probes.len()));
    // The whole kernel boundary is probed: each corner, each edge's midpoint.
    for k in &r.kernel_exact {
        v.require(r.probes.iter().any(|p| at(p, k)), || format!("kernel vertex ({}, {}) not probed", k[0], k[1]));
    }
    let midpoints = r.probes.iter().filter(|p| p.kind == "kernel edge midpoint").count();
    v.require(midpoints == r.kernel_exact.len(), || format!("{midpoints} kernel-edge midpoints probed, the kernel has {} edges", r.kernel_exact.len()));
    // The limit exists: the same value from every direction.
    for l in LINK_VERTICES {
        let vals: Vec<f64> = r
            .probes
            .iter()
            .filter(|p| at(p, &l.map(String::from)))
            .filter_map(|p| match p.approach.verdicts[F_COLUMN].limit {
                Limit::Finite { value, .. } => Some(value),
                _ => None,
            })
            .collect();
        v.require(
            vals.iter().all(|x| (x - vals[0]).abs() < FINITE_TAIL * vals[0].abs()),
            || format!("different limits at ({}, {}) from different directions: {vals:?}", l[0], l[1]),
        );
    }
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(r: &Evidence, opts: &Options) -> String {
    format!(
        "Approach sequences in MPFR-256, δ halving {} times, toward every kernel vertex, kernel-edge midpoint and root \
         of p_ij on the kernel boundary (columns: f_{{1,2}}, t_{{1,2}}, HOT-bar ★0, ★1, ★2). Blow-up rates of f_{{1,2}}: \
         {}.\n\n{}",
        opts.approach_steps,
        rates(r, F_COLUMN),
        r.to_markdown()
    )
}
