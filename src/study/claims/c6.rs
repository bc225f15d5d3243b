//! C6: `f_{1,2}` is negative on some non-regular labeled triangulations (\[M\] Fig. 3.1); the
//! witness is found by search and confirmed exactly.
//!
//! ```
//! use hotmesh::study::claims::{c6, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c6::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C6");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{locally_regular, Entry, Options, Verdict, F1};
use crate::energy::energy;
use crate::scalar::{Exact, Scalar};
use crate::testmeshes::random_abstract;
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "f_{1,2} is negative on some non-regular labeled triangulations ([M] Fig. 3.1).";

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// Random labeled triangulations tried.
    pub searched: usize,
    /// Of those, with `f_{1,2} < 0` exactly.
    pub found: usize,
    /// The first witness: its seed, its exact `f_{1,2}`, and its points and triangles.
    pub seed: Option<u64>,
    /// The witness's `f_{1,2}`, exactly.
    pub f1_exact: Option<String>,
    /// The witness's `f_{1,2}`, as f64.
    pub f1: Option<f64>,
    /// The witness's points.
    pub points: Vec<[f64; 2]>,
    /// The witness's triangles.
    pub triangles: Vec<[usize; 3]>,
    /// The witness's weights.
    pub weights: Vec<f64>,
    /// Whether the witness is a regular triangulation (it must not be: `f = t ≥ 0` there).
    pub locally_regular: bool,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C6", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(opts: &Options) -> Evidence {
    search(0..(opts.random_meshes * 4), 0.3)
}

/// Searches seeded random labeled abstract triangulations for `f_{1,2} < 0`, confirming each hit
/// exactly. With all weights equal every triangle's `E_1(Δ)` is a positive integral, so the
/// total cannot be negative (only an edge's share can, \[M\] Fig. 3.1): the search draws weights
/// in `±weight_scale`.
pub fn search(seeds: std::ops::Range<u64>, weight_scale: f64) -> Evidence {
    let mut res =
        Evidence { searched: 0, found: 0, seed: None, f1_exact: None, f1: None, points: vec![], triangles: vec![], weights: vec![], locally_regular: false };
    for seed in seeds {
        res.searched += 1;
        let m = random_abstract(seed, 6, 0.45, weight_scale);
        let f: f64 = energy(&m, &F1).expect("ok");
        if f < 0.0 {
            let e: Exact = energy(&m, &F1).expect("ok");
            if e.sign() == std::cmp::Ordering::Less {
                res.found += 1;
                if res.seed.is_none() {
                    res.seed = Some(seed);
                    res.f1_exact = Some(e.to_fraction_string());
                    res.f1 = Some(e.to_f64());
                    res.points = m.labels.points.clone();
                    res.triangles = m.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect();
                    res.weights = m.labels.weights.clone();
                    res.locally_regular = locally_regular(&m);
                }
            }
        }
    }
    res
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    v.require(e.found > 0 && e.seed.is_some(), || format!("no f_{{1,2}} < 0 among {} meshes searched", e.searched));
    v.require(!e.locally_regular, || format!("the witness (seed {:?}) is locally regular, so it is no witness", e.seed));
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    format!(
        "With equal weights each triangle's E_1(Δ) is a positive integral, so a negative *total* needs unequal \
         weights (a negative *edge* term is the Fig 3.1 picture below). Searched {} seeded random labeled abstract \
         triangulations (6 points, jitter 0.45, weights in ±0.3): {} have f_{{1,2}} < 0, each confirmed in exact \
         arithmetic. First witness: seed {:?}, f_{{1,2}} = {} ≈ {:.6e}; locally regular: {} (c6_witness.json has \
         its points, weights and triangles).",
        e.searched,
        e.found,
        e.seed,
        e.f1_exact.clone().unwrap_or_default(),
        e.f1.unwrap_or(f64::NAN),
        e.locally_regular
    )
}
