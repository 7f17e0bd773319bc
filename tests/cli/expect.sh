#!/usr/bin/env bash
# expect.sh STATUS REGEX -- COMMAND...: runs COMMAND, fails unless it exits with STATUS and its
# output (stdout + stderr) matches the extended regular expression REGEX.
set -u
want_status=$1 pattern=$2
shift 3
output=$("$@" 2>&1)
status=$?
echo "$output" | head -40
if [ "$status" -ne "$want_status" ]; then
    echo "expected exit status $want_status, got $status" >&2
    exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$output"; then
    echo "output does not match: $pattern" >&2
    exit 1
fi
