use super::*;
use std::cmp::Ordering::*;

fn wp(x: f64, y: f64, w: f64) -> WPoint {
    WPoint::new([x, y], w)
}

#[test]
fn orient_basic_and_exact_near_degenerate() {
    assert_eq!(orient2d([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]), Greater);
    assert_eq!(orient2d([0.0, 0.0], [0.0, 1.0], [1.0, 0.0]), Less);
    assert_eq!(orient2d([0.0, 0.0], [1.0, 1.0], [2.0, 2.0]), Equal);
    // Points on the line y = x, perturbed by one ulp: the naive formula gets these wrong.
    let x = 0.5 + f64::EPSILON;
    assert_eq!(orient2d([0.5, 0.5], [12.0, 12.0], [24.0, 24.0]), Equal);
    assert_eq!(orient2d([x, 0.5], [12.0, 12.0], [24.0, 24.0]), Less);
    // Huge and tiny magnitudes: overflow and underflow both go to the exact path.
    assert_eq!(orient2d([0.0, 0.0], [1e300, 0.0], [0.0, 1e300]), Greater);
    assert_eq!(orient2d([0.0, 0.0], [1e-300, 0.0], [0.0, 1e-300]), Greater);
    assert_eq!(orient2d([0.0, 0.0], [1e-300, 1e-300], [2e-300, 2e-300]), Equal);
}

#[test]
fn power_test_is_incircle_for_zero_weights() {
    let a = wp(1.0, 0.0, 0.0);
    let b = wp(0.0, 1.0, 0.0);
    let c = wp(-1.0, 0.0, 0.0);
    assert_eq!(power_test(a, b, c, wp(0.0, 0.0, 0.0)), Greater);
    assert_eq!(power_test(a, b, c, wp(0.0, -1.0, 0.0)), Equal);
    assert_eq!(power_test(a, b, c, wp(0.0, -1.0 - 1e-15, 0.0)), Less);
    // A weight makes the cocircular point conflict, a negative one hides it.
    assert_eq!(power_test(a, b, c, wp(0.0, -1.0, 1e-300)), Greater);
    assert_eq!(power_test(a, b, c, wp(0.0, -1.0, -1e-300)), Less);
    // Clockwise triangles reverse the sign.
    assert_eq!(power_test(a, c, b, wp(0.0, 0.0, 0.0)), Less);
}

#[test]
fn power_test_exact_at_extreme_scales() {
    for s in [1e-100, 1e100, 1e-150, 1e150, 1e300, 1e-300] {
        let a = wp(s, 0.0, 0.0);
        let b = wp(0.0, s, 0.0);
        let c = wp(-s, 0.0, 0.0);
        assert_eq!(power_test(a, b, c, wp(0.0, 0.0, 0.0)), Greater, "scale {s}");
        assert_eq!(power_test(a, b, c, wp(0.0, -s, 0.0)), Equal, "scale {s}");
    }
}

#[test]
fn power_lift_is_not_rounded() {
    // x² at x = 1 + 2⁻³⁰ needs 61 bits: rounding the lift first would lose the tie.
    let x = 1.0 + 2f64.powi(-30);
    let a = wp(x, 0.0, 0.0);
    let b = wp(0.0, x, 0.0);
    let c = wp(-x, 0.0, 0.0);
    // The lifted a, b, c all sit at height x²; d at the origin with weight −fl(x²) sits at
    // fl(x²) = 1 + 2⁻²⁹, just below the exact x² = 1 + 2⁻²⁹ + 2⁻⁶⁰.
    let d = wp(0.0, 0.0, -(x * x));
    assert_eq!(power_test(a, b, c, d), Greater);
}

#[test]
fn sos_rules() {
    // Four cocircular points: exactly one of the two diagonals is regular.
    let p = [wp(0.0, 0.0, 0.0), wp(1.0, 0.0, 0.0), wp(1.0, 1.0, 0.0), wp(0.0, 1.0, 0.0)];
    let s1 = power_test_sos(p[0], 0, p[1], 1, p[2], 2, p[3], 3);
    let s2 = power_test_sos(p[0], 0, p[2], 2, p[3], 3, p[1], 1);
    let s3 = power_test_sos(p[1], 1, p[2], 2, p[3], 3, p[0], 0);
    let s4 = power_test_sos(p[0], 0, p[1], 1, p[3], 3, p[2], 2);
    assert_ne!(s1, Equal);
    // Diagonal 0-2 regular iff 3 not in conflict with (0,1,2) iff 1 not in conflict with (0,2,3).
    assert_eq!(s1, s2);
    // The other diagonal is the opposite decision.
    assert_eq!(s3, s4);
    assert_ne!(s1, s3);
    // Duplicates: equal weights keep the smaller index, else the larger weight.
    let a = wp(0.0, 0.0, 0.0);
    let b = wp(4.0, 0.0, 0.0);
    let c = wp(0.0, 4.0, 0.0);
    let dup = wp(0.0, 0.0, 0.0);
    assert_eq!(power_test_sos(a, 5, b, 1, c, 2, dup, 7), Less, "7 loses to 5");
    assert_eq!(power_test_sos(a, 5, b, 1, c, 2, dup, 3), Greater, "3 beats 5");
    assert_eq!(power_test_sos(a, 5, b, 1, c, 2, wp(0.0, 0.0, 1.0), 7), Greater);
    // 1D: same rules.
    assert_eq!(lifted_below_1d_sos(a, 5, b, 1, dup, 7), Less);
    assert_eq!(lifted_below_1d_sos(a, 5, b, 1, dup, 3), Greater);
    let mid = wp(2.0, 0.0, -4.0); // lifted to 8: exactly on the lifted segment from 0 to 16
    assert_eq!(lifted_below_1d(a, b, mid), Equal);
    assert_eq!(lifted_below_1d_sos(a, 5, b, 1, mid, 0), Greater);
    assert_eq!(lifted_below_1d_sos(a, 5, b, 1, mid, 9), Less);
}

#[test]
fn sos_agrees_between_1d_and_2d_on_an_edge() {
    let a = wp(0.0, 0.0, 0.0);
    let b = wp(4.0, 0.0, 0.0);
    let c = wp(1.0, 3.0, 0.5);
    let p = wp(2.0, 0.0, 4.0);
    for ids in [[0, 1, 2, 3], [3, 2, 1, 0], [1, 3, 0, 2], [2, 0, 3, 1]] {
        let s2 = power_test_sos(a, ids[0], b, ids[1], c, ids[2], p, ids[3]);
        let s1 = lifted_below_1d_sos(a, ids[0], b, ids[1], p, ids[3]);
        assert_eq!(s1, s2, "{ids:?}");
    }
}
