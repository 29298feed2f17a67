#!/usr/bin/env bash
# Every test layer, in order (`npm test`): fmt, clippy, doc, native, wasm, build (`npm run
# build`: www/pkg and the static site dist/), e2e, site (page tests against dist/), python
# (the PyO3 package in python/, scripts/test-python.sh). A failing
# layer does not stop the others; the exit status is non-zero if any failed. A layer that runs
# no tests counts as failed.
# Each layer's output is also kept in target/test-logs/LAYER.log.
set -uo pipefail
cd "$(dirname "$0")/.."

echo "[test] bash scripts/setup.sh"
if ! bash scripts/setup.sh; then
    echo "[test] setup FAILED: nothing was tested"
    exit 1
fi
# shellcheck source=scripts/env.sh
source scripts/env.sh

LOGS=target/test-logs
mkdir -p "$LOGS"
SUMMARY=()
FAILED=0

# Sum of "N passed" over cargo-style "test result:" lines (cargo test, wasm-bindgen-test-runner).
cargo_passed() {
    grep -Eo 'test result: [a-zA-Z]+\. [0-9]+ passed' "$1" | awk '{ n += $4 } END { print n + 0 }'
}
# The "pass N" line of node --test's summary (TAP "# pass N" or spec "ℹ pass N").
node_passed() {
    grep -Eo '^(# |ℹ )pass [0-9]+' "$1" | awk '{ n += $3 } END { print n + 0 }'
}

# The "N passed" of pytest's closing line.
pytest_passed() {
    grep -Eo '[0-9]+ passed' "$1" | tail -n 1 | awk '{ n += $1 } END { print n + 0 }'
}

# layer NAME COUNTER CMD...: runs CMD, logging to $LOGS/NAME.log. COUNTER is a function that
# prints how many tests passed (or "-" when the layer is a check, not a test run).
layer() {
    local name=$1 counter=$2
    shift 2
    local log="$LOGS/$name.log" start=$SECONDS status=ok note=""
    printf '\n\033[1m[test] %s:\033[0m %s\n' "$name" "$*"
    if ! "$@" 2>&1 | tee "$log"; then
        status=FAILED
    elif [ "$counter" != - ]; then
        local passed
        passed=$("$counter" "$log")
        if [ "$passed" -gt 0 ]; then
            note=", $passed passed"
        else
            status=FAILED
            note=", no tests ran"
        fi
    fi
    [ "$status" = ok ] || FAILED=1
    local line
    line=$(printf '[test] %s %s %s (%d s%s)' "$name" "$(printf '%*s' $((12 - ${#name})) '' | tr ' ' .)" \
        "$status" $((SECONDS - start)) "$note")
    SUMMARY+=("$line")
    echo "$line"
}

layer fmt - cargo fmt --all -- --check
layer clippy - cargo clippy --all-targets -- -D warnings
layer doc - env RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
layer native cargo_passed cargo test --release
layer wasm cargo_passed wasm_env wasm-pack test --headless --chrome --release -- --lib --test web --test numerics
layer build - npm run --silent build
layer e2e node_passed node --test tests/e2e/
# The built site (dist/) as a plain static host serves it under a sub-path: the page tests of
# solving and the worker pool, share links and exports again (tests/e2e/harness.mjs DG_SITE).
layer site node_passed env DG_SITE=dist node --test tests/e2e/page.test.mjs tests/e2e/share.test.mjs tests/e2e/exports.test.mjs
# The wheel of python/ built into target/py-venv, and pytest against it and the CLI.
layer python pytest_passed bash scripts/test-python.sh

printf '\n'
printf '%s\n' "${SUMMARY[@]}"
if [ "$FAILED" != 0 ]; then
    echo "[test] FAILED (logs in $LOGS/)"
    exit 1
fi
echo "[test] all layers passed"
