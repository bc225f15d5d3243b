//! C13 (\[M\] §7's conjecture): formula-based HOT-bar ★1 and ★2 keep a barrier with unequal
//! weights. The adversarial searches of `barrier_search`: refuted for ★1, and for ★2 (proved,
//! [proofs/C13.md](crate::docs::proofs::c13)) no counterexample, including exactly at the roots of `p_ij`.
//!
//! ```
//! use hotmesh::study::claims::{c13, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c13::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C13");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict};
use crate::study::barrier_search::{self, convex_fan, hexagon_fan, search, search_p_roots, SearchReport};
use crate::energy::Star;
use crate::mesh::VertexId;
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "[M] §7 conjecture: formula-based HOT-bar ★1 and ★2 keep a barrier with unequal weights. \
                             Settled here: refuted for ★1 (the search finds regular weightings where ★1-bar → −∞); proved for ★2 \
                             (proofs/C13.md: ★2-bar ≥ L²/(36a) for any weights). PASS means the ★1 counterexample is found and \
                             the ★2 searches, including exactly at the roots of p_ij where the δ⁻³ term vanishes, classify every \
                             approach as a barrier (an unclear approach fails), at the rates the proof predicts.";

/// The ★1 witness blows up at least like `δ⁻³` ([proofs/C13.md](crate::docs::proofs::c13): δ⁻³ at a kernel-edge point,
/// faster at a kernel vertex): its log-log slope is below this ...
pub const STAR1_MAX_SLOPE: f64 = -2.9;
/// ... and the family of ★1 counterexamples is large, not one lucky draw.
pub const STAR1_MIN_COUNTEREXAMPLES: usize = 10;
/// Each ★2 strategy makes at least this many approaches.
pub const STAR2_MIN_APPROACHES: usize = 100;
/// ★2 at random targets: rate 3 away from the roots of `p`; a target near a root is still in
/// transit toward rate 1 at these depths, so the slowest measured rate is a little lower.
pub const STAR2_RANDOM_MIN_RATE: f64 = 2.5;
/// ★2 exactly at the roots of `p`: rate 1 (the circumcenter stays bounded, ★2 energy Θ(a), / a²).
pub const STAR2_ROOT_RATES: (f64, f64) = (0.85, 1.05);

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// The search on ★1.
    pub star1: SearchReport,
    /// The searches on ★2, one per strategy.
    pub star2: Vec<SearchReport>,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C13", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(_: &Options) -> Evidence {
    searches()
}

/// ★1-bar by random targets; ★2-bar by random targets and at the roots of `p_ij` (the case the
/// asymptotics leave open), on the hexagon fan and on seeded convex fans.
pub fn searches() -> Evidence {
    let hexagon = hexagon_fan();
    let mut star2 = vec![
        search(&hexagon, VertexId(0), Star::Star2, 30, 6, 0.5, 17),
        search_p_roots(&hexagon, VertexId(0), Star::Star2, 40, 0.5, 19),
    ];
    for seed in 0..3 {
        star2.push(search_p_roots(&convex_fan(seed), VertexId(0), Star::Star2, 20, 0.5, 23 + seed));
    }
    Evidence { star1: search(&hexagon, VertexId(0), Star::Star1, 40, 6, 1.0, 13), star2 }
}

/// Whether a search probed the roots of `p_ij` (else random kernel-boundary targets).
pub fn at_roots(r: &SearchReport) -> bool {
    r.strategy.starts_with("roots of p_ij")
}

fn counts(r: &SearchReport) -> String {
    format!("{} approaches: {} barrier, {} → −∞, {} bounded, {} unclear", r.approaches, r.barrier, r.negative_blowup, r.bounded, r.unclear)
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    let s1 = &e.star1;
    match &s1.worst {
        None => v.fail(format!("★1: no counterexample found ({})", counts(s1))),
        Some(w) => {
            v.require(w.verdict == barrier_search::Verdict::NegativeBlowup, || format!("★1: the witness is {:?}, not → −∞", w.verdict));
            v.require(w.slope < STAR1_MAX_SLOPE, || format!("★1: the witness's slope {:.3} is not below {STAR1_MAX_SLOPE}", w.slope));
            v.require(w.samples.windows(2).all(|p| p[1].1 < p[0].1), || "★1: the witness's E does not decrease monotonically toward the boundary".into());
        }
    }
    v.require(s1.negative_blowup >= STAR1_MIN_COUNTEREXAMPLES, || format!("★1: only {} counterexamples, need {STAR1_MIN_COUNTEREXAMPLES}", s1.negative_blowup));

    v.require(e.star2.iter().any(|r| !at_roots(r)), || "★2: no search at random targets".into());
    v.require(e.star2.iter().any(at_roots), || "★2: no search at the roots of p_ij".into());
    for r in &e.star2 {
        let name = format!("★2 [{}, seed {}]", r.strategy, r.seed);
        v.require(r.approaches > 0 && r.barrier == r.approaches, || format!("{name}: not every approach is a barrier ({})", counts(r)));
        match (r.barrier_rates, at_roots(r)) {
            (None, _) => v.fail(format!("{name}: no blow-up rates")),
            (Some((lo, _)), false) => {
                v.require(r.approaches >= STAR2_MIN_APPROACHES, || format!("{name}: only {} approaches", r.approaches));
                v.require(lo > STAR2_RANDOM_MIN_RATE, || format!("{name}: slowest blow-up rate {lo:.3} ≤ {STAR2_RANDOM_MIN_RATE}"));
            }
            (Some((lo, hi)), true) => {
                let (min, max) = STAR2_ROOT_RATES;
                v.require(lo > min && hi < max, || format!("{name}: rates {lo:.3}–{hi:.3}, not in ({min}, {max})"));
            }
        }
    }
    let at_root_approaches: usize = e.star2.iter().filter(|r| at_roots(r)).map(|r| r.approaches).sum();
    v.require(at_root_approaches >= STAR2_MIN_APPROACHES, || format!("★2: only {at_root_approaches} approaches at roots of p_ij"));
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    let line = |r: &SearchReport| {
        let rates = r.barrier_rates.map_or(String::new(), |(lo, hi)| format!(" (rates {lo:.2}–{hi:.2})"));
        format!(
            "{} [{}]: {} weightings drawn, {} regular, {} approaches in MPFR-256 (δ = 1e-2 … 1e-11 of the patch size): \
             {} barrier{rates}, {} → −∞, {} bounded, {} unclear",
            r.spec, r.strategy, r.drawn, r.regular, r.approaches, r.barrier, r.negative_blowup, r.bounded, r.unclear
        )
    };
    let witness = e.star1.worst.as_ref().map_or("none".to_string(), |w| {
        let last = w.samples[w.samples.len() - 1];
        format!("weights {:?}, target ({:.4}, {:.4}), slope {:.3}, E = {:.3e} at δ = {:.0e}", w.weights, w.target[0], w.target[1], w.slope, last.1, last.0)
    });
    let searched: usize = e.star2.iter().map(|r| r.approaches).sum();
    let not_barrier: usize = e.star2.iter().map(|r| r.approaches - r.barrier).sum();
    let counter: usize = e.star2.iter().map(|r| r.counterexamples()).sum();
    let star2 = if not_barrier == 0 {
        "every approach → +∞, as proved (rate 3 where p ≠ 0, 1 at the roots of p)".to_string()
    } else {
        format!("{not_barrier} approaches not classified as a barrier, of which {counter} COUNTEREXAMPLES to the proof (see c13_search.json)")
    };
    format!(
        "Regular weightings only (every interior edge locally regular, exactly).\n\n{}\n\n★1-bar counterexample (E → −∞ like δ⁻³): {}. \
         ★2-bar: {} approaches, {}.",
        std::iter::once(&e.star1).chain(&e.star2).map(|r| format!("- {}", line(r))).collect::<Vec<_>>().join("\n"),
        witness,
        searched,
        star2
    )
}
