#!/usr/bin/env bash
# Fuzzes one loader with libFuzzer under ASan and UBSan (docs/fuzzing.md).
#
#   tools/fuzz.sh TARGET SECONDS [LIBFUZZER_FLAG...]   e.g. tools/fuzz.sh gltf 300
#   tools/fuzz.sh --list
#
# Installs what is missing (tools/deps.sh, then clang and its libFuzzer runtime), builds the
# target into build-fuzz/ (clang, -DLOOM_FUZZ=ON, the whole build sanitized), seeds the working
# corpus build-fuzz/corpus/TARGET from content/ and tests/corpus, and fuzzes for SECONDS.
# Everything it writes stays in build-fuzz/. Exit status: 0 nothing found; 1 a crash, hang,
# out-of-memory or sanitizer report (the input is in build-fuzz/crashes/TARGET/, and the
# command to reproduce it is printed); 2 bad usage.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD=$ROOT/build-fuzz

declare -A ABOUT=(
    [gltf]="glTF scenes (.gltf, .glb) through loadGltfScene, materials and textures included"
    [material]=".mat materials, effect and graph, through parseMaterial and the graph importer"
    [effect]="effect files (.shader) through parseEffect with the default include resolver"
    [nodes]="data-file nodes (content/nodes/*.json) through NodeLibrary::addFromJson"
    [graph]="the shader graph's own loaders: graph materials and node files, saved and reloaded"
    [image]="images through decodeImage: plain PNGs with libpng, other formats through the module"
)
ORDER=(gltf material effect nodes graph image)

# The seed files of a target: every file of its kinds in content/ and tests/corpus (and the
# engine's built-in effects), paths relative to the repository, one a line.
seeds() {
    local dirs=(content tests/corpus)
    case "$1" in
        gltf) find "${dirs[@]}" -type f \( -name '*.gltf' -o -name '*.glb' \) ;;
        material) find "${dirs[@]}" -type f -name '*.mat' ;;
        effect) find "${dirs[@]}" engine/shaders -type f -name '*.shader' ;;
        nodes) find "${dirs[@]}" -type f -name '*.json' ;;
        graph) find "${dirs[@]}" -type f \( -name '*.mat' -o -name '*.json' \) ;;
        image) find "${dirs[@]}" -type f \( -name '*.png' -o -name '*.jpg' -o -name '*.bmp' \) ;;
    esac
}

usage() {
    echo "usage: tools/fuzz.sh TARGET SECONDS [LIBFUZZER_FLAG...] | tools/fuzz.sh --list" >&2
    exit 2
}

if [ "${1:-}" = "--list" ]; then
    for t in "${ORDER[@]}"; do printf '%-9s %s\n' "$t" "${ABOUT[$t]}"; done
    exit 0
fi
[ $# -ge 2 ] || usage
TARGET=$1
SECONDS_TO_RUN=$2
shift 2
[ -n "${ABOUT[$TARGET]:-}" ] || { echo "fuzz.sh: no target '$TARGET' (see --list)" >&2; exit 2; }
[[ "$SECONDS_TO_RUN" =~ ^[0-9]+$ ]] || usage

# [SECTION] Install
"$ROOT/tools/deps.sh"
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
install() {
    echo "fuzz.sh: installing Debian packages: $*"
    local sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get update -q
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends "$@"
}
installed clang || install clang
# libFuzzer and the sanitizer runtimes: Debian's compiler-rt for this clang (14 on Debian 12).
CLANG_MAJOR=$(clang++ -dumpversion | cut -d. -f1)
installed "libclang-rt-$CLANG_MAJOR-dev" || install "libclang-rt-$CLANG_MAJOR-dev"

# [SECTION] Build
# No vptr check: Debian's glslang is built without RTTI, so its classes have no typeinfo.
SANITIZE="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr"
SANITIZE+=" -fno-sanitize-recover=undefined"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    -DLOOM_FUZZ=ON -DCMAKE_CXX_FLAGS="$SANITIZE -fno-omit-frame-pointer" >/dev/null
cmake --build "$BUILD" --target "${TARGET}_fuzz" --parallel "${LOOM_FUZZ_JOBS:-$(nproc)}"

# [SECTION] Corpus
CORPUS=$BUILD/corpus/$TARGET      # the working corpus: seeds plus what the fuzzer adds
CRASHES=$BUILD/crashes/$TARGET
mkdir -p "$CORPUS" "$CRASHES" "$BUILD/logs"
count=0
while IFS= read -r seed; do
    cp -n "$seed" "$CORPUS/seed-${seed//\//_}"  # seed-tests_corpus_gltf_valid_triangle.gltf
    count=$((count + 1))
done < <(seeds "$TARGET" | sort)
echo "fuzz.sh: $TARGET: $count seed files, $(find "$CORPUS" -type f | wc -l) in $CORPUS"

# [SECTION] Run
# Loaders that read by path get a scratch copy of content/ per process (tests/fuzz/fuzz_scratch.h).
export LOOM_FUZZ_SCRATCH=$BUILD/fuzz-scratch
rm -rf "$LOOM_FUZZ_SCRATCH/$TARGET"-*
trap 'rm -rf "$LOOM_FUZZ_SCRATCH/$TARGET"-*' EXIT
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0}
LOG=$BUILD/logs/$TARGET.log
MARK=$BUILD/logs/$TARGET.start
touch "$MARK"
status=0
cd "$BUILD"  # what libFuzzer writes beside itself (-jobs logs) stays in build-fuzz/ too
# -max_len: the hostile seeds reach 300 KB and mutating them is ten times slower; longer seeds
# are cut (ctest keeps them whole). A -max_len among the flags given wins.
"$BUILD/bin/${TARGET}_fuzz" -max_total_time="$SECONDS_TO_RUN" -timeout=5 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$CRASHES/" "$@" "$CORPUS" 2>&1 |
    tee "$LOG" ||
    status=$?  # the fuzzer's status (pipefail; tee succeeds)

found=$(find "$CRASHES" -type f -newer "$MARK" | head -n 1)
if [ "$status" -ne 0 ] || [ -n "$found" ]; then
    echo "fuzz.sh: $TARGET FAILED (exit $status); log: $LOG" >&2
    if [ -n "$found" ]; then
        echo "fuzz.sh: the input: $found" >&2
        echo "  reproduce: $BUILD/bin/${TARGET}_fuzz $found" >&2
        echo "  minimize:  $BUILD/bin/${TARGET}_fuzz -minimize_crash=1 -max_total_time=60" \
             "-exact_artifact_path=$found.min $found" >&2
    fi
    exit 1
fi
echo "fuzz.sh: $TARGET: nothing found in ${SECONDS_TO_RUN} s; log: $LOG"
