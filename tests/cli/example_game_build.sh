#!/usr/bin/env bash
# Builds examples/keyword-game as a game on Loom is built (docs/game.md): Loom installed to a
# prefix with `cmake --install`, a copy of the example outside Loom's tree configured with
# -DCMAKE_PREFIX_PATH and built. Then checks that the installed `loom` draws as the build's,
# and that the game reads the engine's files from its package: with the package's share/loom
# moved away it says it cannot find them there.
# usage: example_game_build.sh LOOM_BUILD_DIR LOOM_SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
cp -r "$source/examples/keyword-game" "$work/src"
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
cmake --build "$work/build"
game="$work/build/keyword-game"
[ -x "$game" ] || { echo "FAILED: no $game" >&2; exit 1; }

# The installed `loom` finds the engine's files relative to itself, and draws as the build's.
"$work/prefix/bin/loom" render "$source/content/scenes/lights.gltf" -o "$work/installed.png" \
    --width 160 --height 90 >/dev/null
"$build/bin/loom" render "$source/content/scenes/lights.gltf" -o "$work/built.png" \
    --width 160 --height 90 >/dev/null
cmp -s "$work/installed.png" "$work/built.png" ||
    { echo "FAILED: the installed loom draws lights.gltf otherwise than the build's" >&2; exit 1; }

# The package's own files, and no others: its share/loom gone, the game says what is missing.
mv "$work/prefix/share/loom" "$work/prefix/share/loom.away"
status=0
"$game" "$source/content/scenes/shadows.gltf" --frames 1 --screenshot "$work/away.png" \
    2>"$work/away.log" || status=$?
mv "$work/prefix/share/loom.away" "$work/prefix/share/loom"
if ! grep -q "$work/prefix/share/loom/" "$work/away.log"; then
    echo "FAILED: without its package's share/loom the game did not name it; it printed:" >&2
    head -5 "$work/away.log" >&2
    exit 1
fi
echo "built $game (exit $status without the package's shaders: $(head -1 "$work/away.log"))"
