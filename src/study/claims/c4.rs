//! C4: `t_{1,2} ≥ 0` on every labeled abstract triangulation (the proof is in [proofs/](crate::docs::proofs)).
//!
//! ```
//! use hotmesh::study::claims::{c4, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c4::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C4");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict, T1};
use crate::energy::energy;
use crate::scalar::{Exact, Scalar};
use crate::testmeshes::random_abstract;
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "t_{1,2} ≥ 0 for every labeled abstract triangulation.";

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// Random labeled abstract triangulations evaluated.
    pub meshes: usize,
    /// Their seeds.
    pub seeds: std::ops::Range<u64>,
    /// The smallest exact `t_{1,2}` seen (as f64) and its seed.
    pub min_value: f64,
    /// The seed of the smallest.
    pub min_seed: u64,
    /// Meshes where `t_{1,2} < 0`, exactly (the claim says none).
    pub negatives: usize,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C4", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(opts: &Options) -> Evidence {
    search(0..opts.random_meshes)
}

/// Exact `t_{1,2}` on seeded random labeled abstract triangulations (inverted triangles, weights
/// of both signs).
pub fn search(seeds: std::ops::Range<u64>) -> Evidence {
    let mut min_value = f64::INFINITY;
    let mut min_seed = seeds.start;
    let mut negatives = 0;
    for seed in seeds.clone() {
        let m = random_abstract(seed, 7, 0.35, 0.05);
        let t: Exact = energy(&m, &T1).expect("nondegenerate");
        if t.sign() == std::cmp::Ordering::Less {
            negatives += 1;
        }
        if t.to_f64() < min_value {
            min_value = t.to_f64();
            min_seed = seed;
        }
    }
    Evidence { meshes: (seeds.end - seeds.start) as usize, seeds, min_value, min_seed, negatives }
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    v.require(e.meshes > 0, || "no meshes were checked".into());
    v.require(e.negatives == 0, || format!("{} meshes with t_{{1,2}} < 0 (smallest {:e}, seed {})", e.negatives, e.min_value, e.min_seed));
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    format!(
        "Exact t_{{1,2}} on {} seeded random labeled abstract triangulations (7 points, jitter 0.35 so triangles \
         invert, weights in ±0.05; seeds {:?}): {} negative; smallest value {:.6e} (seed {}). The proof is in proofs/.",
        e.meshes, e.seeds, e.negatives, e.min_value, e.min_seed
    )
}
