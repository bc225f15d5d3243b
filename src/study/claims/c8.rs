//! C8: the kernel of (6,0) in the Figure 5.1 mesh, exactly.
//!
//! ```
//! use hotmesh::study::claims::{c8, Claim, Options};
//! // Recompute the claim at `paper --quick`'s sizes and judge it.
//! let judged = c8::CLAIM.judge(&Options::quick());
//! assert_eq!(judged.id, "C8");
//! assert!(judged.verdict.pass, "{:?}", judged.verdict.reasons);
//! ```

use super::{Entry, Options, Verdict};
use crate::landscape::kernel_report;
use crate::testmeshes::{fig51, FIG51_FREE};
use serde::Serialize;

/// The claim as \[M\] states it.
pub const STATEMENT: &str = "The kernel of vertex (6,0) in the Figure 5.1 mesh is (4,0), (16/3,-1/3), (8,0), (16/3,1/3).";

/// What the recomputation found: the evidence the verdict is drawn from.
#[derive(Clone, Debug, Serialize)]
pub struct Evidence {
    /// The kernel's corners as computed, exactly (`p/q`).
    pub kernel_exact: Vec<[String; 2]>,
    /// [SPEC](crate::docs::spec)'s kernel.
    pub expected: Vec<[String; 2]>,
    /// Equal as cyclic sequences of exact points.
    pub equal: bool,
}

/// The claim's entry in the registry.
pub static CLAIM: Entry<Evidence> = Entry { id: "C8", statement: STATEMENT, evidence, verdict, markdown };

/// Computes the evidence.
pub fn evidence(_: &Options) -> Evidence {
    kernel()
}

/// The kernel of the Figure 5.1 mesh's free vertex, computed exactly and compared with [SPEC](crate::docs::spec)'s.
pub fn kernel() -> Evidence {
    let (exact, _) = kernel_report(&fig51(), FIG51_FREE).expect("kernel");
    let expected: Vec<[String; 2]> =
        [("4", "0"), ("16/3", "-1/3"), ("8", "0"), ("16/3", "1/3")].iter().map(|(a, b)| [a.to_string(), b.to_string()]).collect();
    let n = exact.len();
    let equal = n == expected.len() && (0..n).any(|s| (0..n).all(|i| exact[(i + s) % n] == expected[i]));
    Evidence { kernel_exact: exact, expected, equal }
}

/// Judges the evidence: whether it confirms the claim, and what failed if not.
pub fn verdict(e: &Evidence) -> Verdict {
    let mut v = Verdict::new();
    v.require(e.equal, || format!("kernel {:?}, expected {:?} (cyclically)", e.kernel_exact, e.expected));
    v
}

/// The report's section: what was computed, in Markdown.
pub fn markdown(e: &Evidence, _: &Options) -> String {
    format!(
        "Exact kernel (rational clipping of the patch by its link half-planes): {}.",
        e.kernel_exact.iter().map(|p| format!("({}, {})", p[0], p[1])).collect::<Vec<_>>().join(", ")
    )
}
