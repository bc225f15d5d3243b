//! The `Scalar` backends' laws (quickcheck): field identities within each backend's rounding,
//! and the same signs and comparisons across backends.

use hotmesh::energy::{energy, EnergySpec, LocalTerms, Star};
use hotmesh::scalar::{Exact, Fwd, Mpfr256, Scalar};
use num_dual::{Dual64, DualSVec64};
use quickcheck::{quickcheck, TestResult};
use std::cmp::Ordering;

fn ok(x: f64) -> bool {
    x.is_finite() && x.abs() < 1e100 && (x == 0.0 || x.abs() > 1e-100)
}

/// `(a + b) c - (a c + b c)` and `a (1/a) - 1` in backend S, relative to the operands' size.
fn field_defects<S: Scalar>(a: f64, b: f64, c: f64) -> (f64, f64) {
    let (sa, sb, sc) = (S::from_f64(a), S::from_f64(b), S::from_f64(c));
    let dist = (sa.clone() + sb.clone()) * sc.clone() - (sa.clone() * sc.clone() + sb * sc);
    let scale = (a.abs() + b.abs()) * c.abs();
    let inv = sa.clone() * (S::one() / sa) - S::one();
    (dist.to_f64().abs() / scale.max(f64::MIN_POSITIVE), inv.to_f64().abs())
}

quickcheck! {
    fn distributivity_and_inverses(a: f64, b: f64, c: f64) -> TestResult {
        if !(ok(a) && ok(b) && ok(c)) || a == 0.0 {
            return TestResult::discard();
        }
        let (d_exact, i_exact) = field_defects::<Exact>(a, b, c);
        let (d_mpfr, i_mpfr) = field_defects::<Mpfr256>(a, b, c);
        let (d_f64, i_f64) = field_defects::<f64>(a, b, c);
        let (d_dual, _) = field_defects::<Dual64>(a, b, c);
        TestResult::from_bool(
            d_exact == 0.0 && i_exact == 0.0
                && d_mpfr <= 1e-75 && i_mpfr <= 1e-75
                && d_f64 <= 4.0 * f64::EPSILON && i_f64 <= 2.0 * f64::EPSILON
                && d_dual == d_f64,
        )
    }

    /// Signs of differences: exact and MPFR-256 agree always (the difference of two f64 is exact
    /// in 256 bits); f64 agrees whenever it is not zero by rounding.
    fn signs_agree_across_backends(a: f64, b: f64, c: f64) -> TestResult {
        if !(ok(a) && ok(b) && ok(c)) {
            return TestResult::discard();
        }
        let e = Exact::from_f64(a) * Exact::from_f64(b) - Exact::from_f64(c);
        let m = Mpfr256::from_f64(a) * Mpfr256::from_f64(b) - Mpfr256::from_f64(c);
        let f = a * b - c;
        let f64_ok = Scalar::sign(&f) == e.sign() || (f - 0.0).abs() <= 2.0 * f64::EPSILON * (a * b).abs().max(c.abs());
        TestResult::from_bool(e.sign() == m.sign() && f64_ok && Fwd::<Exact, 2>::from_f64(a).sign() == Exact::from_f64(a).sign())
    }

    /// The real part of a dual evaluation is the f64 evaluation to rounding (num-dual computes
    /// quotients through reciprocals, so not bit for bit).
    fn dual_real_part_is_the_f64_value(seed: u64) -> bool {
        let mesh = hotmesh::testmeshes::random_abstract(seed, 6, 0.2, 0.05);
        let t = mesh.topology.triangle_ids().next().unwrap();
        let tri = mesh.topology.triangle(t);
        let x = tri.map(|v| mesh.point(v));
        let w = tri.map(|v| mesh.weight(v));
        let xd = x.map(|p| p.map(DualSVec64::<9>::from_re));
        let wd = w.map(DualSVec64::<9>::from_re);
        let (lf, ld) = (LocalTerms::new(&x, &w).unwrap(), LocalTerms::new(&xd, &wd).unwrap());
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * a.abs().max(b.abs()) + 1e-300;
        let ef = energy::<f64>(&mesh, &EnergySpec::theory(Star::Star1)).unwrap();
        let ed = energy::<Dual64>(&mesh, &EnergySpec::theory(Star::Star1)).unwrap().re;
        (0..3).all(|k| close(lf.moments[k].d3h, ld.moments[k].d3h.re) && close(lf.moments[k].dh3, ld.moments[k].dh3.re))
            && close(ef, ed)
    }
}

#[test]
fn comparisons_are_exact_where_f64_is_not() {
    // (1 + 2⁻³⁰)(1 - 2⁻³⁰) - 1 = -2⁻⁶⁰: f64 rounds the product to 1 and says zero.
    let (a, b) = (1.0 + 2f64.powi(-30), 1.0 - 2f64.powi(-30));
    let e = Exact::from_f64(a) * Exact::from_f64(b) - Exact::one();
    let m = Mpfr256::from_f64(a) * Mpfr256::from_f64(b) - Mpfr256::one();
    assert_eq!(e.sign(), Ordering::Less);
    assert_eq!(m.sign(), Ordering::Less);
    assert_eq!(Scalar::sign(&(a * b - 1.0)), Ordering::Equal);
}

/// The new f64 backends carry the f64 evaluation unchanged in their value part: the same energy
/// bits from `Fwd<f64, 9>` (its quotient keeps `a/b`), from a complex number with zero imaginary
/// part, and from reverse mode's tape (whose gradient is then read off the same recording).
#[test]
fn value_parts_of_the_f64_backends_are_the_f64_evaluation() {
    use hotmesh::grad::local;
    use hotmesh::scalar::{Complex, Rev};
    for seed in 0..8 {
        let mesh = hotmesh::testmeshes::random_abstract(seed, 7, 0.2, 0.05);
        for spec in [EnergySpec::formula(Star::Star0), EnergySpec::theory(Star::Star2)] {
            let f = energy::<f64>(&mesh, &spec).unwrap();
            assert_eq!(energy::<Fwd<f64, 9>>(&mesh, &spec).unwrap().re.to_bits(), f.to_bits());
            let c = energy::<Complex>(&mesh, &spec).unwrap();
            assert_eq!((c.re.to_bits(), c.im), (f.to_bits(), 0.0));
            let t = mesh.topology.triangle_ids().next().unwrap();
            let tri = mesh.topology.triangle(t);
            let v = local::pack(&tri.map(|v| mesh.point(v)), &tri.map(|v| mesh.weight(v)));
            let plain = local::local_value(&v, &spec, [1, -1, 1]).unwrap();
            let (value, _) = Rev::gradient(&v, |x| local::local_value(x, &spec, [1, -1, 1])).unwrap();
            assert_eq!(value.to_bits(), plain.to_bits());
        }
    }
}

quickcheck! {
    /// Complex and reverse-mode arithmetic agree with f64 on the real line: the same field
    /// defects, bit for bit.
    fn complex_and_reverse_satisfy_the_f64_laws(a: f64, b: f64, c: f64) -> TestResult {
        use hotmesh::scalar::{Complex, Rev};
        if !(ok(a) && ok(b) && ok(c)) || a == 0.0 {
            return TestResult::discard();
        }
        let f = field_defects::<f64>(a, b, c);
        let z = field_defects::<Complex>(a, b, c);
        let r = Rev::gradient(&[a], |_| Ok::<_, ()>(Rev::from_f64(0.0))).map(|_| field_defects::<Rev>(a, b, c)).unwrap();
        TestResult::from_bool(f == z && f == r)
    }
}
