//! Whole `energy` commands through the library's command layer (`hotmesh::cli::energy_report`:
//! read the file, evaluate, vouch, build the JSON the command prints) on degenerate-prone meshes.
//! Asserts: no panic; every value printed (exit 0) lies within its stated `error_bound` of the
//! exact energy; a refusal is a typed error (the CLI's exit 2 or 3), never a wrong number.
#![no_main]
use hotmesh::cli::EnergyArgs;
use hotmesh::energy::{energy, BoundaryPolicy, Family, Normalization, Precision, Star};
use hotmesh::scalar::{Exact, Scalar};
use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let Some(mesh) = common::mesh_from_bytes(data) else { return };
    let dir = std::env::temp_dir().join(format!("hotmesh-fuzz-commands-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.json");
    hotmesh::io::save(&path, &mesh, &[]).unwrap();
    // The last byte picks the energy; every precision the CLI offers is driven.
    let pick = data.last().copied().unwrap_or(0) as usize;
    let args = |precision| EnergyArgs {
        star: Star::ALL[pick % 3],
        family: if pick & 4 == 0 { Family::Formula } else { Family::Theory },
        boundary: Some([BoundaryPolicy::Signed, BoundaryPolicy::Theory, BoundaryPolicy::PositiveOnly][(pick >> 3) % 3]),
        normalize: [Normalization::None, Normalization::Area, Normalization::Area2][(pick >> 5) % 3],
        precision,
    };
    for precision in [Precision::F64, Precision::Mpfr(64), Precision::Mpfr(256), Precision::Auto, Precision::Exact] {
        let a = args(precision);
        let exact = energy::<Exact>(&mesh, &a.spec()).expect("nondegenerate");
        let Ok((obj, _text)) = hotmesh::cli::energy_report(&path, &a, false, None) else { continue };
        let value = obj["value"].as_f64().expect("a printed value is a number");
        let bound = obj["error_bound"].as_f64().expect("a printed value has a finite bound");
        let err = (Exact::from_f64(value) - exact.clone()).abs_value();
        assert!(
            err <= Exact::from_f64(bound),
            "{precision}: printed {value:e} ± {bound:e}, exact {:e}: {mesh:?}",
            exact.to_f64()
        );
    }
});
