#!/usr/bin/env bash
# quick_key_taps.sh LOOM: in the real editor window, a key chord tapped faster than a frame
# (xdotool sends Ctrl down, S down, S up, Ctrl up within a millisecond) still works: each of
# five quick Ctrl+S taps saves the scene. Exit 77 (skipped) without an X display.
set -u
loom=$1
[ -n "${DISPLAY:-}" ] || { echo "no X display (tools/test.sh starts Xvfb)"; exit 77; }
command -v xdotool >/dev/null || { echo "xdotool is missing (tools/deps.sh installs it)"; exit 1; }
dir=$(mktemp -d)
cp -r "$(dirname "$0")/../../content" "$dir/"
scene=$dir/content/scenes/shadows.gltf
"$loom" edit "$scene" --width 800 --height 600 >"$dir/editor.log" 2>&1 &
editor=$!
cleanup() { kill "$editor" 2>/dev/null; wait "$editor" 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
window=$(timeout 60 xdotool search --sync --name "Loom editor - $scene" | head -1)  # this one
[ -n "$window" ] || { echo "the editor window did not open"; cat "$dir/editor.log"; exit 1; }
# Other tests' editor windows may be open on the same display: give this one the keyboard
# (there is no window manager), and let its first frames build.
xdotool mousemove --window "$window" 400 300
sleep 3
saved=0
for i in 1 2 3 4 5; do
    before=$(stat -c %y "$scene")
    xdotool windowfocus --sync "$window" key ctrl+s
    for _ in $(seq 40); do
        [ "$(stat -c %y "$scene")" != "$before" ] && break
        sleep 0.05
    done
    if [ "$(stat -c %y "$scene")" != "$before" ]; then saved=$((saved + 1)); else echo "tap $i: not saved"; fi
    sleep 0.2
done
echo "$saved of 5 quick Ctrl+S taps saved the scene"
[ "$saved" -eq 5 ]
