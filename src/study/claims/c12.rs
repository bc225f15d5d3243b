//! C12: HOT-bar is invariant under `x → s x`, `w → s² w`; HOT scales by `s⁴`, exactly.
//!
//! ```
//! use hotmesh::study::claims::{c12, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c12::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C12");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict};
use crate::energy::{EnergySpec, Normalization, Star, VertexLabels};
use crate::mesh::{Labels, VertexId};
use crate::scalar::{Exact, Scalar};
use crate::testmeshes::random_abstract;
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "HOT-bar is invariant under x → s·x, w → s²·w; HOT scales by s⁴.";

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// Meshes checked.
    pub meshes: usize,
    /// The scale `s`, exactly.
    pub scale: String,
    /// Every HOT-bar energy unchanged, exactly.
    pub bar_invariant: bool,
    /// Every HOT energy times `s⁴`, exactly.
    pub hot_scales_s4: bool,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C12", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(opts: &Options) -> Evidence {
    scaling(0..opts.random_meshes.min(20), 3, 2)
}

/// The labels of a mesh scaled exactly: `x → s x`, `w → s² w`, in exact arithmetic (what
/// C12's scaling law is checked on; the energy property tests use it too).
pub struct Scaled<'a> {
    /// The labels scaled.
    pub base: &'a Labels,
    /// The scale `s`.
    pub s: Exact,
}

impl VertexLabels<Exact> for Scaled<'_> {
    fn point(&self, v: VertexId) -> [Exact; 2] {
        self.base.points[v.index()].map(|c| Exact::from_f64(c) * self.s.clone())
    }
    fn weight(&self, v: VertexId) -> Exact {
        Exact::from_f64(self.base.weights[v.index()]) * self.s.square()
    }
}

/// Exact scaling by the rational `num/den`, every star, both families, HOT and HOT-bar.
pub fn scaling(seeds: std::ops::Range<u64>, num: i64, den: i64) -> Evidence {
    let mut bar_ok = true;
    let mut hot_ok = true;
    let mut meshes = 0;
    let se = Exact::ratio(num, den);
    for seed in seeds {
        meshes += 1;
        let m = random_abstract(seed, 7, 0.3, 0.1);
        let scaled = Scaled { base: &m.labels, s: se.clone() };
        let mut specs = Vec::new();
        for star in Star::ALL {
            for fam in [EnergySpec::formula(star), EnergySpec::theory(star)] {
                specs.push(fam);
                specs.push(fam.normalized(Normalization::Area2));
            }
        }
        let a = crate::energy::totals_with::<Exact, _>(&m.topology, &m.labels, &specs, false).expect("ok");
        let b = crate::energy::totals_with::<Exact, _>(&m.topology, &scaled, &specs, false).expect("ok");
        for (k, spec) in specs.iter().enumerate() {
            if spec.normalization == Normalization::Area2 {
                bar_ok &= a[k] == b[k];
            } else {
                hot_ok &= b[k] == a[k].clone() * se.powi_scalar(4);
            }
        }
    }
    Evidence { meshes, scale: format!("{num}/{den}"), bar_invariant: bar_ok, hot_scales_s4: hot_ok }
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    v.require(e.meshes > 0, || "no meshes were checked".into());
    v.require(e.bar_invariant, || format!("some HOT-bar energy changed under scaling by {}", e.scale));
    v.require(e.hot_scales_s4, || format!("some HOT energy did not scale by ({})⁴", e.scale));
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    format!(
        "Exact arithmetic, s = {}, {} random labeled abstract triangulations, all stars, formula and theory families: \
         HOT-bar unchanged: {}; HOT × s⁴: {}.",
        e.scale, e.meshes, e.bar_invariant, e.hot_scales_s4
    )
}
