#!/usr/bin/env bash
# The Python layer: builds the wheel of python/ (maturin, PyO3) into target/py-venv and runs
# pytest against it and the CLI (the reference its results are compared with); first fmt and
# clippy of the python crate. The wheel is
# rebuilt only when its sources (python/, src/, the manifests) changed since the last build.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/py-env.sh
VENV=target/py-venv
CLI_TARGET=${CARGO_TARGET_DIR:-$PWD/target}

# The python crate is not in the root's build, so the fmt and clippy layers do not see it.
echo "[python] cargo fmt --check and cargo clippy --all-targets -- -D warnings in python/"
(cd python && cargo fmt -- --check && PYO3_PYTHON="$PWD/../$VENV/bin/python" \
    CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/../target/py-build} cargo clippy -q --all-targets -- -D warnings)

echo "[python] cargo build --release --bin diffusion-guidance (the CLI the tests compare with)"
cargo build --release --bin diffusion-guidance

# The library embeds its git commit in every result's provenance (build.rs): a new commit or
# a change in the checkout's state is a new wheel too.
stamp=$({ git rev-parse HEAD 2>/dev/null; git status --porcelain --untracked-files=no 2>/dev/null; } | sha256sum | cut -d' ' -f1)
stamp=$stamp-$(find build.rs src python/src python/diffusion_guidance Cargo.toml Cargo.lock \
    python/Cargo.toml python/Cargo.lock python/pyproject.toml -type f ! -name '*.pyc' -print0 |
    sort -z | xargs -0 sha256sum | sha256sum | cut -d' ' -f1)
if [ "$(cat "$VENV/.wheel" 2>/dev/null)" = "$stamp" ] && "$VENV/bin/python" -c 'import diffusion_guidance' 2>/dev/null; then
    echo "[python] wheel: up to date"
else
    echo "[python] pip install ./python (maturin builds the wheel from source)"
    # The python crate's own target dir, beside the root crate's; maturin is in the venv.
    PATH="$PWD/$VENV/bin:$PATH" CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target/py-build} \
        "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-build-isolation \
        --force-reinstall --no-deps ./python
    echo "$stamp" >"$VENV/.wheel"
fi

# From the root, so that the installed package is imported, not python/diffusion_guidance.
DG_CLI="$CLI_TARGET/release/diffusion-guidance" exec "$VENV/bin/python" -m pytest python/tests -q -p no:cacheprovider "$@"
