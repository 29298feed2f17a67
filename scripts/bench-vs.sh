#!/usr/bin/env bash
# Criterion benchmarks of this checkout side by side with another commit, in one run:
#
#   bash scripts/bench-vs.sh [REF] [FILTER]
#
# REF (default: origin/main, else main) is checked out in target/bench-base (a git worktree),
# both bench binaries are built, and then each criterion benchmark matching FILTER (a regex;
# default: the paper example's cost, cost and gradient, and multistart, and the 2D preset's
# cost and gradient) runs for the other commit and for this checkout in turn, ROUNDS times
# (default 2), so that a drift of the machine's speed shows in both. Prints criterion's
# estimate line of each.
set -euo pipefail
cd "$(dirname "$0")/.."
REF=${1:-$(git rev-parse --verify -q origin/main >/dev/null && echo origin/main || echo main)}
FILTER=${2:-'^(cost/|cost_and_gradient/|solve/multistart_ap$|two_d_n8_k50_m2/cost_and_gradient/)'}
ROUNDS=${ROUNDS:-2}
BASE=target/bench-base
if [ -d "$BASE" ]; then
    git -C "$BASE" checkout -q --detach "$REF"
else
    git worktree add -q --detach "$BASE" "$REF"
fi
bench_bin() { # $1 = checkout: builds its bench and prints the binary's path
    (cd "$1" && cargo bench --bench solver --no-run --message-format=json 2>/dev/null) |
        sed -n 's/.*"executable":"\([^"]*solver-[^"]*\)".*/\1/p' | tail -1
}
A=$(bench_bin "$BASE")
B=$(bench_bin .)
echo "base: $(git -C "$BASE" log -1 --format='%h %s' | cut -c1-70)"
echo "this: $(git log -1 --format='%h %s' | cut -c1-70)$(git diff --quiet || echo ' (+ uncommitted changes)')"
for round in $(seq "$ROUNDS"); do
    for side in base this; do
        bin=$A
        [ "$side" = this ] && bin=$B
        echo "--- round $round, $side"
        "$bin" --bench --warm-up-time 1 --measurement-time 3 --noplot "$FILTER" 2>/dev/null |
            awk '/^[A-Za-z_0-9\/]+ *$/ { name = $1; next }
                 /time:/ { if ($1 != "time:") { name = $1 }; sub(/.*time: */, ""); printf "%-48s %s\n", name, $0 }'
    done
done
