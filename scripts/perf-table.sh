#!/usr/bin/env bash
# Re-runs the native rows of the "Current figures" table of docs/performance.md and prints
# them as Markdown table rows (what | min / median / max | command | commit, date), with the
# load average before and after each row, so that the table can be regenerated.
#
#   bash scripts/perf-table.sh [--runs N] [--full]
#
# --runs N   runs of each timed command (default 5; at most 3 of those taking seconds, one
#            of `figures` and `bench`; Criterion takes its own samples)
# --full     also the slow rows: the 2D multistart (`solve` on the 2D preset, about 20 s a
#            run on a quiet machine) and the paper's method (`bench`, over 3 minutes, one run)
#
# A few minutes on 2 cores without --full, the build not counted (2 min 46 s with --runs 1 at
# load average 11 – 14). Runs under `nice -n 10`. The in-browser rows (tests/e2e/bench.mjs,
# bench2d.mjs, drag_probe.mjs) need the wasm build and Chromium and are run by hand; see
# docs/performance.md.
set -euo pipefail
cd "$(dirname "$0")/.."

RUNS=5
FULL=0
while [ $# -gt 0 ]; do
    case "$1" in
        --runs) RUNS=$2; shift 2 ;;
        --full) FULL=1; shift ;;
        *) echo "usage: bash scripts/perf-table.sh [--runs N] [--full]" >&2; exit 2 ;;
    esac
done
case "$RUNS" in
    '' | *[!0-9]* | 0) echo "--runs: a whole number of at least 1, got '$RUNS'" >&2; exit 2 ;;
esac

SLOW_RUNS=$((RUNS < 3 ? RUNS : 3)) # for the rows that take seconds a run
NICE="nice -n 10"
DG=target/release/diffusion-guidance
EX=target/release/examples
PRESET_2D='{"dimension": 2, "modes": 8, "intervals": 50, "advection": [0.3, 0], "actuators": [{"start": [0.3, 0.5], "half_width": 0.1}, {"start": [0.7, 0.5], "half_width": 0.1}]}'
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

COMMIT=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
git diff --quiet HEAD 2>/dev/null || COMMIT="$COMMIT (with local changes)"
DAY=$(date -u +%Y-%m-%d)

echo "[perf-table] building (cargo build --release --bins --examples) ..." >&2
$NICE cargo build --release --bins --examples --quiet

load() { awk '{ printf "%.1f", $1 }' /proc/loadavg; }

# A number of milliseconds, written with a unit and 3 significant digits.
fmt() {
    awk -v v="$1" 'BEGIN {
        if (v >= 100000) printf "%.0f s", v / 1000;
        else if (v >= 10000) printf "%.1f s", v / 1000;
        else if (v >= 1000) printf "%.2f s", v / 1000;
        else if (v >= 100) printf "%.0f ms", v;
        else if (v >= 10) printf "%.1f ms", v;
        else if (v >= 1) printf "%.2f ms", v;
        else printf "%.3f ms", v;
    }'
}

# Numbers (one a line, milliseconds) on standard input → "min / median / max (n = K)".
spread() {
    local sorted n min max med
    sorted=$(sort -g)
    n=$(printf '%s\n' "$sorted" | grep -c .)
    [ "$n" -gt 0 ] || { echo "no value"; return; }
    min=$(printf '%s\n' "$sorted" | head -n1)
    max=$(printf '%s\n' "$sorted" | tail -n1)
    med=$(printf '%s\n' "$sorted" | awk '{a[NR] = $1} END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }')
    echo "$(fmt "$min") / $(fmt "$med") / $(fmt "$max") (n = $n)"
}

# row WHAT VALUE COMMAND LOAD_BEFORE: the load goes into VALUE's "(n = K)", or after it.
row() {
    local command=${3//|/\\|} # a | in a table cell, even in code, is written \|
    local loads="load $4 → $(load)" value=$2
    case "$value" in
        *"(n = "*) value=$(printf '%s' "$value" | sed "s/(n = \([0-9]*\))/(n = \1; $loads)/") ;;
        *) value="$value ($loads)" ;;
    esac
    printf '| %s | %s | `%s` | %s, %s |\n' "$1" "$value" "$command" "$COMMIT" "$DAY"
}

# Wall time of a command in milliseconds, its output discarded (shown if it fails).
wall_ms() {
    local t0 t1
    t0=$(date +%s%N)
    if ! "$@" >"$TMP/last.out" 2>&1; then
        echo "[perf-table] failed: $*" >&2
        tail -n 5 "$TMP/last.out" >&2
        exit 1
    fi
    t1=$(date +%s%N)
    echo $(((t1 - t0) / 1000000))
}

echo "[perf-table] commit $COMMIT, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
echo "| what | min / median / max | command | commit, date |"
echo "|---|---|---|---|"

# --- one cost of the paper example, the machine's speed on the day -----------------------
l0=$(load)
for _ in $(seq "$RUNS"); do
    SCHEME=Splitting $NICE "$EX/sweep_time"
done >"$TMP/sweep_time"
row "one cost, paper example (a_IC² = 10, \"constant +\", the splitting, its default), fastest of 15 batches of 200" \
    "$(sed -n 's/.*: cost \([0-9.]*\) ms.*/\1/p' "$TMP/sweep_time" | spread)" \
    "SCHEME=Splitting cargo run --release --example sweep_time" "$l0"
row "one cost and gradient, the same" \
    "$(sed -n 's/.*cost and gradient \([0-9.]*\) ms.*/\1/p' "$TMP/sweep_time" | spread)" \
    "SCHEME=Splitting cargo run --release --example sweep_time" "$l0"

# --- Criterion ------------------------------------------------------------------------------
BENCHES='^(cost|cost_and_gradient)/(splitting|rk4)$|^solve/(single_start_ap|multistart_ap)$|^two_d_n8_k50_m2/(cost|cost_and_gradient)/default$|^limits/modes64_k200_m1/splitting$|^mild_flow/(1d_n32_k50|2d_n8_k50_m2)/cost_and_gradient/eigenbasis$'
l0=$(load)
echo "[perf-table] cargo bench --bench solver (a few minutes) ..." >&2
$NICE cargo bench --quiet --bench solver -- --warm-up-time 1 --measurement-time 3 --noplot "$BENCHES" \
    >"$TMP/criterion" 2>&1 || { cat "$TMP/criterion" >&2; exit 1; }
# Each sample's time per iteration (ms) from Criterion's sample.json.
samples() {
    # Criterion's directory: the group, then the function's name with '/' made '_'.
    local group=${1%%/*} function=${1#*/}
    local f="target/criterion/$group/${function//\//_}/new/sample.json"
    [ -f "$f" ] || return 0
    local iters times
    iters=$(sed 's/.*"iters":\[\([^]]*\)\].*/\1/' "$f" | tr ',' '\n')
    times=$(sed 's/.*"times":\[\([^]]*\)\].*/\1/' "$f" | tr ',' '\n')
    paste <(printf '%s\n' "$iters") <(printf '%s\n' "$times") | awk '{ printf "%.6f\n", $2 / $1 / 1e6 }'
}
crit() { # crit ID WHAT
    row "$2" "$(samples "$1" | spread), Criterion samples" "cargo bench --bench solver -- --warm-up-time 1 --measurement-time 3 '^$1\$'" "$l0"
}
crit cost/splitting "one cost, paper example (a_IC² = 10, \"constant +\"), the splitting (the default)"
crit cost_and_gradient/splitting "one cost and gradient, the same"
crit cost/rk4 "one cost, the same with RK4 (the baseline)"
crit cost_and_gradient/rk4 "one cost and gradient, RK4"
crit solve/single_start_ap "a single-start AP solve, paper example (a_IC² = 10, \"constant +\")"
crit solve/multistart_ap "the AP multistart, paper example (a_IC² = 10; 9 starts, 5 run, 2 threads)"
crit two_d_n8_k50_m2/cost/default "one cost, 2D preset (n = 8, N = 64, K = 50, m = 2, v = (0.3, 0)), its default (the splitting)"
crit two_d_n8_k50_m2/cost_and_gradient/default "one cost and gradient, 2D preset"
crit limits/modes64_k200_m1/splitting "one cost and gradient at the size limit N = 64, K = 200 (the splitting, the default there)"
crit mild_flow/1d_n32_k50/cost_and_gradient/eigenbasis "one cost and gradient, mild flow in 1D (N = 32, K = 50, diffusivity 0.1, v = 0.5): the eigenbasis path, the default there"
crit mild_flow/2d_n8_k50_m2/cost_and_gradient/eigenbasis "one cost and gradient, mild flow in 2D (the 2D preset at diffusivity 0.1): the eigenbasis path"

# --- the command-line tool ----------------------------------------------------------------
l0=$(load)
for _ in $(seq "$RUNS"); do wall_ms $NICE "$DG" solve; done >"$TMP/solve"
row "\`solve\` of the paper example (\`{}\`: a_IC² = 1, 9 starts, 2 threads), wall" "$(spread <"$TMP/solve")" \
    "target/release/diffusion-guidance solve" "$l0"

l0=$(load)
for _ in $(seq "$RUNS"); do wall_ms $NICE taskset -c 0 "$DG" solve; done >"$TMP/solve1"
row "the same on one core, wall" "$(spread <"$TMP/solve1")" \
    "taskset -c 0 target/release/diffusion-guidance solve" "$l0"

l0=$(load)
for _ in $(seq "$RUNS"); do wall_ms $NICE "$DG" compare; done >"$TMP/compare"
row "\`compare\` of the paper example (AP, then P1 at its worst case), wall" "$(spread <"$TMP/compare")" \
    "target/release/diffusion-guidance compare" "$l0"

l0=$(load)
wall_ms $NICE "$DG" figures --out-dir "$TMP/figures" >"$TMP/figures.ms"
row "\`figures\`: Figs. 1–3 with their sweep (17 ξ0 × 2 a_IC², \`compare\` at each), wall" "$(spread <"$TMP/figures.ms")" \
    "target/release/diffusion-guidance figures --out-dir figures" "$l0"

# --- examples -------------------------------------------------------------------------------
l0=$(load)
for _ in $(seq "$SLOW_RUNS"); do $NICE "$EX/single_2d" "y constant +"; done >"$TMP/single_2d"
row "a single 2D AP start (2D preset, \"y constant +\", the time scheme's choice included)" \
    "$(sed -n 's/.*: *\([0-9.]*\) s,.*/\1/p' "$TMP/single_2d" | awk '{ print $1 * 1000 }' | spread), $(sed -n 's/.*s, *\([0-9]*\) evaluations.*/\1/p' "$TMP/single_2d" | sort -u | tr '\n' ' ')evaluations" \
    "cargo run --release --example single_2d 'y constant +'" "$l0"

l0=$(load)
for _ in $(seq "$RUNS"); do NOCOLD=1 $NICE "$EX/drag_path" | tail -n1; done >"$TMP/drag"
row "the page's scripted drag natively: ξ0 0.1 → 0.9 by 0.04, 21 warm re-solves, all of them" \
    "$(sed -n 's/re-solves: \([0-9.]*\) ms.*/\1/p' "$TMP/drag" | spread), $(sed -n 's/.*ms, \([0-9.]*\) fine.*/\1/p' "$TMP/drag" | sort -u | tr '\n' ' ')fine evaluations" \
    "NOCOLD=1 cargo run --release --example drag_path" "$l0"

if [ "$FULL" = 1 ]; then
    l0=$(load)
    printf '%s\n' "$PRESET_2D" >"$TMP/preset_2d.json"
    for _ in $(seq "$SLOW_RUNS"); do wall_ms $NICE "$DG" solve - <"$TMP/preset_2d.json"; done >"$TMP/solve2d"
    row "\`solve\` of the 2D preset (13 starts, 2 threads), wall" "$(spread <"$TMP/solve2d")" \
        "echo '$PRESET_2D' | target/release/diffusion-guidance solve -" "$l0"

    l0=$(load)
    $NICE "$DG" bench >"$TMP/bench" 2>/dev/null || true
    row "\`bench\`: the paper's method (2000 iterations) against ours, one thread each" \
        "$(grep -E "^ +paper's method|^ +ours \(L-BFGS\)|^speed ratio" "$TMP/bench" | tr -s ' ' | tr '\n' ';' | sed 's/;$//')" \
        "target/release/diffusion-guidance bench" "$l0"
fi
echo "[perf-table] done; load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
