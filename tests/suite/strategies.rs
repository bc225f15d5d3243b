//! The public strategies (`hotmesh::strategies`, feature `proptest`) generate what they say and
//! shrink: a property that fails for meshes of five or more vertices is reduced to a mesh of
//! exactly five, and one that fails below some thickness to a triangle near the range's thick
//! end.

use crate::common;
use hotmesh::energy::{evaluate, Precision};
use hotmesh::strategies::{delaunay_mesh, energy_spec, regular_mesh, thin_triangle_mesh};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::{TestCaseError, TestError, TestRunner};

fn runner() -> TestRunner {
    TestRunner::new_with_rng(proptest::test_runner::Config { cases: 64, failure_persistence: None, ..Default::default() }, proptest::test_runner::TestRng::deterministic_rng(proptest::test_runner::RngAlgorithm::ChaCha))
}

#[test]
fn a_failing_mesh_property_shrinks_to_the_smallest_counterexample() {
    let result = runner().run(&delaunay_mesh(3..40, 0.2), |m| {
        if m.n_vertices() >= 5 { Err(TestCaseError::fail("five or more vertices")) } else { Ok(()) }
    });
    match result {
        Err(TestError::Fail(_, m)) => assert_eq!(m.n_vertices(), 5, "shrunk to {} vertices", m.n_vertices()),
        other => panic!("the property should fail: {other:?}"),
    }
}

#[test]
fn a_failing_thin_triangle_property_shrinks_toward_the_thick_end() {
    // Fails whenever the thinnest triangle is thinner than 1e-3 of the unit size (the range is
    // 1e-6 .. 1): the minimal counterexample is just under 1e-3, not near 1e-6.
    let thinnest = |m: &hotmesh::mesh::LabeledMesh| {
        m.topology.triangle_ids().map(|t| m.doubled_signed_area(t).abs()).fold(f64::INFINITY, f64::min)
    };
    let result = runner().run(&thin_triangle_mesh(-6.0..0.0), |m| {
        if thinnest(&m) < 1e-3 { Err(TestCaseError::fail("thin")) } else { Ok(()) }
    });
    match result {
        Err(TestError::Fail(_, m)) => {
            let t = thinnest(&m);
            assert!(t < 1e-3 && t > 1e-5, "shrunk to a triangle of doubled area {t:e}");
        }
        other => panic!("the property should fail: {other:?}"),
    }
}

#[test]
fn generated_meshes_and_specs_are_valid_and_vouched_for() {
    let mut runner = runner();
    let strategy = (delaunay_mesh(3..30, 0.3), energy_spec());
    for _ in 0..common::scaled(32) {
        let (mesh, spec) = strategy.new_tree(&mut runner).unwrap().current();
        assert!(mesh.zero_area_triangles().is_empty());
        assert!(mesh.labels.weights.iter().all(|w| w.abs() <= 0.3));
        let e = evaluate(&mesh, &spec, Precision::F64).unwrap();
        assert!(e.error_bound.is_finite(), "{spec}: no finite bound");
    }
}

/// Issue 28: `regular_mesh` gives regular meshes (checked exactly), and `delaunay_mesh`, as its
/// documentation now says, does not in general once weights are attached: both found here.
#[test]
fn regular_mesh_is_regular_and_delaunay_mesh_with_weights_need_not_be() {
    let mut r = runner();
    r.run(&regular_mesh(3..40, 0.3), |m| {
        let c = hotmesh::regular::check(&m);
        if c.regular { Ok(()) } else { Err(TestCaseError::fail(format!("not regular: {c:?}"))) }
    })
    .unwrap();
    // The weighted Delaunay meshes: some draw is not regular (a witness found by the runner).
    let found = runner().run(&delaunay_mesh(3..40, 0.3), |m| {
        if hotmesh::regular::check(&m).regular { Ok(()) } else { Err(TestCaseError::fail("not regular")) }
    });
    assert!(matches!(found, Err(TestError::Fail(..))), "every weighted Delaunay mesh drawn was regular: {found:?}");
}
