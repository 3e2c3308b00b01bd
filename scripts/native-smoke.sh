#!/usr/bin/env bash
# Opens the native app under Xvfb on the paper's arm, checks that the window drew
# something (not one flat colour), drags the gravity slider with xdotool and checks from
# the app's JSON snapshot that the design changed; prints the frame CPU times it saw and
# keeps a screenshot. Then the same on the Franka Panda in 3-D, dragging joint 1's slider
# (screenshot OUT-panda.png). Usage: native-smoke.sh BIN [OUT.png]
set -euo pipefail
bin=$1
out=${2:-/tmp/opspace-native.png}
display=:97
home=$(mktemp -d)
snapshot="$home/snapshot.json"
Xvfb "$display" -screen 0 1440x900x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
app=""
cleanup() { [ -n "$app" ] && kill "$app" 2>/dev/null; kill "$xvfb" 2>/dev/null || true; rm -rf "$home"; }
trap cleanup EXIT
sleep 1
# A fresh HOME: no stored session, so the window opens on the paper's initial design.
HOME="$home" XDG_DATA_HOME="$home" DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 OPSPACE_SNAPSHOT="$snapshot" \
  "$bin" --preset khatib-burdick-1986-initial >"$home/app.log" 2>&1 &
app=$!
for _ in $(seq 1 30); do [ -s "$snapshot" ] && break; sleep 0.5; done
kill -0 "$app" || { echo "native app exited early:"; cat "$home/app.log"; exit 1; }
[ -s "$snapshot" ] || { echo "native app wrote no snapshot"; exit 1; }
sleep 2
DISPLAY="$display" import -window root "$out"
colours=$(convert "$out" -colors 16 -format '%k' info:)
echo "native smoke: screenshot $out with $colours colours"
[ "$colours" -gt 4 ] || { echo "native window looks blank"; exit 1; }
field() { python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print(s["design"]["gravity"] if sys.argv[2]=="gravity" else s[sys.argv[2]])' "$snapshot" "$1"; }
# The frame figures of what happened since FRAMES_BEFORE / UPDATES_BEFORE (the histories
# keep the last 120): report LABEL FRAMES_BEFORE UPDATES_BEFORE. Called right after a drag,
# it reports the drag's frames (the refinement after the release is not a drag's).
report() {
  python3 - "$snapshot" "$1" "$2" "$3" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
label, frames_before, updates_before = sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
def stats(history, total, before):
    xs = history[max(0, len(history) - (total - before)):]
    xs_sorted = sorted(xs)
    p95 = xs_sorted[min(len(xs) - 1, int(0.95 * len(xs)))]
    return f"{len(xs)} frames: mean {sum(xs) / len(xs):.1f} ms, 95th percentile {p95:.1f} ms, worst {max(xs):.1f} ms"
print(f"native smoke, {label}: frame CPU", stats(s["frame_cpu_ms_history"], s["frames_measured"], frames_before))
print(f"native smoke, {label}: app update", stats(s["ui_ms_history"], s["updates"], updates_before))
print(f"native smoke, {label}: of which the core's computations",
      stats(s["compute_ms_history"], s["updates"], updates_before))
print(f"native smoke, {label}: main-thread CPU per frame (thread clock, not wall time)",
      stats(s["thread_cpu_ms_history"], s["updates"], updates_before))
PY
}
# Drags the slider whose centre the snapshot gives at PATH (a JSON path: "gravity_slider",
# "chain.joint_slider") STEP pixels a move for 30 moves: drag PATH STEP.
drag() {
  read -r x y < <(python3 -c 'import json,sys
v=json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): v=v[k]
print(round(v[0]), round(v[1]))' "$snapshot" "$1")
  DISPLAY="$display" xdotool mousemove "$x" "$y" mousedown 1
  for k in $(seq 1 30); do DISPLAY="$display" xdotool mousemove $((x + $2 * k)) "$y"; sleep 0.03; done
  DISPLAY="$display" xdotool mouseup 1
  # The snapshot of the frame after the release: the histories then end with the drag.
  sleep 0.1
}
before=$(field gravity)
frames_before=$(field frames_measured)
updates_before=$(field updates)
# The sliders are where the app reports them (points = pixels at scale 1).
drag gravity_slider 1
after=$(field gravity)
report "drag with a 128x128 heatmap" "$frames_before" "$updates_before"
echo "native smoke: gravity $before -> $after m/s^2 after the drag"
[ "$before" != "$after" ] || { echo "the drag did not change the design"; exit 1; }

# A fresh window on the Franka Panda, its meshes drawn with OPSPACE_GL_MESHES=$1 (0: sorted
# on the CPU, 1: through the depth buffer), its log in $2, its screenshot in $3 checked for
# more than flat colour ($4 names the run in the messages).
open_panda() {
  kill "$app" 2>/dev/null || true
  wait "$app" 2>/dev/null || true
  rm -rf "$snapshot" "$home/.local" "$home/.config"
  HOME="$home" XDG_DATA_HOME="$home" DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 OPSPACE_SNAPSHOT="$snapshot" \
    OPSPACE_GL_MESHES="$1" "$bin" --preset franka-panda >"$2" 2>&1 &
  app=$!
  for _ in $(seq 1 30); do [ -s "$snapshot" ] && break; sleep 0.5; done
  kill -0 "$app" || { echo "native app exited early on the Panda ($4):"; cat "$2"; exit 1; }
  sleep 2
  DISPLAY="$display" import -window root "$3"
  colours=$(convert "$3" -colors 16 -format '%k' info:)
  echo "native smoke: Panda ($4) screenshot $3 with $colours colours"
  [ "$colours" -gt 4 ] || { echo "native window looks blank on the Panda ($4)"; exit 1; }
}

# The Franka Panda in 3-D: a fresh window on the preset, a drag of joint 1's slider.
open_panda 0 "$home/app-panda.log" "${out%.png}-panda.png" "meshes sorted on the CPU"
chain() { python3 -c 'import json,sys; c=json.load(open(sys.argv[1]))["chain"]; print(json.dumps(c[sys.argv[2]]))' "$snapshot" "$1"; }
[ "$(chain joints)" = 7 ] || { echo "the Panda preset shows $(chain joints) joints"; exit 1; }
q_before=$(chain q)
frames_before=$(field frames_measured)
updates_before=$(field updates)
drag chain.joint_slider 2
q_after=$(chain q)
report "Panda joint drag" "$frames_before" "$updates_before"
echo "native smoke: Panda q $q_before -> $q_after after the drag"
[ "$q_before" != "$q_after" ] || { echo "the drag did not move the Panda"; exit 1; }

# A design slider (gravity) dragged on the Panda: every frame restarts the workspace
# summary, which refines within its budget.
frames_before=$(field frames_measured)
updates_before=$(field updates)
g_before=$(chain gravity)
drag chain.gravity_slider 1
report "Panda gravity drag (summary and heatmap refining)" "$frames_before" "$updates_before"
g_after=$(chain gravity)
echo "native smoke: Panda gravity $g_before -> $g_after after the drag"
[ "$g_before" != "$g_after" ] || { echo "the drag did not change the Panda's gravity"; exit 1; }

# The same joint drag with the meshes drawn through the GPU's depth buffer (the 3-D view's
# "depth buffer (GPU)" toggle) instead of sorted on the CPU: a fresh window, the figures of
# both renderers side by side.
open_panda 1 "$home/app-gl.log" "${out%.png}-panda-gl.png" "depth buffer"
[ "$(chain mesh_triangles)" -gt 0 ] || { echo "no mesh triangles drawn with the depth buffer"; exit 1; }
if grep -q "GPU mesh renderer could not be made" "$home/app-gl.log"; then
  cat "$home/app-gl.log"; exit 1
fi
frames_before=$(field frames_measured)
updates_before=$(field updates)
drag chain.joint_slider 2
report "Panda joint drag, meshes through the depth buffer" "$frames_before" "$updates_before"
