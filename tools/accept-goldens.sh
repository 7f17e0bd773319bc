#!/usr/bin/env bash
# Renders every golden-image test case and overwrites its committed PNG in
# tests/engine/golden/. Look at the images (and `git diff --stat`) before committing them.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
LOOM_ACCEPT_GOLDENS=1 build/bin/golden_test
git status --short tests/engine/golden
