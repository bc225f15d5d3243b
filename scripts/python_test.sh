#!/usr/bin/env bash
# The Python package (crates/hotmesh-py): a virtual environment with maturin, numpy, pytest, meshio and scipy
# (from PyPI), the extension built in release mode into it, then its pytest suite.
#   bash scripts/python_test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${HOTMESH_VENV:-target/python-venv}"
if [ ! -x "$venv/bin/python" ]; then
    # Debian's python3 has no venv module until python3-venv is installed: install what is
    # missing (as root), as the other set-up steps do.
    if ! python3 -m venv "$venv" 2>/dev/null; then
        rm -rf "$venv"
        if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
            apt-get install -y python3 python3-venv >/dev/null 2>&1 || { apt-get update >/dev/null && apt-get install -y python3 python3-venv >/dev/null; }
        fi
        python3 -m venv "$venv"
    fi
fi
# Without a package index the suite cannot run: say so loudly and stop (CI then shows SKIPPED;
# a build or test failure below still fails).
if ! "$venv/bin/python" -m pip install --quiet --upgrade "maturin>=1.5,<2" "numpy>=1.21" "pytest>=7" "meshio>=5" "scipy>=1.8"; then
    echo "python: SKIPPED: pip could not install maturin, numpy and pytest (no package index reachable)" >&2
    exit 0
fi
(cd crates/hotmesh-py && VIRTUAL_ENV="$PWD/../../$venv" PATH="$PWD/../../$venv/bin:$PATH" maturin develop --release --quiet)
"$venv/bin/python" -m pytest -q crates/hotmesh-py/tests
