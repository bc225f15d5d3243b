//! SPEC §3 reference values: exact with the rational backend, to 1e-14 in f64.

use hotmesh::energy::{breakdown, energy, EnergySpec, Normalization, Star};
use hotmesh::scalar::{Exact, Mpfr256, Scalar};
use hotmesh::testmeshes::{equilateral_triangle, fig51, unit_right_triangle};

fn f(star: Star) -> EnergySpec {
    EnergySpec::formula(star)
}

fn assert_rel(got: f64, want: f64, tol: f64) {
    assert!(((got - want) / want).abs() <= tol, "got {got}, want {want}");
}

#[test]
fn unit_right_triangle_exact() {
    let m = unit_right_triangle();
    let want = [Exact::ratio(1, 12), Exact::ratio(1, 6), Exact::ratio(1, 12)];
    for (star, want) in Star::ALL.into_iter().zip(want) {
        assert_eq!(energy::<Exact>(&m, &f(star)).unwrap(), want, "{star:?}");
        assert_rel(energy::<f64>(&m, &f(star)).unwrap(), want.to_f64(), 1e-14);
    }
}

#[test]
fn equilateral_triangle_f64_and_mpfr() {
    let m = equilateral_triangle();
    let s3 = 3f64.sqrt();
    let want = [5.0 * s3 / 144.0, s3 / 18.0, s3 / 48.0];
    for (star, want) in Star::ALL.into_iter().zip(want) {
        assert_rel(energy::<f64>(&m, &f(star)).unwrap(), want, 1e-14);
        // The apex is rounded to f64, so MPFR agrees with the closed form to f64 input rounding.
        assert_rel(
            energy::<Mpfr256>(&m, &f(star)).unwrap().to_f64(),
            want,
            1e-14,
        );
    }
}

#[test]
fn figure_5_1_formula_values_exact() {
    let m = fig51();
    let want = [
        Exact::ratio(-7547, 16),
        Exact::ratio(8187, 8),
        Exact::ratio(23921, 16),
    ];
    for (star, want) in Star::ALL.into_iter().zip(want) {
        assert_eq!(energy::<Exact>(&m, &f(star)).unwrap(), want, "{star:?}");
        assert_rel(energy::<f64>(&m, &f(star)).unwrap(), want.to_f64(), 1e-14);
    }
}

#[test]
fn figure_5_1_theory_value_exact() {
    let m = fig51();
    let t1 = energy::<Exact>(&m, &EnergySpec::theory(Star::Star1)).unwrap();
    assert_eq!(t1, Exact::ratio(1258787, 8));
}

#[test]
fn figure_5_1_hot_bar_exact() {
    let m = fig51();
    let spec = f(Star::Star1).normalized(Normalization::Area2);
    // 1012.0859375 = 259094 / 256.
    assert_eq!(
        energy::<Exact>(&m, &spec).unwrap(),
        Exact::ratio(259094, 256)
    );
    assert_eq!(energy::<f64>(&m, &spec).unwrap(), 1012.0859375);
}

#[test]
fn breakdowns_sum_to_the_total() {
    let m = fig51();
    for spec in [
        f(Star::Star0),
        EnergySpec::theory(Star::Star1),
        f(Star::Star2).normalized(Normalization::Area),
    ] {
        let b = breakdown::<Exact>(&m, &spec).unwrap();
        let by_tri = b
            .per_triangle
            .iter()
            .cloned()
            .fold(Exact::zero(), |a, x| a + x);
        let by_edge = b.per_edge.iter().cloned().fold(Exact::zero(), |a, x| a + x);
        assert_eq!(by_tri, b.total);
        assert_eq!(by_edge, b.total);
        assert_eq!(b.total, energy::<Exact>(&m, &spec).unwrap());
    }
}

#[test]
fn sb_energy_of_the_unit_right_triangle() {
    use hotmesh::energy::{sb_energy, SbSpec};
    // c = (1/2, 1/2), centroid (1/3, 1/3): |c - g|² = 1/18; a = 1/2.
    let m = unit_right_triangle();
    let sb = |area_power, dist_power| sb_energy::<Exact>(&m, &SbSpec { area_power, dist_power }).unwrap();
    assert_eq!(sb(1, 2), Exact::ratio(1, 36));
    assert_eq!(sb(0, 4), Exact::ratio(1, 324));
    assert_eq!(sb(-2, 2), Exact::ratio(4, 18));
    assert!(sb_energy::<f64>(&m, &SbSpec { area_power: 1, dist_power: 3 }).is_err());
}
