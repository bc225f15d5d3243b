//! C9 ([M] Thm 6.1): f_{1,2} has no barrier on the Figure 5.1 mesh: finite limits at (4,0)
//! and (8,0), +∞ toward every other probed point of the kernel boundary. Judged by the same
//! verdict as the `paper` report; the verdict must also fail on evidence that is not there.

use hotmesh::landscape::{BarrierReport, Limit};
use hotmesh::study::claims::c9::{fig51_barriers, verdict, F_COLUMN};
use std::sync::OnceLock;

/// The analysis, computed once for the tests of this file.
fn report() -> &'static BarrierReport {
    static R: OnceLock<BarrierReport> = OnceLock::new();
    R.get_or_init(|| fig51_barriers(30))
}

#[test]
fn f12_has_finite_limits_only_at_the_link_vertices() {
    let r = report();
    println!("{}", r.to_markdown());
    let v = verdict(r);
    assert!(v.pass, "{:#?}", v.reasons);
    // The verdict's criterion, restated as the hand count of the probes: (4,0) and (8,0), three
    // approach directions each, are finite; (16/3, -1/3) and the 4 midpoints are among the rest.
    let finite: Vec<_> = r.probes.iter().filter(|p| p.approach.verdicts[F_COLUMN].limit.is_finite()).collect();
    assert_eq!(finite.len(), 6);
    for p in &r.probes {
        match &p.approach.verdicts[F_COLUMN].limit {
            Limit::Finite { value, tail } => println!("finite limit at {:?}: {value} ± {tail:e}", p.target_exact),
            Limit::PlusInfinity { rate } => println!("+∞ at {:?} [{}]: rate {rate:.4}", p.target_exact, p.kind),
            other => panic!("{other:?}"),
        }
    }
    assert!(r.probes.iter().any(|p| p.target_exact.as_ref().is_some_and(|e| e[0] == "16/3" && e[1] == "-1/3")));
}

#[test]
fn verdict_fails_without_probes() {
    let mut r = report().clone();
    r.probes.clear();
    let v = verdict(&r);
    assert!(!v.pass, "no probes must not pass");
    assert!(v.reasons.iter().any(|s| s.contains("0 finite limits")), "{:#?}", v.reasons);
}

#[test]
fn verdict_fails_when_a_finite_limit_is_missing() {
    // Drop one approach to (8,0): five finite limits are not the six the theorem gives.
    let mut r = report().clone();
    let i = r.probes.iter().position(|p| p.target_exact.as_ref().is_some_and(|e| e[0] == "8" && e[1] == "0")).expect("(8,0) probed");
    r.probes.remove(i);
    let v = verdict(&r);
    assert!(!v.pass);
    assert!(v.reasons.iter().any(|s| s.contains("5 finite limits")), "{:#?}", v.reasons);
}

#[test]
fn verdict_fails_on_an_unclear_approach() {
    let mut r = report().clone();
    let p = r.probes.iter_mut().find(|p| p.kind == "kernel edge midpoint").expect("a midpoint probe");
    p.approach.verdicts[F_COLUMN].limit = Limit::Unclear;
    assert!(!verdict(&r).pass);
}
