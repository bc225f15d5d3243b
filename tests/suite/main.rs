//! The integration tests of the library, in one binary (one link instead of one per file: most of
//! a clean `cargo test` went on compiling and linking 35 test binaries). One module per subject;
//! run one with `cargo test --test suite MODULE::`.

mod common;

mod claims_c10;
mod claims_c11;
mod claims_c13;
mod claims_c14;
mod claims_c6;
mod claims_c7;
mod claims_c8;
mod claims_c9;
mod claims_exact;
mod claims_fig31;
mod dec;
mod dec_error;
mod dec_problems;
mod energy_properties;
mod energy_reference;
mod experiments;
mod fuzz_regressions;
mod generate;
mod handle_moves;
mod gradient_methods;
mod gradient_properties;
mod io_errors;
mod io_roundtrip;
mod landscape;
mod optimize;
mod optimize_c15;
mod optimize_methods;
mod optimize_sizing;
mod plot_mesh;
mod precision_auto;
mod proofs_index;
mod regular_domains;
mod regular_properties;
mod scalar_laws;
mod strategies;
mod thin_triangles;
mod trust_numbers;
