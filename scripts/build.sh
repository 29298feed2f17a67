#!/usr/bin/env bash
# Builds the WebAssembly package into www/pkg/ (installing what is missing first).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "[build] bash scripts/setup.sh --no-browser"
bash scripts/setup.sh --no-browser

# shellcheck source=scripts/env.sh
source scripts/env.sh
if [ -n "$WASM_PATH_PREFIX" ]; then
    echo "[build] using the wasm32 toolchain in $WASM_PATH_PREFIX"
fi
echo "[build] wasm-pack build --target web --release --out-dir www/pkg --no-typescript"
wasm_env wasm-pack build --target web --release --out-dir www/pkg --no-typescript
echo "[build] done: www/pkg/$(cd www/pkg && ls ./*.wasm | xargs -n1 basename | tr '\n' ' ')"
