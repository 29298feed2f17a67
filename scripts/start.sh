#!/usr/bin/env bash
# Builds the wasm package and serves www/ on http://127.0.0.1:${PORT:-8080}/ (`npm start`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
exec node scripts/serve.mjs
