#!/usr/bin/env bash
# Installs everything the build and the tests need, skipping what is already there.
#
#   scripts/setup.sh            everything (Rust wasm32 toolchain, wasm-bindgen, wasm-pack,
#                               Chromium + ChromeDriver, npm packages)
#   scripts/setup.sh --no-browser   skip Chromium and the Python test venv (enough for
#                                   `npm start` and `npm run build`)
#
# The wasm32 toolchain is found in this order:
#   1. a Rust whose wasm32-unknown-unknown standard library is installed already;
#   2. `rustup target add wasm32-unknown-unknown` (with a short timeout: it hangs offline);
#   3. Debian's rustc-web (Rust with a WebAssembly back end) and a wasm32 std built once
#      from rust-web-src with cargo's build-std (see ../shared/TOOLCHAIN.md).
# The choice is written to target/toolchain.env, which scripts/env.sh reads.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$PWD
WANT_BROWSER=1
[ "${1:-}" = "--no-browser" ] && WANT_BROWSER=0

step() { printf '\033[1m[setup]\033[0m %s\n' "$*"; }
fail() {
    printf '\033[31m[setup] FAILED:\033[0m %s\n' "$1" >&2
    shift
    for line in "$@"; do printf '        %s\n' "$line" >&2; done
    exit 1
}

SUDO=""
if [ "$(id -u)" != 0 ]; then
    command -v sudo >/dev/null 2>&1 && SUDO="sudo"
fi

APT_UPDATED=0
apt_install() {
    command -v apt-get >/dev/null 2>&1 ||
        fail "need the packages: $*" "apt-get is not available; install them with your package manager and re-run."
    if [ "$APT_UPDATED" = 0 ]; then
        step "apt-get update"
        $SUDO apt-get update -qq || fail "apt-get update" "check the network access to the Debian mirrors."
        APT_UPDATED=1
    fi
    step "apt-get install $*"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "$@" >/dev/null ||
        fail "apt-get install $*" "run it by hand to see the error."
}

mkdir -p target
export PATH="$HOME/.cargo/bin:$PATH"
command -v cargo >/dev/null 2>&1 || fail "no cargo on PATH" "install Rust (https://rustup.rs) and re-run."

has_wasm_std() { # $1 = rustc binary
    local dir
    dir=$("$1" --print target-libdir --target wasm32-unknown-unknown 2>/dev/null) || return 1
    compgen -G "$dir/libstd-*.rlib" >/dev/null
}

# ---------------------------------------------------------------- wasm32 Rust toolchain
WASM_PATH_PREFIX=""
# DG_WASM_ROUTE=debian forces the Debian route (to check it on a machine that has the target).
FORCE_DEBIAN=0
if [ "${DG_WASM_ROUTE:-}" = debian ]; then
    step "wasm32 target: Debian route forced by DG_WASM_ROUTE=debian"
    FORCE_DEBIAN=1
fi
if [ "$FORCE_DEBIAN" = 0 ] && has_wasm_std rustc; then
    step "wasm32 target: installed for $(rustc --version)"
elif [ -x /usr/bin/rustc ] && [ -e /usr/bin/rust-lld ] && has_wasm_std /usr/bin/rustc; then
    step "wasm32 target: Debian $(/usr/bin/rustc --version) with a locally built std"
    WASM_PATH_PREFIX=/usr/bin
else
    ok=0
    if [ "$FORCE_DEBIAN" = 0 ] && command -v rustup >/dev/null 2>&1; then
        step "wasm32 target: trying rustup (60 s timeout)"
        if timeout 60 rustup target add wasm32-unknown-unknown >/dev/null 2>&1 && has_wasm_std rustc; then
            ok=1
            step "wasm32 target: installed by rustup"
        else
            step "wasm32 target: rustup could not download it; using Debian's rustc-web"
        fi
    fi
    if [ "$ok" = 0 ]; then
        # rust-web-llvm provides /usr/bin/rust-lld (a link to lld-22), the wasm linker.
        if ! dpkg -s rustc-web cargo-web rust-web-src rust-web-llvm lld-22 >/dev/null 2>&1 || ! [ -e /usr/bin/rust-lld ]; then
            apt_install rustc-web cargo-web rust-web-src rust-web-llvm lld-22
        fi
        [ -x /usr/bin/rustc ] || fail "Debian's rustc-web did not install /usr/bin/rustc"
        if ! has_wasm_std /usr/bin/rustc; then
            step "building the wasm32 standard library from rust-web-src (one time, about 3 minutes)"
            build=$(mktemp -d)
            mkdir -p "$build/src"
            printf '[package]\nname = "stdbuild"\nversion = "0.0.0"\nedition = "2021"\n[lib]\npath = "src/lib.rs"\n' >"$build/Cargo.toml"
            : >"$build/src/lib.rs"
            (cd "$build" && PATH=/usr/bin:$PATH RUSTC_BOOTSTRAP=1 /usr/bin/cargo build -q --release \
                --target wasm32-unknown-unknown -Z build-std=std,panic_abort,test) ||
                fail "build-std of the wasm32 standard library" "see the cargo output above; rust-web-src must match rustc-web's version."
            libdir=$(/usr/bin/rustc --print sysroot)/lib/rustlib/wasm32-unknown-unknown/lib
            $SUDO mkdir -p "$libdir"
            for f in "$build"/target/wasm32-unknown-unknown/release/deps/lib*.rlib; do
                case "$(basename "$f")" in libstdbuild-*) continue ;; esac
                $SUDO cp "$f" "$libdir/"
            done
            rm -rf "$build"
            has_wasm_std /usr/bin/rustc || fail "the wasm32 std was built but rustc does not find it in $libdir"
        fi
        [ -e /usr/bin/rust-lld ] || fail "the wasm linker /usr/bin/rust-lld is missing" "install rust-web-llvm and lld-22."
        WASM_PATH_PREFIX=/usr/bin
        step "wasm32 target: Debian $(/usr/bin/rustc --version)"
    fi
fi
printf 'WASM_PATH_PREFIX=%s\n' "$WASM_PATH_PREFIX" >target/toolchain.env

# ---------------------------------------------------------------- wasm-bindgen-cli, wasm-pack
BINDGEN_VERSION=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/, ""); print; exit}' Cargo.lock)
[ -n "$BINDGEN_VERSION" ] || fail "could not read the wasm-bindgen version from Cargo.lock"
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" = "$BINDGEN_VERSION" ]; then
    step "wasm-bindgen-cli $BINDGEN_VERSION: installed"
else
    step "cargo install wasm-bindgen-cli $BINDGEN_VERSION (5-8 minutes)"
    cargo install -q wasm-bindgen-cli --version "$BINDGEN_VERSION" ||
        fail "cargo install wasm-bindgen-cli --version $BINDGEN_VERSION" "check access to crates.io."
fi
if command -v wasm-pack >/dev/null 2>&1; then
    step "wasm-pack: $(wasm-pack --version)"
else
    step "cargo install wasm-pack (about 5 minutes)"
    cargo install -q wasm-pack --locked || fail "cargo install wasm-pack --locked" "check access to crates.io."
fi

# ---------------------------------------------------------------- Chromium for the browser tests
if [ "$WANT_BROWSER" = 1 ]; then
    if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; then
        step "chromium + chromedriver: installed"
    else
        apt_install chromium chromium-driver
    fi
fi

# ---------------------------------------------------------------- npm packages
# playwright-core drives Chromium in the e2e tests; @axe-core/playwright runs axe-core there.
if [ -d node_modules/playwright-core ] && [ -d node_modules/@axe-core/playwright ] && [ node_modules/.package-lock.json -nt package-lock.json ]; then
    step "npm packages: installed"
else
    step "npm ci"
    npm ci --no-audit --no-fund --loglevel=error || fail "npm ci" "check access to the npm registry."
fi
# ---------------------------------------------------------------- Python test layer
# python3 with venv, then target/py-venv with python/requirements-test.txt (scripts/py-env.sh).
if [ "$WANT_BROWSER" = 1 ]; then
    if ! command -v python3 >/dev/null 2>&1 || ! python3 -c 'import venv, ensurepip' 2>/dev/null; then
        apt_install python3 python3-venv python3-pip
    fi
    bash scripts/py-env.sh || fail "the Python venv (scripts/py-env.sh)" "see the pip output above."
fi
step "ready"
