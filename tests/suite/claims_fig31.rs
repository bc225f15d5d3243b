//! [M] Figure 3.1, judged on its curve: with the free vertex at (0, y) above σ = (-1,0)–(1,0),
//! the formula edge term f_{1,2}(σ) → −∞ and the theory term t_{1,2}(σ) → +∞ as y → 0. The
//! report's verdict, and that it does not pass on one sample.

use hotmesh::study::claims::fig31::{curve, verdict, Evidence, SAMPLES};

#[test]
fn edge_terms_diverge_with_opposite_signs() {
    let e = curve(SAMPLES);
    let v = verdict(&e);
    assert!(v.pass, "{:#?}", v.reasons);
    // The last samples, for the log.
    for i in e.y.len() - 3..e.y.len() {
        println!("y = {:.4}: f(σ) = {:?}, t(σ) = {:?}", e.y[i], e.f[i], e.t[i]);
    }
}

#[test]
fn one_sample_is_not_a_limit() {
    let e = curve(SAMPLES);
    let last = e.y.len() - 1;
    let one = Evidence { y: vec![e.y[last]], f: vec![e.f[last]], t: vec![e.t[last]] };
    // The old criterion (sign and size at the last sample) holds on this one sample ...
    assert!(one.f[0].unwrap() < 0.0 && one.t[0].unwrap() > 1e3);
    // ... the verdict does not pass it.
    let v = verdict(&one);
    assert!(!v.pass);
    assert!(v.reasons.iter().any(|r| r.contains("samples with y ≤ 10·y_min")), "{:#?}", v.reasons);
}

#[test]
fn a_term_that_stops_growing_fails() {
    // t(σ) held constant over the tail: positive and large, but not tending to +∞.
    let mut e = curve(SAMPLES);
    let last = e.t[e.t.len() - 1];
    let n = e.t.len();
    e.t[n - 10..].iter_mut().for_each(|t| *t = last);
    assert!(!verdict(&e).pass);
}
