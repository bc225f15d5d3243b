//! `--precision auto`: f64 where f64 is right, escalation where it is not (issue 7).

use hotmesh::energy::{energy, evaluate, EnergySpec, Precision, Star, AUTO_TARGET};
use hotmesh::mesh::LabeledMesh;
use hotmesh::scalar::{Exact, Scalar};

fn sliver(height: f64) -> LabeledMesh {
    LabeledMesh::from_arrays(
        &[[0.0, 0.0], [1.0, 0.0], [0.5 + 1e-7, height]],
        Some(&[0.01, 0.0, 0.003]),
        &[[0, 1, 2]],
    )
    .unwrap()
}

fn rel(a: f64, exact: &Exact) -> f64 {
    ((a - exact.to_f64()) / exact.to_f64()).abs()
}

#[test]
fn well_conditioned_meshes_stay_in_f64() {
    let m = hotmesh::testmeshes::jittered_grid(1, 8, 8, 0.2, 0.01);
    let e = evaluate(&m, &EnergySpec::formula(Star::Star1), Precision::Auto).unwrap();
    assert_eq!(e.precision, "f64");
    assert!(e.relative_error_estimate <= AUTO_TARGET);
}

#[test]
fn slivers_escalate_and_are_right() {
    let spec = EnergySpec::formula(Star::Star1);
    let mut escalated = 0;
    for &h in &[1e-9, 1e-12, 1e-15] {
        let m = sliver(h);
        let exact = energy::<Exact>(&m, &spec).unwrap();
        let f = evaluate(&m, &spec, Precision::F64).unwrap();
        let auto = evaluate(&m, &spec, Precision::Auto).unwrap();
        eprintln!(
            "height {h:e}: f64 rel. error {:.1e}, auto used {} with rel. error {:.1e}",
            rel(f.value, &exact),
            auto.precision,
            rel(auto.value, &exact)
        );
        assert!(
            rel(auto.value, &exact) <= AUTO_TARGET,
            "auto is wrong at height {h:e}"
        );
        if auto.precision != "f64" {
            escalated += 1;
        }
    }
    // f64 itself is wrong on the thinnest sliver, so auto must have escalated there at least.
    let m = sliver(1e-15);
    let exact = energy::<Exact>(&m, &spec).unwrap();
    assert!(rel(evaluate(&m, &spec, Precision::F64).unwrap().value, &exact) > AUTO_TARGET);
    assert!(escalated >= 1);
}

#[test]
fn precision_names_parse() {
    assert_eq!("f64".parse::<Precision>().unwrap(), Precision::F64);
    assert_eq!(
        "mpfr:256".parse::<Precision>().unwrap(),
        Precision::Mpfr(256)
    );
    assert_eq!(
        "mpfr:100".parse::<Precision>().unwrap(),
        Precision::Mpfr(128)
    );
    assert!("mpfr:99999".parse::<Precision>().is_err());
    assert!("double".parse::<Precision>().is_err());
}

/// On small meshes, where the static filter's bound is loosest, an `f64` evaluation reports the
/// tighter of it and the running bound (issue 28: Figure 5.1's static bound is 36× the running
/// one), and the value is still within the bound of the exact energy.
#[test]
fn f64_reports_the_tighter_bound_on_small_meshes() {
    use hotmesh::energy::{Bounded, Rounding};
    let spec = EnergySpec::formula(Star::Star1);
    for m in [hotmesh::testmeshes::fig51(), hotmesh::testmeshes::random_delaunay(183, 100, 1e-4).unwrap()] {
        let reported = evaluate(&m, &spec, Precision::F64).unwrap();
        let running: Bounded<f64> = energy(&m, &spec).unwrap();
        let fast = <f64 as Rounding>::bounded_parts(&m, &spec, false).unwrap();
        let tighter = running.f64_error_bound().min(fast.total.f64_error_bound());
        assert_eq!(reported.error_bound, tighter);
        assert_eq!(reported.condition, reported.relative_error_bound / f64::EPSILON);
        let exact: Exact = energy(&m, &spec).unwrap();
        assert!((reported.value - exact.to_f64()).abs() <= reported.error_bound);
    }
}
