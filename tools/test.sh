#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs every test with ctest.
# Rendering tests run offscreen (EGL surfaceless on Mesa); window tests need an X server, so
# this script starts its own Xvfb and stops it at the end. The server runs with -noreset: by
# default an X server resets when its last client disconnects, and a client that connects during
# the reset is dropped before its setup is answered (XOpenDisplay fails), which happened when a
# test killed one editor and started the next.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh

XVFB_PID=
cleanup() { [ -n "$XVFB_PID" ] && kill "$XVFB_PID" 2>/dev/null || true; }
trap cleanup EXIT
for display in $(seq 91 120); do
    [ -e "/tmp/.X11-unix/X$display" ] || [ -e "/tmp/.X$display-lock" ] && continue
    Xvfb ":$display" -screen 0 1280x800x24 -nolisten tcp -noreset >/dev/null 2>&1 &
    XVFB_PID=$!
    export DISPLAY=":$display"
    break
done
for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X${DISPLAY#:}" ] && break; sleep 0.1; done

# The formatting check is fast and comes first; the tests run either way, and the command fails
# if either does.
format=0
tools/format-check.sh || format=$?
ctest --test-dir build --output-on-failure --timeout 300 -j "$(nproc)" "$@"
exit "$format"
