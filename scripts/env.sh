# Sourced by the other scripts: the PATH that cargo and wasm-pack need.
#
#   source scripts/env.sh
#   wasm_env wasm-pack build ...     # runs with the wasm-capable toolchain first on PATH
#
# scripts/setup.sh writes target/toolchain.env. WASM_PATH_PREFIX is empty when rustup's
# toolchain has the wasm32 target, or /usr/bin when Debian's rustc-web is the one that does.

export PATH="$HOME/.cargo/bin:$PATH"

WASM_PATH_PREFIX=""
_dg_env_file="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/target/toolchain.env"
if [ -f "$_dg_env_file" ]; then
    WASM_PATH_PREFIX=$(sed -n 's/^WASM_PATH_PREFIX=//p' "$_dg_env_file" | tail -n 1)
fi
unset _dg_env_file
export WASM_PATH_PREFIX

# wasm_env CMD ARGS...: runs CMD with WASM_PATH_PREFIX (if set) first on PATH.
wasm_env() {
    if [ -n "$WASM_PATH_PREFIX" ]; then
        PATH="$WASM_PATH_PREFIX:$PATH" "$@"
    else
        "$@"
    fi
}
