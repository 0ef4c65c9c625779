#!/usr/bin/env bash
# The viewer really opens a window, draws it and answers drags fast enough: start Xvfb, run
# `cdpr view --size 1280x800 --frame-stats FILE` (the default window size) twice, and with xdotool
#  1. judge the 3D view's own area of a screenshot (right of the side panel): cable-coloured
#     (saturated) pixels present and not one flat colour, so a black or blank 3D view fails even
#     though the panel's text is there;
#  2. check that an idle viewer uses no CPU (it draws no frames);
#  3. drag the gizmo's z arrow up and down for a few seconds (where it is drawn is read from the
#     frame-statistics file the viewer writes) and check from the statistics that the pose moved
#     up and the camera did not; print the frame times (frames, p50, p95, max, 3D pass, UI,
#     solve, adapter);
#  3b. in two more runs, the same keys (platform nudges) through shared memory, as the window
#     shows its frames on a CPU rasteriser, and through wgpu's surface: the same screen;
#  4. in a second run, drag empty space (an orbit) and check the opposite: the camera turned, the
#     pose stayed;
#  5. in a third run on the first run's configuration folder: the first run's unsaved pose is
#     restored from the autosave and the title says "modified"; closing the window the way a window
#     manager does (WM_DELETE_WINDOW, .ci/wm_delete.py) opens the unsaved-changes prompt (the
#     viewer's log line, a window still there, a screenshot); D discards, and the viewer exits 0
#     with an autosave that no longer holds the discarded pose;
#  6. in a fourth run with the pick-and-place task (--task): Space plays the motion timeline; the
#     statistics show it still playing seconds later, advanced by more than a second, the 3D view
#     drawn frame after frame, and the picture moved; print the playback's frame times.
# Each run has its own configuration folder (CDPR_CONFIG_DIR), so nothing touches the user's.
# Kills everything it started; exits non-zero with a message on failure. Screenshots and the
# statistics stay in $CDPR_XVFB_OUT (default: a temporary directory, printed).
# Needs: xvfb, xdotool, imagemagick, python3, a software renderer (.ci/install-packages).
set -euo pipefail
cd "$(dirname "$0")/.."

fail() { echo "xvfb check FAILED: $*" >&2; exit 1; }
# A display that could not be had (Xvfb did not start, or died, or the window could not connect)
# is the machine's fault, not the viewer's: exit 3 so the caller tries once more.
no_display() { echo "xvfb check: no display: $*" >&2; exit 3; }
for tool in Xvfb xdotool import convert python3; do
  command -v "$tool" >/dev/null || fail "$tool is missing; run .ci/install-packages"
done

out="${CDPR_XVFB_OUT:-$(mktemp -d /tmp/cdpr-xvfb.XXXXXX)}"
mkdir -p "$out"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$out/xdg}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
# Window size (logical pixels) and how long each drag lasts (seconds).
W="${CDPR_XVFB_W:-1280}"
H="${CDPR_XVFB_H:-800}"
DRAG_SECONDS="${CDPR_XVFB_DRAG_SECONDS:-4}"

if [ -z "${CDPR_BIN:-}" ]; then
  # The test profile (the crate at opt-level 2, as `cargo test` builds it; .ci/run has just done
  # so): in the plain dev profile the grasp's conic solver, generic code instantiated in this
  # crate, runs unoptimised and takes 7 ms of every drag frame, which no user sees.
  cargo build --quiet --profile test --bin cdpr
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
# another X server. It writes the number to fd 3 once it accepts clients.
# -noreset: by default Xvfb resets itself when its last client leaves, and a viewer that connects
# during that reset (the next run starting right after the last one's exit) is refused.
Xvfb -displayfd 3 -screen 0 1600x1000x24 -nolisten tcp -noreset 3>"$out/display" >"$out/xvfb.log" 2>&1 &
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

# A value from the statistics file: json FILE 'expression on s'.
json() { python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print($2)" "$1"; }

# Starts the viewer writing statistics to $1, its configuration in $2 (further arguments go to
# `cdpr view`), and waits until it has drawn its first frames.
start_view() {
  local stats="$1" config="$2"
  shift 2
  rm -f "$stats"
  CDPR_CONFIG_DIR="$config" CDPR_FILE_DIALOG=egui \
    "$CDPR_BIN" view --size "${W}x${H}" --frame-stats "$stats" "$@" >"$out/view.log" 2>&1 &
  view_pid=$!
  local win=""
  for _ in $(seq 300); do
    kill -0 "$xvfb_pid" 2>/dev/null || no_display "Xvfb on $DISPLAY died: $(tail -3 "$out/xvfb.log")"
    if ! kill -0 "$view_pid" 2>/dev/null; then
      grep -q "Failed to open connection to X server" "$out/view.log" &&
        no_display "cdpr view could not connect to $DISPLAY: $(tail -3 "$out/view.log")"
      fail "cdpr view exited early: $(tail -3 "$out/view.log")"
    fi
    win=$(xdotool search --name "cdpr viewer" 2>/dev/null | head -1 || true)
    [ -n "$win" ] && [ -s "$stats" ] && break
    sleep 0.1
  done
  [ -n "$win" ] || fail "no window named 'cdpr viewer' appeared within 30 s"
  [ -s "$stats" ] || fail "the viewer wrote no frame statistics to $stats"
  sleep 3 # first frames: adapter, pipelines, fonts
}

# Stops the viewer with SIGTERM; it must write its statistics and exit 0.
stop_view() {
  kill -TERM "$view_pid"
  local rc=0
  wait "$view_pid" || rc=$?
  view_pid=""
  [ "$rc" -eq 0 ] || fail "cdpr view exited with $rc on SIGTERM: $(tail -3 "$out/view.log")"
}

# A left-button drag from (x0, y0) to (x1, y1) and back, for $DRAG_SECONDS: a move every 12 ms
# (~80 a second, a mouse's pace). One xdotool process plays the whole drag, so the moves come at
# that pace however fast the machine is: with a process per move they came 50-60 times a second,
# fewer when the VM was slow, and runs drew 145-241 frames instead of 337.
drag() {
  local x0=$1 y0=$2 x1=$3 y1=$4 n=24
  local moves=(mousemove "$x0" "$y0" mousedown 1)
  # Each sweep there and back is 2n+2 moves of 12 ms.
  local sweeps=$(((DRAG_SECONDS * 1000 + 12 * (2 * n + 2) - 1) / (12 * (2 * n + 2))))
  for _ in $(seq "$sweeps"); do
    for i in $(seq 0 $n) $(seq $n -1 0); do
      moves+=(mousemove $((x0 + (x1 - x0) * i / n)) $((y0 + (y1 - y0) * i / n)) sleep 0.012)
    done
  done
  # End half-way, so the pose differs from where the drag began; let a frame see it before the
  # button goes up (a slow frame takes its input all at once).
  moves+=(mousemove $((x0 + (x1 - x0) / 2)) $((y0 + (y1 - y0) / 2)) sleep 1.5 mouseup 1 sleep 0.5)
  xdotool "${moves[@]}"
}

# Prints the frame statistics of a run.
report() {
  json "$1" "'%s: %d frames (%d drew the 3D view, %d painted anything), p50 %.1f ms, p95 %.1f ms, max %.1f ms (the frames that drew the 3D view: p50 %.1f ms, p95 %.1f ms); 3D pass %.1f ms, ui %.1f ms, egui %.1f ms, present %.1f ms, solve %.2f ms; the slowest 5%% of the 3D frames (%d) mean %.1f ms: 3D %.1f, ui %.1f, egui %.1f, present %.1f ms; %s, %s, 3D at %g scale while dragging' % ('$2', s['frames'], s['frames_3d'], s['frames_painted'], s['p50_ms'], s['p95_ms'], s['max_ms'], s['p50_3d_ms'], s['p95_3d_ms'], s['render_ms'], s['ui_ms'], s['egui_ms'], s['present_ms'], s['solve_ms'], s['tail_3d']['frames'], s['tail_3d']['frame_ms'], s['tail_3d']['render_ms'], s['tail_3d']['ui_ms'], s['tail_3d']['egui_ms'], s['tail_3d']['present_ms'], s['adapter'], s['antialiasing'], s['drag_scale'])"
}

# --- Run 1: picture, idle, gizmo drag -------------------------------------------------------
stats1="$out/gizmo.json"
config1="$out/config1"
rm -rf "$config1" "$out/config2"
start_view "$stats1" "$config1"
import -window root "$out/before.png" || fail "screenshot failed"
# The 3D view's own area, from the statistics (window points; no window manager: at 0,0).
read -r vx0 vy0 vx1 vy1 < <(json "$stats1" "' '.join(str(int(v)) for v in s['gizmo']['view'])")
view_area="$((vx1 - vx0 - 4))x$((vy1 - vy0 - 4))+$((vx0 + 2))+$((vy0 + 2))"
convert "$out/before.png" -crop "$view_area" +repage "$out/before_view.png"
# Strongly coloured pixels (channel spread over 35 %): the cables (coloured by tension on a grey
# frame and a blue-grey background), the gizmo and the colour bar.
cable_px=$(convert "$out/before_view.png" -fx 'max(r,max(g,b))-min(r,min(g,b)) > 0.35 ? 1 : 0' \
  -format '%[fx:int(w*h*mean)]' info:)
spread=$(convert "$out/before_view.png" -colorspace Gray -format '%[fx:int(1000*standard_deviation)]' info:)
colors=$(identify -format '%k' "$out/before_view.png")
echo "3D view $view_area: $cable_px strongly coloured pixels, $colors colours, grey spread $spread/1000"
[ "$cable_px" -gt 2000 ] || fail "the 3D view shows no cables ($cable_px coloured pixels) — see $out/before.png"
[ "$colors" -gt 500 ] && [ "$spread" -gt 20 ] ||
  fail "the 3D view looks flat ($colors colours, spread $spread) — see $out/before.png"

# Idle: no input, no frames, (almost) no CPU.
cpu() { awk '{print $14 + $15}' "/proc/$view_pid/stat"; }
frames0=$(json "$stats1" "s['frames']")
c0=$(cpu)
sleep 2
c1=$(cpu)
ticks=$((c1 - c0))
hz=$(getconf CLK_TCK)
echo "idle for 2 s: $ticks CPU ticks (of $((2 * hz)) per core)"
[ "$ticks" -le $((hz / 10)) ] || fail "the idle viewer used $ticks CPU ticks in 2 s (it should draw nothing)"

read -r cx cy zx zy az0 < <(json "$stats1" "'%d %d %d %d %s' % (s['gizmo']['center'][0], s['gizmo']['center'][1], s['gizmo']['z_tip'][0], s['gizmo']['z_tip'][1], s['camera']['azimuth_deg'])")
z0=$(json "$stats1" "s['position'][2]")
# Grab the z arrow three quarters along, drag along its direction on the screen (up).
gx=$((cx + (zx - cx) * 3 / 4)); gy=$((cy + (zy - cy) * 3 / 4))
drag "$gx" "$gy" "$gx" $((gy - 90))
import -window root "$out/after_gizmo.png" || fail "screenshot failed"
stop_view
report "$stats1" "gizmo drag"
z1=$(json "$stats1" "s['position'][2]")
az1=$(json "$stats1" "s['camera']['azimuth_deg']")
xy=$(json "$stats1" "'%g,%g' % (s['position'][0], s['position'][1])")
echo "gizmo drag: z $z0 -> $z1 m, x,y $xy, camera azimuth $az0 -> $az1 deg"
python3 -c "import sys; sys.exit(0 if float('$z1') > float('$z0') + 0.05 else 1)" ||
  fail "dragging the z arrow did not raise the platform (z $z0 -> $z1) — see $out/after_gizmo.png"
[ "$xy" = "0,0" ] || fail "dragging the z arrow moved the platform sideways ($xy)"
[ "$az0" = "$az1" ] || fail "dragging the z arrow turned the camera ($az0 -> $az1): that was an orbit"
frames1=$(json "$stats1" "s['frames']")
[ "$frames1" -gt "$frames0" ] || fail "no frames were drawn during the drag"
# egui runs two more frames after each input event; where they change nothing on screen they
# paint and show nothing (every frame that drew the 3D view painted). How many there are depends
# on the pace: while moves come faster than frames, most frames have new input; the drag's end
# (the pause before the button goes up, the release) always leaves some.
read -r n n3d npaint < <(json "$stats1" "'%d %d %d' % (s['frames'], s['frames_3d'], s['frames_painted'])")
[ "$npaint" -ge "$n3d" ] && [ "$npaint" -lt "$n" ] ||
  fail "of $n frames $npaint painted ($n3d drew the 3D view): frames that change nothing must paint nothing"
# Judged on the frames that drew the 3D view (the pose moved): the others, where only egui ran
# (a repaint egui asked for), cost a few ms and would pull the median down.
if [ -n "${CDPR_XVFB_MAX_P50_MS:-}" ]; then
  p50=$(json "$stats1" "s['p50_3d_ms']")
  python3 -c "import sys; sys.exit(0 if float('$p50') <= float('$CDPR_XVFB_MAX_P50_MS') else 1)" ||
    fail "dragging ran at p50 $p50 ms per frame that drew the 3D view, above CDPR_XVFB_MAX_P50_MS=$CDPR_XVFB_MAX_P50_MS"
fi
if [ -n "${CDPR_XVFB_MAX_P95_MS:-}" ]; then
  p95=$(json "$stats1" "s['p95_3d_ms']")
  python3 -c "import sys; sys.exit(0 if float('$p95') <= float('$CDPR_XVFB_MAX_P95_MS') else 1)" ||
    fail "dragging ran at p95 $p95 ms per frame that drew the 3D view, above CDPR_XVFB_MAX_P95_MS=$CDPR_XVFB_MAX_P95_MS"
fi

# --- Run 1b: the changed rectangles through shared memory show what wgpu's surface shows ------
# On lavapipe the window shows only what changed, through the X server's shared memory
# (src/app/present.rs); CDPR_VIEW_PRESENT=surface presents the whole frame through wgpu's
# surface. The same keys in both (nudges: frames that repaint part of the window) must leave the
# same screen, pixel for pixel.
present=$(json "$stats1" "s['present']")
echo "present: $present"
case "$present" in
  shared*) ;;
  *) fail "on a CPU rasteriser the window should show its frames through shared memory, not: $present (see $out/view.log)" ;;
esac
for mode in shared surface; do
  export CDPR_VIEW_PRESENT=$mode
  start_view "$out/present_$mode.json" "$out/config_$mode"
  win=$(xdotool search --name "cdpr viewer" | head -1)
  # The keys to the window, the pointer off it (no hover).
  xdotool windowfocus --sync "$win"
  xdotool mousemove $((W + 100)) $((H + 100))
  for key in Page_Up Page_Up Right Right Right Up; do
    xdotool key "$key"
    sleep 0.3
  done
  sleep 1
  import -window root "$out/present_$mode.png" || fail "screenshot failed"
  stop_view
done
unset CDPR_VIEW_PRESENT
differ=$(compare -metric AE "$out/present_shared.png" "$out/present_surface.png" "$out/present_diff.png" 2>&1 || true)
moved=$(json "$out/present_shared.json" "'%g,%g,%g' % tuple(s['position'])")
echo "shared memory against the surface after six nudges (pose $moved): $differ pixels differ"
[ "$moved" = "0.03,0.01,1.02" ] || fail "the nudges did not move the platform as pressed ($moved)"
[ "$differ" = "0" ] ||
  fail "the window through shared memory differs from the surface's in $differ pixels — see $out/present_diff.png"

# --- Run 2: an orbit ---------------------------------------------------------------------------
stats2="$out/orbit.json"
start_view "$stats2" "$out/config2"
read -r az0 pos0 < <(json "$stats2" "'%s %s' % (s['camera']['azimuth_deg'], s['position'])")
# Empty space: the top right of the 3D view, above the robot.
drag $((vx1 - 200)) $((vy0 + 60)) $((vx1 - 420)) $((vy0 + 90))
import -window root "$out/after_orbit.png" || fail "screenshot failed"
stop_view
report "$stats2" "orbit drag"
read -r az1 pos1 < <(json "$stats2" "'%s %s' % (s['camera']['azimuth_deg'], s['position'])")
echo "orbit drag: camera azimuth $az0 -> $az1 deg, position $pos0 -> $pos1"
[ "$az0" != "$az1" ] || fail "dragging empty space did not turn the camera — see $out/after_orbit.png"
[ "$pos0" = "$pos1" ] || fail "dragging empty space moved the platform ($pos0 -> $pos1)"
changed=$(compare -metric AE "$out/after_gizmo.png" "$out/after_orbit.png" null: 2>&1 | awk '{print int($1)}' || true)
[ "${changed:-0}" -gt 5000 ] || fail "the orbit did not change the picture ($changed pixels)"

# --- Run 3: the last session restored, then the window closed with unsaved work ------------
[ -s "$config1/autosave.toml" ] || fail "the first run left no autosave in $config1"
grep -q "modified = true" "$config1/autosave.toml" ||
  fail "the first run's autosave does not mark its dragged pose unsaved: $(head -3 "$config1/autosave.toml")"
stats3="$out/close.json"
start_view "$stats3" "$config1"
z3=$(json "$stats3" "s['position'][2]")
echo "restored from the autosave: z $z3 m (the first run ended at $z1 m)"
[ "$z3" = "$z1" ] || fail "the autosave did not restore the first run's pose (z $z3, expected $z1)"
win=$(xdotool search --name "cdpr viewer" | head -1)
title=$(xdotool getwindowname "$win")
echo "title: $title"
case "$title" in *modified*) ;; *) fail "the title has no modified mark with unsaved work: '$title'" ;; esac
python3 .ci/wm_delete.py "$win" || fail "could not send WM_DELETE_WINDOW"
for _ in $(seq 100); do
  grep -q "unsaved changes: asking" "$out/view.log" && break
  kill -0 "$view_pid" 2>/dev/null || fail "the viewer closed with unsaved changes instead of asking: $(tail -3 "$out/view.log")"
  sleep 0.1
done
grep -q "unsaved changes: asking" "$out/view.log" || fail "no unsaved-changes prompt within 10 s of WM_DELETE_WINDOW"
sleep 1
kill -0 "$view_pid" 2>/dev/null || fail "the viewer closed while its prompt asked"
import -window root "$out/prompt.png" || fail "screenshot failed"
# The prompt darkens the whole window behind it: the 3D view's area is darker than before.
dark0=$(convert "$out/before_view.png" -colorspace Gray -format '%[fx:int(1000*mean)]' info:)
dark1=$(convert "$out/prompt.png" -crop "$view_area" +repage -colorspace Gray -format '%[fx:int(1000*mean)]' info:)
echo "prompt shown (log line, window open); 3D view brightness $dark0 -> $dark1 /1000"
[ "$dark1" -lt "$dark0" ] || fail "the prompt does not show over the window — see $out/prompt.png"
# No window manager gives the window the keyboard focus: set it, then press D (discard).
xdotool windowfocus "$win"
sleep 0.3
xdotool key d
rc=0
for _ in $(seq 100); do kill -0 "$view_pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$view_pid" 2>/dev/null && fail "the viewer did not close within 10 s of D (discard) in its prompt"
wait "$view_pid" || rc=$?
view_pid=""
[ "$rc" -eq 0 ] || fail "the viewer exited with $rc after discarding: $(tail -3 "$out/view.log")"
grep -q "prompt answered: discard" "$out/view.log" || fail "no 'discard' answer in the log: $(tail -3 "$out/view.log")"
if [ -e "$config1/autosave.toml" ] && grep -q "modified = true" "$config1/autosave.toml"; then
  fail "after discarding, the autosave still holds the unsaved pose"
fi
echo "closing with unsaved work: prompt shown, discarded, clean exit (0)"

# --- Run 4: the motion timeline plays -------------------------------------------------------
stats4="$out/play.json"
start_view "$stats4" "$out/config4" --task assets/tasks/pick_place.toml
t0=$(json "$stats4" "s['motion_time']")
import -window root "$out/before_play.png" || fail "screenshot failed"
win=$(xdotool search --name "cdpr viewer" | head -1)
xdotool windowfocus "$win"
sleep 0.3
xdotool key space
sleep 2.5
import -window root "$out/playing.png" || fail "screenshot failed"
# The statistics are written about once a second while frames are drawn.
sleep 1.2
read -r playing t1 < <(json "$stats4" "'%s %s' % (s['playing'], s['motion_time'])")
stop_view
report "$stats4" "playback"
echo "playback: timeline $t0 -> $t1 s, playing $playing"
[ "$playing" = "True" ] || fail "the timeline stopped playing within 3 s of Space (t = $t1 s) — see $out/playing.png"
python3 -c "import sys; sys.exit(0 if float('$t1') - float('$t0') > 1.0 else 1)" ||
  fail "the timeline did not advance while playing ($t0 -> $t1 s)"
frames3d=$(json "$stats4" "s['frames_3d']")
[ "$frames3d" -gt 30 ] || fail "playback drew the 3D view only $frames3d times"
moved=$(compare -metric AE "$out/before_play.png" "$out/playing.png" null: 2>&1 | awk '{print int($1)}' || true)
[ "${moved:-0}" -gt 2000 ] || fail "the picture did not move while playing ($moved pixels)"
echo "xvfb check passed: 3D view drawn, idle without frames, gizmo drag moved the pose, orbit turned the camera, the last session restored, the unsaved-changes prompt on closing, the motion timeline plays; screenshots and statistics in $out"
