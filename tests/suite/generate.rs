//! `generate`: valid constrained Delaunay meshes of all four domain kinds, with the requested
//! vertex count within 5%.

use crate::common;

use hotmesh::generate::{generate, Domain, DomainSpec, GenerateError, PolygonDomain};
use hotmesh::mesh::LabeledMesh;
use hotmesh::predicates::orient2d;
use std::cmp::Ordering;

fn square_with_hole() -> DomainSpec {
    let d = PolygonDomain::parse("0 0\n3 0\n3 3\n0 3\nhole\n1 1\n2 1\n2 2\n1 2\n", "hole.poly").unwrap();
    DomainSpec::Polygon(d)
}

fn all_domains() -> Vec<(DomainSpec, usize)> {
    // (domain, number of holes)
    vec![(DomainSpec::Named(Domain::Square), 0), (DomainSpec::Named(Domain::Disk), 0), (DomainSpec::Named(Domain::LShape), 0), (square_with_hole(), 1)]
}

fn triangle_area(m: &LabeledMesh, t: [usize; 3]) -> f64 {
    let [a, b, c] = t.map(|v| m.labels.points[v]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))
}

/// Every check a generated mesh must pass; `boundary_on` says whether a point lies on the
/// domain's boundary.
fn assert_valid(m: &LabeledMesh, holes: usize, n: usize, polygon_area: f64, what: &str) {
    let got = m.n_vertices();
    assert!(got.abs_diff(n) * 20 <= n, "{what}: {got} vertices for {n} requested");
    let tris: Vec<[usize; 3]> = m.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect();
    for &t in &tris {
        let [a, b, c] = t.map(|v| m.labels.points[v]);
        assert_eq!(orient2d(a, b, c), Ordering::Greater, "{what}: triangle {t:?} not counter-clockwise");
    }
    assert!(m.topology.unreferenced_vertices().is_empty(), "{what}: unreferenced vertices");
    assert_eq!(m.topology.euler_characteristic(), 1 - holes as i64, "{what}: not a disk with {holes} holes");
    let area: f64 = tris.iter().map(|&t| triangle_area(m, t)).sum();
    assert!((area - polygon_area).abs() <= 1e-9 * polygon_area, "{what}: area {area} vs {polygon_area}");
    // Constrained Delaunay: every interior edge locally Delaunay (exact, zero weights).
    let rep = hotmesh::regular::check(m);
    assert!(rep.non_regular_edges.is_empty(), "{what}: non-Delaunay edges {:?}", rep.non_regular_edges);
    assert!(rep.inverted_triangles.is_empty());
}

#[test]
fn all_four_domains_are_valid_with_the_requested_count() {
    for (spec, holes) in all_domains() {
        let h = (2.0 * spec.area() / (3f64.sqrt() * 600.0)).sqrt();
        let polygon_area = spec.polygon(h).area();
        for (n, jitter) in [(600, 0.0), (600, 0.4), (150, 0.2)] {
            let m = generate(&spec, n, jitter, 7).unwrap();
            let pa = if matches!(spec, DomainSpec::Named(Domain::Disk)) {
                spec.polygon((2.0 * spec.area() / (3f64.sqrt() * n as f64)).sqrt()).area()
            } else {
                polygon_area
            };
            assert_valid(&m, holes, n, pa, &format!("{} n={n} jitter={jitter}", spec.name()));
        }
    }
}

#[test]
fn larger_counts_stay_within_5_percent() {
    let n = 5000 * common::scale() as usize;
    for (spec, _) in all_domains() {
        let m = generate(&spec, n, 0.3, 1).unwrap();
        assert!(m.n_vertices().abs_diff(n) * 20 <= n, "{}: {}", spec.name(), m.n_vertices());
    }
}

#[test]
fn boundary_is_the_domain_boundary() {
    // L-shape: every boundary edge lies on one of the six sides, and the re-entrant corner
    // (0, 0) is a vertex.
    let m = generate(&DomainSpec::Named(Domain::LShape), 800, 0.3, 3).unwrap();
    let on_side = |p: [f64; 2]| {
        let (x, y) = (p[0], p[1]);
        (x == -1.0 || y == 1.0) && x.abs() <= 1.0 && y.abs() <= 1.0
            || (y == -1.0 && (-1.0..=0.0).contains(&x))
            || (x == 0.0 && (-1.0..=0.0).contains(&y))
            || (y == 0.0 && (0.0..=1.0).contains(&x))
            || (x == 1.0 && (0.0..=1.0).contains(&y))
    };
    let mut corner = false;
    for e in m.topology.boundary_edges() {
        for v in m.topology.edge(e) {
            let p = m.labels.points[v.index()];
            assert!(on_side(p), "boundary vertex {p:?} off the L-shape's sides");
            corner |= p == [0.0, 0.0];
        }
    }
    assert!(corner, "the re-entrant corner is a vertex");
}

#[test]
fn seeds_name_meshes() {
    let a = generate(&DomainSpec::Named(Domain::Square), 300, 0.3, 5).unwrap();
    let b = generate(&DomainSpec::Named(Domain::Square), 300, 0.3, 5).unwrap();
    let c = generate(&DomainSpec::Named(Domain::Square), 300, 0.3, 6).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.labels.points, c.labels.points);
}

#[test]
fn bad_requests_are_errors() {
    assert!(matches!(generate(&DomainSpec::Named(Domain::Square), 5, 0.0, 0), Err(GenerateError::TooFew { .. })));
    assert!(matches!(generate(&DomainSpec::Named(Domain::Square), 100, 1.5, 0), Err(GenerateError::Jitter(_))));
    assert!(matches!(generate(&DomainSpec::Named(Domain::Square), 100, f64::NAN, 0), Err(GenerateError::Jitter(_))));
}

/// One domain type (issue 28): a named domain is the same shape for `generate` and for the
/// refinement studies: the same rings (the disk's as fine as each asks: generate's spacing rule
/// against the studies' 64-gon floor, every corner on the unit circle), and an area that is
/// the polygon's.
#[test]
fn a_named_domain_is_one_shape_everywhere() {
    for d in Domain::ALL {
        for h in [0.05, 0.3] {
            let generated: Vec<Vec<[f64; 2]>> = d.polygon(h).rings().cloned().collect();
            let studied = d.study_rings(h);
            if d == Domain::Disk {
                for ring in generated.iter().chain(&studied) {
                    assert!(ring.iter().all(|p| (p[0].hypot(p[1]) - 1.0).abs() < 1e-15));
                }
                assert!(studied[0].len() >= 64 && studied[0].len() >= generated[0].len());
            } else {
                assert_eq!(generated, studied, "{d}");
                let polygon_area = d.polygon(h).area();
                assert!((polygon_area - d.area()).abs() < 1e-12, "{d}: {polygon_area} against {}", d.area());
            }
        }
    }
}
