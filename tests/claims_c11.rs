//! C11 ([M] §7): with equal weights HOT-bar ★1 and ★2 blow up everywhere on the kernel
//! boundary; ★0-bar goes to −∞ there (on the kernel edges; at convex corners it depends on the
//! direction, which the test records).

use hotmesh::landscape::{BarrierReport, Limit};
use hotmesh::study::claims::{c11_hexagon, fig51_barriers};

fn check(r: &BarrierReport, bar0: usize, bar1: usize, bar2: usize) -> Vec<String> {
    let mut corner_plus = vec![];
    for p in &r.probes {
        for s in [bar1, bar2] {
            let l = &p.approach.verdicts[s].limit;
            assert!(l.is_plus_infinity(), "{} at {:?}: {l:?}", r.provenance.specs[s], p.target);
        }
        let l0 = &p.approach.verdicts[bar0].limit;
        if p.kind.starts_with("kernel vertex") {
            assert!(!l0.is_finite(), "★0-bar finite at a corner {:?}", p.target);
            if l0.is_plus_infinity() {
                corner_plus.push(format!("{:?} along {:?}", p.target, p.approach.direction));
            }
        } else {
            assert!(l0.is_minus_infinity(), "★0-bar at {:?}: {l0:?}", p.target);
        }
        if let Limit::PlusInfinity { rate } | Limit::MinusInfinity { rate } = p.approach.verdicts[bar1].limit {
            println!("{:?} [{}]: ★1-bar rate {rate:.3}, ★0-bar {}", p.target, p.kind, l0.short());
        }
    }
    corner_plus
}

#[test]
fn hot_bar_barriers_on_fig51() {
    let r = fig51_barriers(30);
    // Columns: f, t, ★0-bar, ★1-bar, ★2-bar.
    let plus = check(&r, 2, 3, 4);
    // On Figure 5.1 ★0-bar → −∞ at every probe, corners included.
    assert!(plus.is_empty(), "{plus:?}");
}

#[test]
fn hot_bar_barriers_on_a_convex_hexagon() {
    let r = c11_hexagon(30);
    let plus = check(&r, 0, 1, 2);
    // Found: at the hexagon's convex corners, approached along the bisector, ★0-bar → +∞.
    println!("★0-bar → +∞ at corners: {plus:?}");
    assert!(!plus.is_empty());
}
