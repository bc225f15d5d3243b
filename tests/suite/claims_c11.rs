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

/// The leading coefficient of ★0-bar at a convex corner of interior angle `theta` (both link
/// edges of length 1), approached at angle `alpha` from one link edge: each of the two
/// shrinking triangles contributes `−cos 2α / (6 δ sin³α)` (proofs/C11.md), so `δ · ★0-bar`
/// tends to the sum of the two.
fn corner_coefficient(alpha: f64, theta: f64) -> f64 {
    let one = |a: f64| -(2.0 * a).cos() / (6.0 * a.sin().powi(3));
    one(alpha) + one(theta - alpha)
}

#[test]
fn star0_bar_at_a_convex_corner_has_the_sign_of_the_corner_coefficient() {
    use hotmesh::energy::{energy, EnergySpec, Normalization, Star};
    use hotmesh::mesh::LabeledMesh;
    use hotmesh::scalar::{Exact, Scalar};
    // The regular hexagon fan, weights 0, free centre 6; the corner (1, 0) has interior angle
    // 120° between its link edges towards vertices 1 and 5.
    let mut pts: Vec<[f64; 2]> = (0..6).map(|k| {
        let t = k as f64 * std::f64::consts::FRAC_PI_3;
        [t.cos(), t.sin()]
    }).collect();
    pts.push([0.0, 0.0]);
    let tris: Vec<[usize; 3]> = (0..6).map(|k| [6, k, (k + 1) % 6]).collect();
    let theta = 120f64.to_radians();
    // The coefficient changes sign at α* ≈ 38.22° (and 120° − α*), found by bisection.
    let (mut lo, mut hi) = (30f64.to_radians(), 45f64.to_radians());
    assert!(corner_coefficient(lo, theta) < 0.0 && corner_coefficient(hi, theta) > 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if corner_coefficient(mid, theta) < 0.0 { lo = mid } else { hi = mid }
    }
    let star = lo.to_degrees();
    println!("★0-bar corner coefficient changes sign at α* = {star:.4}°");
    assert!((38.2..38.25).contains(&star), "α* = {star}");
    let spec = EnergySpec::formula(Star::Star0).normalized(Normalization::Area2);
    let bar0 = |alpha_deg: f64, delta: f64| {
        // From the corner, α measured from its link edge towards vertex 1 (direction 120°).
        let dir = (120.0 + alpha_deg).to_radians();
        let mut p = pts.clone();
        p[6] = [1.0 + delta * dir.cos(), delta * dir.sin()];
        let m = LabeledMesh::from_arrays(&p, None, &tris).unwrap();
        energy::<Exact>(&m, &spec).unwrap().to_f64()
    };
    for alpha in [20.0, 36.0, star - 1.5, star + 1.5, 40.0, 44.0, 60.0] {
        let c = corner_coefficient(f64::to_radians(alpha), theta);
        let (e6, e7) = (bar0(alpha, 1e-6), bar0(alpha, 1e-7));
        println!("α = {alpha:.2}°: exact ★0-bar {e6:.4e} at δ = 1e-6, δ·E {:.6} at 1e-7, coefficient {c:.6}", 1e-7 * e7);
        assert_eq!(e6 > 0.0, c > 0.0, "α = {alpha}°: ★0-bar {e6:e} against coefficient {c}");
        assert!((1e-7 * e7 - c).abs() < 1e-3 * c.abs().max(0.1), "α = {alpha}°: δ·E = {} against {c}", 1e-7 * e7);
    }
}
