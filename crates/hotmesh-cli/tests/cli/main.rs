//! The command line, run as a user runs it: one binary for every command test (see
//! tests/suite/main.rs of the library for why one).

mod dec;
mod general;
mod generate;
mod trust;

use assert_cmd::Command;

/// The `hotmesh` binary, run from the repository root (where the bundled meshes are).
pub fn hotmesh() -> Command {
    let mut c = Command::cargo_bin("hotmesh").unwrap();
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    c
}
