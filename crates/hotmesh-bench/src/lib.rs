//! hotmesh's criterion benchmarks live in `benches/` of this package. They sit apart from the
//! library so that `cargo test` does not build criterion and its dependencies; the package is a
//! workspace member but not a default one.
//!
//! Run one from the repository root: `cargo bench -p hotmesh-bench --bench energy` (also
//! `gradient_methods`, `regular`, `optimize`, `dec`).
