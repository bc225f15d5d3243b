//! C14 (\[M\] §4, Fig. 4.1 example 1): re-triangulation vs the extrapolated energy on the four-point
//! configuration ([SPEC §9](crate::docs::spec) "DT vs non-DT").
//!
//! ```
//! use hotmesh::study::claims::{c14, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c14::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C14");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict};
use crate::energy::{energy, EnergySpec, Star};
use crate::mesh::LabeledMesh;
use crate::testmeshes::delaunay;
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "[M] §4, example 1 of Fig. 4.1: for i = 1, 2, ★i-HOT(M'') < f_{i,2}(M'); for i = 0, f_0(M') < \
                             ★0-HOT(M'') < ★0-HOT(M). (The statistical part over optimizer runs is not computed here.)";

/// `x_i = (-1,0)`, `x_j = (1,0)`, `x_l = (0,-1)` fixed, `x_k = (0,h)`, weights 0. `M'` keeps the
/// triangles `ijk, jil` (regular for `h ≥ 1`); `M''` is the Delaunay triangulation (edge `kl`)
/// for `h < 1`; `M` is `M'` at the start of the step, `h = 1` (where both triangulations are
/// Delaunay).
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// The heights `h` of the moving vertex.
    pub h: Vec<f64>,
    /// `[star][h]`: `f_p(M')`, `★p-HOT(M'')`.
    pub f_m_prime: Vec<Vec<f64>>,
    /// `[star][h]`: ★p-HOT(M''), the energy after re-triangulation.
    pub hot_m_second: Vec<Vec<f64>>,
    /// `★p-HOT(M)` at `h = 1`.
    pub hot_m: Vec<f64>,
    /// Per star: at how many `h` `★p-HOT(M'') < f_p(M')`.
    pub retriangulation_lowers: Vec<usize>,
    /// Per star: at how many `h` `f_p(M') < ★p-HOT(M'') < ★p-HOT(M)`.
    pub chain_below_start: Vec<usize>,
    /// Whether `M''` was Delaunay with the edge `kl` at every `h` (checked).
    pub m_second_has_kl: bool,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C14", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(_: &Options) -> Evidence {
    heights(99)
}

/// The four points with `x_k = (0, h)`: triangles `ijk, jil` if `flipped`, else `ilk, klj`.
pub fn four_point(h: f64, flipped: bool) -> LabeledMesh {
    let points = [[-1.0, 0.0], [1.0, 0.0], [0.0, h], [0.0, -1.0]];
    let tris: &[[usize; 3]] = if flipped { &[[0, 1, 2], [1, 0, 3]] } else { &[[0, 3, 2], [2, 3, 1]] };
    let mut m = LabeledMesh::from_arrays(&points, None, tris).expect("valid");
    m.normalize_orientation().expect("orientable");
    m
}

/// The comparison at `n` heights equally spaced in `(0, 1)`.
pub fn heights(n: usize) -> Evidence {
    let hs: Vec<f64> = (1..=n).map(|i| i as f64 / (n + 1) as f64).collect();
    let mut f_mp = vec![vec![]; 3];
    let mut hot_ms = vec![vec![]; 3];
    let mut kl = true;
    let start = four_point(1.0, true);
    let hot_m: Vec<f64> = Star::ALL.iter().map(|&s| energy::<f64>(&start, &EnergySpec::formula(s)).expect("ok")).collect();
    for &h in &hs {
        let mp = four_point(h, true);
        let md = delaunay(&mp.labels.points, None).expect("4 points in convex position");
        kl &= md.topology.edges().iter().any(|e| e[0].index() == 2 && e[1].index() == 3);
        for s in Star::ALL {
            f_mp[s.index()].push(energy::<f64>(&mp, &EnergySpec::formula(s)).expect("ok"));
            hot_ms[s.index()].push(energy::<f64>(&md, &EnergySpec::formula(s)).expect("ok"));
        }
    }
    let lowers = (0..3).map(|s| (0..n).filter(|&i| hot_ms[s][i] < f_mp[s][i]).count()).collect();
    let chain = (0..3).map(|s| (0..n).filter(|&i| f_mp[s][i] < hot_ms[s][i] && hot_ms[s][i] < hot_m[s]).count()).collect();
    Evidence {
        h: hs,
        f_m_prime: f_mp,
        hot_m_second: hot_ms,
        hot_m,
        retriangulation_lowers: lowers,
        chain_below_start: chain,
        m_second_has_kl: kl,
    }
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    let n = e.h.len();
    v.require(n > 0, || "no heights".into());
    v.require(e.m_second_has_kl, || "M'' is not the Delaunay triangulation with edge kl at every h".into());
    for s in [1, 2] {
        v.require(e.retriangulation_lowers[s] == n, || format!("★{s}: ★{s}-HOT(M'') < f_{s}(M') at {} of {n} heights", e.retriangulation_lowers[s]));
    }
    v.require(e.chain_below_start[0] == n, || format!("★0: f_0(M') < ★0-HOT(M'') < ★0-HOT(M) at {} of {n} heights", e.chain_below_start[0]));
    v.require(e.retriangulation_lowers[0] == 0, || format!("★0: re-triangulating lowers the energy at {} heights", e.retriangulation_lowers[0]));
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    let n = e.h.len();
    format!(
        "x_i = (-1,0), x_j = (1,0), x_l = (0,-1) fixed, x_k = (0,h), weights 0, h on {n} points of (0,1). M' keeps \
         the triangles ijk, jil; M'' = Delaunay (edge kl at every h: {}); M = M' at h = 1 with ★p-HOT(M) = {:?}. \
         ★p-HOT(M'') < f_p(M') holds at {:?} of {n} heights (p = 0, 1, 2); f_p(M') < ★p-HOT(M'') < ★p-HOT(M) at \
         {:?}.",
        e.m_second_has_kl, e.hot_m, e.retriangulation_lowers, e.chain_below_start
    )
}
