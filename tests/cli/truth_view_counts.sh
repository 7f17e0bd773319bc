#!/usr/bin/env bash
# `loom render --truth-view --json` counts what `loom shadowcheck --json` counts (docs/shadows.md):
# on each of the nine shadow scenes, at the same size and camera, every light's covered, false
# shadow, false lit and outside-the-band pixels are the same numbers. usage: truth_view_counts.sh
# LOOM OUT_DIR, from the source root.
set -uo pipefail
loom=$1 out=$2
mkdir -p "$out"
fields='"(light|covered_px|false_shadow_px|false_lit_px|outside_band_px)":("[^"]*"|[0-9]+)'
failed=0 scenes=0
for setup in resting wall sphere; do
    for type in directional spot point; do
        scene=content/scenes/shadow-$setup-$type.gltf
        # shadowcheck exits 1 when a light misses the bar: the counts are what is compared.
        check=$("$loom" shadowcheck "$scene" --json --width 640 --height 360 | grep -oE "$fields")
        render=$("$loom" render "$scene" --truth-view --json --width 640 --height 360 \
                     -o "$out/truth-$setup-$type.png")
        status=$?
        render=$(grep -oE "$fields" <<<"$render")
        if [ $status -ne 0 ] || [ -z "$check" ] || [ "$check" != "$render" ]; then
            echo "$scene: loom render --truth-view (exit $status) and loom shadowcheck differ:"
            diff <(echo "$check") <(echo "$render")
            failed=$((failed + 1))
        else
            echo "$scene: $(tr '\n' ' ' <<<"$render")"
        fi
        scenes=$((scenes + 1))
    done
done
[ $failed -eq 0 ] && echo "ok: the same counts on $scenes scenes" && exit 0
echo "$failed of $scenes scenes differ"
exit 1
