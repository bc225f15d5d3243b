//! C5: on a regular triangulation `f_{1,2}` and `t_{1,2}` agree edge by edge on interior edges,
//! and on a boundary edge iff its `h ≥ 0`; the Figure 5.1 mesh's exact values.
//!
//! ```
//! use hotmesh::study::claims::{c5, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c5::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C5");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict, F1, T1};
use crate::energy::{breakdown, energy, HeightCache};
use crate::mesh::LabeledMesh;
use crate::scalar::{Exact, Scalar};
use crate::testmeshes::{fig51, random_delaunay_unweighted};
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "On a regular triangulation f_{1,2} and t_{1,2} agree edge by edge on interior edges; on a boundary \
                             edge iff its h ≥ 0. On the Figure 5.1 mesh f_1 = 8187/8, t_1 = 1258787/8.";

/// \[M\]'s values on the Figure 5.1 mesh ([SPEC §4](crate::docs::spec) C5 states them exactly).
pub const FIG51_F1: &str = "8187/8";
/// \[M\]'s `t_{1,2}` of the Figure 5.1 mesh.
pub const FIG51_T1: &str = "1258787/8";

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// `f_{1,2}` of the Figure 5.1 mesh, exactly.
    pub f1_fig51: String,
    /// `t_{1,2}` of the Figure 5.1 mesh, exactly.
    pub t1_fig51: String,
    /// Boundary edges of the Figure 5.1 mesh where `f` and `t` differ, and whether each has `h < 0`.
    pub fig51_boundary_disagreements: Vec<(usize, usize, bool)>,
    /// Interior edges of the Figure 5.1 mesh where `f` and `t` differ (the claim says none).
    pub fig51_interior_disagreements: usize,
    /// Over random Delaunay meshes (weights 0): interior edges where f ≠ t; boundary edges where
    /// (f = t) ≠ (h ≥ 0).
    pub random_meshes: usize,
    /// Interior edges where `f ≠ t` over the random meshes (the claim says none).
    pub random_interior_disagreements: usize,
    /// Boundary edges where `(f = t) ≠ (h ≥ 0)` over the random meshes (the claim says none).
    pub random_boundary_mismatches: usize,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C5", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(opts: &Options) -> Evidence {
    agreement(opts.random_meshes.min(30))
}

fn edge_agreement(m: &LabeledMesh) -> (usize, Vec<(usize, usize, bool)>, usize) {
    let f = breakdown::<Exact>(m, &F1).expect("nondegenerate");
    let t = breakdown::<Exact>(m, &T1).expect("nondegenerate");
    let topo = &m.topology;
    let heights = HeightCache::<Exact>::build(topo, &m.labels, false).expect("nondegenerate");
    let mut interior = 0;
    let mut boundary = Vec::new();
    let mut mismatches = 0;
    for e in topo.edge_ids() {
        let agree = f.per_edge[e.index()] == t.per_edge[e.index()];
        let sides = topo.edge_sides(e);
        if sides[1].is_some() {
            interior += usize::from(!agree);
        } else {
            let s = sides[0].expect("an edge has a side");
            let h_neg = heights.get(s.triangle, s.opposite as usize).sign() == std::cmp::Ordering::Less;
            let [a, b] = topo.edge(e);
            if !agree {
                boundary.push((a.index(), b.index(), h_neg));
            }
            // Agreement iff h ≥ 0, unless the term itself vanishes.
            if agree == h_neg && !f.per_edge[e.index()].is_zero() {
                mismatches += 1;
            }
        }
    }
    (interior, boundary, mismatches)
}

/// Edge-by-edge agreement of `f` and `t` on the Figure 5.1 mesh and on `random` Delaunay meshes
/// (weights 0).
pub fn agreement(random: u64) -> Evidence {
    let m = fig51();
    let f1: Exact = energy(&m, &F1).expect("ok");
    let t1: Exact = energy(&m, &T1).expect("ok");
    let (fi, fb, _) = edge_agreement(&m);
    let mut ri = 0;
    let mut rb = 0;
    for seed in 0..random {
        let m = random_delaunay_unweighted(seed, 12);
        let (i, _, mm) = edge_agreement(&m);
        ri += i;
        rb += mm;
    }
    Evidence {
        f1_fig51: f1.to_fraction_string(),
        t1_fig51: t1.to_fraction_string(),
        fig51_boundary_disagreements: fb,
        fig51_interior_disagreements: fi,
        random_meshes: random as usize,
        random_interior_disagreements: ri,
        random_boundary_mismatches: rb,
    }
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    v.require(e.f1_fig51 == FIG51_F1, || format!("Figure 5.1: f_1 = {}, not {FIG51_F1}", e.f1_fig51));
    v.require(e.t1_fig51 == FIG51_T1, || format!("Figure 5.1: t_1 = {}, not {FIG51_T1}", e.t1_fig51));
    v.require(e.fig51_interior_disagreements == 0, || format!("Figure 5.1: {} interior edges where f ≠ t", e.fig51_interior_disagreements));
    let d = &e.fig51_boundary_disagreements;
    v.require(d.len() == 2 && d.iter().all(|d| d.2), || format!("Figure 5.1: boundary disagreements {d:?}, expected two, both with h < 0"));
    v.require(e.random_meshes > 0, || "no random meshes were checked".into());
    v.require(e.random_interior_disagreements == 0, || format!("{} interior disagreements on random meshes", e.random_interior_disagreements));
    v.require(e.random_boundary_mismatches == 0, || format!("{} boundary edges where (f = t) ≠ (h ≥ 0)", e.random_boundary_mismatches));
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    format!(
        "Figure 5.1 mesh, exact: f_1 = {}, t_1 = {}; interior edges where they differ: {}; boundary edges where they \
         differ (a, b, h<0): {:?}. Over {} random Delaunay meshes (12 points, weights 0): interior disagreements {}, \
         boundary edges where (f = t) ≠ (h ≥ 0): {}.",
        e.f1_fig51,
        e.t1_fig51,
        e.fig51_interior_disagreements,
        e.fig51_boundary_disagreements,
        e.random_meshes,
        e.random_interior_disagreements,
        e.random_boundary_mismatches
    )
}
