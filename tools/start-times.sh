#!/usr/bin/env bash
# Whole-process times of the commands issue "Start fast" names, for two builds one after the
# other (alternated, 10 runs each, median): how long a user waits for each `loom` command.
#
#   tools/start-times.sh OLD_LOOM NEW_LOOM [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { sed -n '2,6s/^# \{0,1\}//p' "$0" >&2; exit 2; }
OLD=$1 NEW=$2 RUNS=${3:-10}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
commands=(
    "--help"
    "check content/shaders/table91.shader"
    "variants content/shaders/table91.shader"
    "compile content/materials/silver.mat -o $out/silver.shader"
)
ms() {  # milliseconds one run of "$@" takes, output discarded
    local start end
    start=$(date +%s%N)
    "$@" >/dev/null 2>&1 || true
    end=$(date +%s%N)
    echo $(((end - start) / 1000000))
}
median() { sort -n | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
printf '%-48s %10s %10s\n' "command" "old ms" "new ms"
for c in "${commands[@]}"; do
    read -ra args <<<"$c"
    : >"$out/old" && : >"$out/new"
    for _ in $(seq "$RUNS"); do
        ms "$OLD" "${args[@]}" >>"$out/old"
        ms "$NEW" "${args[@]}" >>"$out/new"
    done
    printf '%-48s %10s %10s\n' "loom ${c%% -o *}" "$(median <"$out/old")" "$(median <"$out/new")"
done
