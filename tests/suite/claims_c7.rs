//! C7 ([M] Thm 5.1): non-convexity, with witnesses found by search and confirmed exactly.

use hotmesh::landscape::{exact_second_difference, Connectivity};
use hotmesh::scalar::Scalar;
use hotmesh::study::claims::c7::{probes, verdict, Evidence};
use hotmesh::study::claims::F1;
use hotmesh::testmeshes::{fig51, FIG51_FREE};
use std::cmp::Ordering;
use std::sync::OnceLock;

/// Smaller probes than the report's (257 samples on the axis, 12 lines of 65 in the kernel).
fn evidence() -> &'static Evidence {
    static E: OnceLock<Evidence> = OnceLock::new();
    E.get_or_init(|| probes(257, 12, 65))
}

#[test]
fn verdict_passes() {
    let v = verdict(evidence());
    assert!(v.pass, "{:#?}", v.reasons);
}

#[test]
fn hot1_of_md_along_the_axis_is_not_convex() {
    let r = &evidence().md;
    let w = r.witness.as_ref().expect("a negative second difference was found");
    println!("M_D(h,0) witness: {w:?} ({} f64 candidates)", r.negative_candidates);
    // Three points of (4, 8) × {0}, exactly equally spaced.
    for p in &w.points {
        assert!(p[0] > 4.0 && p[0] < 8.0 && p[1] == 0.0);
    }
    assert_eq!(w.points[1][0] - w.points[0][0], w.points[2][0] - w.points[1][0]);
    // Recompute independently in exact arithmetic.
    let sd = exact_second_difference(&fig51(), FIG51_FREE, &w.points, &F1, Connectivity::Delaunay).unwrap();
    assert_eq!(sd.sign(), Ordering::Less, "exact second difference {}", sd.to_fraction_string());
    assert_eq!(sd.to_fraction_string(), w.second_difference_exact);
}

#[test]
fn f12_of_m_inside_the_kernel_is_not_convex() {
    let w = evidence().keep.witness.as_ref().expect("a negative second difference inside the kernel");
    println!("M(x,y) witness: {w:?}");
    let sd = exact_second_difference(&fig51(), FIG51_FREE, &w.points, &F1, Connectivity::Keep).unwrap();
    assert_eq!(sd.sign(), Ordering::Less);
    // All three points inside the kernel (so the witness does not straddle a barrier).
    let k = hotmesh::landscape::kernel::<f64>(&fig51(), FIG51_FREE).unwrap().vertices;
    for p in &w.points {
        assert!((0..k.len()).all(|i| {
            let (a, b) = (k[i], k[(i + 1) % k.len()]);
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0.0
        }));
    }
}
