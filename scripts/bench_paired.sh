#!/usr/bin/env bash
# Speed of the current code against a baseline commit, paired in one run: both benchmark binaries
# are built (the baseline in a git worktree under target/bench-baseline), then run alternately,
# ROUNDS times each, so that the machine's drift hits both alike. Prints each run's figures, the
# medians and their ratio.
#   scripts/bench_paired.sh [BASELINE_COMMIT] [ROUNDS]      (default: be4c818, the last of 0.1.0; 5)
set -euo pipefail
cd "$(dirname "$0")/.."
BASE=${1:-be4c818}
ROUNDS=${2:-5}
WT=target/bench-baseline
if [ ! -d "$WT/.git" ] && [ ! -f "$WT/.git" ]; then
    git worktree add -f --detach "$WT" "$BASE" >/dev/null
else
    git -C "$WT" checkout -q --detach "$BASE"
fi
echo "building the baseline ($BASE) and the current benchmark"
(cd "$WT" && CARGO_TARGET_DIR="$PWD/../bench-baseline-target" cargo build --release -q --example benchmark)
cargo build --release -q --example benchmark
OLD=target/bench-baseline-target/release/examples/benchmark
NEW=target/release/examples/benchmark
# The first median on the output: the benchmark's own configuration (newer benchmarks also print
# the previous default's, paired).
rate() { "$1" | awk '/median/ {for (i = 1; i <= NF; i++) if ($i == "median") {print $(i + 1); exit}}'; }
old=(); new=()
for i in $(seq "$ROUNDS"); do
    o=$(rate "$OLD"); n=$(rate "$NEW")
    old+=("$o"); new+=("$n")
    echo "round $i: baseline $o, current $n simulated s per wall s"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
mo=$(median "${old[@]}"); mn=$(median "${new[@]}")
echo "median: baseline $mo, current $mn simulated s per wall s; ratio $(awk -v a="$mn" -v b="$mo" 'BEGIN {printf "%.2f", a/b}')"
"$NEW" | sed 's/^/current: /'
