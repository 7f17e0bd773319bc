#!/usr/bin/env bash
# hostile_listed.sh DIR: every hostile file in DIR has its line in DIR/expected.txt (a file
# left out would never be tested). Helpers they refer to are listed under "# helpers:".
set -u
dir=$1 missing=0
for f in "$dir"/*; do
    name=$(basename "$f")
    [ "$name" = expected.txt ] || [ -d "$f" ] && continue
    if ! grep -qE "^(${name//./\\.}( |$)|# helpers:.* ${name//./\\.}( |$))" "$dir/expected.txt"; then
        echo "$name is not in expected.txt" >&2
        missing=1
    fi
done
exit $missing
