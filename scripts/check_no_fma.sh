#!/usr/bin/env bash
# The static filter's proof (proofs/static_filter.md §1) assumes one rounding per written
# operation: no fused multiply-add and no reassociation. Rust never contracts a*b+c on its own,
# but a `mul_add`, an intrinsic or a changed compiler default would break the proof silently.
# This disassembles a built binary and fails if any function of the energy kernel, the static
# filter or the geometry (demangled names containing hotmesh::energy:: or hotmesh::geometry::,
# closures and generic instances included) contains an FMA instruction. To show that the
# pattern can match, it also counts the FMAs elsewhere (faer's SIMD kernels use them on purpose).
#
# Usage: scripts/check_no_fma.sh [BINARY]   (default: target/release/hotmesh, else the test
# build's target/debug/hotmesh, which `cargo test` leaves behind)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-}"
if [ -z "$bin" ]; then
    for b in target/release/hotmesh target/debug/hotmesh; do
        if [ -x "$b" ]; then bin="$b"; break; fi
    done
fi
if [ -z "$bin" ] || [ ! -x "$bin" ]; then
    echo "check_no_fma: no binary to check (build one first: cargo build --release)" >&2
    exit 2
fi
if ! command -v objdump >/dev/null && [ "$(id -u)" = 0 ]; then
    apt-get install -y binutils >/dev/null || { apt-get update >/dev/null && apt-get install -y binutils >/dev/null; }
fi
command -v objdump >/dev/null || { echo "check_no_fma: objdump not found (apt-get install -y binutils)" >&2; exit 2; }
objdump -d --no-show-raw-insn -C "$bin" | awk '
    /^[0-9a-f]+ <.*>:$/ { fn = $0; kernel = (fn ~ /hotmesh::(energy|geometry)::/); if (kernel) functions++; next }
    /\tv?fn?m(add|sub)[0-9]*[ps][sd]/ {
        if (kernel) { bad++; if (bad <= 20) print "FMA in " fn ": " $0 } else other++
    }
    END {
        printf "check_no_fma: %d kernel functions scanned, %d FMA instructions in them; %d elsewhere (dependencies)\n", functions, bad, other
        if (functions == 0) { print "check_no_fma: no kernel function found: were symbols stripped?"; exit 1 }
        if (other == 0) { print "check_no_fma: no FMA found anywhere: the pattern may no longer match objdump output"; exit 1 }
        exit bad > 0
    }'
