#!/usr/bin/env bash
# The whole test suite, as CI runs it: set-up, then `cargo test` (unit, integration, property,
# doc tests). HOTMESH_PROPTEST_CASES scales the property tests for deep runs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo test --all-targets
cargo test --doc
