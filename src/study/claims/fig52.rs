//! Figure 5.2 of \[M\] (pictures of per-triangle contours), judged on its computable part: on one
//! triangle over (-1,0)–(1,0) the energy blows up as the apex goes down onto the base's midpoint
//! (the circumcenter leaves to infinity) and does not grow over an endpoint (the circumcenter
//! tends to the base's midpoint and the energy to 0).
//!
//! ```
//! use hotmesh::study::claims::{fig52, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = fig52::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "Fig 5.2");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict};
use crate::energy::{energy, EnergySpec, Star};
use crate::mesh::{LabeledMesh, VertexId};
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "Per-triangle energies f_j have non-convex contours (pictures); on a single triangle over \
                             (-1,0)-(1,0) the energy blows up toward the x-axis except at (±1, 0).";

/// The apex heights compared: `|f(x, Y_NEAR)| / |f(x, Y_FAR)|`.
pub const Y_NEAR: f64 = 1e-6;
/// The far height.
pub const Y_FAR: f64 = 1e-2;
/// Over the midpoint the ratio must exceed this (a blow-up over four decades of y) ...
pub const MIN_BLOWUP: f64 = 1e3;
/// ... and over an endpoint it must not exceed this.
pub const MAX_ENDPOINT_GROWTH: f64 = 1.0;

/// The triangle `(-1,0), (1,0), (0,1)`; vertex 2 is the apex that moves.
pub fn triangle() -> LabeledMesh {
    LabeledMesh::from_arrays(&[[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]], None, &[[0, 1, 2]]).expect("valid")
}
/// The apex, the vertex that moves.
pub const APEX: VertexId = VertexId(2);

/// Per star: `(star index, ratio over the midpoint x = 0, ratio over the endpoint x = 1)`.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// `(star index, ratio over the midpoint, ratio over the endpoint)`, one per star.
    pub ratios: Vec<(usize, f64, f64)>,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "Fig 5.2", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(_: &Options) -> Evidence {
    let tri = triangle();
    let at = |x: f64, y: f64, s: Star| -> f64 {
        energy::<f64>(&tri.with_vertex_moved(APEX, [x, y]), &EnergySpec::formula(s)).expect("a nondegenerate triangle")
    };
    let ratios = Star::ALL
        .iter()
        .map(|&s| (s.index(), (at(0.0, Y_NEAR, s) / at(0.0, Y_FAR, s)).abs(), (at(1.0, Y_NEAR, s) / at(1.0, Y_FAR, s)).abs()))
        .collect();
    Evidence { ratios }
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    v.require(e.ratios.len() == Star::ALL.len(), || format!("{} stars computed, expected {}", e.ratios.len(), Star::ALL.len()));
    for &(s, middle, end) in &e.ratios {
        v.require(middle > MIN_BLOWUP, || format!("★{s}: over the midpoint |f| grows only by {middle:.3e}"));
        v.require(end <= MAX_ENDPOINT_GROWTH, || format!("★{s}: over the endpoint |f| grows by {end:.3e}"));
    }
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    let computed = e
        .ratios
        .iter()
        .map(|(s, middle, end)| format!("★{s}: |f(0,1e-6)| / |f(0,1e-2)| = {middle:.3e}, |f(1,1e-6)| / |f(1,1e-2)| = {end:.3e}"))
        .collect::<Vec<_>>()
        .join("; ");
    format!("{computed}. Contour maps below (quantile color scale).")
}
