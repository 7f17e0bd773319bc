#!/usr/bin/env bash
# The arrows that are never drawn, and the size rules (docs/architecture.md,
# docs/contributing.md). usage: architecture.sh CHECK, from the source root; prints each breach
# and exits 1 when there is one.
set -uo pipefail
cd "$(dirname "$0")/../.."
files() { git ls-files -- "$@" | grep -E '\.(cpp|h)$'; }
breaches=0
breach() { echo "$1"; breaches=$((breaches + 1)); }

# Which engine subsystem declares each public header: "engine/renderer.h" -> renderer.
declare -A owner
for header in engine/*/include/engine/*.h; do
    sub=${header#engine/}; owner[engine/$(basename "$header")]=${sub%%/*}
done
# What each subsystem may include (itself and the ones below it).
declare -A allowed=(
    [core]="core" [effects]="core effects" [scene]="core effects scene"
    [renderer]="core effects scene renderer" [reference]="core effects scene reference"
    [editor]="core effects scene renderer reference editor")

case "${1:-}" in
engine-arrows)  # each subsystem includes only the public headers of those below it
    for sub in "${!allowed[@]}"; do
        for f in $(files "engine/$sub"); do
            for h in $(grep -oE '#include [<"]engine/[a-z_]+\.h' "$f" | grep -oE 'engine/[a-z_]+\.h'); do
                [[ " ${allowed[$sub]} " == *" ${owner[$h]:-?} "* ]] ||
                    breach "$f includes $h (${owner[$h]:-no subsystem}), which $sub may not"
            done
        done
    done ;;
engine-knows-no-graph)  # the engine knows no shader graph and no plugin
    hits=$(grep -nE '#include [<"](shadergraph|plugin)/' $(files engine))
    [ -z "$hits" ] || breach "$hits" ;;
graph-knows-no-engine)  # the shader graph knows no engine, no plugin, no GL, no ImGui
    hits=$(grep -nE '#include [<"](engine/|plugin/|GL/|epoxy/|GLFW/|imgui)' $(files shadergraph))
    [ -z "$hits" ] || breach "$hits" ;;
gl-only-in-renderer)  # GL calls and GL headers only in the renderer target
    hits=$(grep -nE '#include [<"](epoxy|GL)/|\bgl[A-Z][A-Za-z0-9]*\(' \
               $(files engine plugin tools examples tests) | grep -v '^engine/renderer/' |
           grep -v '^tests/corpus/')
    [ -z "$hits" ] || breach "$hits" ;;
packages-where-used)  # ImGui only in the editors, Embree only in the reference, Draco and
    # meshoptimizer only in the glTF loader
    hits=$(grep -nE '#include [<"](imgui|backends/imgui)' $(files engine plugin tools examples) |
           grep -vE '^(engine/editor|plugin/graph_editor)/')
    [ -z "$hits" ] || breach "ImGui outside the editors: $hits"
    hits=$(grep -nE '#include [<"]embree' $(files engine plugin tools examples) |
           grep -v '^engine/reference/')
    [ -z "$hits" ] || breach "Embree outside the reference: $hits"
    hits=$(grep -nE '#include [<"](draco/|meshoptimizer)' $(files engine plugin tools examples) |
           grep -v '^engine/scene/src/gltf/')
    [ -z "$hits" ] || breach "a mesh decoder outside the glTF loader: $hits"
    hits=$(grep -nE '#include "\.\./' $(files engine plugin shadergraph tools examples))
    [ -z "$hits" ] || breach "an include reaching into another folder: $hits" ;;
file-sizes)  # no source file outside tests/ over 800 lines
    for f in $(git ls-files | grep -E '\.(cpp|h)$' | grep -v '^tests/'); do
        n=$(wc -l <"$f"); [ "$n" -le 800 ] || breach "$f: $n lines (at most 800)"
    done ;;
folder-sizes)  # no folder with more than 25 source files
    while read -r count dir; do
        [ "$count" -le 25 ] || breach "$dir: $count source files (at most 25)"
    done < <(git ls-files | grep -E '\.(cpp|h)$' | grep -v '^tests/corpus/' | xargs -n1 dirname |
             sort | uniq -c)
    ;;
citations)  # nothing cites a file the project lacks
    hits=$(git grep -nE 'STYLE\.md|DESIGN\.md|\.\./shared|shared/seed' -- ':!tests/cli/architecture.sh')
    [ -z "$hits" ] || breach "$hits" ;;
*) echo "usage: architecture.sh engine-arrows|engine-knows-no-graph|graph-knows-no-engine|gl-only-in-renderer|packages-where-used|file-sizes|folder-sizes|citations" >&2
   exit 2 ;;
esac
[ "$breaches" -eq 0 ] && echo "ok: $1" && exit 0
exit 1
