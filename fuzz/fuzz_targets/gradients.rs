//! Gradients: the hand-derived adjoint against forward-mode duals, triangle by triangle, for
//! both families (the theory family's per-edge signs are drawn from the input), wherever the
//! value is well enough conditioned for f64 to mean something. The tolerance is 1e-8 plus the
//! shape² loss a thin triangle explains (tests/thin_triangles.rs).
#![no_main]
use hotmesh::energy::{term_error_bounds, EnergySpec, Normalization, Star};
use hotmesh::grad::local;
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
        let (an, du) = (local::analytic(&v, &spec, factors), local::dual(&v, &spec, factors));
        // Where the f64 area rounds to zero both kernels must say so (a typed error).
        assert_eq!(an.is_err(), du.is_err(), "kernels disagree on degeneracy: {mesh:?}");
        let (Ok((va, ga)), Ok((vd, gd))) = (an, du) else { continue };
        let bounds = term_error_bounds(&x, &w, spec.star, spec.normalization);
        let rel = bounds.iter().sum::<f64>() * f64::EPSILON / va.abs().max(1e-300);
        if !(rel < 1e-8) || !va.is_finite() || ga.iter().chain(&gd).any(|g| !g.is_finite()) {
            continue;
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
            assert!((ga[i] - gd[i]).abs() <= tol * (scale + natural) + 1e-300, "component {i}: {} vs {} (factors {factors:?}): {mesh:?}", ga[i], gd[i]);
        }
    }
});
