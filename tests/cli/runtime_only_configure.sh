#!/usr/bin/env bash
# Loom configured as the runtime alone (-DLOOM_RUNTIME_ONLY=ON, docs/game.md): it configures,
# it has the runtime's targets and not the editor's, and it never looked for ImGui, Embree or
# CLI11 (each package is found only by the targets that use it).
# usage: runtime_only_configure.sh LOOM_SOURCE_DIR WORK_DIR
set -euo pipefail
source=$1 work=$2
rm -rf "$work"
cmake -S "$source" -B "$work" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLOOM_RUNTIME_ONLY=ON \
      >"$work.log" 2>&1 || { echo "FAILED: the runtime alone does not configure:"; tail -20 "$work.log"; exit 1; }
status=0
for target in loom_core loom_effects loom_scene loom_renderer shadergraph loom_graph; do
    grep -q "^build [^:]*lib$target\.a:" "$work/build.ninja" ||
        { echo "FAILED: no target $target"; status=1; }
done
for target in loom_reference loom_editor loom_graph_editor loom; do
    ! grep -q "lib$target\.a:\|bin/$target:" "$work/build.ninja" ||
        { echo "FAILED: the runtime alone builds $target"; status=1; }
done
if found=$(grep -E '^(embree_DIR|IMGUI_[A-Z_]*|CLI11_DIR|pkgcfg_lib_IMGUI[A-Za-z_]*)[:=]' "$work/CMakeCache.txt"); then
    echo "FAILED: the runtime alone looked for a package only the editor or reference use:"
    echo "$found"
    status=1
fi
[ "$status" -eq 0 ] && echo "the runtime alone configures, without ImGui, Embree or CLI11"
exit "$status"
