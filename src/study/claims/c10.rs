//! C10 (\[M\] Thm 6.2) with unequal weights: `t_{1,2}(M(c, y))` has a finite limit as `y → 0` iff
//! `p_ij(c) = 0`; and the corner search that refutes the statement as written at kernel corners
//! and confirms the corrected one ([proofs/C10.md](crate::docs::proofs::c10)).
//!
//! ```
//! use hotmesh::study::claims::{c10, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c10::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C10");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{locally_regular, rates, target, Entry, Options, Verdict, F1, T1};
use crate::landscape::barrier::{corner_search, CornerCase};
use crate::landscape::{barrier_analysis, BarrierOptions, BarrierReport, Limit};
use crate::mesh::{LabeledMesh, VertexId};
use crate::testmeshes::{fig51, FIG51_FREE};
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "[M] Thm 6.2 with unequal weights: as y → 0, t(M(c,y)) → ∞ iff p_ij(c) ≠ 0 for some opposite edge on \
                             the axis; report the blow-up rate. **Correction to [M]:** false as stated at kernel corners; the limit \
                             is finite iff p_e(c) = 0 for *every* link edge e whose line contains c (c not a link vertex, \
                             non-tangential straight approach; proofs/C10.md). PASS means: the measured verdict equals the corrected \
                             prediction at every probe of the hexagon fan and at every case of the corner search, and the corner \
                             search finds a regular counterexample to the statement as written.";

/// Column of `t_{1,2}` in [`barriers`].
pub const T_COLUMN: usize = 0;
/// `t` blows up like `δ⁻³` where `p ≠ 0` ([proofs/C10.md](crate::docs::proofs::c10)) ...
pub const RATE: f64 = 3.0;
/// ... measured within this along the hexagon's approach sequences,
pub const RATE_TOLERANCE: f64 = 0.05;
/// ... and within this in the corner search's exact samples.
pub const CORNER_RATE_TOLERANCE: f64 = 0.01;
/// A finite limit's estimated error, relative to its value.
pub const FINITE_TAIL: f64 = 1e-6;

/// A hexagonal fan (centre (-1/4, 9/8), locally regular) with unequal weights whose link edge
/// `(-1,0)–(1,0)` lies on the x-axis. For that edge `L² = 4`, `w_i = 1`, `w_j = 1/2`,
/// `w_k = 1/8`, so `q(τ) = 4τ² - 9/2 τ + 7/8` with roots `τ = 1/4, 7/8`: the points `(-1/2, 0)`
/// and `(3/4, 0)` (computed by the code, not typed in anywhere it is checked).
pub fn mesh() -> LabeledMesh {
    let points = [[-1.0, 0.0], [1.0, 0.0], [2.0, 1.0], [1.0, 2.5], [-1.0, 2.5], [-2.0, 1.0], [-0.25, 1.125]];
    let weights = [1.0, 0.5, 0.25, 0.0, 0.125, 0.375, 0.125];
    let tris = [[6, 0, 1], [6, 1, 2], [6, 2, 3], [6, 3, 4], [6, 4, 5], [6, 5, 0]];
    let mut m = LabeledMesh::from_arrays(&points, Some(&weights), &tris).expect("valid");
    m.normalize_orientation().expect("orientable");
    m
}
/// The free vertex of [`mesh`].
pub const FREE: VertexId = VertexId(6);

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// Barrier analysis of the hexagon fan, `t_{1,2}` and `f_{1,2}`.
    pub hexagon: BarrierReport,
    /// The hexagon fan is locally regular (exactly).
    pub regular: bool,
    /// The corner search on the Figure 5.1 mesh (exact rationals).
    pub corners: Vec<CornerCase>,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C10", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(opts: &Options) -> Evidence {
    analysis(opts.approach_steps)
}

/// The analysis with `steps` approach distances per direction.
pub fn analysis(steps: usize) -> Evidence {
    Evidence {
        hexagon: barriers(steps),
        regular: locally_regular(&mesh()),
        corners: corner_search(&fig51(), FIG51_FREE, &T1).expect("the Figure 5.1 vertex is interior"),
    }
}

/// Barrier analysis of [`mesh`] for `t_{1,2}` (the theorem's energy) and `f_{1,2}`.
pub fn barriers(steps: usize) -> BarrierReport {
    let opts = BarrierOptions { steps, input: "C10 hexagon fan, unequal weights".into(), ..BarrierOptions::default() };
    barrier_analysis(&mesh(), FREE, &[T1, F1], &opts).expect("interior vertex")
}

/// The corner cases that refute \[M\]'s statement as written, on regular weightings.
pub fn counterexamples(corners: &[CornerCase]) -> Vec<&CornerCase> {
    corners.iter().filter(|c| c.refutes_statement() && c.regular).collect()
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    let r = &e.hexagon;
    v.require(e.regular, || "the hexagon fan is not locally regular: the theorem is about a regular mesh".into());
    v.require(!r.probes.is_empty(), || "no probes on the hexagon fan".into());
    for p in &r.probes {
        let l = &p.approach.verdicts[T_COLUMN].limit;
        v.require(p.theorem_finite == l.is_finite(), || format!("{} at {}: measured {l:?}, Thm 6.2 predicts finite = {}", p.kind, target(p), p.theorem_finite));
        match *l {
            Limit::Finite { value, tail } => v.require(tail < FINITE_TAIL * value.abs(), || format!("finite limit {value} at {} not converged (tail {tail:e})", target(p))),
            Limit::PlusInfinity { rate } => v.require((rate - RATE).abs() < RATE_TOLERANCE, || format!("t → +∞ at {} with rate {rate:.4}, not {RATE}", target(p))),
            ref other => v.fail(format!("t_{{1,2}} → {other:?} at {} [{}]", target(p), p.kind)),
        }
    }
    v.require(!e.corners.is_empty(), || "the corner search found no corner cases".into());
    for c in &e.corners {
        let at = || format!("corner ({}, {}) axis {:?} [{}]", c.corner[0], c.corner[1], c.axis, c.weighting);
        v.require(c.corrected_holds(), || format!("{}: the corrected condition predicts finite = {}, measured {:?}", at(), c.corrected_finite, c.limit));
        match c.limit {
            Limit::Finite { .. } => {}
            Limit::PlusInfinity { rate } => v.require((rate - RATE).abs() < CORNER_RATE_TOLERANCE, || format!("{}: rate {rate:.4}, not {RATE}", at())),
            ref other => v.fail(format!("{}: t → {other:?}", at())),
        }
    }
    v.require(!counterexamples(&e.corners).is_empty(), || "no regular counterexample to the statement as written".into());
    v.require(e.corners.iter().any(|c| c.corrected_finite && c.limit.is_finite()), || "no corner case with a finite limit (p = 0 on every line)".into());
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    let c10 = &e.hexagon;
    let corners = &e.corners;
    let hexagon_agrees = c10.probes.iter().all(|p| {
        let l = &p.approach.verdicts[T_COLUMN].limit;
        p.theorem_finite == l.is_finite() && (l.is_finite() || l.is_plus_infinity())
    });
    let counter = counterexamples(corners);
    let witness = counter.first().map_or("none found".to_string(), |c| {
        let rate = match c.limit {
            Limit::PlusInfinity { rate } | Limit::MinusInfinity { rate } => format!("{rate:.3}"),
            _ => "—".into(),
        };
        format!(
            "Figure 5.1 mesh with weights ({}), corner b = ({}, {}) of the kernel, axis = link edge {}–{} (p_axis(b) = 0, \
             so the statement predicts a finite limit), approach b + δ({}, {}); the line of link edge(s) {} also holds b, \
             with q = {}. Exact t_{{1,2}} at δ = {}: {}; t → +∞ like δ^-{rate}. Regular (exactly): {}",
            c.weights.join(", "),
            c.corner[0],
            c.corner[1],
            c.axis.0,
            c.axis.1,
            c.normal[0],
            c.normal[1],
            c.lines.iter().filter(|&&l| l != c.axis).map(|l| format!("{}–{}", l.0, l.1)).collect::<Vec<_>>().join(", "),
            c.q_values.join(", "),
            c.samples.iter().map(|s| format!("{:.0e}", s.0)).collect::<Vec<_>>().join(", "),
            c.samples.iter().map(|s| format!("{:.4e}", s.1)).collect::<Vec<_>>().join(", "),
            c.regular
        )
    });
    let corner_rows = corners
        .iter()
        .map(|c| {
            format!(
                "| ({}, {}) | {}–{} | {} | {} | {} | {} | {} |",
                c.corner[0],
                c.corner[1],
                c.axis.0,
                c.axis.1,
                c.weighting,
                c.regular,
                if c.stated_finite { "finite" } else { "∞" },
                if c.corrected_finite { "finite" } else { "∞" },
                c.limit.short()
            )
        })
        .collect::<Vec<_>>()
        .join("\n");
    let roots_on_axis: Vec<String> = c10.probes.iter().filter(|p| p.kind == "root of p_ij").map(target).collect();
    format!(
        "Hexagonal fan around (1/4, 9/8) with weights 1, 1/2, 1/4, 0, 1/8, 3/8 on the link and 1/8 at the centre; \
         locally regular (every interior h_k + h_l > 0, exactly): {}. Roots of p_ij on the kernel boundary \
         (found by the code): {}. Measured verdict equals Thm 6.2's prediction at every probe: {}. Blow-up rates of \
         t_{{1,2}} (E ~ δ^-rate): {}.\n\n{}\n\n**Corner search** (`landscape::barrier::corner_search`, Figure 5.1 \
         mesh, exact rationals): every kernel corner that is not a link vertex, every link line through it as the \
         axis, three weightings (the mesh's own; the free weight solved so that p_axis = 0; also one weight of the \
         other line solved). {} cases; the corrected condition predicts every one: {}; regular counterexamples to the \
         statement as written: {}.\n\n**Counterexample (found by the code).** {}.\n\n| corner | axis | weighting | \
         regular | [M] as stated | corrected | measured t_{{1,2}} |\n|---|---|---|---|---|---|---|\n{}",
        e.regular,
        roots_on_axis.join(", "),
        hexagon_agrees,
        rates(c10, T_COLUMN),
        c10.to_markdown(),
        corners.len(),
        !corners.is_empty() && corners.iter().all(|c| c.corrected_holds()),
        counter.len(),
        witness,
        corner_rows
    )
}
