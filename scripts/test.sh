#!/usr/bin/env bash
# The whole test suite, as CI runs it: set-up, then `cargo test` (unit, integration, property
# and doc tests), the Python package's pytest suite, then the computer-algebra checks of proofs/
# when python3 has sympy.
# HOTMESH_TEST_SCALE=N multiplies the property tests and seeded loops for deep runs;
# HOTMESH_CAS=all adds the two slow CAS scripts (c3_transport.py, gradient_check.py, ~3 min).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo test
# The Python package: built into a virtual environment, then its pytest suite.
bash scripts/python_test.sh
if python3 -c 'import sympy' >/dev/null 2>&1; then
    scripts=(derivations asymptotics)
    [ "${HOTMESH_CAS:-}" = "all" ] && scripts+=(c3_transport gradient_check)
    for s in "${scripts[@]}"; do
        python3 "scripts/$s.py" | tail -n 1
    done
else
    echo "test: python3 with sympy not found; skipping the CAS checks of proofs/ (scripts/*.py)"
fi
