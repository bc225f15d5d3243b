//! \[M\] §8 Q4 under refinement: do optimized meshes give better DEC solutions? For each domain,
//! each mesh producer (the generated input, and every optimizer or smoother in the list) and
//! each weight use (the mesh's weights, or zero weights on the same triangulation), a
//! refinement study ([`super::refinement`]); the report compares every method with the input at
//! the same level and states what the numbers say, whichever way they point.
//!
//! ```
//! use hotmesh::generate::Domain;
//! use hotmesh::study::q4::{run_q4_refinement, Q4RefinementOptions};
//! use hotmesh::study::{Producer, WeightUse};
//! // The generated input against itself: every ratio is 1.
//! let opts = Q4RefinementOptions { domains: vec![Domain::Square], producers: vec![Producer::input()], weights: vec![WeightUse::Weighted], levels: vec![100, 200], seed: 1 };
//! let report = run_q4_refinement(&opts, &mut |_, _, _| {});
//! assert!(report.comparisons.iter().all(|c| (c.l2_ratio - 1.0).abs() < 1e-12));
//! ```

use crate::dec::meshes::Domain;
use crate::dec::norms::Manufactured;
use super::refinement::{refinement_study, Producer, RefinementOptions, RefinementReport, WeightUse};
use serde::Serialize;
use std::fmt::Write as _;

/// What [`run_q4_refinement`] runs: domains × producers × weight uses, each a refinement study.
#[derive(Clone, Debug)]
pub struct Q4RefinementOptions {
    /// The domains, each with its problem ([`q4_problem`]).
    pub domains: Vec<Domain>,
    /// The mesh producers (the input among them, as the reference).
    pub producers: Vec<Producer>,
    /// The weight uses each produced mesh is judged with.
    pub weights: Vec<WeightUse>,
    /// Target vertex counts, coarse to fine.
    pub levels: Vec<usize>,
    /// The seed of the first level's mesh.
    pub seed: u64,
}

/// The problem of each domain: sin-sin where it is smooth, the corner singularity on the L.
pub fn q4_problem(d: Domain) -> Manufactured {
    match d {
        Domain::LShape => Manufactured::LShapeCorner,
        Domain::Holed => Manufactured::LogRadius,
        _ => Manufactured::SinSin,
    }
}

/// One method against the input on one domain, at the finest level both solved.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Q4Comparison {
    /// The domain.
    pub domain: Domain,
    /// The method (producer) compared.
    pub method: String,
    /// The weight use of its solves.
    pub weights: WeightUse,
    /// Vertices at the level compared.
    pub vertices: usize,
    /// error(method) / error(input, weighted), at the finest common level.
    pub l2_ratio: f64,
    /// The same ratio of max errors.
    pub max_ratio: f64,
    /// The method's fitted L2 order.
    pub order_l2: Option<f64>,
    /// The method's fitted max-error order.
    pub order_max: Option<f64>,
}

/// What [`run_q4_refinement`] found: every refinement study and the comparisons with the input.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Q4RefinementReport {
    /// Every refinement study, domain by domain.
    pub reports: Vec<RefinementReport>,
    /// Every method against the input.
    pub comparisons: Vec<Q4Comparison>,
    /// Methods that failed on some level, with the first reason.
    pub failures: Vec<String>,
}

/// Runs the study; `progress(done, total)` counts refinement studies.
pub fn run_q4_refinement(opts: &Q4RefinementOptions, progress: &mut dyn FnMut(usize, usize, &str)) -> Q4RefinementReport {
    let total = opts.domains.len() * opts.producers.len() * opts.weights.len();
    let mut reports = Vec::new();
    for &domain in &opts.domains {
        for p in &opts.producers {
            progress(reports.len(), total, &format!("{domain:?} {}", p.name));
            let o = RefinementOptions {
                domain,
                problem: q4_problem(domain),
                levels: opts.levels.clone(),
                seed: opts.seed,
                weights: opts.weights.clone(),
            };
            reports.extend(refinement_study(&o, p, &mut |_, _| {}));
        }
    }
    progress(total, total, "done");
    let comparisons = compare(&reports);
    let failures = reports
        .iter()
        .filter_map(|r| {
            r.rows
                .iter()
                .find_map(|row| row.error.as_ref())
                .map(|e| format!("{:?} {} {:?}: {e}", r.domain, r.method, r.weights))
        })
        .collect();
    Q4RefinementReport { reports, comparisons, failures }
}

fn compare(reports: &[RefinementReport]) -> Vec<Q4Comparison> {
    let mut out = Vec::new();
    for r in reports {
        let Some(base) = reports
            .iter()
            .find(|b| b.domain == r.domain && b.method == "input" && b.weights == WeightUse::Weighted)
        else {
            continue;
        };
        if std::ptr::eq(base, r) {
            continue;
        }
        // The finest level where both solved.
        let common = r
            .rows
            .iter()
            .zip(&base.rows)
            .rev()
            .find_map(|(a, b)| Some((a.vertices, a.norms?, b.norms?)));
        if let Some((v, a, b)) = common {
            out.push(Q4Comparison {
                domain: r.domain,
                method: r.method.clone(),
                weights: r.weights,
                vertices: v,
                l2_ratio: a.l2_abs / b.l2_abs,
                max_ratio: a.max / b.max,
                order_l2: r.order_l2,
                order_max: r.order_max,
            });
        }
    }
    out
}

impl Q4RefinementReport {
    /// The paragraph that answers Q4 from the comparisons (computed, not typed in).
    pub fn answer(&self) -> String {
        if self.comparisons.is_empty() {
            return "No optimized mesh was solved at any level, so the numbers cannot answer Q4.".into();
        }
        let better: Vec<&Q4Comparison> = self.comparisons.iter().filter(|c| c.l2_ratio < 0.95 && c.max_ratio < 0.95).collect();
        let worse: Vec<&Q4Comparison> = self.comparisons.iter().filter(|c| c.l2_ratio > 1.05 || c.max_ratio > 1.05).collect();
        let fmt = |cs: &[&Q4Comparison]| {
            cs.iter()
                .map(|c| format!("{} ({:?}, {:?}: l2 ×{:.2}, max ×{:.2})", c.method, c.domain, c.weights, c.l2_ratio, c.max_ratio))
                .collect::<Vec<_>>()
                .join("; ")
        };
        let mut s = format!(
            "Against the generated input mesh at the finest level both solved, {} of {} (method, domain, weights) cases lower both \
             the L2 and the max error by more than 5%, and {} raise one of them by more than 5%.",
            better.len(),
            self.comparisons.len(),
            worse.len()
        );
        if !better.is_empty() {
            let _ = write!(s, " Better: {}.", fmt(&better));
        }
        if !worse.is_empty() {
            let _ = write!(s, " Worse: {}.", fmt(&worse));
        }
        s += if better.len() * 2 > self.comparisons.len() {
            " On these meshes the answer is mostly yes."
        } else if better.is_empty() {
            " On these meshes the answer is no: no optimized mesh gives a clearly better DEC solution than the mesh it started from."
        } else {
            " On these meshes the answer is: only sometimes, as listed."
        };
        if !self.failures.is_empty() {
            let _ = write!(s, " {} (domain, method, weights) runs failed on some level (listed below); they are not counted.", self.failures.len());
        }
        s
    }

    /// The report as Markdown: every refinement study, then the comparisons with the input and what they say; `command` is the command line that produced it, as [`super::refinement::reports_markdown`] prints it.
    pub fn to_markdown(&self, command: &str) -> String {
        let mut s = super::refinement::reports_markdown("[M] §8 Q4: DEC accuracy on optimized meshes, under refinement", &self.reports, command);
        s += "\n## Against the input mesh (finest common level)\n\n| domain | method | weights | V | l2 ratio | max ratio | order l2 | order max |\n|---|---|---|---:|---:|---:|---:|---:|\n";
        let f = |o: Option<f64>| o.map_or("—".to_string(), |v| format!("{v:.3}"));
        for c in &self.comparisons {
            let _ = writeln!(
                s,
                "| {:?} | {} | {:?} | {} | {:.3} | {:.3} | {} | {} |",
                c.domain, c.method, c.weights, c.vertices, c.l2_ratio, c.max_ratio, f(c.order_l2), f(c.order_max)
            );
        }
        s += "\n## Answer\n\n";
        s += &self.answer();
        s += "\n";
        if !self.failures.is_empty() {
            s += "\n## Failures\n\n";
            for f in &self.failures {
                let _ = writeln!(s, "- {f}");
            }
        }
        s
    }
}
