#!/usr/bin/env bash
# Fuzz smoke (CI) or deep run: each target for SECONDS (default 30), on stable Rust with
# `-s none` (no sanitizer). Installs cargo-fuzz if it is missing. Crashes land in
# fuzz/artifacts/TARGET/; turn each into a named regression test (tests/suite/fuzz_regressions.rs).
#   bash scripts/fuzz.sh            # 30 s per target
#   bash scripts/fuzz.sh 600        # a deep run, 10 minutes per target
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
SECONDS_PER_TARGET="${1:-30}"
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked
# A smoke run (a minute or less per target) builds the targets unoptimized and without debug
# info: its job is to replay the corpus and try some new inputs, and the build is most of its
# time. Measured on this 2-core machine from an empty target directory: the instrumented build
# took 104 s at opt-level 0 against 266 s at opt-level 1, and a 10 s run still executed
# 1.6k-12.7k inputs per target (against 20k-49k at opt-level 1), the whole corpus first. Same
# checks (cargo-fuzz's release mode, no debug assertions); deep runs keep the optimized build.
if [ "$SECONDS_PER_TARGET" -le 60 ]; then
    export CARGO_PROFILE_RELEASE_OPT_LEVEL=0 CARGO_PROFILE_RELEASE_DEBUG=false
fi
cargo fuzz build -s none
# The `cli` target drives the real binary: the test build that `cargo test` leaves behind, or
# one built here (the same profile, so a later `cargo test` reuses it).
export HOTMESH_BIN="${HOTMESH_BIN:-$PWD/../target/debug/hotmesh}"
if [ ! -x "$HOTMESH_BIN" ]; then
    (cd .. && cargo build -p hotmesh-cli --profile test)
fi
for target in $(cargo fuzz list); do
    echo "fuzz: $target for ${SECONDS_PER_TARGET}s"
    mkdir -p "corpus/$target"
    log="$(mktemp)"
    # A build failure, a crash or a run that never finished must fail the script, so the exit
    # status is checked and libFuzzer's closing "Done" line is required.
    status=0
    cargo fuzz run -s none "$target" "corpus/$target" -- -max_total_time="$SECONDS_PER_TARGET" -print_final_stats=1 >"$log" 2>&1 || status=$?
    grep -E "^(Done|stat::number_of_executed_units|stat::peak_rss)|panicked|SUMMARY|ERROR" "$log" || true
    if [ "$status" -ne 0 ] || ! grep -q "^Done" "$log" || [ -n "$(ls -A "artifacts/$target" 2>/dev/null)" ]; then
        tail -n 40 "$log" >&2
        echo "fuzz: $target failed (exit status $status); crashes, if any, are in fuzz/artifacts/$target" >&2
        exit 1
    fi
    rm -f "$log"
done
