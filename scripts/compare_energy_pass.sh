#!/usr/bin/env bash
# A/B timing of `hotmesh energy`'s f64 pass (bound included) against the bare kernel, for two
# revisions, on a machine whose speed drifts: builds each revision's
# `energy_pass_interleaved` example (the current one, copied in, so older revisions work too),
# then runs them in alternating bursts. Compare the minima of the same run; report figures from
# the criterion bench (`cargo bench -p hotmesh-bench --bench energy -- energy_bounded`).
#   bash scripts/compare_energy_pass.sh REV_A [REV_B]    # REV_B: the working tree if omitted
# Environment: ROUNDS (passes per burst, 300), BURSTS (per revision, 4), THREADS (1; with more,
# the kernel runs in parallel too). Two release builds from scratch: about 7 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
rev_a="${1:?usage: bash scripts/compare_energy_pass.sh REV_A [REV_B]}"
rev_b="${2:-}"
rounds="${ROUNDS:-300}" bursts="${BURSTS:-4}" threads="${THREADS:-1}"
work="$(mktemp -d)"
cleanup() {
    for w in A B; do
        [ -d "$work/$w" ] && git -C "$root" worktree remove --force "$work/$w" >/dev/null 2>&1
    done
    rm -rf "$work"
}
trap cleanup EXIT
example=crates/hotmesh-bench/examples/energy_pass_interleaved.rs
build() { # build DIR NAME: the example of the tree in DIR, copied to $work/bin-NAME
    [ "$1" = "$root" ] || cp "$root/$example" "$1/$example"
    # A target directory per revision: with one shared, the second build's example was not
    # always the one copied.
    (cd "$1" && CARGO_TARGET_DIR="$work/target-$2" cargo build --release -q -p hotmesh-bench --example energy_pass_interleaved)
    cp "$work/target-$2/release/examples/energy_pass_interleaved" "$work/bin-$2"
}
git worktree add -q --detach "$work/A" "$rev_a"
build "$work/A" A
if [ -n "$rev_b" ]; then
    git worktree add -q --detach "$work/B" "$rev_b"
    build "$work/B" B
else
    build "$root" B
fi
mode=""; [ "$threads" -gt 1 ] && mode=parallel
echo "A = $rev_a, B = ${rev_b:-working tree}; $bursts bursts of $rounds passes each, $threads thread(s)"
for _ in $(seq "$bursts"); do
    for v in A B; do
        RAYON_NUM_THREADS="$threads" "$work/bin-$v" "$rounds" $mode | grep -E '^(kernel|evaluate|ratio) ' | sed "s/^/$v  /"
    done
done
