//! The computational claims of [SPEC §4](crate::docs::spec), one module per claim, and their registry.
//!
//! Each module holds the claim's statement, `evidence(opts)` (computes the evidence and returns
//! it as data), `verdict(&evidence)` (the one criterion the claim is judged by, with the reasons
//! when it fails) and `markdown(&evidence, opts)` (what was computed, for the report). The
//! `paper` command loops over [`all`]; the claim tests (`tests/claims_*.rs`) call the same
//! `verdict` on the same evidence and add their own, stricter checks. One judgement, two users.
//!
//! ```
//! use hotmesh::study::claims::all;
//! // The registry: every claim once, in the report's order.
//! let ids: Vec<&str> = all().iter().map(|c| c.id()).collect();
//! assert!(ids.contains(&"C4") && ids.contains(&"C14"));
//! let mut unique = ids.clone();
//! unique.sort();
//! unique.dedup();
//! assert_eq!(unique.len(), ids.len());
//! ```

pub mod c10;
pub mod c11;
pub mod c12;
pub mod c13;
pub mod c14;
pub mod c4;
pub mod c5;
pub mod c6;
pub mod c7;
pub mod c8;
pub mod c9;
pub mod fig31;
pub mod fig52;

use crate::energy::{BoundaryPolicy, EnergySpec, Normalization, Star};
use serde::Serialize;
use std::any::Any;

pub use crate::study::barrier_search::locally_regular;

/// `f_{1,2}` with the signed boundary: \[H\]'s formulas, what \[M\] calls ★1-HOT on a regular mesh.
pub const F1: EnergySpec = EnergySpec::formula(Star::Star1);
/// `t_{1,2}` with the theory boundary.
pub const T1: EnergySpec = EnergySpec::theory(Star::Star1);

/// The boundary policy the study uses for ★-HOT of regular meshes: \[H\]'s signed formulas.
pub const HOT_BOUNDARY: BoundaryPolicy = BoundaryPolicy::Signed;

/// HOT-bar (formula family, divided by `a²`) of each star.
pub fn hot_bar(star: Star) -> EnergySpec {
    EnergySpec::formula(star).normalized(Normalization::Area2)
}

/// The sizes the evidence is computed at (the rest of each claim's sizes are fixed in its module).
#[derive(Clone, Debug)]
pub struct Options {
    /// Steps of each barrier approach sequence (δ halves each step): C9, C10, C11.
    pub approach_steps: usize,
    /// Random meshes for C4/C5/C12 and (×4) seeds searched for C6.
    pub random_meshes: u64,
}

impl Options {
    /// The sizes of the full `paper` run.
    pub fn paper() -> Self {
        Options { approach_steps: 36, random_meshes: 60 }
    }
    /// The sizes of `paper --quick`.
    pub fn quick() -> Self {
        Options { approach_steps: 24, random_meshes: 8 }
    }
}

/// A claim's judgement: `pass`, and what failed when it does not.
#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    /// Whether every condition held.
    pub pass: bool,
    /// What failed, one line per failed condition.
    pub reasons: Vec<String>,
}

impl Default for Verdict {
    fn default() -> Self {
        Verdict::new()
    }
}

impl Verdict {
    /// Nothing checked yet: passing.
    pub fn new() -> Self {
        Verdict { pass: true, reasons: Vec::new() }
    }
    /// Records one condition; `why` (only built when `ok` is false) says what failed.
    pub fn require(&mut self, ok: bool, why: impl FnOnce() -> String) {
        if !ok {
            self.fail(why());
        }
    }
    /// Records a failed condition.
    pub fn fail(&mut self, reason: String) {
        self.pass = false;
        self.reasons.push(reason);
    }
}

/// A claim judged: the statement, the verdict, the report's Markdown, and the evidence itself
/// (for the pictures and files the `paper` command draws from it).
pub struct Judged {
    /// The claim's id (`C1`…`C14`, `F1`, …).
    pub id: &'static str,
    /// The claim as \[M\] states it.
    pub statement: &'static str,
    /// Its judgement.
    pub verdict: Verdict,
    /// The report's section for it.
    pub markdown: String,
    /// The evidence computed (the claim's own `Evidence` type).
    pub evidence: Box<dyn Any + Send>,
}

impl Judged {
    /// The evidence as the claim's own type (`cNN::Evidence`); `None` if `E` is another type.
    pub fn evidence<E: Any>(&self) -> Option<&E> {
        self.evidence.downcast_ref()
    }
}

/// One claim of the registry.
pub trait Claim: Sync {
    /// The claim's id.
    fn id(&self) -> &'static str;
    /// The claim as \[M\] states it.
    fn statement(&self) -> &'static str;
    /// Computes the evidence, judges it and renders it.
    fn judge(&self, opts: &Options) -> Judged;
}

/// A claim as its module defines it: the four functions over its own `Evidence` type.
pub struct Entry<E> {
    /// The claim's id.
    pub id: &'static str,
    /// The claim as \[M\] states it.
    pub statement: &'static str,
    /// Computes the evidence.
    pub evidence: fn(&Options) -> E,
    /// Judges it.
    pub verdict: fn(&E) -> Verdict,
    /// Renders it as the report's section.
    pub markdown: fn(&E, &Options) -> String,
}

impl<E: Any + Send> Claim for Entry<E> {
    fn id(&self) -> &'static str {
        self.id
    }
    fn statement(&self) -> &'static str {
        self.statement
    }
    fn judge(&self, opts: &Options) -> Judged {
        let e = (self.evidence)(opts);
        Judged {
            id: self.id,
            statement: self.statement,
            verdict: (self.verdict)(&e),
            markdown: (self.markdown)(&e, opts),
            evidence: Box::new(e),
        }
    }
}

/// Every claim, in the order of the report.
pub fn all() -> Vec<&'static dyn Claim> {
    vec![
        &c4::CLAIM,
        &c5::CLAIM,
        &c6::CLAIM,
        &fig31::CLAIM,
        &c7::CLAIM,
        &c8::CLAIM,
        &c9::CLAIM,
        &c10::CLAIM,
        &c11::CLAIM,
        &c12::CLAIM,
        &c13::CLAIM,
        &c14::CLAIM,
        &fig52::CLAIM,
    ]
}

/// `(x, y)` or the exact target of a barrier probe, for reasons and tables.
pub(crate) fn target(p: &crate::landscape::BarrierProbe) -> String {
    p.target_exact.as_ref().map_or(format!("({:.6}, {:.6})", p.target[0], p.target[1]), |e| format!("({}, {})", e[0], e[1]))
}

/// The blow-up rates seen in column `spec` of a barrier report, deduplicated, as text.
pub(crate) fn rates(r: &crate::landscape::BarrierReport, spec: usize) -> String {
    use crate::landscape::Limit;
    let v: std::collections::BTreeSet<String> = r
        .probes
        .iter()
        .filter_map(|p| match p.approach.verdicts[spec].limit {
            Limit::PlusInfinity { rate } | Limit::MinusInfinity { rate } => Some(format!("{rate:.3}")),
            _ => None,
        })
        .collect();
    v.into_iter().collect::<Vec<_>>().join(", ")
}
