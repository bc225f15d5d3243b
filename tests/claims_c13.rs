//! C13 ([M] §7's conjecture): formula-based HOT-bar ★1 and ★2 keep a barrier with unequal
//! weights. The adversarial searches look for regular weightings and approach directions where
//! the energy stays bounded or goes to −∞ at the kernel boundary: at random kernel-boundary
//! points, and (for ★2, the case proofs/C13.md leaves open) exactly at the roots of `p_ij`.

use hotmesh::barrier_search::{convex_fan, hexagon_fan, search, search_p_roots, SearchReport, Verdict};
use hotmesh::energy::Star;
use hotmesh::mesh::VertexId;
use hotmesh::testmeshes::{fig51, FIG51_FREE};

fn summary(name: &str, r: &SearchReport) {
    eprintln!(
        "{} on {name} [{}]: {} drawn, {} regular, {} approaches: {} barrier (rates {:?}), {} → −∞, {} bounded, {} unclear",
        r.spec, r.strategy, r.drawn, r.regular, r.approaches, r.barrier, r.barrier_rates, r.negative_blowup, r.bounded, r.unclear
    );
}

#[test]
fn star1_bar_conjecture_is_refuted_by_search() {
    let r = search(&hexagon_fan(), VertexId(0), Star::Star1, 40, 6, 1.0, 13);
    summary("the hexagon fan", &r);
    let w = r.worst.expect("the search should find a counterexample for ★1-bar");
    eprintln!("witness: weights {:?}, target {:?}, direction {:?}, slope {:.3}, samples {:?}", w.weights, w.target, w.direction, w.slope, w.samples);
    assert_eq!(w.verdict, Verdict::NegativeBlowup);
    // The witness is a real blow-up: |E| grows at least like δ⁻³ (proofs/C13.md: δ⁻³ at a
    // kernel-edge point, faster at a kernel vertex) and E decreases monotonically.
    assert!(w.slope < -2.9, "slope {}", w.slope);
    assert!(w.samples.windows(2).all(|p| p[1].1 < p[0].1), "E decreases monotonically toward the boundary");
    assert!(r.negative_blowup >= 10, "one witness is luck; the family is large");
}

#[test]
fn star2_bar_search_finds_no_counterexample_at_random_targets() {
    for (name, mesh, v) in [("hexagon", hexagon_fan(), VertexId(0)), ("fig 5.1", fig51(), FIG51_FREE)] {
        let r = search(&mesh, v, Star::Star2, 30, 6, 0.5, 17);
        summary(name, &r);
        assert!(r.approaches >= 100, "{name}: too few approaches ({})", r.approaches);
        assert_eq!(r.counterexamples(), 0, "{name}: counterexample {:?}", r.worst);
        // Away from the roots of p the rate is 3 (proofs/C13.md); a target near a root is still in
        // transit toward rate 1 at these depths, so the slowest measured rate is a little lower.
        let (lo, _) = r.barrier_rates.unwrap();
        assert!(lo > 2.5, "{name}: slowest blow-up rate {lo}");
    }
}

/// The case the asymptotics leave open: at a point where `p_ij` vanishes (the free weight solved
/// exactly for it), the δ⁻³ term of ★2-bar is gone. The search finds the barrier still there,
/// at rate 1: what the lower bound ★2-bar ≥ Σℓ²/(36a) of proofs/C13.md predicts (the
/// circumcenter stays bounded, so the triangle's ★2 energy is Θ(a) and divided by a² it is
/// Θ(1/a)).
#[test]
fn star2_bar_at_the_roots_of_p() {
    let mut reports = vec![("hexagon".to_string(), search_p_roots(&hexagon_fan(), VertexId(0), Star::Star2, 40, 0.5, 19))];
    for seed in 0..3 {
        reports.push((format!("convex fan {seed}"), search_p_roots(&convex_fan(seed), VertexId(0), Star::Star2, 20, 0.5, 23 + seed)));
    }
    for (name, r) in &reports {
        summary(name, r);
        if let Some(w) = &r.worst {
            eprintln!("  worst: {:?} at {:?} from {:?}, free weight {}, slope {:.3}, samples {:?}", w.verdict, w.target, w.direction, w.free_weight, w.slope, w.samples);
        }
    }
    let approaches: usize = reports.iter().map(|r| r.1.approaches).sum();
    assert!(approaches >= 100, "only {approaches} approaches at roots of p");
    for (name, r) in &reports {
        assert_eq!(r.barrier, r.approaches, "{name}: not every approach blows up to +∞: {:?}", r.worst);
        let (lo, hi) = r.barrier_rates.unwrap();
        assert!(lo > 0.85 && hi < 1.05, "{name}: rates {lo}–{hi}, not 1");
    }
}
