use super::*;

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn random_points_build_and_verify() {
    let mut r = lcg(7);
    for n in [3, 4, 10, 100, 2000] {
        let pts: Vec<[f64; 2]> = (0..n).map(|_| [r(), r()]).collect();
        let w: Vec<f64> = (0..n).map(|_| r() * 0.01).collect();
        fuzz_build(&pts, &w).unwrap();
        fuzz_build(&pts, &vec![0.0; n]).unwrap();
    }
}

#[test]
fn grid_circle_collinear_duplicates() {
    let grid: Vec<[f64; 2]> = (0..15).flat_map(|i| (0..15).map(move |j| [i as f64, j as f64])).collect();
    let r = build(&grid, &vec![0.0; grid.len()]).unwrap();
    assert!(r.hidden.is_empty());
    assert_eq!(r.mesh.n_triangles(), 2 * 14 * 14);
    verify(&r).unwrap();
    let circle: Vec<[f64; 2]> = (0..64).map(|i| [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]][i % 4]).collect();
    let r = build(&circle, &vec![0.0; 64]).unwrap();
    assert_eq!(r.hidden.len(), 60);
    assert_eq!(r.triangles().len(), 2);
    assert!(r.hidden.iter().all(|&h| h >= 4), "the first copy of each point is kept");
    verify(&r).unwrap();
    let line: Vec<[f64; 2]> = (0..10).map(|i| [i as f64, 2.0 * i as f64]).collect();
    let mut w = vec![0.0; 10];
    w[5] = -100.0;
    let r = build(&line, &w).unwrap();
    assert!(r.triangles().is_empty());
    assert_eq!(r.hidden, vec![5]);
    // Collinear plus one point off the line.
    let mut l2 = line.clone();
    l2.push([0.0, 5.0]);
    let r = build(&l2, &[0.0; 11]).unwrap();
    assert_eq!(r.triangles().len(), 9);
    verify(&r).unwrap();
    // Duplicates with different weights: the largest weight wins.
    let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0]];
    let r = build(&pts, &[0.0, 0.0, 0.0, 0.5, 0.5]).unwrap();
    assert_eq!(r.hidden, vec![0, 4]);
    verify(&r).unwrap();
}

#[test]
fn big_weight_hides_everything_inside() {
    let mut r = lcg(3);
    let mut pts: Vec<[f64; 2]> = vec![[-1.0, -1.0], [2.0, -1.0], [0.5, 2.0]];
    pts.extend((0..300).map(|_| [r(), r()]));
    let mut w = vec![0.0; pts.len()];
    w[..3].iter_mut().for_each(|x| *x = 100.0);
    let res = build(&pts, &w).unwrap();
    assert_eq!(res.hidden.len(), 300);
    verify(&res).unwrap();
}

#[test]
fn non_finite_is_an_error() {
    assert!(matches!(build(&[[0.0, f64::NAN]], &[0.0]), Err(RegularError::NotFinite { index: 0, .. })));
    assert!(matches!(build(&[[0.0, 0.0]], &[f64::INFINITY]), Err(RegularError::NotFinite { .. })));
    assert!(matches!(build(&[[0.0, 0.0]], &[]), Err(RegularError::WeightCount { .. })));
    assert!(build(&[], &[]).unwrap().triangles().is_empty());
}

#[test]
fn repair_after_small_moves() {
    let mut r = lcg(11);
    let n = 3000;
    let pts: Vec<[f64; 2]> = (0..n).map(|_| [r(), r()]).collect();
    let w: Vec<f64> = (0..n).map(|_| r() * 1e-4).collect();
    let built = build(&pts, &w).unwrap();
    let (same, rep) = repair(&built.mesh).unwrap();
    assert_eq!(rep.method, RepairMethod::Unchanged);
    assert_eq!(same.hidden, built.hidden);
    let mut moved = built.mesh.clone();
    for p in moved.labels.points.iter_mut() {
        p[0] += (r() - 0.5) * 0.0004;
        p[1] += (r() - 0.5) * 0.0004;
    }
    let (rep_mesh, rep) = repair(&moved).unwrap();
    let fresh = build(&moved.labels.points, &moved.labels.weights).unwrap();
    let norm = |t: &RegularTriangulation| crate::mesh::canonical_triangles(t.triangles());
    assert_eq!(norm(&rep_mesh), norm(&fresh), "{rep:?}");
    assert_eq!(rep_mesh.hidden, fresh.hidden);
    assert_eq!(rep.method, RepairMethod::Flips, "{rep:?}");
    assert!(rep.flips > 0);

}

#[test]
fn regression_signed_zero_and_subnormal() {
    // Found by proptest: −0 and +0 at the same position, a subnormal coordinate.
    let p = [[0.0, 0.0], [0.0, 0.0], [-1.0012976440249665e-6, 0.0], [0.0, 0.0], [-0.0, 2.280782498097417e-309], [-0.0, 0.0]];
    fuzz_build(&p, &[0.0; 6]).unwrap();
}

#[test]
fn fast_topology_equals_hashed_topology() {
    let mut r = lcg(5);
    let pts: Vec<[f64; 2]> = (0..500).map(|_| [r(), r()]).collect();
    let w: Vec<f64> = (0..500).map(|_| r() * 1e-3).collect();
    let b = build(&pts, &w).unwrap();
    let slow = crate::mesh::Topology::from_indices(pts.len(), &b.triangles()).unwrap();
    assert_eq!(*b.mesh.topology, slow);
}

#[test]
fn repair_untangles_and_reports() {
    // Every vertex moved by up to a quarter of the spacing: many inverted triangles.
    let mut r = lcg(21);
    let n = 2000;
    let pts: Vec<[f64; 2]> = (0..n).map(|_| [r(), r()]).collect();
    let w = vec![0.0; n];
    let built = build(&pts, &w).unwrap();
    let mut moved = built.mesh.clone();
    let s = 0.25 / (n as f64).sqrt();
    for p in moved.labels.points.iter_mut() {
        p[0] += (r() - 0.5) * s;
        p[1] += (r() - 0.5) * s;
    }
    assert!(!check(&moved).inverted_triangles.is_empty());
    let (fixed, rep) = repair(&moved).unwrap();
    verify(&fixed).unwrap();
    let fresh = build(&moved.labels.points, &moved.labels.weights).unwrap();
    let mut a = fixed.triangles();
    let mut b = fresh.triangles();
    for t in a.iter_mut().chain(b.iter_mut()) {
        let m = (0..3).min_by_key(|&i| t[i]).unwrap();
        *t = [t[m], t[(m + 1) % 3], t[(m + 2) % 3]];
    }
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b, "{rep:?}");
}
