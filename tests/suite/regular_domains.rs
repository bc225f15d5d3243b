//! Constrained regular triangulations of real domains (L-shape, square with a hole), the
//! persistent handle, and boundary rules.

use crate::common;

use hotmesh::generate::{generate, Domain, DomainSpec, PolygonDomain};
use hotmesh::mesh::{LabeledMesh, Labels};
use hotmesh::regular::{
    check, constrained_delaunay, BoundaryMode, BoundaryRule, BoundaryRules, Handle, RepairFailure, VertexMove,
};
use hotmesh::predicates::orient2d;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::cmp::Ordering;
use std::collections::BTreeSet;
use std::sync::Arc;

fn square_with_hole() -> DomainSpec {
    DomainSpec::Polygon(PolygonDomain::parse("0 0\n3 0\n3 3\n0 3\nhole\n1 1\n2 1\n2 2\n1 2\n", "hole").unwrap())
}

/// Triangles as a set of rotation-normalized triples (smallest index first, orientation kept).
fn tri_set(tris: impl IntoIterator<Item = [usize; 3]>) -> BTreeSet<[usize; 3]> {
    tris.into_iter()
        .map(|t| {
            let k = (0..3).min_by_key(|&k| t[k]).unwrap();
            [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
        })
        .collect()
}

fn boundary_edges(m: &LabeledMesh) -> BTreeSet<[usize; 2]> {
    m.topology.boundary_edges().map(|e| m.topology.edge(e).map(|v| v.index())).collect()
}

fn constraints_of(m: &LabeledMesh) -> Vec<[usize; 2]> {
    let topo = &m.topology;
    topo.boundary_edges()
        .map(|e| {
            let s = topo.edge_sides(e)[0].unwrap();
            let tri = topo.triangle(s.triangle);
            let k = s.opposite as usize;
            [tri[(k + 1) % 3].index(), tri[(k + 2) % 3].index()]
        })
        .collect()
}

/// A generated, jittered mesh of `spec` with random small interior weights (boundary 0).
fn weighted(spec: &DomainSpec, n: usize, seed: u64) -> LabeledMesh {
    let mut m = generate(spec, n, 0.35, seed).unwrap();
    let h2 = spec.area() / n as f64;
    let b: BTreeSet<usize> = boundary_edges(&m).into_iter().flatten().collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for v in 0..m.n_vertices() {
        if !b.contains(&v) {
            m.labels.weights[v] = rng.random_range(0.0..0.2) * h2;
        }
    }
    m
}

fn fresh(h: &Handle) -> Handle {
    Handle::from_points(&h.labels().points, &h.labels().weights, h.constraints()).unwrap()
}

#[test]
fn l_shape_and_hole_every_interior_edge_regular_every_boundary_edge_present() {
    for spec in [DomainSpec::Named(Domain::LShape), square_with_hole()] {
        let m = weighted(&spec, 400, 1);
        let mut h = Handle::from_mesh(&m).unwrap();
        let out = h.mesh().clone();
        let rep = check(&out);
        assert!(rep.interior_regular && rep.constrained_regular, "{}: {rep:?}", spec.name());
        assert!(!rep.hull_ok, "{}: the boundary is not the convex hull", spec.name());
        assert_eq!(boundary_edges(&out), boundary_edges(&m), "{}: boundary edges", spec.name());
        // The input's own triangulation was Delaunay, not regular for these weights: the
        // handle had something to do.
        assert!(!check(&m).interior_regular, "{}: weights should matter", spec.name());
    }
}

#[test]
fn at_zero_weights_it_is_spades_constrained_delaunay() {
    for spec in [DomainSpec::Named(Domain::LShape), square_with_hole()] {
        let m = generate(&spec, 500, 0.3, 2).unwrap();
        let cons = constraints_of(&m);
        let cdt = tri_set(constrained_delaunay(&m.labels.points, &cons).unwrap());
        let h = Handle::from_points(&m.labels.points, &m.labels.weights, &cons).unwrap();
        assert_eq!(tri_set(h.triangles()), cdt, "{}: direct build", spec.name());
        // Through repairs: weights on, then off again.
        let mut h = Handle::from_mesh(&weighted(&spec, 500, 2)).unwrap();
        let mut labels = h.labels().clone();
        labels.points = m.labels.points.clone();
        labels.weights.iter_mut().for_each(|w| *w = 0.0);
        h.set_labels(&labels).unwrap();
        assert_eq!(tri_set(h.triangles()), cdt, "{}: after repairs", spec.name());
        assert!(h.hidden().is_empty());
    }
}

#[test]
fn check_reports_interior_regularity_apart_from_the_hull() {
    let m = generate(&DomainSpec::Named(Domain::LShape), 300, 0.3, 4).unwrap();
    let rep = check(&m);
    assert!(!rep.regular && !rep.hull_ok);
    assert!(rep.interior_regular && rep.constrained_regular && rep.non_regular_edges.is_empty());
}

/// Random moves of interior vertices (and weights): after every move, the handle equals a
/// fresh constrained build; a rejected move leaves it unchanged.
#[test]
fn handle_after_random_moves_equals_a_fresh_build() {
    let steps = common::scaled(40) as usize;
    for (spec, seed) in [(DomainSpec::Named(Domain::LShape), 5u64), (square_with_hole(), 6), (DomainSpec::Named(Domain::Disk), 7)] {
        let m = weighted(&spec, 300, seed);
        let mut h = Handle::from_mesh(&m).unwrap();
        let spacing = (spec.area() / 300.0).sqrt();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (mut ok, mut rejected, mut flips) = (0, 0, 0);
        for step in 0..steps {
            let before = tri_set(h.triangles());
            let old_labels = h.labels().clone();
            // Alternately: a few vertices by a lot, or every vertex by a little.
            let big = step % 2 == 0;
            let chosen: Vec<usize> = (0..h.n_vertices())
                .filter(|&v| !h.is_boundary(v) && (!big || rng.random_range(0.0..1.0) < 0.05))
                .collect();
            let moves: Vec<VertexMove> = chosen
                .into_iter()
                .map(|v| {
                    let r = if big { 0.6 } else { 0.05 } * spacing;
                    let p = old_labels.points[v];
                    VertexMove {
                        vertex: hotmesh::mesh::VertexId::new(v),
                        point: [p[0] + rng.random_range(-r..r), p[1] + rng.random_range(-r..r)],
                        weight: old_labels.weights[v] * rng.random_range(0.5..1.5),
                    }
                })
                .collect();
            match h.move_vertices(&moves) {
                Ok(rep) => {
                    ok += 1;
                    flips += rep.flips;
                    let f = fresh(&h);
                    assert_eq!(tri_set(h.triangles()), tri_set(f.triangles()), "{} step {step}", spec.name());
                    assert_eq!(h.hidden(), f.hidden());
                    let c = check(h.mesh());
                    assert!(c.constrained_regular, "{} step {step}: {c:?}", spec.name());
                }
                Err(_) => {
                    rejected += 1;
                    assert_eq!(h.labels(), &old_labels, "a rejected move restores the labels");
                    assert_eq!(tri_set(h.triangles()), before, "a rejected move restores the triangles");
                }
            }
        }
        assert!(ok > steps / 2, "{}: only {ok} of {steps} moves repaired ({rejected} rejected)", spec.name());
        assert!(flips > 0, "{}: the moves should need flips", spec.name());
        assert_eq!(h.flips(), flips);
    }
}

#[test]
fn moves_out_of_the_domain_are_typed_errors_and_change_nothing() {
    let m = weighted(&DomainSpec::Named(Domain::LShape), 300, 8);
    let mut h = Handle::from_mesh(&m).unwrap();
    let before = tri_set(h.triangles());
    let v = (0..h.n_vertices()).find(|&v| !h.is_boundary(v)).unwrap();
    // Into the missing quadrant of the L.
    let e = h.move_vertices(&[VertexMove { vertex: hotmesh::mesh::VertexId::new(v), point: [0.5, -0.5], weight: 0.0 }]).unwrap_err();
    assert!(matches!(e, RepairFailure::OutsideDomain { .. } | RepairFailure::Untangle(_) | RepairFailure::Unflippable(_)), "{e:?}");
    assert_eq!(tri_set(h.triangles()), before);
    let e = h.move_vertices(&[VertexMove { vertex: hotmesh::mesh::VertexId::new(v), point: [f64::NAN, 0.0], weight: 0.0 }]).unwrap_err();
    assert!(matches!(e, RepairFailure::NotFinite { .. }));
    let e = h.move_vertices(&[VertexMove { vertex: hotmesh::mesh::VertexId::new(10_000), point: [0.0, 0.0], weight: 0.0 }]).unwrap_err();
    assert!(matches!(e, RepairFailure::NoSuchVertex { .. }));
    // Far outside everything.
    let e = h.move_vertices(&[VertexMove { vertex: hotmesh::mesh::VertexId::new(v), point: [5.0, 5.0], weight: 0.0 }]).unwrap_err();
    assert!(!matches!(e, RepairFailure::NotFinite { .. }), "{e:?}");
    assert_eq!(tri_set(h.triangles()), before);
}

#[test]
fn a_move_that_flips_nothing_keeps_the_topology() {
    let m = weighted(&DomainSpec::Named(Domain::Square), 400, 9);
    let mut h = Handle::from_mesh(&m).unwrap();
    let t0 = Arc::clone(&h.mesh().topology);
    let mut labels = h.labels().clone();
    for (v, p) in labels.points.iter_mut().enumerate() {
        if !h.is_boundary(v) {
            p[0] += 1e-9;
        }
    }
    let rep = h.set_labels(&labels).unwrap();
    assert!(!rep.changed(), "{rep:?}");
    assert!(Arc::ptr_eq(&t0, &h.mesh().topology), "no flip, same topology");
    assert_eq!(h.mesh().labels, labels);
}

#[test]
fn boundary_rules_fix_corners_and_slide_along_segments() {
    let m = generate(&DomainSpec::Named(Domain::LShape), 400, 0.3, 10).unwrap();
    let fixed = BoundaryRules::classify(&m, BoundaryMode::Fixed);
    let slide = BoundaryRules::classify(&m, BoundaryMode::Slide);
    let b: BTreeSet<usize> = boundary_edges(&m).into_iter().flatten().collect();
    let corners = [[-1.0, -1.0], [0.0, -1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [-1.0, 1.0]];
    let mut sliding = 0;
    for v in 0..m.n_vertices() {
        let p = m.labels.points[v];
        match (b.contains(&v), fixed.rule(v), slide.rule(v)) {
            (false, BoundaryRule::Interior, BoundaryRule::Interior) => {}
            (true, BoundaryRule::Fixed { at }, s) => {
                assert_eq!(at, p);
                if corners.contains(&p) {
                    assert_eq!(s, BoundaryRule::Fixed { at: p }, "corner {p:?} is fixed");
                } else {
                    let BoundaryRule::Slide { from, to } = s else { panic!("{p:?} should slide: {s:?}") };
                    assert!(corners.contains(&from) && corners.contains(&to));
                    assert_eq!(orient2d(from, p, to), Ordering::Equal);
                    sliding += 1;
                }
            }
            other => panic!("vertex {v} at {p:?}: {other:?}"),
        }
        assert!(!slide.weight_free(v) || !b.contains(&v), "boundary weights are fixed");
    }
    assert!(sliding > 20);
    // Projections: fixed vertices do not move, sliding ones stay on their segment (exactly,
    // here: the L's sides are axis-parallel), interior ones are untouched.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..common::scaled(20) {
        for v in 0..m.n_vertices() {
            let p = m.labels.points[v];
            let q = [p[0] + rng.random_range(-0.3..0.3), p[1] + rng.random_range(-0.3..0.3)];
            assert_eq!(fixed.project(v, q), if b.contains(&v) { p } else { q });
            let s = slide.project(v, q);
            match slide.rule(v) {
                BoundaryRule::Interior => assert_eq!(s, q),
                BoundaryRule::Fixed { at } => assert_eq!(s, at),
                BoundaryRule::Slide { from, to } => {
                    assert_eq!(orient2d(from, s, to), Ordering::Equal, "{s:?} off {from:?}-{to:?}");
                    let inside = |k: usize| from[k].min(to[k]) <= s[k] && s[k] <= from[k].max(to[k]);
                    assert!(inside(0) && inside(1));
                    let d = slide.project_direction(v, [1.0, 1.0]);
                    assert_eq!(orient2d([0.0, 0.0], d, [to[0] - from[0], to[1] - from[1]]), Ordering::Equal);
                }
            }
        }
    }
}

#[test]
fn sliding_boundary_vertices_are_repaired_like_a_fresh_build() {
    let m = weighted(&DomainSpec::Named(Domain::LShape), 300, 12);
    let rules = BoundaryRules::classify(&m, BoundaryMode::Slide);
    let mut h = Handle::from_mesh(&m).unwrap();
    let spacing = (3.0f64 / 300.0).sqrt();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut ok = 0;
    for _ in 0..common::scaled(15) {
        let mut labels: Labels = h.labels().clone();
        for v in 0..labels.points.len() {
            let p = labels.points[v];
            let r = 0.2 * spacing;
            let q = [p[0] + rng.random_range(-r..r), p[1] + rng.random_range(-r..r)];
            labels.points[v] = rules.project(v, q);
        }
        if h.set_labels(&labels).is_ok() {
            ok += 1;
            let f = fresh(&h);
            assert_eq!(tri_set(h.triangles()), tri_set(f.triangles()));
            assert!(check(h.mesh()).constrained_regular);
        }
        for v in 0..labels.points.len() {
            if let BoundaryRule::Fixed { at } = rules.rule(v) {
                assert_eq!(h.labels().points[v], at, "fixed vertices do not move");
            }
        }
    }
    assert!(ok > 0);
}
