#!/usr/bin/env bash
# `npm test` on a busy machine, as docs/testing.md reports it: RUNS times in a row, each in a
# fresh clone of this checkout's HEAD, while HOGS CPU-bound processes (`yes > /dev/null`) run.
#
#   bash scripts/busy-test.sh [RUNS] [HOGS]      (defaults: 3 runs, 2 hogs)
#
# Each run's output is kept in target/busy-test/run-N.log; a summary line per run (seconds,
# the 1-minute load average's minimum, median and maximum over the run, the layer times) goes to target/busy-test/summary.txt
# and to standard output. Stops at the first failing run. The toolchain itself (Chromium,
# wasm-bindgen, wasm-pack) is installed once by scripts/setup.sh and not counted.
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
RUNS=${1:-3}
HOGS=${2:-2}
OUT=$ROOT/target/busy-test
mkdir -p "$OUT"
: >"$OUT/summary.txt"

bash scripts/setup.sh >/dev/null || { echo "[busy-test] setup failed" >&2; exit 1; }

HOG_PIDS=()
stop_hogs() { [ ${#HOG_PIDS[@]} -gt 0 ] && kill "${HOG_PIDS[@]}" 2>/dev/null; HOG_PIDS=(); }
trap stop_hogs EXIT
for _ in $(seq "$HOGS"); do
    yes >/dev/null &
    HOG_PIDS+=($!)
done
echo "[busy-test] $HOGS CPU hogs running (pids ${HOG_PIDS[*]}); $RUNS runs of npm test on $(nproc) cores"
sleep 5 # let the load average see the hogs before the first reading

status=0
for i in $(seq "$RUNS"); do
    clone=$(mktemp -d /tmp/dg-busy-XXXXXX)
    git clone -q --no-local "$ROOT" "$clone"
    # The 1-minute load average every 15 s while the run lasts.
    (while :; do cut -d' ' -f1 /proc/loadavg; sleep 15; done) >"$OUT/load-$i.txt" &
    sampler=$!
    start=$SECONDS
    (cd "$clone" && npm test) >"$OUT/run-$i.log" 2>&1
    rc=$?
    took=$((SECONDS - start))
    kill "$sampler" 2>/dev/null
    load=$(sort -n "$OUT/load-$i.txt" | awk '{ v[NR] = $1; s += $1 } END { printf "load min %s, median %s, max %s", v[1], v[int((NR + 1) / 2)], v[NR] }')
    # test.sh prints each layer's line when it ends and all of them again at the end: the last 8.
    layers=$(grep -E '^\[test\] [a-z0-9]+ \.+ ' "$OUT/run-$i.log" | tail -n 8 | sed -E 's/^\[test\] ([a-z0-9]+) \.+ ([A-Z]+) \(([0-9]+) s.*/\1 \2 \3s/' | tr '\n' ';')
    line="run $i: exit $rc, ${took} s, $load; $layers"
    echo "$line" | tee -a "$OUT/summary.txt"
    rm -rf "$clone"
    if [ "$rc" != 0 ]; then
        echo "[busy-test] run $i failed; its log is $OUT/run-$i.log"
        status=1
        break
    fi
done
exit $status
