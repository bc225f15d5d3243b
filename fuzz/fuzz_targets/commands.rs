//! Whole energy evaluations as the `energy` command runs them, through the library alone: write
//! the mesh to a file, load it back (`hotmesh::io::load`), evaluate at every precision, vouch,
//! and serialize the result ([`hotmesh::energy::Evaluated`] is what the command prints).
//! Asserts: no panic; every vouched value, read back from its JSON, lies within its stated
//! `error_bound` of the exact energy; a refusal is a typed error, never a wrong number.
#![no_main]
use hotmesh::energy::{energy, evaluate, BoundaryPolicy, EnergySpec, Family, Normalization, Precision, Star};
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
    let spec = EnergySpec {
        star: Star::ALL[pick % 3],
        family: if pick & 4 == 0 { Family::Formula } else { Family::Theory },
        boundary: BoundaryPolicy::ALL[(pick >> 3) % BoundaryPolicy::ALL.len()],
        normalization: Normalization::ALL[(pick >> 5) % Normalization::ALL.len()],
    };
    let Ok(loaded) = hotmesh::io::load(&path, &Default::default()) else { return };
    let exact = energy::<Exact>(&mesh, &spec).expect("nondegenerate");
    for precision in [Precision::F64, Precision::Mpfr(64), Precision::Mpfr(256), Precision::Auto, Precision::Exact] {
        let Ok(e) = evaluate(&loaded.mesh, &spec, precision) else { continue };
        if e.vouch(&loaded.mesh, &spec).is_err() {
            continue;
        }
        let obj = serde_json::to_value(&e).expect("an evaluation serializes");
        if let Some(q) = obj["exact"].as_str() {
            assert_eq!(q, exact.to_fraction_string(), "{precision}: the printed fraction is not the exact value");
        }
        // An exact value beyond f64's range prints `value: null`: the fraction above is the value.
        let Some(value) = obj["value"].as_f64() else {
            assert!(obj["exact"].is_string() && exact.to_f64().is_infinite(), "{precision}: no value printed: {obj}");
            continue;
        };
        let bound = obj["error_bound"].as_f64().expect("a printed value has a finite bound");
        let err = (Exact::from_f64(value) - exact.clone()).abs_value();
        assert!(
            err <= Exact::from_f64(bound),
            "{precision}: printed {value:e} ± {bound:e}, exact {:e}: {mesh:?}",
            exact.to_f64()
        );
    }
});
