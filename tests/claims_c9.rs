//! C9 ([M] Thm 6.1): f_{1,2} has no barrier on the Figure 5.1 mesh: finite limits at (4,0)
//! and (8,0), +∞ toward every other probed point of the kernel boundary.

use hotmesh::landscape::Limit;
use hotmesh::study::claims::fig51_barriers;

#[test]
fn f12_has_finite_limits_only_at_the_link_vertices() {
    let r = fig51_barriers(30);
    println!("{}", r.to_markdown());
    let mut finite = 0;
    let mut infinite = 0;
    for p in &r.probes {
        let v = &p.approach.verdicts[0]; // f_{1,2}
        let e = p.target_exact.as_ref().expect("rational targets");
        let at_link_vertex = e[1] == "0" && (e[0] == "4" || e[0] == "8");
        match &v.limit {
            Limit::Finite { value, tail } => {
                assert!(at_link_vertex, "finite limit at {e:?}");
                println!("finite limit at ({}, {}): {value} ± {tail:e}", e[0], e[1]);
                assert!(*tail < 1e-6 * value.abs());
                finite += 1;
            }
            Limit::PlusInfinity { rate } => {
                assert!(!at_link_vertex, "blow-up at {e:?}");
                println!("+∞ at ({}, {}) [{}]: rate {rate:.4}", e[0], e[1], p.kind);
                assert!(*rate > 0.9, "rate {rate}");
                infinite += 1;
            }
            other => panic!("{other:?} at {e:?}"),
        }
    }
    // (4,0) and (8,0), three approach directions each; (16/3, ±1/3) and the 4 midpoints blow up.
    assert_eq!(finite, 6);
    assert!(r.probes.iter().any(|p| p.target_exact.as_ref().is_some_and(|e| e[0] == "16/3" && e[1] == "-1/3")));
    assert!(r.probes.iter().filter(|p| p.kind == "kernel edge midpoint").count() == 4);
    assert_eq!(infinite, r.probes.len() - 6);
    // The same finite value from every direction at (4,0) (the limit exists).
    let vals: Vec<f64> = r
        .probes
        .iter()
        .filter(|p| p.target_exact.as_ref().is_some_and(|e| e[0] == "4" && e[1] == "0"))
        .map(|p| match p.approach.verdicts[0].limit {
            Limit::Finite { value, .. } => value,
            _ => f64::NAN,
        })
        .collect();
    assert!(vals.iter().all(|v| (v - vals[0]).abs() < 1e-6 * vals[0].abs()), "{vals:?}");
}
