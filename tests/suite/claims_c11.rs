//! C11 ([M] §7): with equal weights HOT-bar ★1 and ★2 blow up everywhere on the kernel
//! boundary; ★0-bar goes to −∞ there (on the kernel edges; at convex corners it depends on the
//! direction, which the test records). Judged by the `paper` report's verdict.

use hotmesh::landscape::Limit;
use hotmesh::study::claims::c11::{analysis, corner_plus, verdict, Evidence, FIG51_COLUMNS, HEXAGON_COLUMNS};
use std::sync::OnceLock;

fn evidence() -> &'static Evidence {
    static E: OnceLock<Evidence> = OnceLock::new();
    E.get_or_init(|| analysis(30))
}

#[test]
fn hot_bar_barriers_on_fig51_and_a_convex_hexagon() {
    let e = evidence();
    for (r, [bar0, bar1, _]) in [(&e.fig51, FIG51_COLUMNS), (&e.hexagon, HEXAGON_COLUMNS)] {
        for p in &r.probes {
            if let Limit::PlusInfinity { rate } | Limit::MinusInfinity { rate } = p.approach.verdicts[bar1].limit {
                println!("{:?} [{}]: ★1-bar rate {rate:.3}, ★0-bar {}", p.target, p.kind, p.approach.verdicts[bar0].limit.short());
            }
        }
    }
    // ★1-, ★2-bar → +∞ at every probe, ★0-bar → −∞ at every kernel-edge point, never finite at
    // a corner, and → +∞ at some corner.
    let v = verdict(e);
    assert!(v.pass, "{:#?}", v.reasons);
    let plus = corner_plus(e);
    println!("★0-bar → +∞ at corners: {:?}", plus.iter().map(|(m, p)| (m, p.target, p.approach.direction)).collect::<Vec<_>>());
    // Found: on Figure 5.1 ★0-bar → −∞ at every probe, corners included; at the hexagon's convex
    // corners, approached along the bisector, it → +∞.
    assert!(plus.iter().all(|(m, _)| *m == "hexagon"), "{plus:?}");
    assert!(!plus.is_empty());
}

#[test]
fn verdict_fails_when_star1_bar_is_bounded_somewhere() {
    let mut e = evidence().clone();
    e.hexagon.probes[0].approach.verdicts[HEXAGON_COLUMNS[1]].limit = Limit::Finite { value: 1.0, tail: 0.0 };
    assert!(!verdict(&e).pass);
}
