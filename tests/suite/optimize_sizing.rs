//! Sizing fields (issue 25, part 2): on a graded mesh every method that has a sizing keeps the
//! grading (the vertex count near the refined corner within 10% of the input's), and the
//! classical unweighted Lloyd does not — so the check can fail, and sizing is what passes it.

use hotmesh::dec::Domain;
use hotmesh::energy::{EnergySpec, Star};
use hotmesh::mesh::LabeledMesh;
use hotmesh::optimize::graded::graded_domain;
use hotmesh::optimize::sizing::Sizing;
use hotmesh::optimize::{optimize, Method, MethodOptions};

fn near_corner(m: &LabeledMesh, r: f64) -> usize {
    m.labels.points.iter().filter(|p| p[0].hypot(p[1]) < r).count()
}

#[test]
fn every_method_keeps_the_grading_of_a_graded_l_shape() {
    let input = graded_domain(Domain::LShape, 1200, 6.0, 3).unwrap();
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
        let out = optimize(&input, &o, &mut |_| {}).unwrap();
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

/// nsh's cold start (a ★0 stage, then ★1) never wrecks a mesh. With the signed boundary policy
/// ★0-HOT is unbounded below on an L-shape — on this graded L, 40 iterations of it reach about
/// −2.5e3 with a 5e-9° triangle — so the stage uses the positive-only policy and is kept only
/// when the ★1 objective there is positive and no higher than at the input; and a descent that
/// runs a positive energy to zero or below is refused (`OptimizeError::Runaway`).
#[test]
fn nsh_cold_start_on_a_graded_l_ends_below_its_input_with_sound_triangles() {
    let input = graded_domain(Domain::LShape, 1200, 6.0, 3).unwrap();
    // The witness that a guard is needed: a plain descent of signed ★0 runs the energy below
    // zero, and the run is refused instead of written.
    let mut o = MethodOptions::new(Method::Nsh, EnergySpec::formula(Star::Star0));
    o.iters = 40;
    o.nsh_start = hotmesh::optimize::NshStart::Input;
    o.smooth.sizing = Sizing::Uniform;
    match optimize(&input, &o, &mut |_| {}) {
        Err(hotmesh::optimize::OptimizeError::Runaway { initial, last, .. }) => assert!(initial > 0.0 && last <= 0.0),
        other => panic!("signed ★0 on a graded L: expected a refused runaway, got {:?}", other.map(|r| r.final_energy)),
    }
    for sizing in [Sizing::Uniform, Sizing::Input] {
        let mut o = MethodOptions::new(Method::Nsh, EnergySpec::formula(Star::Star1));
        o.iters = 60;
        o.nsh_start = hotmesh::optimize::NshStart::Input;
        o.smooth.sizing = sizing.clone();
        let r = optimize(&input, &o, &mut |_| {}).unwrap();
        let a = hotmesh::optimize::log::angles(&r.mesh);
        let (lo, inverted) = (a.min_deg - a.min_bound, a.inverted);
        assert!(r.final_energy > 0.0 && r.final_energy < r.initial_energy, "{sizing:?}: {} -> {}", r.initial_energy, r.final_energy);
        assert!(lo > 5.0 && inverted == 0, "{sizing:?}: min angle {lo}°, {inverted} inverted");
    }
}
