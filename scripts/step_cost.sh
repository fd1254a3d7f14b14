#!/usr/bin/env bash
# Instructions per internal step of the default case (set A, d = 3 mm, solver.step 8e-6 s at third
# order, outputs read every 4e-5 s), counted by callgrind: the figure by which a change to the
# step kernel is judged (docs/results.md, "Speed"). Instruction counts do not depend on the
# machine's load. Two runs of examples/profile_run, 0.22 s and 0.02 s simulated: their difference
# is 0.2 s, 25 000 internal steps, without the build of the gears and the start-up.
#   scripts/step_cost.sh
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "step_cost: valgrind not found (scripts/setup.sh installs it)" >&2; exit 1; }
cargo build --profile profiling -q --example profile_run
BIN=target/profiling/examples/profile_run
count() {
    # env: bash's own SECONDS is a special variable (the shell's clock), not passed as given.
    out=$(env SECONDS="$1" valgrind --tool=callgrind --callgrind-out-file=/dev/null "$BIN" 2>&1 >/dev/null)
    echo "$out" | awk '/Collected :/ {print $4}'
}
long=$(count 0.22)
short=$(count 0.02)
steps=$(awk 'BEGIN {printf "%d", 0.2 / 8e-6 + 0.5}')
awk -v l="$long" -v s="$short" -v n="$steps" 'BEGIN {
    printf "instructions: %d for 0.22 s, %d for 0.02 s; per internal step (%d steps of 8e-6 s): %.0f\n", l, s, n, (l - s) / n }'
