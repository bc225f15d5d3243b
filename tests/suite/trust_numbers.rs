//! No wrong number: every value `evaluate` reports lies within its stated bound of the exact
//! energy, at every precision, on the inputs where the old estimate failed (issue 12's table)
//! and on the thin-triangle generators; `auto` always reaches its target; the exact value is
//! correctly rounded.

use crate::common;
use crate::common::spec_strategy;

use hotmesh::energy::{
    energy, evaluate, evaluate_with, EnergySpec, Evaluated, Normalization, Parts, Precision, Star,
    AUTO_TARGET, VOUCH_TARGET,
};
use hotmesh::mesh::LabeledMesh;
use hotmesh::scalar::{Exact, Scalar};
use hotmesh::testmeshes::{thin_mesh, Thin};
use proptest::prelude::*;

/// The unit square (times `scale`) fanned from one interior apex.
fn fan(apex: [f64; 2], scale: f64) -> LabeledMesh {
    let p = |x: f64, y: f64| [x * scale, y * scale];
    LabeledMesh::from_arrays(
        &[p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0), p(apex[0], apex[1])],
        None,
        &[[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]],
    )
    .unwrap()
}

/// The unit square as two triangles, times `scale`.
fn square(scale: f64) -> LabeledMesh {
    LabeledMesh::from_arrays(
        &[[0.0, 0.0], [scale, 0.0], [scale, scale], [0.0, scale]],
        None,
        &[[0, 1, 2], [0, 2, 3]],
    )
    .unwrap()
}

/// `|value − exact| ≤ error_bound`, decided in rational arithmetic.
fn within_bound(e: &Evaluated, exact: &Exact) -> bool {
    if !e.error_bound.is_finite() {
        return true; // bounds nothing, claims nothing (and is never vouched for)
    }
    let err = (Exact::from_f64(e.value) - exact.clone()).abs_value();
    err <= Exact::from_f64(e.error_bound)
}

const LADDER: [Precision; 6] = [
    Precision::F64,
    Precision::Mpfr(64),
    Precision::Mpfr(128),
    Precision::Mpfr(256),
    Precision::Auto,
    Precision::Exact,
];

/// Every precision's value within its bound; `auto` and `exact` vouched for and right; a value
/// whose bound is within the vouching target really is that close.
fn check_every_precision(name: &str, mesh: &LabeledMesh, spec: &EnergySpec) -> Vec<(Precision, Evaluated)> {
    let exact = energy::<Exact>(mesh, spec).unwrap();
    let mut out = Vec::new();
    for p in LADDER {
        let e = evaluate(mesh, spec, p).unwrap();
        assert!(within_bound(&e, &exact), "{name} {spec} at {p}: {} is not within {:e} of {}", e.value, e.error_bound, exact.to_f64());
        if matches!(p, Precision::Auto | Precision::Exact) {
            assert!(e.relative_error_bound <= AUTO_TARGET, "{name} {spec} at {p}: relative bound {:e}", e.relative_error_bound);
        }
        if e.is_vouched(VOUCH_TARGET) && exact.to_f64() != 0.0 {
            let rel = ((e.value - exact.to_f64()) / exact.to_f64()).abs();
            assert!(rel <= VOUCH_TARGET, "{name} {spec} at {p}: vouched but off by {rel:e}");
        }
        out.push((p, e));
    }
    out
}

fn at(results: &[(Precision, Evaluated)], p: Precision) -> &Evaluated {
    &results.iter().find(|(q, _)| *q == p).unwrap().1
}

#[test]
fn table_square_fanned_to_a_cap_is_refused_in_f64() {
    let m = fan([0.5, 1e-12], 1.0);
    let r = check_every_precision("fan (0.5, 1e-12)", &m, &EnergySpec::formula(Star::Star1));
    assert!(!at(&r, Precision::F64).is_vouched(VOUCH_TARGET), "f64 was 0.2344 against 5.2e9");
}

#[test]
fn table_square_fanned_to_the_left_edge_is_refused_in_f64() {
    let m = fan([1e-12, 0.5], 1.0);
    let r = check_every_precision("fan (1e-12, 0.5)", &m, &EnergySpec::formula(Star::Star1));
    assert!(!at(&r, Precision::F64).is_vouched(VOUCH_TARGET), "f64 was 0 against 5.2e9");
}

#[test]
fn table_apex_at_1e_300_is_refused_at_mpfr_256() {
    let m = fan([1e-300, 0.5], 1.0);
    let r = check_every_precision("fan (1e-300, 0.5)", &m, &EnergySpec::formula(Star::Star1));
    assert!(!at(&r, Precision::Mpfr(256)).is_vouched(VOUCH_TARGET), "mpfr:256 was 0 against 5.2e297");
    assert_eq!(at(&r, Precision::Auto).precision, "exact");
}

#[test]
fn table_star2_at_mpfr_64_has_no_wrong_sign() {
    let m = fan([0.3, 1e-12], 1.0);
    let spec = EnergySpec::formula(Star::Star2);
    let r = check_every_precision("fan (0.3, 1e-12)", &m, &spec);
    let e = at(&r, Precision::Mpfr(64));
    let exact = energy::<Exact>(&m, &spec).unwrap().to_f64();
    // It printed -1.76e13 with an "8%" estimate; now it is either right or unvouched.
    assert!(!e.is_vouched(VOUCH_TARGET) || e.value.signum() == exact.signum());
}

#[test]
fn table_square_at_1e150_theory_area2_escalates_past_overflow() {
    let m = square(1e150);
    let spec = EnergySpec::theory(Star::Star1).normalized(Normalization::Area2);
    let r = check_every_precision("square 1e150", &m, &spec);
    assert!(!at(&r, Precision::F64).is_vouched(VOUCH_TARGET), "f64 printed 0 against 8/3");
    let exact = energy::<Exact>(&m, &spec).unwrap();
    assert_eq!(at(&r, Precision::Auto).value, exact.to_f64());
}

#[test]
fn per_triangle_parts_carry_bounds_that_hold() {
    let m = fan([0.5, 1e-12], 1.0);
    let spec = EnergySpec::formula(Star::Star1);
    let exact = hotmesh::energy::breakdown::<Exact>(&m, &spec).unwrap();
    for p in [Precision::F64, Precision::Mpfr(256), Precision::Auto] {
        let e = evaluate(&m, &spec, p).unwrap();
        for (t, q) in exact.per_triangle.iter().enumerate() {
            let part = Evaluated { value: e.per_triangle[t], error_bound: e.per_triangle_bound[t], ..e.clone() };
            assert!(within_bound(&part, q), "{p}: triangle {t}: {} vs {} (bound {:e})", e.per_triangle[t], q.to_f64(), e.per_triangle_bound[t]);
        }
    }
}

/// Asking for the total alone (what `hotmesh energy` does without `--per-triangle`) changes
/// nothing but the parts: the same value bits, bound and worst triangle at every precision, on a
/// mesh with a cap whose bound dominates, under a spec the f64 signed-formula pass takes and one
/// it leaves to the visit.
#[test]
fn the_total_alone_is_the_same_report_without_parts() {
    let m = fan([0.5, 1e-9], 1.0);
    for spec in [EnergySpec::formula(Star::Star1), EnergySpec::theory(Star::Star0).normalized(Normalization::Area)] {
        for p in [Precision::F64, Precision::Mpfr(128), Precision::Exact, Precision::Auto] {
            let (all, total) = (evaluate(&m, &spec, p).unwrap(), evaluate_with(&m, &spec, p, Parts::Total).unwrap());
            assert_eq!(all.per_triangle.len(), m.n_triangles());
            assert!(total.per_triangle.is_empty() && total.per_triangle_bound.is_empty(), "{p}: parts were kept");
            assert_eq!(total.value.to_bits(), all.value.to_bits(), "{spec} at {p}");
            assert_eq!(total.error_bound.to_bits(), all.error_bound.to_bits(), "{spec} at {p}");
            assert_eq!(total.worst_triangle, all.worst_triangle, "{spec} at {p}");
            assert!(total.worst_triangle.is_some(), "{spec} at {p}");
        }
    }
}

#[test]
fn mpfr_below_64_bits_is_an_error() {
    for bits in [0, 1, 53, 63] {
        assert!(format!("mpfr:{bits}").parse::<Precision>().is_err(), "mpfr:{bits} was accepted");
    }
    assert_eq!("mpfr:64".parse::<Precision>().unwrap(), Precision::Mpfr(64));
}

/// The f64 nearest to `q` (ties either way): no neighbour is closer.
fn is_nearest(f: f64, q: &Exact) -> bool {
    let d = |x: f64| (Exact::from_f64(x) - q.clone()).abs_value();
    let here = d(f);
    let up = f64::from_bits(f.to_bits() + 1);
    let down = f64::from_bits(f.to_bits() - 1);
    [up, down].iter().all(|&n| !n.is_finite() || d(n) >= here)
}

#[test]
fn exact_values_are_correctly_rounded() {
    let mut checked = 0;
    for seed in 0..common::scaled(40) {
        let m = thin_mesh(seed, Thin::ALL[seed as usize % 3], 1e-3, 0.5).expect("valid thin-mesh parameters");
        for star in Star::ALL {
            let q = energy::<Exact>(&m, &EnergySpec::formula(star)).unwrap();
            let e = evaluate(&m, &EnergySpec::formula(star), Precision::Exact).unwrap();
            assert!(is_nearest(e.value, &q), "seed {seed} {star:?}: {} is not the nearest f64 to {}", e.value, q.to_fraction_string());
            checked += 1;
        }
    }
    // Ratios with a tie-free but truncation-sensitive last bit: 1/3 and 2/3 round differently
    // under truncation and nearest.
    assert!(is_nearest(Exact::ratio(2, 3).to_f64(), &Exact::ratio(2, 3)));
    assert!(is_nearest(Exact::ratio(-2, 3).to_f64(), &Exact::ratio(-2, 3)));
    // The subnormal range rounds at its own grid.
    let tiny = Exact::from_f64(f64::from_bits(3)) * Exact::ratio(1, 2);
    assert!(is_nearest(tiny.to_f64(), &tiny));
    assert!(checked > 0);
}

proptest! {
    #![proptest_config(common::config(24))]

    /// The bound holds against exact on caps, needles and slivers down to δ = 1e-14, for every
    /// energy and every precision of the ladder.
    #[test]
    fn bound_holds_on_thin_triangles_at_every_precision(
        seed in 0u64..1_000_000, kind in 0usize..3, log_delta in -14.0f64..-1.0,
        spec in spec_strategy(), ws in 0.0f64..2.0,
    ) {
        let m = thin_mesh(seed, Thin::ALL[kind], 10f64.powf(log_delta), ws).expect("valid thin-mesh parameters");
        check_every_precision("thin", &m, &spec);
    }
}

/// Issue 28: `energy::<f64>` on coordinates near 1e200 returned `Ok(NaN)`; it is an overflow
/// error, while MPFR and exact compute the same energy. `Precision::Mpfr(10)` ran at 64 bits and
/// `Mpfr(100000)` at 4096, silently; both are errors, as the parser says.
#[test]
fn overflow_and_unsupported_precisions_are_errors() {
    use hotmesh::energy::{energy, evaluate, EnergyError, EnergySpec, Precision, Star};
    use hotmesh::mesh::LabeledMesh;
    use hotmesh::scalar::{Exact, Mpfr256, Scalar};
    let s = 1e200;
    let pts = [[0.0, 0.0], [s, 0.0], [0.3 * s, 0.8 * s]];
    let m = LabeledMesh::from_arrays(&pts, None, &[[0, 1, 2]]).unwrap();
    let spec = EnergySpec::formula(Star::Star1);
    assert!(matches!(energy::<f64>(&m, &spec), Err(EnergyError::Overflow { .. })), "{:?}", energy::<f64>(&m, &spec));
    let big = energy::<Mpfr256>(&m, &spec).unwrap();
    let exact = energy::<Exact>(&m, &spec).unwrap();
    assert!(big.0.is_finite() && exact.to_f64().is_infinite());
    for bits in [10, 63, 4097, 100_000] {
        assert_eq!(evaluate(&m, &spec, Precision::Mpfr(bits)).unwrap_err(), EnergyError::UnsupportedPrecision { bits });
    }
    let unit = LabeledMesh::from_arrays(&[[0.0, 0.0], [1.0, 0.0], [0.3, 0.8]], None, &[[0, 1, 2]]).unwrap();
    assert!(evaluate(&unit, &spec, Precision::Mpfr(64)).is_ok() && evaluate(&unit, &spec, Precision::Mpfr(4096)).is_ok());
}

/// Issue 28: a mesh's Debug is its points, weights and triangles, not the topology's tables.
#[test]
fn a_mesh_debugs_as_its_labels_and_triangles() {
    let m = hotmesh::mesh::LabeledMesh::from_arrays(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], Some(&[0.0, 0.5, 0.0]), &[[0, 1, 2]]).unwrap();
    let text = format!("{m:?}");
    assert_eq!(text, "LabeledMesh { points: [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], weights: [0.0, 0.5, 0.0], triangles: [[0, 1, 2]] }");
    assert!(format!("{m:#?}").lines().count() < 40);
}
