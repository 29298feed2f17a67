#!/usr/bin/env bash
# The Python test layer's virtual environment, target/py-venv, with the packages of
# python/requirements-test.txt, skipping what is there (a stamp holds the requirements' hash).
# Run by scripts/setup.sh and scripts/test-python.sh; needs python3 (3.9 or later) with venv.
set -euo pipefail
cd "$(dirname "$0")/.."

VENV=target/py-venv
REQUIREMENTS=python/requirements-test.txt
step() { printf '\033[1m[setup]\033[0m %s\n' "$*"; }
fail() {
    printf '\033[31m[setup] FAILED:\033[0m %s\n' "$1" >&2
    exit 1
}

PYTHON=${PYTHON:-python3}
command -v "$PYTHON" >/dev/null 2>&1 || fail "no $PYTHON on PATH (install python3 and python3-venv)"
"$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 9))' ||
    fail "$PYTHON is $("$PYTHON" --version 2>&1); the package needs Python 3.9 or later"

if ! [ -x "$VENV/bin/python" ]; then
    step "python venv: creating $VENV"
    mkdir -p target
    "$PYTHON" -m venv "$VENV" || fail "$PYTHON -m venv $VENV (on Debian: apt-get install python3-venv)"
fi
want=$(sha256sum "$REQUIREMENTS" | cut -d' ' -f1)
if [ "$(cat "$VENV/.requirements" 2>/dev/null)" = "$want" ]; then
    step "python packages: installed ($VENV)"
else
    step "pip install -r $REQUIREMENTS (into $VENV)"
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check -r "$REQUIREMENTS" ||
        fail "pip install -r $REQUIREMENTS: check access to PyPI"
    echo "$want" >"$VENV/.requirements"
fi
