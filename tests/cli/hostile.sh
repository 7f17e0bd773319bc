#!/usr/bin/env bash
# hostile.sh LOOM FILE CODE...: `loom check FILE` (or `loom $LOOM_COMMAND FILE`) on a hostile
# file (tests/corpus/hostile) must end as a check does (status 0 or 1: never a crash, never
# killed by ctest's timeout), report exactly the codes CODE... (each at least once, no others:
# a file that should not have been read gives no parse codes), and quote no byte of the files
# its references aimed at outside the project (their first lines are looked for in the output).
set -u
loom=$1 file=$2
shift 2
output=$("$loom" "${LOOM_COMMAND:-check}" "$file" 2>&1)
status=$?
echo "$output" | head -30 | cut -c1-300
if [ "$status" -gt 1 ]; then
    echo "loom check exited with $status (a crash or an abort)" >&2
    exit 1
fi
got=$(grep -oE '\[[a-z_]+\.[a-z_]+\]' <<<"$output" | tr -d '[]' | sort -u | tr '\n' ' ')
want=
[ $# -gt 0 ] && want=$(printf '%s\n' "$@" | sort -u | tr '\n' ' ')
if [ "$got" != "$want" ]; then
    echo "codes: expected [ $want] got [ $got]" >&2
    exit 1
fi
for secret in /etc/passwd /etc/shadow; do
    [ -r "$secret" ] || continue
    line=$(head -1 "$secret")
    if [ -n "$line" ] && grep -qF -- "$line" <<<"$output"; then
        echo "the output quotes $secret" >&2
        exit 1
    fi
done
