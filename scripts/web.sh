#!/usr/bin/env bash
# Builds the browser version with Trunk (offline, pinned tools) into dist/ and serves it
# on http://127.0.0.1:${PORT:-8080}/. With --build-only it stops after the build.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# The same target directory as `cargo run` and scripts/check.sh (./target unless set).
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
[ -x tests/browser/node_modules/.bin/wasm-opt ] && command -v trunk >/dev/null || bash scripts/install-tools.sh
# Trunk finds wasm-opt (npm's binaryen, pinned in Trunk.toml) on PATH.
export PATH="$root/tests/browser/node_modules/.bin:$PATH"
# Trunk runs cargo with --offline: make sure every crate is in the local registry.
cargo fetch --target wasm32-unknown-unknown >/dev/null
trunk build --release
[ "${1:-}" = "--build-only" ] && exit 0
port=${PORT:-8080}
echo "OpSpace Explorer: open http://127.0.0.1:${port}/ (Ctrl-C to stop)"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory dist
