//! C13 ([M] §7's conjecture): formula-based HOT-bar ★1 and ★2 keep a barrier with unequal
//! weights. The adversarial searches look for regular weightings and approach directions where
//! the energy stays bounded or goes to −∞ at the kernel boundary: at random kernel-boundary
//! points, and (for ★2, where the leading term vanishes and proofs/C13.md proves rate 1) exactly at the
//! roots of `p_ij`.
//! The searches are the `paper` report's evidence, judged by the same verdict; the verdict must
//! fail when one ★2 approach is unclear.

use hotmesh::study::barrier_search::{search, SearchReport};
use hotmesh::energy::Star;
use hotmesh::study::claims::c13::{at_roots, searches, verdict, Evidence};
use hotmesh::testmeshes::{fig51, FIG51_FREE};
use std::sync::OnceLock;

fn evidence() -> &'static Evidence {
    static E: OnceLock<Evidence> = OnceLock::new();
    E.get_or_init(searches)
}

fn summary(r: &SearchReport) {
    eprintln!(
        "{} [{}, seed {}]: {} drawn, {} regular, {} approaches: {} barrier (rates {:?}), {} → −∞, {} bounded, {} unclear",
        r.spec, r.strategy, r.seed, r.drawn, r.regular, r.approaches, r.barrier, r.barrier_rates, r.negative_blowup, r.bounded, r.unclear
    );
}

#[test]
fn star1_refuted_and_star2_barrier_found_by_search() {
    let e = evidence();
    for r in std::iter::once(&e.star1).chain(&e.star2) {
        summary(r);
        if let Some(w) = &r.worst {
            eprintln!("  worst: {:?} at {:?} from {:?}, free weight {}, slope {:.3}, samples {:?}", w.verdict, w.target, w.direction, w.free_weight, w.slope, w.samples);
        }
    }
    let v = verdict(e);
    assert!(v.pass, "{:#?}", v.reasons);
    // What the verdict rests on, counted here: the ★1 family of counterexamples, and ★2 searched
    // both ways with no counterexample.
    assert!(e.star1.negative_blowup >= 10);
    assert!(e.star2.iter().any(at_roots) && e.star2.iter().any(|r| !at_roots(r)));
    assert_eq!(e.star2.iter().map(|r| r.counterexamples()).sum::<usize>(), 0);
}

/// Beyond the report: the random-target ★2 search on the Figure 5.1 mesh too.
#[test]
fn star2_bar_search_finds_no_counterexample_on_fig51() {
    let r = search(&fig51(), FIG51_FREE, Star::Star2, 30, 6, 0.5, 17);
    summary(&r);
    assert!(r.approaches >= 100, "too few approaches ({})", r.approaches);
    assert_eq!(r.counterexamples(), 0, "counterexample {:?}", r.worst);
    assert_eq!(r.barrier, r.approaches, "not every approach is a barrier");
    let (lo, _) = r.barrier_rates.unwrap();
    assert!(lo > 2.5, "slowest blow-up rate {lo}");
}

#[test]
fn verdict_fails_on_an_unclear_star2_approach() {
    // At the roots of p and at random targets: one approach classified unclear instead of barrier
    // (no counterexample, so only the "every approach is a barrier" criterion can catch it).
    for roots in [true, false] {
        let mut e = evidence().clone();
        let r = e.star2.iter_mut().find(|r| at_roots(r) == roots).expect("a ★2 search of each kind");
        r.barrier -= 1;
        r.unclear += 1;
        assert_eq!(r.counterexamples(), 0);
        let v = verdict(&e);
        assert!(!v.pass, "an unclear ★2 approach must fail (roots: {roots})");
        assert!(v.reasons.iter().any(|s| s.contains("not every approach is a barrier")), "{:#?}", v.reasons);
    }
}

#[test]
fn verdict_fails_without_star2_searches_or_star1_witness() {
    let mut e = evidence().clone();
    e.star2.clear();
    assert!(!verdict(&e).pass, "no ★2 search must not pass");
    let mut e = evidence().clone();
    e.star2.iter_mut().for_each(|r| {
        r.unclear += r.barrier;
        r.barrier = 0;
    });
    assert!(!verdict(&e).pass, "every ★2 approach unclear must not pass");
    let mut e = evidence().clone();
    e.star1.worst = None;
    assert!(!verdict(&e).pass, "no ★1 witness must not pass");
}
