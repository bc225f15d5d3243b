//! C14 ([M] §4, Fig. 4.1 example 1): re-triangulation vs the extrapolated energy.

use hotmesh::study::claims::c14::{heights, verdict};

#[test]
fn retriangulating_the_four_point_configuration() {
    let r = heights(49);
    let v = verdict(&r);
    assert!(v.pass, "{:#?}", v.reasons);
    let n = r.h.len();
    println!("★p-HOT(M) at h = 1: {:?}", r.hot_m);
    for i in [0, n / 2, n - 1] {
        println!(
            "h = {:.3}: f(M') = {:?}, HOT(M'') = {:?}",
            r.h[i],
            (0..3).map(|s| r.f_m_prime[s][i]).collect::<Vec<_>>(),
            (0..3).map(|s| r.hot_m_second[s][i]).collect::<Vec<_>>()
        );
    }
    assert!(r.m_second_has_kl, "M'' is the Delaunay triangulation with edge kl");
    // Stars 1 and 2: re-triangulating lowers the energy at every h.
    assert_eq!(r.retriangulation_lowers[1], n);
    assert_eq!(r.retriangulation_lowers[2], n);
    // Star 0: f_0(M') < ★0-HOT(M'') < ★0-HOT(M) at every h.
    assert_eq!(r.chain_below_start[0], n);
    assert_eq!(r.retriangulation_lowers[0], 0);
}
