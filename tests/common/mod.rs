//! Shared by the integration tests.
#![allow(dead_code)]

/// Property-test case count: `HOTMESH_PROPTEST_CASES` scales it for deep runs (README).
pub fn cases(default: u32) -> u32 {
    std::env::var("HOTMESH_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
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
