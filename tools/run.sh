#!/usr/bin/env bash
# The README's run command: installs what is missing, builds, then opens the editor on the
# demo scene. Without a display it renders the demo scene to out/demo.png instead.
set -euo pipefail
cd "$(dirname "$0")/.."
SCENE="${1:-content/scenes/entrance.gltf}"
tools/build.sh
if [ -n "${DISPLAY:-}" ] && { ! command -v xdpyinfo >/dev/null || xdpyinfo >/dev/null 2>&1; }; then
    exec build/bin/loom edit "$SCENE"
fi
mkdir -p out
build/bin/loom render "$SCENE" -o out/demo.png
echo "No display here: rendered $SCENE to $PWD/out/demo.png instead."
