//! Crashes the fuzzers found (fuzz/), each turned into a named regression test.

use hotmesh::energy::{energy, evaluate, EnergyError, EnergySpec, Precision, Star};
use hotmesh::grad::local;
use hotmesh::mesh::LabeledMesh;
use hotmesh::scalar::{Exact, Scalar};

/// fuzz/energy, deep run: the exact energy is 0 and f64 gives -1.6e-19. A relative bound cannot
/// cover that; the bounded evaluation's absolute `error_bound` must.
#[test]
fn energy_zero_exact_total_is_covered_by_the_absolute_bound() {
    let points = [[-0.25, -0.25], [0.0, 0.25], [0.0, 0.0], [0.0, 0.0], [21.25, 21.25], [-0.25, 31.5], [-7.5, 14.75], [-0.25, 0.0]];
    let weights = [0.0, 0.0, 0.0, 0.0, 2.65625, 2.15625, -0.03125, 0.0];
    let m = LabeledMesh::from_arrays(&points, Some(&weights), &[[1, 0, 3], [7, 1, 2]]).unwrap();
    for star in Star::ALL {
        let spec = EnergySpec::formula(star);
        let exact = energy::<Exact>(&m, &spec).unwrap().to_f64();
        let b = evaluate(&m, &spec, Precision::F64).unwrap();
        assert!((b.value - exact).abs() <= b.error_bound, "{star:?}: f64 {} exact {exact} bound {:e}", b.value, b.error_bound);
    }
}

/// fuzz/gradients, deep run: a triangle whose exact area is nonzero but whose f64 area rounds to
/// zero (two vertices 3e-28 apart, far from the third). Exact arithmetic evaluates it; every f64
/// path reports a typed zero-area error instead of a wrong number, and the kernels agree.
#[test]
fn f64_rounds_a_thin_triangle_to_zero_area_and_says_so() {
    let points = [[-2.026692556111875e-6, 939917693.4901967], [1.0387856152602562e-13, 1.0387856152602562e-13], [1.0387856152602535e-13, 1.0387856152602562e-13]];
    let m = LabeledMesh::from_arrays(&points, None, &[[0, 1, 2]]).unwrap();
    assert!(m.require_nondegenerate().is_ok(), "exactly, the area is not zero");
    let spec = EnergySpec::formula(Star::Star1);
    assert!(energy::<Exact>(&m, &spec).is_ok());
    assert_eq!(energy::<f64>(&m, &spec), Err(EnergyError::ZeroArea { triangle: 0 }));
    let v = local::pack(&[points[0], points[1], points[2]], &[0.0; 3]);
    assert!(local::analytic(&v, &spec, [1, 1, 1]).is_err());
    assert!(local::dual(&v, &spec, [1, 1, 1]).is_err());
}

/// fuzz/cli, smoke run: coordinates near 1e153 and weights near 1e304, with two triangles
/// inverted. The f64 terms overflow to NaN, and the fast kernel's NaN and the running bound's
/// NaN differed in their bits, which a debug assertion (comparing bits) took for a wrong value:
/// a panic in debug builds. The evaluation must return (its bound infinite: it vouches for
/// nothing, and `energy` refuses with exit 3).
#[test]
fn an_overflowing_term_is_unbounded_not_a_panic() {
    let points = [
        [4.713682475370444e152, 1.3748240553163796e153],
        [1.545040366926979e153, 1.3224498055900413e153],
        [1.5188532420638098e153, 1.3224498055900413e153],
        [1.5319468044953944e153, 1.4402918674743024e153],
        [0.0, 0.0],
    ];
    let weights = [9.429275743239152e303, 9.772158497538758e303, 8.572068857490139e303, 8.572068857490139e303, 9.600717120388955e303];
    let m = LabeledMesh::from_arrays(&points, Some(&weights), &[[4, 3, 1], [1, 2, 0], [0, 1, 4]]).unwrap();
    let b = evaluate(&m, &EnergySpec::formula(Star::Star1), Precision::F64).unwrap();
    assert!(!(b.error_bound <= 1e-6 * b.value.abs()), "an overflow must not be vouched for: {} ± {:e}", b.value, b.error_bound);
}
