//! C10 ([M] Thm 6.2) with unequal weights: t_{1,2}(M(c, y)) has a finite limit as y → 0 iff
//! p_ij(c) = 0, on a mesh whose link has an edge on the x-axis.

use hotmesh::landscape::{barrier_polynomial, Limit};
use hotmesh::study::claims::{c10, c10_mesh, locally_regular, C10_FREE};

#[test]
fn finite_limit_exactly_at_the_roots_of_p() {
    let m = c10_mesh();
    assert!(locally_regular(&m), "the theorem is about a regular mesh");
    let w = &m.labels.weights;
    assert!(w.iter().any(|&x| x != w[0]), "unequal weights");
    // The roots on the axis edge (-1,0)-(1,0), computed exactly by the code.
    let polys = barrier_polynomial(&m, C10_FREE);
    let axis = polys.iter().find(|p| p.a[1] == 0.0 && p.b[1] == 0.0).expect("a link edge on the x-axis");
    println!("axis edge: q = {:?}, roots τ = {:?}, points {:?}", axis.q_coefficients, axis.roots_tau_exact, axis.root_points);
    let mut xs: Vec<f64> = axis.root_points.iter().map(|p| p[0]).collect();
    xs.sort_by(f64::total_cmp);
    assert_eq!(xs, vec![-0.5, 0.75]);

    let r = c10(30);
    println!("{}", r.to_markdown());
    // On the axis: approach (c, y → 0) vertically.
    let on_axis: Vec<_> = r.probes.iter().filter(|p| p.target[1] == 0.0 && p.kind != "kernel vertex (skewed)").collect();
    assert!(on_axis.len() >= 5);
    for p in &on_axis {
        if p.kind != "kernel vertex" {
            assert_eq!(p.approach.direction, [0.0, 1.0], "vertical approach");
        }
    }
    let mut finite_at = vec![];
    for p in &r.probes {
        let v = &p.approach.verdicts[0]; // t_{1,2}
        assert_eq!(v.limit.is_finite(), p.theorem_finite, "{} at {:?}: {:?} (q = {:?})", p.kind, p.target, v.limit, p.q_values);
        match v.limit {
            Limit::Finite { value, tail } => {
                assert!(tail < 1e-6 * value.abs());
                if p.target[1] == 0.0 {
                    finite_at.push(p.target[0]);
                }
            }
            Limit::PlusInfinity { rate } => {
                println!("t → +∞ at {:?} [{}]: E ~ δ^-{rate:.4}", p.target, p.kind);
                assert!((rate - 3.0).abs() < 0.05, "rate {rate}");
            }
            ref other => panic!("t must not tend to {other:?}"),
        }
    }
    finite_at.sort_by(f64::total_cmp);
    println!("finite limits on the axis at x = {finite_at:?}");
    assert_eq!(finite_at, vec![-0.5, 0.75]);
}
