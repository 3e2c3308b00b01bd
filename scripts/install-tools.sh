#!/usr/bin/env bash
# Installs what the checks need on a fresh machine, and skips whatever is
# already there at the right version. Safe to run again.
set -euo pipefail

TRUNK_VERSION=0.21.14
# Must equal the wasm-bindgen version that Cargo.lock pulls in (and Trunk.toml).
WASM_BINDGEN_VERSION=0.2.130

root=$(cd "$(dirname "$0")/.." && pwd)
# Tool builds go to a cache outside the clone so that a second run is free.
export CARGO_TARGET_DIR="${HOME}/.cache/opspace-tools-target"

log() { printf '[install-tools] %s\n' "$*"; }

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "adding rust target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

apt_packages=()
command -v chromium >/dev/null || apt_packages+=(chromium)
command -v Xvfb >/dev/null || apt_packages+=(xvfb)
[ -x /usr/bin/import ] || apt_packages+=(imagemagick)
command -v xdotool >/dev/null || apt_packages+=(xdotool)
# The Python package's build and tests (a venv; pip fetches maturin and numpy).
command -v python3 >/dev/null || apt_packages+=(python3 python3-venv python3-dev)
python3 -c "import venv, ensurepip" 2>/dev/null || apt_packages+=(python3-venv)
# OpenGL and X libraries for the native window under Xvfb (Mesa llvmpipe).
for pkg in libgl1-mesa-dri libegl1 libxkbcommon-x11-0 libxcursor1 libxi6 libxrandr2; do
  dpkg -s "$pkg" >/dev/null 2>&1 || apt_packages+=("$pkg")
done
if [ ${#apt_packages[@]} -gt 0 ]; then
  log "apt-get install ${apt_packages[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${apt_packages[@]}" >/dev/null
fi

if [ "$(trunk --version 2>/dev/null || true)" != "trunk ${TRUNK_VERSION}" ]; then
  log "cargo install trunk ${TRUNK_VERSION} (about 16 min on 2 cores)"
  cargo install --locked trunk --version "${TRUNK_VERSION}"
fi

if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen ${WASM_BINDGEN_VERSION}" ]; then
  # Not --locked: its lock file pins a crate version the registry no longer serves.
  log "cargo install wasm-bindgen-cli ${WASM_BINDGEN_VERSION} (about 7 min)"
  cargo install wasm-bindgen-cli --version "${WASM_BINDGEN_VERSION}"
fi

if [ ! -d "${root}/tests/browser/node_modules/playwright-core" ] || [ ! -x "${root}/tests/browser/node_modules/.bin/wasm-opt" ]; then
  log "npm ci in tests/browser (playwright-core, no browser download; binaryen's wasm-opt)"
  (cd "${root}/tests/browser" && npm ci --no-audit --no-fund)
fi
log "tools ready"
