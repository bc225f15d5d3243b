//! Energy evaluation on degenerate-prone meshes: no panic; t ≥ 0 exactly for every star; the f64 value within
//! its own reported (absolute) error bound of the exact value. A triangle whose f64 area rounds
//! to zero is a typed error in f64 (tests/suite/fuzz_regressions.rs), so such meshes are skipped.
#![no_main]
use hotmesh::energy::{energy, evaluate, EnergySpec, Normalization, Precision, Star};
use hotmesh::scalar::{Exact, Scalar};
use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let Some(mesh) = common::mesh_from_bytes(data) else { return };
    // C4 (and its extension to ★0, ★2, proofs/C4.md): every theory-family energy is ≥ 0.
    for star in Star::ALL {
        let t = energy::<Exact>(&mesh, &EnergySpec::theory(star)).expect("nondegenerate");
        assert!(t.sign() != std::cmp::Ordering::Less, "t_{} < 0: {mesh:?}", star.index());
    }
    for spec in [EnergySpec::formula(Star::Star0), EnergySpec::formula(Star::Star1).normalized(Normalization::Area2)] {
        let exact = energy::<Exact>(&mesh, &spec).expect("nondegenerate").to_f64();
        let Ok(b) = evaluate(&mesh, &spec, Precision::F64) else { continue };
        if !exact.is_finite() || !b.value.is_finite() {
            continue; // beyond f64's range: nothing to compare
        }
        let err = (b.value - exact).abs();
        let bound = b.error_bound;
        assert!(err <= bound || !bound.is_finite(), "f64 {} vs exact {exact}: error {err:e} beyond bound {bound:e}: {mesh:?}", b.value);
    }
});
