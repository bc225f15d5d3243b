//! Caps, needles and slivers (`testmeshes::thin_mesh`): where f64 loses digits. The exact and
//! MPFR backends are the reference; f64 must stay within the error it reports for itself, the
//! universal claims must still hold exactly, and the f64 gradients must lose digits no faster
//! than the conditioning of a thin triangle predicts.

use crate::common;
use crate::common::spec_strategy;

use hotmesh::energy::{breakdown, energy, evaluate, EnergySpec, Precision, Star};
use hotmesh::grad::local;
use hotmesh::scalar::{Exact, Fwd, Mpfr256, Scalar};
use hotmesh::testmeshes::{thin_mesh, Thin};
use proptest::prelude::*;
use std::cmp::Ordering;

fn thin_strategy() -> impl Strategy<Value = (u64, Thin, f64)> {
    (0u64..1_000_000, 0usize..3, -12.0f64..-2.0)
        .prop_map(|(seed, k, log_delta)| (seed, Thin::ALL[k], 10f64.powf(log_delta)))
}

fn to_float(q: &Exact) -> rug::Float {
    rug::Float::with_val(256, q.as_rational())
}

proptest! {
    #![proptest_config(common::config(48))]

    /// The precision ladder where it matters: f64 within its own absolute error bound of exact,
    /// MPFR-256 within 1e-40 relative (it has ~77 digits and a thin triangle costs at most
    /// ~2·12 of them here), and f64 right to 1e-11 whenever its estimate says so.
    #[test]
    fn f64_stays_within_its_reported_bound((seed, kind, delta) in thin_strategy(), spec in spec_strategy(), ws in 0.0f64..2.0) {
        let mesh = thin_mesh(seed, kind, delta, ws).expect("valid thin-mesh parameters");
        let exact = energy::<Exact>(&mesh, &spec).unwrap();
        let b = evaluate(&mesh, &spec, Precision::F64).unwrap();
        let abs_err = (b.value - exact.to_f64()).abs();
        prop_assert!(abs_err <= b.error_bound, "{:?} δ={:e} {}: |err| {:e} > bound {:e}", kind, delta, spec, abs_err, b.error_bound);
        if b.relative_error_bound <= 1e-11 {
            prop_assert!(abs_err <= 1e-11 * b.value.abs());
        }
        let mpfr = energy::<Mpfr256>(&mesh, &spec).unwrap();
        let reference = to_float(&exact);
        let d = (mpfr.inner().clone() - &reference).abs();
        prop_assert!(d <= reference.abs() * 1e-40_f64 + 1e-300_f64, "MPFR off by {}", d);
    }

    /// C4 (t ≥ 0 per edge) and f_1 = f_0 + f_2 hold exactly on thin triangles too.
    #[test]
    fn universal_claims_hold_exactly((seed, kind, delta) in thin_strategy(), ws in 0.0f64..2.0) {
        let mesh = thin_mesh(seed, kind, delta, ws).expect("valid thin-mesh parameters");
        let t = breakdown::<Exact>(&mesh, &EnergySpec::theory(Star::Star1)).unwrap();
        prop_assert!(t.per_edge.iter().all(|v| v.sign() != Ordering::Less));
        let f = |s| energy::<Exact>(&mesh, &EnergySpec::formula(s)).unwrap();
        prop_assert_eq!(f(Star::Star1), f(Star::Star0) + f(Star::Star2));
    }

    /// Per triangle, the f64 analytic and dual gradients against the exact one (exact forward
    /// duals through the same generic code). A triangle of size L and smallest altitude h loses
    /// about (L/h)² in relative accuracy (its area and its H both cancel), and no more.
    #[test]
    fn f64_gradients_lose_digits_no_faster_than_the_shape_predicts((seed, kind, delta) in thin_strategy(), spec in spec_strategy(), ws in 0.0f64..2.0) {
        let mesh = thin_mesh(seed, kind, delta, ws).expect("valid thin-mesh parameters");
        for t in mesh.topology.triangle_ids() {
            let [a, b, c] = mesh.topology.triangle(t).map(|v| mesh.labels.points[v.index()]);
            let w = mesh.topology.triangle(t).map(|v| mesh.labels.weights[v.index()]);
            let inputs = local::pack(&[a, b, c], &w);
            let exact: [Fwd<Exact, 9>; 9] = std::array::from_fn(|i| Fwd::variable(Exact::from_f64(inputs[i]), i));
            let want: Vec<f64> = local::local_value(&exact, &spec, [1, 1, 1]).unwrap().eps.iter().map(Scalar::to_f64).collect();
            let scale = want.iter().map(|x| x * x).sum::<f64>().sqrt();
            if scale == 0.0 { continue; }
            let len = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
            let longest = len(a, b).max(len(b, c)).max(len(c, a));
            let twice_area = ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs();
            let shape = longest * longest / twice_area; // ≈ L / h
            let bound = 256.0 * f64::EPSILON * shape * shape;
            for (method, got) in [("analytic", local::analytic(&inputs, &spec, [1, 1, 1]).unwrap().1), ("dual", local::dual(&inputs, &spec, [1, 1, 1]).unwrap().1)] {
                let err = got.iter().zip(&want).map(|(g, x)| (g - x).abs()).fold(0.0, f64::max) / scale;
                prop_assert!(err <= bound, "{:?} δ={:e} {} {}: rel err {:e} > {:e}", kind, delta, spec, method, err, bound);
            }
        }
    }
}

/// Parameters no mesh can have are errors naming the parameter, not panics or NaN coordinates.
#[test]
fn impossible_test_mesh_parameters_are_errors() {
    use hotmesh::testmeshes::{grid, TestMeshError};
    let named = |r: Result<hotmesh::mesh::LabeledMesh, TestMeshError>, param: &str| match r {
        Err(TestMeshError::Parameter { name, .. }) => assert_eq!(name, param),
        other => panic!("expected a {param} error, got {other:?}"),
    };
    named(grid(3, 3, f64::NAN), "scale");
    named(grid(3, 3, -1.0), "scale");
    named(thin_mesh(1, Thin::Needle, 2.5, 0.1), "delta");
    for kind in Thin::ALL {
        named(thin_mesh(1, kind, f64::NAN, 0.1), "delta");
        named(thin_mesh(1, kind, 1e-3, f64::INFINITY), "weight_scale");
    }
    assert!(thin_mesh(1, Thin::Needle, 1e-3, 0.1).is_ok());
    assert_eq!(grid(2, 3, 0.5).unwrap().n_triangles(), 12);
    // A weight scale no draw can satisfy: before, the redraw loop never returned.
    use hotmesh::testmeshes::random_delaunay;
    named(random_delaunay(1, 10, f64::NAN), "weight_scale");
    named(random_delaunay(1, 10, f64::NEG_INFINITY), "weight_scale");
    assert_eq!(random_delaunay(1, 10, 0.1).unwrap().n_vertices(), 10);
}
