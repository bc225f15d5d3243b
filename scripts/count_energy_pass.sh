#!/usr/bin/env bash
# Instructions per triangle of the f64 energy kernel and of the CLI's energy pass with its bound
# (`energy::evaluate` at f64), counted by callgrind on one thread: repeatable to a few instructions
# per triangle (the mesh's construction, subtracted, hashes with random keys), where the criterion
# bench (`cargo bench -p hotmesh-bench --bench energy -- energy_bounded`) is at the
# mercy of a shared machine. Installs valgrind if it is missing.
#   bash scripts/count_energy_pass.sh [PASSES]     # default 3
set -euo pipefail
cd "$(dirname "$0")/.."
PASSES="${1:-3}"
if ! command -v valgrind >/dev/null 2>&1; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq && $SUDO apt-get install -y -qq valgrind >/dev/null
fi
cargo build --release -q -p hotmesh-bench --example energy_pass_count
target_dir="$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')"
bin="$target_dir/release/examples/energy_pass_count"
out="$(mktemp -d)"
count() {
    RAYON_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$out/$1" "$bin" "$1" "$2" 2>&1 >/dev/null \
        | sed -n 's/.*I *refs: *//p' | tr -d ','
}
setup=$(count setup "$PASSES")
kernel=$(count kernel "$PASSES")
evaluate=$(count evaluate "$PASSES")
triangles=$("$bin" setup 0 | sed -n 's/^triangles //p')
python3 - "$setup" "$kernel" "$evaluate" "$triangles" "$PASSES" <<'PY'
import sys
setup, kernel, evaluate, n, passes = map(int, sys.argv[1:])
k = (kernel - setup) / (n * passes)
e = (evaluate - setup) / (n * passes)
print(f"instructions per triangle, one thread, {passes} passes over {n} triangles:")
print(f"  kernel (totals_with::<f64>)        {k:8.0f}")
print(f"  evaluate at f64, bound included    {e:8.0f}")
print(f"  ratio                              {e / k:8.2f}   (the goal is 1.5)")
PY
rm -rf "$out"
