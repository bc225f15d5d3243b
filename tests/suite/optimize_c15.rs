//! C15, exactly: at a flip threshold the four weighted points share one orthocenter, and the
//! energy of both triangulations of the quadrilateral (or of the 3-1 configuration: a vertex
//! and the triangle it is about to be hidden in) is compared in rational arithmetic.
//!
//! The configurations are built so that the threshold holds exactly in f64 labels: a dyadic
//! center `c` and power `P`, dyadic positions, and weights `w = |x − c|² − P`, all exactly
//! representable. The exact power test confirms the threshold.
//!
//! Findings (proofs/C15.md): the formula family (every star, every boundary policy) and the
//! theory family are equal on both sides, with no normalization; normalized energies (by
//! `a` or `a²`, HOT-bar) jump, and a jump witness is found by the code.

use hotmesh::energy::{energy, BoundaryPolicy, EnergySpec, Normalization, Star};
use hotmesh::mesh::LabeledMesh;
use hotmesh::predicates::{orient2d, power_test, WPoint};
use hotmesh::scalar::{Exact, Scalar};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::cmp::Ordering;

fn dyadic(rng: &mut ChaCha8Rng, lo: i64, hi: i64) -> f64 {
    rng.random_range(lo..=hi) as f64 / 8.0
}

/// Four points with one orthocenter `c`: weights `|x − c|² − P`.
fn weights(pts: &[[f64; 2]], c: [f64; 2], p: f64) -> Vec<f64> {
    pts.iter().map(|x| (x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2) - p).collect()
}

fn wp(pts: &[[f64; 2]], w: &[f64], i: usize) -> WPoint {
    WPoint::new(pts[i], w[i])
}

/// A convex quadrilateral (counter-clockwise) at its flip threshold, or `None`.
fn quad(rng: &mut ChaCha8Rng) -> Option<(Vec<[f64; 2]>, Vec<f64>)> {
    let pts: Vec<[f64; 2]> = (0..4).map(|_| [dyadic(rng, -24, 24), dyadic(rng, -24, 24)]).collect();
    let convex = (0..4).all(|i| orient2d(pts[i], pts[(i + 1) % 4], pts[(i + 2) % 4]) == Ordering::Greater);
    if !convex {
        return None;
    }
    let c = [dyadic(rng, -16, 16), dyadic(rng, -16, 16)];
    let w = weights(&pts, c, dyadic(rng, -16, 16));
    Some((pts, w))
}

fn specs() -> Vec<EnergySpec> {
    let mut v = Vec::new();
    for star in Star::ALL {
        for b in BoundaryPolicy::ALL {
            v.push(EnergySpec::formula(star).with_boundary(b));
        }
        v.push(EnergySpec::theory(star));
    }
    v
}

fn exact(m: &LabeledMesh, spec: &EnergySpec) -> Exact {
    energy::<Exact>(m, spec).expect("non-degenerate")
}

#[test]
fn c15_quad_flip_is_continuous_unnormalized_and_jumps_normalized() {
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let (mut cases, mut jumps_area, mut jumps_area2) = (0, 0, 0);
    while cases < 60 {
        let Some((pts, w)) = quad(&mut rng) else { continue };
        // The threshold, exactly: point 3 on the weighted circle of 0, 1, 2.
        assert_eq!(power_test(wp(&pts, &w, 0), wp(&pts, &w, 1), wp(&pts, &w, 2), wp(&pts, &w, 3)), Ordering::Equal);
        let a = LabeledMesh::from_arrays(&pts, Some(&w), &[[0, 1, 2], [0, 2, 3]]).unwrap();
        let b = LabeledMesh::from_arrays(&pts, Some(&w), &[[0, 1, 3], [1, 2, 3]]).unwrap();
        for spec in specs() {
            assert_eq!(exact(&a, &spec), exact(&b, &spec), "{spec} jumps at a flip: {pts:?} {w:?}");
            for (norm, count) in [(Normalization::Area, &mut jumps_area), (Normalization::Area2, &mut jumps_area2)] {
                let s = spec.normalized(norm);
                if exact(&a, &s) != exact(&b, &s) {
                    *count += 1;
                }
            }
        }
        cases += 1;
    }
    // A witness that normalized energies are not continuous, found by the search above.
    assert!(jumps_area > 0 && jumps_area2 > 0, "no jump found: area {jumps_area}, area2 {jumps_area2}");
    println!("normalized by a: {jumps_area} jumps; by a² (HOT-bar): {jumps_area2} jumps, over {} spec×case pairs", 60 * specs().len());
}

#[test]
fn c15_vertex_hiding_three_to_one_is_continuous_unnormalized() {
    let mut rng = ChaCha8Rng::seed_from_u64(151);
    let mut cases = 0;
    while cases < 40 {
        let mut pts: Vec<[f64; 2]> = (0..3).map(|_| [dyadic(&mut rng, -24, 24), dyadic(&mut rng, -24, 24)]).collect();
        if orient2d(pts[0], pts[1], pts[2]) != Ordering::Greater {
            continue;
        }
        // A dyadic point strictly inside: a convex combination with weights /8.
        let (u, v) = (rng.random_range(1..6) as f64, rng.random_range(1..6) as f64);
        if u + v >= 8.0 {
            continue;
        }
        let s = 8.0 - u - v;
        let q = [(s * pts[0][0] + u * pts[1][0] + v * pts[2][0]) / 8.0, (s * pts[0][1] + u * pts[1][1] + v * pts[2][1]) / 8.0];
        pts.push(q);
        let c = [dyadic(&mut rng, -16, 16), dyadic(&mut rng, -16, 16)];
        let w = weights(&pts, c, dyadic(&mut rng, -16, 16));
        assert_eq!(power_test(wp(&pts, &w, 0), wp(&pts, &w, 1), wp(&pts, &w, 2), wp(&pts, &w, 3)), Ordering::Equal);
        let one = LabeledMesh::from_arrays(&pts, Some(&w), &[[0, 1, 2]]).unwrap();
        let three = LabeledMesh::from_arrays(&pts, Some(&w), &[[0, 1, 3], [1, 2, 3], [2, 0, 3]]).unwrap();
        for spec in specs() {
            assert_eq!(exact(&one, &spec), exact(&three, &spec), "{spec} jumps when a vertex hides");
        }
        cases += 1;
    }
}

#[test]
fn c15_each_side_of_the_threshold_is_the_triangulation_the_power_test_says() {
    // Off the threshold (w₃ ± 1/64) the regular triangulation is one or the other, and E_RT
    // approaches the common value from both sides: the difference to the threshold value is
    // of the order of the perturbation.
    let pts = vec![[0.0, 0.0], [2.0, 0.0], [3.0, 2.0], [0.0, 2.0]];
    let w0 = weights(&pts, [1.0, 1.0], 2.0);
    let spec = EnergySpec::formula(Star::Star1);
    let at = LabeledMesh::from_arrays(&pts, Some(&w0), &[[0, 1, 2], [0, 2, 3]]).unwrap();
    let e0 = exact(&at, &spec);
    let mut diffs = Vec::new();
    for eps in [1.0 / 64.0, -1.0 / 64.0, 1.0 / 1024.0, -1.0 / 1024.0] {
        let mut w = w0.clone();
        w[2] += eps;
        // Heavier vertex 2 → 2 is below the plane of 0,1,3 → diagonal 0-2 is the regular one.
        let s = power_test(wp(&pts, &w, 0), wp(&pts, &w, 1), wp(&pts, &w, 3), wp(&pts, &w, 2));
        let tris: &[[usize; 3]] = if s == Ordering::Greater { &[[0, 1, 2], [0, 2, 3]] } else { &[[0, 1, 3], [1, 2, 3]] };
        let m = LabeledMesh::from_arrays(&pts, Some(&w), tris).unwrap();
        assert!(hotmesh::regular::check(&m).regular, "eps {eps}: the chosen triangulation is regular");
        let d = exact(&m, &spec) - e0.clone();
        diffs.push((eps, d.0.to_f64()));
    }
    // The jump is continuous: shrinking eps by 16 shrinks the difference by at least 8.
    for k in 0..2 {
        let (big, small) = (diffs[k].1.abs(), diffs[k + 2].1.abs());
        assert!(small * 8.0 <= big, "{diffs:?}");
    }
}

#[test]
fn c15_boundary_two_to_one_is_continuous_unnormalized() {
    // A vertex v on the hull edge ab, at the weight where it hides: the triangles avc, vbc
    // become abc. The inner edge vc cancels as in a 3-1 flip; the split edge av + vb gives
    // the terms of ab because each half-edge term is odd in d (proofs/C15.md).
    let mut rng = ChaCha8Rng::seed_from_u64(152);
    let (mut cases, mut jumps_area2) = (0, 0);
    while cases < 40 {
        let mut pts: Vec<[f64; 2]> = (0..3).map(|_| [dyadic(&mut rng, -24, 24), dyadic(&mut rng, -24, 24)]).collect();
        if orient2d(pts[0], pts[1], pts[2]) != Ordering::Greater {
            continue;
        }
        let s = rng.random_range(1..8) as f64 / 8.0;
        pts.push([pts[0][0] + s * (pts[1][0] - pts[0][0]), pts[0][1] + s * (pts[1][1] - pts[0][1])]);
        assert_eq!(orient2d(pts[0], pts[1], pts[3]), Ordering::Equal, "v is on ab exactly");
        let c = [dyadic(&mut rng, -16, 16), dyadic(&mut rng, -16, 16)];
        let w = weights(&pts, c, dyadic(&mut rng, -16, 16));
        let one = LabeledMesh::from_arrays(&pts, Some(&w), &[[0, 1, 2]]).unwrap();
        let two = LabeledMesh::from_arrays(&pts, Some(&w), &[[0, 3, 2], [3, 1, 2]]).unwrap();
        for spec in specs() {
            assert_eq!(exact(&one, &spec), exact(&two, &spec), "{spec} jumps when a hull-edge vertex hides: {pts:?} {w:?}");
            let bar = spec.normalized(Normalization::Area2);
            if exact(&one, &bar) != exact(&two, &bar) {
                jumps_area2 += 1;
            }
        }
        cases += 1;
    }
    assert!(jumps_area2 > 0, "no HOT-bar jump found at a boundary 2-1 event");
    // The event as a weight threshold: (1,0) on the edge (0,0)-(2,0) of (0,0),(2,0),(1,2), all
    // other weights 0, hides exactly at w = -1.
    let pts = vec![[0.0, 0.0], [2.0, 0.0], [1.0, 2.0], [1.0, 0.0]];
    let at = |w3: f64| {
        let r = hotmesh::regular::build(&pts, &[0.0, 0.0, 0.0, w3]).unwrap();
        (r.mesh.n_triangles(), exact(&r.mesh, &EnergySpec::formula(Star::Star1)))
    };
    let (visible, hidden) = (at(-1.0 + 1.0 / 1024.0), at(-1.0 - 1.0 / 1024.0));
    assert_eq!((visible.0, hidden.0), (2, 1), "the vertex hides below w = -1");
    let two = LabeledMesh::from_arrays(&pts, Some(&[0.0, 0.0, 0.0, -1.0]), &[[0, 3, 2], [3, 1, 2]]).unwrap();
    let one = LabeledMesh::from_arrays(&pts, Some(&[0.0, 0.0, 0.0, -1.0]), &[[0, 1, 2]]).unwrap();
    assert_eq!(exact(&two, &EnergySpec::formula(Star::Star1)), exact(&one, &EnergySpec::formula(Star::Star1)));
    let bar = EnergySpec::formula(Star::Star1).normalized(Normalization::Area2);
    println!("w = -1: HOT-bar ★1 {} (two triangles) against {} (one)", exact(&two, &bar).to_f64(), exact(&one, &bar).to_f64());
}

#[test]
fn c15_every_triangulation_of_five_cocircular_points_agrees() {
    // Five or more weighted points with one orthocenter: every triangulation of their convex
    // polygon is regular at the threshold, and any two are joined by 2-2 flips inside it, each
    // of which keeps the energy. Here all five fans of random dyadic convex pentagons.
    let mut rng = ChaCha8Rng::seed_from_u64(153);
    let mut cases = 0;
    while cases < 20 {
        let pts: Vec<[f64; 2]> = (0..5).map(|_| [dyadic(&mut rng, -24, 24), dyadic(&mut rng, -24, 24)]).collect();
        let convex = (0..5).all(|i| (0..5).all(|j| j == i || j == (i + 1) % 5 || orient2d(pts[i], pts[(i + 1) % 5], pts[j]) == Ordering::Greater));
        if !convex {
            continue;
        }
        let c = [dyadic(&mut rng, -16, 16), dyadic(&mut rng, -16, 16)];
        let w = weights(&pts, c, dyadic(&mut rng, -16, 16));
        let fan = |apex: usize| {
            let tris: Vec<[usize; 3]> = (1..4).map(|k| [apex, (apex + k) % 5, (apex + k + 1) % 5]).collect();
            LabeledMesh::from_arrays(&pts, Some(&w), &tris).unwrap()
        };
        for spec in specs() {
            let e0 = exact(&fan(0), &spec);
            for apex in 1..5 {
                assert_eq!(exact(&fan(apex), &spec), e0, "{spec}: fans 0 and {apex} differ: {pts:?} {w:?}");
            }
        }
        cases += 1;
    }
}

#[test]
fn c15_fails_at_a_change_of_the_convex_hull() {
    // (1, y) crosses the hull edge (0,0)-(2,0) of the triangle (0,0), (2,0), (1,2), all weights 0.
    // Below the edge the regular triangulation is two triangles whose energy tends to that at
    // y = 0; above it the sliver (0,0), (2,0), (1,y) is in it, and ★1 grows like 1/y: E_RT is
    // not continuous there. The blow-up rate is measured, not assumed.
    let spec = EnergySpec::formula(Star::Star1);
    let at = |y: f64| {
        let pts = vec![[0.0, 0.0], [2.0, 0.0], [1.0, 2.0], [1.0, y]];
        let r = hotmesh::regular::build(&pts, &[0.0; 4]).unwrap();
        (r.mesh.n_triangles(), exact(&r.mesh, &spec).to_f64())
    };
    let at_zero = at(0.0);
    assert_eq!(at_zero.0, 2);
    let mut above = Vec::new();
    for k in [20, 24, 28] {
        let y = 2f64.powi(-k);
        let (below, over) = (at(-y), at(y));
        assert_eq!((below.0, over.0), (2, 3), "y = ±2^-{k}");
        // From below: within O(y) of the value at the threshold.
        assert!((below.1 - at_zero.1).abs() < 64.0 * y, "below: {} against {} at y = 0", below.1, at_zero.1);
        above.push((y, over.1));
    }
    println!("hull change: ★1 {:.7} at y = 0 (and from below); from above {above:?}", at_zero.1);
    for w in above.windows(2) {
        let rate = (w[1].1 / w[0].1).ln() / (w[0].0 / w[1].0).ln();
        assert!((rate - 1.0).abs() < 1e-3, "★1 from above grows like y^-{rate}, not y^-1");
    }
    assert!(above[0].1 > 1e5);
}
