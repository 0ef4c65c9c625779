#!/usr/bin/env bash
# The viewer really opens a window and draws it: start Xvfb, run `cdpr view`, take a screenshot
# with ImageMagick's `import`, check that it is not blank, drag the mouse over the 3D view with
# xdotool (the platform's z arrow, then empty space to orbit), check that each changed the picture
# and that the window still answers. Kills everything it started; exits non-zero with a message
# on failure. Screenshots stay in $CDPR_XVFB_OUT (default: a temporary directory, printed).
# Needs: xvfb, xdotool, imagemagick, a software renderer (.ci/install-packages installs them).
set -euo pipefail
cd "$(dirname "$0")/.."

fail() { echo "xvfb check FAILED: $*" >&2; exit 1; }
# A display that could not be had (Xvfb did not start, or died, or the window could not connect)
# is the machine's fault, not the viewer's: exit 3 so the caller below tries once more.
no_display() { echo "xvfb check: no display: $*" >&2; exit 3; }
for tool in Xvfb xdotool import compare convert; do
  command -v "$tool" >/dev/null || fail "$tool is missing; run .ci/install-packages"
done

out="${CDPR_XVFB_OUT:-$(mktemp -d /tmp/cdpr-xvfb.XXXXXX)}"
mkdir -p "$out"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$out/xdg}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"

if [ -z "${CDPR_BIN:-}" ]; then
  cargo build --quiet --bin cdpr
  CDPR_BIN=target/debug/cdpr
fi

xvfb_pid=""
view_pid=""
cleanup() {
  [ -n "$view_pid" ] && kill "$view_pid" 2>/dev/null || true
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true
  wait 2>/dev/null || true
}
trap cleanup EXIT

# Xvfb picks a free display itself (-displayfd): it binds the socket, so it cannot collide with
# another X server, even one in a container that shares our network namespace but not our /tmp
# (lock files alone do not see those). It writes the number to fd 3 once it accepts clients.
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$out/display" >"$out/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 100); do
  [ -s "$out/display" ] && break
  kill -0 "$xvfb_pid" 2>/dev/null || no_display "Xvfb exited: $(tail -3 "$out/xvfb.log")"
  sleep 0.1
done
[ -s "$out/display" ] || no_display "Xvfb did not report a display within 10 s (see $out/xvfb.log)"
export DISPLAY=":$(head -1 "$out/display")"
xdotool getdisplaygeometry >/dev/null 2>&1 || no_display "cannot reach Xvfb on $DISPLAY (see $out/xvfb.log)"
echo "Xvfb on $DISPLAY (pid $xvfb_pid)"

"$CDPR_BIN" view >"$out/view.log" 2>&1 &
view_pid=$!
win=""
for _ in $(seq 300); do
  kill -0 "$xvfb_pid" 2>/dev/null || no_display "Xvfb on $DISPLAY died: $(tail -3 "$out/xvfb.log")"
  if ! kill -0 "$view_pid" 2>/dev/null; then
    grep -q "Failed to open connection to X server" "$out/view.log" &&
      no_display "cdpr view could not connect to $DISPLAY: $(tail -3 "$out/view.log")"
    fail "cdpr view exited early: $(tail -3 "$out/view.log")"
  fi
  win=$(xdotool search --name "cdpr viewer" 2>/dev/null | head -1 || true)
  [ -n "$win" ] && break
  sleep 0.1
done
[ -n "$win" ] || fail "no window named 'cdpr viewer' appeared within 30 s"
sleep 3 # first frames: adapter, pipelines, fonts

shot() { import -window root "$out/$1.png" || fail "screenshot $1 failed"; }
differ() { compare -metric AE "$out/$1.png" "$out/$2.png" null: 2>&1 | awk '{print int($1)}' || true; }

shot before
colors=$(identify -format '%k' "$out/before.png")
spread=$(convert "$out/before.png" -colorspace Gray -format '%[fx:int(1000*standard_deviation)]' info:)
echo "screenshot: $colors colours, grey spread $spread/1000"
[ "$colors" -gt 200 ] && [ "$spread" -gt 30 ] || fail "the window looks blank ($colors colours, spread $spread) — see $out/before.png"

# Gizmo: drag the platform's z arrow upwards (seed8 at home, default iso view, 1280x800 window:
# the platform origin is drawn near (824, 449), the z arrow above it).
xdotool mousemove 824 405 mousedown 1
for y in $(seq 405 -5 330); do xdotool mousemove 824 "$y"; sleep 0.03; done
xdotool mouseup 1
sleep 1
shot after_gizmo
moved=$(differ before after_gizmo)
echo "gizmo drag changed $moved pixels"
[ "${moved:-0}" -gt 2000 ] || fail "dragging the z arrow did not move the platform ($moved pixels) — see $out/after_gizmo.png"

# Orbit: drag over empty space in the 3D view (right of the 370 px panel, above the robot).
xdotool mousemove 1000 120 mousedown 1
for x in $(seq 1000 -20 760); do xdotool mousemove "$x" 150; sleep 0.02; done
xdotool mouseup 1
sleep 1
shot after_orbit
changed=$(differ after_gizmo after_orbit)
echo "orbit drag changed $changed pixels"
[ "${changed:-0}" -gt 5000 ] || fail "an xdotool drag did not change the picture ($changed pixels) — see $out/after_orbit.png"
kill -0 "$view_pid" 2>/dev/null || fail "cdpr view died during the drags: $(tail -3 "$out/view.log")"
echo "xvfb check passed: window drawn, gizmo and orbit drags changed the picture; screenshots in $out"
