//! Shared by the integration tests.
#![allow(dead_code)]

/// The deep-run multiplier: `HOTMESH_TEST_SCALE=N` multiplies every property suite's case count
/// and every seeded loop's length by N (README), so each suite keeps its relative weight.
pub fn scale() -> u32 {
    std::env::var("HOTMESH_TEST_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
        .max(1)
}

/// A seeded loop's length, `default` times the deep-run scale.
pub fn scaled(default: u64) -> u64 {
    default * u64::from(scale())
}

/// Property-test case count: `default` times the deep-run scale, or exactly
/// `HOTMESH_PROPTEST_CASES` when that is set (to pin one count for every suite).
pub fn cases(default: u32) -> u32 {
    std::env::var("HOTMESH_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default * scale())
}

/// Proptest's seed: fixed so every run checks the same cases (reproducible CI), overridable with
/// `HOTMESH_PROPTEST_SEED` to explore.
pub fn seed() -> u64 {
    std::env::var("HOTMESH_PROPTEST_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5EED_2026)
}

pub fn config(default: u32) -> proptest::test_runner::Config {
    proptest::test_runner::Config {
        cases: cases(default),
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed()),
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}

/// Every `EnergySpec`, shrinking toward the first: the library's own strategy.
pub use hotmesh::strategies::energy_spec as spec_strategy;

/// Armijo's sufficient decrease `φ(α) ≤ φ(0) + c1 α φ'(0)` of one logged step, where `value`
/// is the `φ(α)` the search evaluated (`f(M')` for `hot`, `E_RT` for `nsh`).
pub fn assert_sufficient_decrease(iter: usize, value: f64, s: &hotmesh::optimize::StepRecord, c1: f64) {
    let bound = s.energy_before + c1 * s.step * s.dir_deriv;
    assert!(value <= bound, "iter {iter}: φ(α) = {value} > φ(0) + c1 α φ'(0) = {bound}");
}
