//! C13 ([M] §7's conjecture): formula-based HOT-bar ★1 and ★2 keep a barrier with unequal
//! weights. The adversarial search looks for regular weightings and approach directions where the
//! energy stays bounded or goes to −∞ at the kernel boundary.

use hotmesh::barrier_search::{hexagon_fan, search, Verdict};
use hotmesh::energy::Star;
use hotmesh::mesh::VertexId;
use hotmesh::testmeshes::{fig51, FIG51_FREE};

#[test]
fn star1_bar_conjecture_is_refuted_by_search() {
    let r = search(&hexagon_fan(), VertexId(0), Star::Star1, 40, 6, 1.0, 13);
    eprintln!("★1-bar on the hexagon fan: {} weightings drawn, {} regular, {} approaches: {} barrier, {} → −∞, {} bounded",
        r.drawn, r.regular, r.approaches, r.barrier, r.negative_blowup, r.bounded);
    let w = r.worst.expect("the search should find a counterexample for ★1-bar");
    eprintln!("witness: weights {:?}, target {:?}, direction {:?}, slope {:.3}, samples {:?}", w.weights, w.target, w.direction, w.slope, w.samples);
    assert_eq!(w.verdict, Verdict::NegativeBlowup);
    // The witness is a real blow-up: |E| grows like δ⁻³ (proofs/C13.md) and E < 0.
    assert!(w.slope < -2.5 && w.slope > -3.5, "slope {}", w.slope);
    assert!(w.samples.windows(2).all(|p| p[1].1 < p[0].1), "E decreases monotonically toward the boundary");
}

#[test]
fn star2_bar_search_finds_no_counterexample_where_searched() {
    for (name, mesh, v) in [("hexagon", hexagon_fan(), VertexId(0)), ("fig 5.1", fig51(), FIG51_FREE)] {
        let r = search(&mesh, v, Star::Star2, 30, 6, 0.5, 17);
        eprintln!("★2-bar on {name}: {} drawn, {} regular, {} approaches: {} barrier, {} → −∞, {} bounded",
            r.drawn, r.regular, r.approaches, r.barrier, r.negative_blowup, r.bounded);
        assert!(r.approaches >= 30, "{name}: too few approaches ({})", r.approaches);
        assert_eq!(r.negative_blowup + r.bounded, 0, "{name}: counterexample {:?}", r.worst);
    }
}
