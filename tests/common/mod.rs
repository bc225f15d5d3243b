//! Shared by the integration tests.
#![allow(dead_code)]

/// Property-test case count: `HOTMESH_PROPTEST_CASES` scales it for deep runs (README).
pub fn cases(default: u32) -> u32 {
    std::env::var("HOTMESH_PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

pub fn config(default: u32) -> proptest::test_runner::Config {
    proptest::test_runner::Config { cases: cases(default), ..proptest::test_runner::Config::default() }
}
