//! C10 ([M] Thm 6.2) with unequal weights: t_{1,2}(M(c, y)) has a finite limit as y → 0 iff
//! p_ij(c) = 0, on a mesh whose link has an edge on the x-axis.

use hotmesh::landscape::{barrier_polynomial, Limit};
use hotmesh::study::claims::c10::{analysis, mesh, verdict, FREE};
use hotmesh::study::claims::locally_regular;
use hotmesh::study::claims::c10::Evidence;
use std::sync::OnceLock;

fn evidence() -> &'static Evidence {
    static E: OnceLock<Evidence> = OnceLock::new();
    E.get_or_init(|| analysis(30))
}

#[test]
fn finite_limit_exactly_at_the_roots_of_p() {
    let m = mesh();
    assert!(locally_regular(&m), "the theorem is about a regular mesh");
    let w = &m.labels.weights;
    assert!(w.iter().any(|&x| x != w[0]), "unequal weights");
    // The roots on the axis edge (-1,0)-(1,0), computed exactly by the code.
    let polys = barrier_polynomial(&m, FREE);
    let axis = polys.iter().find(|p| p.a[1] == 0.0 && p.b[1] == 0.0).expect("a link edge on the x-axis");
    println!("axis edge: q = {:?}, roots τ = {:?}, points {:?}", axis.q_coefficients, axis.roots_tau_exact, axis.root_points);
    let mut xs: Vec<f64> = axis.root_points.iter().map(|p| p[0]).collect();
    xs.sort_by(f64::total_cmp);
    assert_eq!(xs, vec![-0.5, 0.75]);

    let e = evidence();
    let v = verdict(e);
    assert!(v.pass, "{:#?}", v.reasons);
    let r = &e.hexagon;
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

/// [M] Thm 6.2 at a kernel corner: the search over the corners of the Figure 5.1 kernel finds
/// the counterexample to the theorem as stated (p_axis(b) = 0 predicts a finite limit, t grows
/// like δ⁻³ because the second link line through the corner has p ≠ 0), and the corrected
/// condition (p_e(b) = 0 for every link edge whose line holds b) predicts every case, in exact
/// rationals.
#[test]
fn corner_search_refutes_the_statement_and_confirms_the_correction() {
    use hotmesh::testmeshes::FIG51_FREE;
    // The corner search is part of the same evidence the verdict judges (checked above); its
    // counts and the hand-derived witness are checked here.
    let cases = &evidence().corners;
    for c in cases {
        println!(
            "corner ({}, {}) axis {:?} lines {:?} [{}]: regular {}, q {:?}, stated {}, corrected {}, {:?}, samples {:?}",
            c.corner[0], c.corner[1], c.axis, c.lines, c.weighting, c.regular, c.q_values,
            if c.stated_finite { "finite" } else { "∞" }, if c.corrected_finite { "finite" } else { "∞" }, c.limit, c.samples
        );
    }
    // Two non-link-vertex corners, two lines each, three weightings each.
    assert_eq!(cases.len(), 12, "{cases:#?}");
    for c in cases {
        assert!(c.corrected_holds(), "the corrected condition fails at {c:?}");
        match c.limit {
            Limit::PlusInfinity { rate } => assert!((rate - 3.0).abs() < 0.01, "rate {rate} at {c:?}"),
            Limit::Finite { .. } => {}
            ref other => panic!("{other:?} at {c:?}"),
        }
    }
    // Counterexamples to the statement as written: regular, p_axis(b) = 0, t → +∞ like δ⁻³.
    let counter: Vec<_> = cases.iter().filter(|c| c.refutes_statement() && c.regular).collect();
    assert!(!counter.is_empty(), "no regular counterexample found");
    // The hand derivation (proofs/C10.md): at b = (16/3, -1/3) on the axis x + 4y = 4
    // the solved free weight is 68/9.
    let w = counter
        .iter()
        .find(|c| c.corner == ["16/3".to_string(), "-1/3".to_string()] && c.normal == ["1".to_string(), "4".to_string()])
        .expect("the witness of proofs/C10.md");
    assert_eq!(w.weights[FIG51_FREE.index()], "68/9");
    // Both statements agree away from the counterexamples: the mesh's own weights blow up, and
    // with p = 0 on both lines the limit is finite.
    assert!(cases.iter().any(|c| c.corrected_finite && c.limit.is_finite()));
    assert!(cases.iter().filter(|c| !c.stated_finite).all(|c| !c.limit.is_finite()));
}
