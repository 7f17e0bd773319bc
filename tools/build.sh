#!/usr/bin/env bash
# Configures and builds Loom into build/ (Release unless LOOM_BUILD_TYPE says otherwise).
set -euo pipefail
cd "$(dirname "$0")/.."
"$PWD/tools/deps.sh"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="${LOOM_BUILD_TYPE:-Release}" >/dev/null
cmake --build build --parallel "$(nproc)"
