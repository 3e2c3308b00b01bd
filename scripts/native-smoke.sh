#!/usr/bin/env bash
# Opens the native app under Xvfb on the paper's arm, takes a screenshot and checks that
# the window drew something (not one flat colour). Usage: native-smoke.sh BIN [OUT.png]
set -euo pipefail
bin=$1
out=${2:-/tmp/opspace-native.png}
display=:97
Xvfb "$display" -screen 0 1440x900x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
home=$(mktemp -d)
cleanup() { kill "$app" "$xvfb" 2>/dev/null || true; rm -rf "$home"; }
trap cleanup EXIT
sleep 1
# A fresh HOME: no stored session, so the window opens on the paper's initial design.
HOME="$home" XDG_DATA_HOME="$home" DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 "$bin" --preset khatib-burdick-1986-initial >/tmp/opspace-native.log 2>&1 &
app=$!
sleep 8
kill -0 "$app" || { echo "native app exited early:"; cat /tmp/opspace-native.log; exit 1; }
DISPLAY="$display" import -window root "$out"
colours=$(convert "$out" -colors 16 -format '%k' info:)
echo "native smoke: screenshot $out with $colours colours"
[ "$colours" -gt 4 ] || { echo "native window looks blank"; exit 1; }
