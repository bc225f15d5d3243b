//! Gradients: every f64 method (hand-derived adjoint, the project's forward dual, reverse mode,
//! complex step; num-dual's dual as the reference) triangle by triangle, for both families (the
//! theory family's per-edge signs are drawn from the input), wherever the value is well enough
//! conditioned for f64 to mean something. The tolerance is 1e-8 plus the shape² loss a thin
//! triangle explains (tests/suite/thin_triangles.rs). On the first triangle, the adjoint run in exact
//! arithmetic must equal exact forward mode, bit for bit, and the Hessian-vector product must
//! match the forward-over-analytic Hessian.
#![no_main]
use hotmesh::energy::{Bounded, EnergySpec, Normalization, Star};
use hotmesh::grad::{adjoint, local, GradientMethod};
use hotmesh::scalar::{Exact, Scalar as _};
use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let Some(mesh) = common::mesh_from_bytes(data) else { return };
    let spec_pick = data.last().copied().unwrap_or(0) as usize;
    let spec = EnergySpec::formula(Star::ALL[spec_pick % 3])
        .normalized([Normalization::None, Normalization::Area, Normalization::Area2][(spec_pick / 3) % 3]);
    for t in mesh.topology.triangle_ids() {
        let tri = mesh.topology.triangle(t);
        let (x, w) = (tri.map(|v| mesh.point(v)), tri.map(|v| mesh.weight(v)));
        let v = local::pack(&x, &w);
        // Formula family: all +1; theory family: the signs of h_k + h_l, here drawn from the input.
        let bits = data.first().copied().unwrap_or(0) >> (t.index() % 6);
        let factors: [i8; 3] = std::array::from_fn(|k| if bits >> k & 1 == 1 { -1 } else { 1 });
        if t.index() == 0 {
            let exact_inputs = v.map(Exact::from_f64);
            match (local::exact(&v, &spec, factors), adjoint(&exact_inputs, &spec, factors)) {
                (Ok(want), Ok(got)) => assert!(got == want, "exact adjoint differs from exact forward mode: {mesh:?}"),
                (want, got) => assert_eq!(want.is_err(), got.is_err(), "exact kernels disagree on degeneracy"),
            }
            let d: local::Inputs = std::array::from_fn(|i| (i as f64 - 4.0) / 4.0);
            if let (Ok((_, _, hv)), Ok((_, _, h))) = (local::hvp(&v, &d, &spec, factors), local::hessian(&v, &spec, factors)) {
                // Both are the same adjoint differentiated along d, once as one lane and once as
                // nine: they differ by the lanes' rounding, which a thin triangle amplifies by
                // its shape² (as for the gradients), relative to the Hessian's size.
                let hmax = h.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
                let tol = (1e-8 + 256.0 * f64::EPSILON * hotmesh::grad::compare::shape_factor(&v).powi(2)) * hmax * 9.0;
                for i in 0..9 {
                    let want: f64 = (0..9).map(|j| h[i][j] * d[j]).sum();
                    assert!(!(hv[i] - want).is_finite() || !tol.is_finite() || (hv[i] - want).abs() <= tol, "hvp row {i}: {} vs {want}: {mesh:?}", hv[i]);
                }
            }
        }
        let du = local::dual(&v, &spec, factors);
        for method in [GradientMethod::Analytic, GradientMethod::Fwd, GradientMethod::Reverse, GradientMethod::Complex] {
            check(method, method.kernel()(&v, &spec, factors), &du, &x, &w, &spec, factors, &mesh);
        }
    }
});

#[allow(clippy::too_many_arguments)]
fn check(
    method: GradientMethod,
    an: Result<(f64, local::Inputs), hotmesh::geometry::ZeroArea>,
    du: &Result<(f64, local::Inputs), hotmesh::geometry::ZeroArea>,
    x: &[[f64; 2]; 3],
    w: &[f64; 3],
    spec: &EnergySpec,
    factors: [i8; 3],
    mesh: &hotmesh::mesh::LabeledMesh,
) {
    {
        // Where the f64 area rounds to zero every kernel must say so (a typed error).
        assert_eq!(an.is_err(), du.is_err(), "{} and dual disagree on degeneracy: {mesh:?}", method.name());
        let (Ok((va, ga)), Ok((vd, gd))) = (an, du) else { return };
        let (vd, gd) = (*vd, *gd);
        // The triangle's own rounding bound, from the same kernel in running-error numbers.
        let inputs = local::pack(x, w).map(Bounded::exact);
        let Ok(bounded) = local::local_value(&inputs, spec, factors) else { return };
        let rel = bounded.f64_error_bound() / va.abs().max(1e-300);
        if !(rel < 1e-8) || !va.is_finite() || ga.iter().chain(&gd).any(|g| !g.is_finite()) {
            return;
        }
        assert!((va - vd).abs() <= 1e-9 * va.abs().max(vd.abs()), "values differ");
        // The natural size of a partial is value/length (positions) or value/length² (weights),
        // which matters where the gradient itself vanishes.
        let ell = (0..3).map(|k| ((x[k][0] - x[(k + 1) % 3][0]).powi(2) + (x[k][1] - x[(k + 1) % 3][1]).powi(2)).sqrt()).fold(0.0, f64::max);
        let scale = gd.iter().map(|g| g * g).sum::<f64>().sqrt();
        let twice_area = ((x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[1][1] - x[0][1]) * (x[2][0] - x[0][0])).abs();
        let shape = ell * ell / twice_area;
        let tol = 1e-8 + 256.0 * f64::EPSILON * shape * shape;
        for i in 0..9 {
            let natural = if i < 6 { va.abs() / ell } else { va.abs() / (ell * ell) };
            assert!((ga[i] - gd[i]).abs() <= tol * (scale + natural) + 1e-300, "{} component {i}: {} vs {} (factors {factors:?}): {mesh:?}", method.name(), ga[i], gd[i]);
        }
    }
}
