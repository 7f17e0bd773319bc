#!/usr/bin/env bash
# Checks that every C++ file git tracks follows the tree's .clang-format (run by tools/test.sh).
# A table that reads better aligned by hand turns the formatter off around itself with
# `// clang-format off` / `// clang-format on`.
#
#   tools/format-check.sh          list the files that differ, with the first differences; exit 1 if any
#   tools/format-check.sh --fix    reformat them in place
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "format-check: clang-format is missing (tools/deps.sh installs it)" >&2; exit 1; }

mapfile -t files < <(git ls-files '*.cpp' '*.h')
if [ "${1:-}" = "--fix" ]; then
    clang-format -i "${files[@]}"
    exit 0
fi

mapfile -t bad < <(printf '%s\0' "${files[@]}" | xargs -0 -n 16 -P "$(nproc)" sh -c \
    'for f; do clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || echo "$f"; done' format-check | sort)
if [ ${#bad[@]} -eq 0 ]; then
    echo "format-check: ${#files[@]} files follow .clang-format"
    exit 0
fi
echo "format-check: ${#bad[@]} of ${#files[@]} files differ from .clang-format (tools/format-check.sh --fix reformats them):" >&2
for f in "${bad[@]}"; do
    echo "  $f" >&2
    clang-format "$f" | diff -u --label "$f" --label "$f (formatted)" "$f" - | sed -n '3,12p' | sed 's/^/    /' >&2 || true
done
exit 1
