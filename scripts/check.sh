#!/usr/bin/env bash
# The one test command (the README's, and CI's through .ci/run): installs what is
# missing, then fmt, clippy, every test, doc tests, the Python package's pytest suite, a
# wasm32 check, the Trunk build, the browser end-to-end test and the native smoke test
# under Xvfb.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# Builds go where cargo puts them (./target, shared with the README's `cargo run`) unless
# CARGO_TARGET_DIR says otherwise; CI sets it to a cache outside its fresh clone.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
export CARGO_TERM_COLOR=never
step() { printf '\n==> %s\n' "$*"; }
# The Python package (crates/opspace-py) is a workspace member built as an extension
# module everywhere, by cargo and by pip's maturin alike, for the venv's interpreter: the
# same settings, so that neither rebuilds what the other built.
venv="$CARGO_TARGET_DIR/py-venv"
export PYO3_BUILD_EXTENSION_MODULE=1 PYO3_PYTHON="$venv/bin/python"

step "install tools"
bash scripts/install-tools.sh

step "python venv (fresh)"
python3 -m venv --clear "$venv"

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo test (release: shares the build with the app and the benchmarks)"
cargo test --workspace --release --all-targets
cargo test --workspace --release --doc

step "python package: pip install ./crates/opspace-py into the fresh venv, then pytest"
start=$(date +%s)
"$venv/bin/pip" install -q --disable-pip-version-check pytest pycapacity
"$venv/bin/pip" install -q --disable-pip-version-check ./crates/opspace-py
OPSPACE_CLI="$CARGO_TARGET_DIR/release/opspace" "$venv/bin/python" -m pytest -q crates/opspace-py/tests
echo "python package: $(( $(date +%s) - start )) s"

step "cargo clippy -D warnings (native and wasm32)"
cargo clippy --workspace --all-targets --release -- -D warnings
CLIPPY_CONF_DIR="$root/scripts/clippy-wasm" cargo clippy -p opspace -p opspace-app -p opspace-worker --release --target wasm32-unknown-unknown -- -D warnings

step "wasm32 check of the core without default features"
cargo check -p opspace --no-default-features --target wasm32-unknown-unknown

step "trunk build (offline)"
bash scripts/web.sh --build-only

step "browser end-to-end test (headless Chromium)"
cargo build --release -p opspace-cli
(cd tests/browser && DIST="$root/dist" SHOTS="${SHOTS:-/tmp}" OPSPACE_CLI="$CARGO_TARGET_DIR/release/opspace" node --test)

step "native smoke test under Xvfb"
cargo build --release -p opspace-app
bash scripts/native-smoke.sh "$CARGO_TARGET_DIR/release/opspace-app" "${SHOTS:-/tmp}/opspace-native.png"

step "all checks passed"
