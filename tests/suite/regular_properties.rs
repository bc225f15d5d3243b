//! Property tests of the regular triangulation (issue 4), with shrinking.
//!
//! Case counts are modest by default; set `HOTMESH_PROPTEST_CASES` to scale up.
//!
//! For every generated input we assert:
//! 1. the output triangulates the convex hull of the visible points: every triangle is
//!    counter-clockwise, the boundary runs along the convex hull, the Euler characteristic is 1,
//!    and the doubled areas sum *exactly* to the hull's doubled area (so nothing overlaps);
//! 2. every interior edge is locally regular by the exact (unperturbed) power test;
//! 3. every hidden point is truly hidden: it lies in some triangle (by exact orientation) and its
//!    lifted point is not below that triangle's plane (brute force, independent of the walk);
//! 4. with zero weights and points in general position, the triangles are spade's Delaunay
//!    triangles;
//! 5. repair after random small moves gives the triangulation that build gives on the moved
//!    points.

use crate::common;

use hotmesh::predicates::{orient2d, power_test, WPoint};
use hotmesh::regular::{self, RegularTriangulation};
use proptest::prelude::*;
use rug::Rational;
use std::cmp::Ordering;

fn cases() -> u32 {
    common::cases(64)
}

fn q(x: f64) -> Rational {
    Rational::from_f64(x).unwrap()
}

fn doubled_area(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Rational {
    (q(b[0]) - q(a[0])) * (q(c[1]) - q(a[1])) - (q(b[1]) - q(a[1])) * (q(c[0]) - q(a[0]))
}

/// Triangles with the smallest index first, sorted: a canonical form.
fn canon(tris: &[[usize; 3]]) -> Vec<[usize; 3]> {
    hotmesh::mesh::canonical_triangles(tris.iter().copied())
}

/// Properties 1–3 on one build result.
fn assert_regular(points: &[[f64; 2]], weights: &[f64], r: &RegularTriangulation) -> Result<(), TestCaseError> {
    let rep = regular::check(&r.mesh);
    prop_assert!(rep.inverted_triangles.is_empty(), "inverted {:?}", rep.inverted_triangles);
    prop_assert!(rep.hull_ok, "boundary is not the convex hull");
    prop_assert!(rep.non_regular_edges.is_empty(), "non-regular {:?}", rep.non_regular_edges);
    prop_assert!(rep.regular, "{rep:?}");
    regular::verify(r).map_err(|e| TestCaseError::fail(e.0))?;
    let tris = r.triangles();
    let hull = regular::convex_hull(points);
    if hull.len() >= 3 {
        prop_assert_eq!(r.mesh.topology.euler_characteristic(), 1);
        let mut sum = Rational::new();
        for t in &tris {
            sum += doubled_area(points[t[0]], points[t[1]], points[t[2]]);
        }
        let mut hull_area = Rational::new();
        for i in 1..hull.len() - 1 {
            hull_area += doubled_area(hull[0], hull[i], hull[i + 1]);
        }
        prop_assert_eq!(sum, hull_area, "triangles do not tile the hull");
    } else {
        prop_assert!(tris.is_empty());
    }
    // Hidden points, brute force.
    let wp = |i: usize| WPoint::new(points[i], weights[i]);
    let mut used = vec![false; points.len()];
    for t in &tris {
        for &v in t {
            used[v] = true;
        }
    }
    for &h in &r.hidden {
        prop_assert!(!used[h]);
        if tris.is_empty() {
            continue;
        }
        let p = points[h];
        let inside = tris.iter().find(|t| {
            orient2d(points[t[0]], points[t[1]], p) != Ordering::Less
                && orient2d(points[t[1]], points[t[2]], p) != Ordering::Less
                && orient2d(points[t[2]], points[t[0]], p) != Ordering::Less
        });
        let t = inside.ok_or_else(|| TestCaseError::fail(format!("hidden point {h} outside the triangulation")))?;
        prop_assert_ne!(power_test(wp(t[0]), wp(t[1]), wp(t[2]), wp(h)), Ordering::Greater, "hidden {} is below", h);
    }
    if !tris.is_empty() {
        for (v, &u) in used.iter().enumerate() {
            prop_assert!(u || r.hidden.contains(&v), "vertex {v} neither used nor hidden");
        }
    }
    Ok(())
}

fn spade_triangles(points: &[[f64; 2]]) -> Vec<[usize; 3]> {
    use spade::{DelaunayTriangulation, Point2, Triangulation};
    let d: DelaunayTriangulation<Point2<f64>> =
        DelaunayTriangulation::bulk_load_stable(points.iter().map(|p| Point2::new(p[0], p[1])).collect()).unwrap();
    let tris: Vec<[usize; 3]> = d.inner_faces().map(|f| f.vertices().map(|v| v.fix().index())).collect();
    canon(&tris)
}

// ---------- generators ----------

fn uniform(max_n: usize) -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    (3..max_n).prop_flat_map(|n| {
        (
            prop::collection::vec([0.0f64..1.0, 0.0f64..1.0], n),
            prop::collection::vec(0.0f64..(0.1 / n as f64), n),
        )
    })
}

/// Integer grids (cocircular everywhere), subsets, small integer weights or none.
fn grid() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    (2usize..9, 2usize..9, any::<bool>(), prop::collection::vec(any::<bool>(), 81), prop::collection::vec(0i32..3, 81))
        .prop_map(|(nx, ny, weighted, keep, w)| {
            let mut p = Vec::new();
            let mut ws = Vec::new();
            for i in 0..nx {
                for j in 0..ny {
                    let k = i * 9 + j;
                    if keep[k] || i == 0 || j == 0 || i == nx - 1 || j == ny - 1 {
                        p.push([i as f64, j as f64]);
                        ws.push(if weighted { w[k] as f64 * 0.25 } else { 0.0 });
                    }
                }
            }
            (p, ws)
        })
}

/// Exactly cocircular points (a Pythagorean circle of radius 5·s), maybe with the centre.
fn circle() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    let base: Vec<[f64; 2]> = vec![
        [5., 0.], [4., 3.], [3., 4.], [0., 5.], [-3., 4.], [-4., 3.], [-5., 0.], [-4., -3.],
        [-3., -4.], [0., -5.], [3., -4.], [4., -3.],
    ];
    (prop::collection::vec(any::<bool>(), 12), 1u32..1000, any::<bool>(), -2.0f64..2.0).prop_map(
        move |(keep, s, centre, cw)| {
            let s = s as f64;
            let mut p: Vec<[f64; 2]> =
                base.iter().zip(&keep).filter(|(_, &k)| k).map(|(b, _)| [b[0] * s, b[1] * s]).collect();
            if p.len() < 3 {
                p = base.iter().map(|b| [b[0] * s, b[1] * s]).collect();
            }
            let mut w = vec![0.0; p.len()];
            if centre {
                p.push([0.0, 0.0]);
                w.push(cw * s * s * 25.0); // hidden for cw < 25 … exactly on for cw = 25
            }
            (p, w)
        },
    )
}

/// Exactly collinear points, possibly with a few points off the line.
fn collinear() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    (
        (-3i32..4, -3i32..4),
        prop::collection::vec((-20i32..20, 0i32..3), 2..30),
        prop::collection::vec((-20i32..20, -20i32..20), 0..3),
    )
        .prop_map(|((dx, dy), ts, off)| {
            let (dx, dy) = if dx == 0 && dy == 0 { (1, 0) } else { (dx, dy) };
            let mut p: Vec<[f64; 2]> = ts.iter().map(|&(t, _)| [(t * dx) as f64 + 0.5, (t * dy) as f64 - 0.25]).collect();
            let mut w: Vec<f64> = ts.iter().map(|&(_, w)| w as f64).collect();
            for (x, y) in off {
                p.push([x as f64, y as f64]);
                w.push(0.0);
            }
            (p, w)
        })
}

/// Few distinct positions, repeated, with weights from a small set (ties).
fn duplicates() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    (
        prop::collection::vec([0i32..6, 0i32..6], 1..8),
        prop::collection::vec((0usize..8, 0i32..2), 1..40),
    )
        .prop_map(|(base, picks)| {
            let p = picks.iter().map(|&(i, _)| {
                let b = base[i % base.len()];
                [b[0] as f64, b[1] as f64]
            });
            let w = picks.iter().map(|&(_, w)| w as f64 * 0.5);
            (p.collect(), w.collect())
        })
}

/// Random points scaled to 1e±100 (weights scaled by the square).
fn extreme_scale() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    (uniform(60), prop::sample::select(vec![1e100, 1e-100, 1e150, 1e-150])).prop_map(|((p, w), s)| {
        (p.iter().map(|x| [x[0] * s, x[1] * s]).collect(), w.iter().map(|x| x * s * s * 100.0).collect())
    })
}

/// A few heavy points that hide most of the others (checked by
/// `the_heavy_generator_hides_most_points`).
fn heavy() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    (uniform(120), prop::collection::vec((0usize..120, 0.5f64..4.0), 1..5)).prop_map(|((p, mut w), heavy)| {
        for (i, h) in heavy {
            let k = i % w.len();
            w[k] = h;
        }
        (p, w)
    })
}

fn any_input() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    prop_oneof![uniform(200), grid(), circle(), collinear(), duplicates(), extreme_scale(), heavy()]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn random_inputs_are_regular((p, w) in uniform(300)) {
        let r = regular::build(&p, &w).unwrap();
        assert_regular(&p, &w, &r)?;
    }

    #[test]
    fn grids_are_regular((p, w) in grid()) {
        let r = regular::build(&p, &w).unwrap();
        assert_regular(&p, &w, &r)?;
        if w.iter().all(|&x| x == 0.0) {
            prop_assert!(r.hidden.is_empty());
        }
    }

    #[test]
    fn circles_are_regular((p, w) in circle()) {
        let r = regular::build(&p, &w).unwrap();
        assert_regular(&p, &w, &r)?;
    }

    #[test]
    fn collinear_sets_are_regular((p, w) in collinear()) {
        let r = regular::build(&p, &w).unwrap();
        assert_regular(&p, &w, &r)?;
    }

    #[test]
    fn duplicates_follow_the_rule((p, w) in duplicates()) {
        let r = regular::build(&p, &w).unwrap();
        assert_regular(&p, &w, &r)?;
        // Among equal positions exactly one survives unless hidden by others: the largest
        // weight, then the smallest index.
        for (i, &pi) in p.iter().enumerate() {
            if !r.hidden.contains(&i) {
                for (j, &pj) in p.iter().enumerate() {
                    if j != i && pj == pi {
                        prop_assert!(r.hidden.contains(&j));
                        prop_assert!(w[i] > w[j] || (w[i] == w[j] && i < j), "kept {i} over {j}");
                    }
                }
            }
        }
    }

    #[test]
    fn extreme_scales_are_regular((p, w) in extreme_scale()) {
        let r = regular::build(&p, &w).unwrap();
        assert_regular(&p, &w, &r)?;
    }

    #[test]
    fn heavy_weights_hide_points((p, w) in heavy()) {
        let r = regular::build(&p, &w).unwrap();
        assert_regular(&p, &w, &r)?;
    }

    #[test]
    fn zero_weights_match_spade((p, _w) in uniform(300)) {
        let z = vec![0.0; p.len()];
        let r = regular::build(&p, &z).unwrap();
        prop_assert_eq!(canon(&r.triangles()), spade_triangles(&p));
    }

    #[test]
    fn repair_matches_build(
        (p, w) in any_input(),
        moves in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 300),
        scale in prop::sample::select(vec![0.0, 1e-3, 1e-2, 0.1, 0.5]),
    ) {
        let r = regular::build(&p, &w).unwrap();
        // Move every vertex by up to `scale` times the typical spacing.
        let hull = regular::convex_hull(&p);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for x in &hull { for i in 0..2 { lo[i] = lo[i].min(x[i]); hi[i] = hi[i].max(x[i]); } }
        let spacing = ((hi[0] - lo[0]).max(hi[1] - lo[1])) / (p.len() as f64).sqrt();
        let mut m = r.mesh.clone();
        for (i, x) in m.labels.points.iter_mut().enumerate() {
            let (dx, dy) = moves[i % moves.len()];
            x[0] += dx * scale * spacing;
            x[1] += dy * scale * spacing;
        }
        let (rep, report) = regular::repair(&m).unwrap();
        let fresh = regular::build(&m.labels.points, &m.labels.weights).unwrap();
        prop_assert_eq!(canon(&rep.triangles()), canon(&fresh.triangles()), "{:?}", report);
        prop_assert_eq!(&rep.hidden, &fresh.hidden);
        if scale == 0.0 && !r.triangles().is_empty() {
            prop_assert_eq!(report.method, regular::RepairMethod::Unchanged);
        }
    }

    #[test]
    fn fuzz_entry_never_fails(data in prop::collection::vec(prop::num::f64::ANY, 0..60)) {
        let pts: Vec<[f64; 2]> = data.chunks_exact(3).map(|c| [c[0], c[1]]).collect();
        let w: Vec<f64> = data.chunks_exact(3).map(|c| c[2]).collect();
        regular::fuzz_build(&pts, &w).map_err(|e| TestCaseError::fail(e.0))?;
    }
}

/// The `heavy` generator does what its name says: over 32 fixed draws, most input points end up
/// hidden (only points near the hull keep a power cell against a weight of order the squared
/// diameter), so `heavy_weights_hide_points` really tests hiding.
#[test]
fn the_heavy_generator_hides_most_points() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::new_with_rng(
        ProptestConfig::default(),
        proptest::test_runner::TestRng::from_seed(proptest::test_runner::RngAlgorithm::ChaCha, &[7; 32]),
    );
    let (mut hidden, mut total) = (0, 0);
    for _ in 0..32 {
        let (p, w) = heavy().new_tree(&mut runner).unwrap().current();
        let r = regular::build(&p, &w).unwrap();
        hidden += r.hidden.len();
        total += p.len();
    }
    assert!(2 * hidden > total, "only {hidden} of {total} points hidden");
}

/// The untangle path is taken, and succeeds without a rebuild: over seeded random meshes, one
/// interior vertex is pushed across the opposite edge of one of its triangles (a fold), and
/// `repair` must report the inverted triangles it found on import, end by flips (not a
/// rebuild), and give exactly the fresh build. (Without the untangle step every such case
/// would be a rebuild, and the result test alone could not tell.)
#[test]
fn repair_untangles_folds_without_rebuilding() {
    let mut untangled = 0;
    let mut tried = 0;
    for seed in 0..common::scaled(40) {
        let r = regular::build_delaunay(&hotmesh::testmeshes::random_points(&mut <rand::rngs::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed), 60)).unwrap();
        let mesh = &r.mesh;
        let boundary = mesh.topology.boundary_vertex_mask();
        let Some(t) = mesh.topology.triangle_ids().find(|&t| !mesh.topology.triangle(t).iter().any(|v| boundary[v.index()])) else { continue };
        let [a, b, c] = mesh.topology.triangle(t).map(|v| mesh.point(v));
        // Reflect a across the line bc (a little beyond): the triangle folds.
        let (ex, ey) = (c[0] - b[0], c[1] - b[1]);
        let s = ((a[0] - b[0]) * ex + (a[1] - b[1]) * ey) / (ex * ex + ey * ey);
        let foot = [b[0] + s * ex, b[1] + s * ey];
        let moved = [2.0 * foot[0] - a[0] + 0.01 * (foot[0] - a[0]), 2.0 * foot[1] - a[1] + 0.01 * (foot[1] - a[1])];
        let v = mesh.topology.triangle(t)[0];
        let m = mesh.with_vertex_moved(v, moved);
        tried += 1;
        let (rep, report) = regular::repair(&m).unwrap();
        let fresh = regular::build(&m.labels.points, &m.labels.weights).unwrap();
        assert_eq!(canon(&rep.triangles()), canon(&fresh.triangles()), "seed {seed}: {report:?}");
        assert!(report.inverted_on_import > 0, "seed {seed}: the move must fold a triangle: {report:?}");
        if report.method == regular::RepairMethod::Flips {
            untangled += 1;
        }
    }
    assert!(tried >= 20, "only {tried} meshes had an interior triangle");
    assert!(untangled * 2 >= tried, "untangling succeeded without a rebuild in only {untangled} of {tried} folds");
}
