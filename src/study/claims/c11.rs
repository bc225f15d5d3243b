//! C11 (\[M\] §7): with equal weights HOT-bar ★1 and ★2 blow up everywhere on the kernel boundary;
//! ★0-bar goes to −∞ inside the kernel edges, and (the correction, [proofs/C11.md](crate::docs::proofs::c11)) not at every
//! convex corner.
//!
//! ```
//! use hotmesh::study::claims::{c11, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c11::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C11");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{hot_bar, rates, Entry, Options, Verdict};
use crate::energy::Star;
use crate::landscape::{barrier_analysis, BarrierOptions, BarrierProbe, BarrierReport};
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "[M] §7: with equal weights, HOT-bar ★1 and ★2 have barriers (→ +∞ everywhere on the kernel boundary); \
                             ★0-bar tends to −∞ there. **Correction to [M]:** the ★0-bar half is false at convex corners of the \
                             kernel (proved inside kernel edges, proofs/C11.md). PASS means: ★1-bar, ★2-bar → +∞ at every probe, \
                             ★0-bar → −∞ at every kernel-edge probe and never finite at a corner, and a corner where ★0-bar → +∞ \
                             is found.";

/// Columns of HOT-bar ★0, ★1, ★2 in [`super::c9::fig51_barriers`] ...
pub const FIG51_COLUMNS: [usize; 3] = [2, 3, 4];
/// ... and in [`hexagon`].
pub const HEXAGON_COLUMNS: [usize; 3] = [0, 1, 2];

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// The Figure 5.1 mesh (C9's analysis: `f`, `t`, then the three HOT-bar columns).
    pub fig51: BarrierReport,
    /// The C10 hexagon with all weights 0.
    pub hexagon: BarrierReport,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C11", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(opts: &Options) -> Evidence {
    analysis(opts.approach_steps)
}

/// The analysis with `steps` approach distances per direction.
pub fn analysis(steps: usize) -> Evidence {
    Evidence { fig51: super::c9::fig51_barriers(steps), hexagon: hexagon(steps) }
}

/// The C10 hexagon with all weights 0, for HOT-bar (C11 on a second mesh).
pub fn hexagon(steps: usize) -> BarrierReport {
    let mut m = super::c10::mesh();
    m.labels.weights.iter_mut().for_each(|w| *w = 0.0);
    let specs = [hot_bar(Star::Star0), hot_bar(Star::Star1), hot_bar(Star::Star2)];
    let opts = BarrierOptions { steps, input: "C10 hexagon fan, weights 0".into(), ..BarrierOptions::default() };
    barrier_analysis(&m, super::c10::FREE, &specs, &opts).expect("interior vertex")
}

fn at_corner(p: &BarrierProbe) -> bool {
    p.kind.starts_with("kernel vertex")
}

/// Both meshes with their HOT-bar columns.
fn meshes(e: &Evidence) -> [(&'static str, &BarrierReport, [usize; 3]); 2] {
    [("Figure 5.1", &e.fig51, FIG51_COLUMNS), ("hexagon", &e.hexagon, HEXAGON_COLUMNS)]
}

/// The corner approaches where ★0-bar → +∞ (the counterexample to \[M\]'s ★0-bar half).
pub fn corner_plus(e: &Evidence) -> Vec<(&'static str, &BarrierProbe)> {
    meshes(e)
        .into_iter()
        .flat_map(|(name, r, [bar0, ..])| {
            r.probes.iter().filter(move |p| at_corner(p) && p.approach.verdicts[bar0].limit.is_plus_infinity()).map(move |p| (name, p))
        })
        .collect()
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    for (name, r, [bar0, bar1, bar2]) in meshes(e) {
        v.require(!r.probes.is_empty(), || format!("{name}: no probes"));
        for p in &r.probes {
            for s in [bar1, bar2] {
                let l = &p.approach.verdicts[s].limit;
                v.require(l.is_plus_infinity(), || format!("{name}: {} at {:?} [{}] → {l:?}, not +∞", r.provenance.specs[s], p.target, p.kind));
            }
            let l0 = &p.approach.verdicts[bar0].limit;
            if at_corner(p) {
                v.require(!l0.is_finite(), || format!("{name}: ★0-bar finite at the corner {:?}", p.target));
            } else {
                v.require(l0.is_minus_infinity(), || format!("{name}: ★0-bar at the kernel-edge point {:?} [{}] → {l0:?}, not −∞", p.target, p.kind));
            }
        }
    }
    v.require(!corner_plus(e).is_empty(), || "no corner where ★0-bar → +∞ was found".into());
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    let [b0, b1, b2] = FIG51_COLUMNS;
    let corners: Vec<String> = corner_plus(e)
        .iter()
        .map(|(name, p)| format!("({}, {}) along ({:.3}, {:.3}) ({name})", p.target[0], p.target[1], p.approach.direction[0], p.approach.direction[1]))
        .collect();
    format!(
        "Figure 5.1 mesh (table under C9, columns 3–5) and the C10 hexagon with all weights 0 (below). HOT-bar ★1 and \
         ★2 → +∞ at every probe (edge points, corners, skewed corner approaches). ★0-bar → −∞ at every kernel-edge \
         point. **Counterexample to [M] (found by the code):** at a convex corner of the kernel ★0-bar → +∞ (rate 1) \
         along {}; it → −∞ along directions close to the edges. So [M]'s \
         \"★0-bar → −∞ at the patch boundary\" holds on kernel edges and is refuted at convex corners. Rates on Figure 5.1: \
         ★0-bar {}, ★1-bar {}, ★2-bar {}.\n\n{}",
        corners.join("; "),
        rates(&e.fig51, b0),
        rates(&e.fig51, b1),
        rates(&e.fig51, b2),
        e.hexagon.to_markdown()
    )
}
