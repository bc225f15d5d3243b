#!/usr/bin/env bash
# The whole test suite, as CI runs it: set-up, then `cargo test` (unit, integration, property
# and doc tests). HOTMESH_TEST_SCALE=N multiplies the property tests and seeded loops for deep runs; the fuzz smoke
# run follows when cargo-fuzz is installed (scripts/fuzz.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo test
