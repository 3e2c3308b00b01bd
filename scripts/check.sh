#!/usr/bin/env bash
# The one test command (the README's, and CI's through .ci/run): installs what is
# missing, then fmt, clippy, every test, doc tests, a wasm32 check, the Trunk build, the
# browser end-to-end test and the native smoke test under Xvfb.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# Builds go where cargo puts them (./target, shared with the README's `cargo run`) unless
# CARGO_TARGET_DIR says otherwise; CI sets it to a cache outside its fresh clone.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
export CARGO_TERM_COLOR=never
step() { printf '\n==> %s\n' "$*"; }

step "install tools"
bash scripts/install-tools.sh

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo test (release: shares the build with the app and the benchmarks)"
cargo test --workspace --release --all-targets
cargo test --workspace --release --doc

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
