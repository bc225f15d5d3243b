//! Sizing fields (issue 25, part 2): on a graded mesh every method that has a sizing keeps the
//! grading (the vertex count near the refined corner within 10% of the input's), and the
//! classical unweighted Lloyd does not — so the check can fail, and sizing is what passes it.

use hotmesh::dec::Domain;
use hotmesh::energy::{EnergySpec, Star};
use hotmesh::mesh::LabeledMesh;
use hotmesh::optimize::graded::graded_domain;
use hotmesh::optimize::sizing::Sizing;
use hotmesh::optimize::{run_method, Method, MethodOptions};

fn near_corner(m: &LabeledMesh, r: f64) -> usize {
    m.labels.points.iter().filter(|p| p[0].hypot(p[1]) < r).count()
}

#[test]
fn every_method_keeps_the_grading_of_a_graded_l_shape() {
    let input = graded_domain(Domain::Lshape, 1200, 6.0, 3).unwrap();
    assert!((1100..1300).contains(&input.n_vertices()), "{}", input.n_vertices());
    let r = 0.2;
    let before = near_corner(&input, r);
    // Graded: the disk of radius 0.2 (1/60 of the L's area) holds far more than 1/60 of the vertices.
    assert!(
        before as f64 > 4.0 * input.n_vertices() as f64 / 60.0,
        "{before} of {}",
        input.n_vertices()
    );
    let run = |method: Method, sizing: Sizing| {
        let mut o = MethodOptions::new(method, EnergySpec::formula(Star::Star1));
        o.iters = 40;
        o.smooth.iters = 80;
        o.smooth.sizing = sizing;
        let out = run_method(&input, &o, &mut |_| {}).unwrap();
        assert_eq!(out.mesh.n_vertices(), input.n_vertices());
        near_corner(&out.mesh, r)
    };
    for method in [Method::Lloyd, Method::Odt, Method::Hot, Method::Nsh] {
        let after = run(method, Sizing::Input);
        assert!(
            (after as f64 - before as f64).abs() <= 0.1 * before as f64,
            "{}: {before} vertices within {r} of the corner before, {after} after",
            method.name()
        );
    }
    let uniform = run(Method::Lloyd, Sizing::Uniform);
    assert!((uniform as f64) < 0.8 * before as f64, "uniform Lloyd: {before} -> {uniform}");
}
