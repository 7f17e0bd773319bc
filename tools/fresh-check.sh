#!/usr/bin/env bash
# Proves the README's test command works on a fresh machine: makes a minimal Debian 12 root
# (mmdebstrap --variant=apt, nothing of Loom's preinstalled), clones the committed HEAD into
# /root/loom there and runs tools/test.sh in it as root, in a chroot inside its own mount and
# PID namespaces. Prints each phase's wall time and ctest's summary; exits with test.sh's
# status. As root, on a Debian host (installs mmdebstrap if missing). Takes 14-37 minutes on
# 2 cores, by load: mmdebstrap under 1, apt-get and the build 11-29, ctest 2-7; too slow for CI.
#
#   tools/fresh-check.sh [--keep] [--root DIR] [--base TARBALL] [-- CTEST-ARGS...]
#     --keep          leave the root in place at the end (its path is printed)
#     --root DIR      make the root in DIR (new or empty; default: a new /var/tmp/loom-fresh.*,
#                     or $LOOM_FRESH_ROOT)
#     --base TARBALL  start from TARBALL instead of running mmdebstrap; if it does not exist,
#                     mmdebstrap writes it first, for the next run (default: fully fresh)
#   The log is kept next to the root, in ROOT.log.
set -euo pipefail
{ # Parsed whole before it runs, so editing this file during a run does not change the run.
REPO=$(cd "$(dirname "$0")/.." && pwd)
KEEP=0 ROOT=${LOOM_FRESH_ROOT:-} BASE=
while [ $# -gt 0 ]; do
    case $1 in
        --keep) KEEP=1 ;;
        --root) ROOT=$2; shift ;;
        --base) BASE=$2; shift ;;
        --) shift; break ;;
        *) sed -n '2,/^set -e/{/^set -e/d;s/^# \{0,1\}//;p}' "$0" >&2; exit 2 ;;
    esac
    shift
done
[ "$(id -u)" -eq 0 ] || { echo "fresh-check: run as root" >&2; exit 1; }
command -v mmdebstrap >/dev/null || {
    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q mmdebstrap; }

if [ -n "$ROOT" ]; then
    mkdir -p "$ROOT"
    [ -z "$(ls -A "$ROOT")" ] || { echo "fresh-check: $ROOT is not empty" >&2; exit 1; }
else
    ROOT=$(mktemp -d /var/tmp/loom-fresh.XXXXXX)
fi
ROOT=$(realpath "$ROOT")
[ "$ROOT" != / ] || exit 1
LOG=$ROOT.log

# Mount points under the root, as this (the host's) mount namespace sees them, deepest first.
mounts() { findmnt -rn -o TARGET | awk -v r="$ROOT" '$0 == r || index($0, r "/") == 1' | sort -r; }
NS=
cleanup() {
    local status=$? m
    [ -z "$NS" ] || { kill -KILL "$NS"; wait "$NS"; } 2>/dev/null || true
    for m in $(mounts); do umount "$m" 2>/dev/null || umount -l "$m" || true; done
    if [ -n "$(mounts)" ]; then
        echo "fresh-check: still mounted, not removing $ROOT:" >&2; mounts >&2; exit 1
    fi
    if [ "$KEEP" -eq 1 ]; then echo "fresh-check: kept $ROOT"
    else rm -rf --one-file-system -- "$ROOT"; fi
    exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

t=$SECONDS
phase() { printf 'fresh-check: %-11s %dm%02ds\n' "$1" $(((SECONDS - t) / 60)) $(((SECONDS - t) % 60)); t=$SECONDS; }
if [ -z "$BASE" ]; then
    mmdebstrap --variant=apt bookworm "$ROOT"
else
    [ -e "$BASE" ] || mmdebstrap --variant=apt bookworm "$BASE"
    tar -C "$ROOT" -xpf "$BASE"
fi
phase debootstrap

git clone -q --no-local "$REPO" "$ROOT/root/loom"
echo "fresh-check: testing $(git -C "$ROOT/root/loom" log -1 --format='%h %s' | cut -c1-100)"
changed=$(git -C "$REPO" status --porcelain --untracked-files=no | wc -l)
[ "$changed" -eq 0 ] || echo "fresh-check: $changed changed files in $REPO are not tested (only HEAD is)"
cp /etc/resolv.conf "$ROOT/etc/resolv.conf"
phase clone

# In private mount and PID namespaces: every mount and process inside goes away with the
# namespace when unshare ends or is killed; the inner trap unmounts on the way out as well.
# In the background, so that Ctrl-C reaches this script at once (apt-get and bash inside
# would swallow it) and cleanup() kills the namespace; env undoes the background's
# ignored SIGINT for what runs inside.
exec 3> >(tee "$LOG")
TEE=$!
unshare --mount --propagation private --pid --fork --kill-child -- bash -c '
    set -euo pipefail
    r=$1; shift
    trap "for m in tmp dev/shm dev/pts dev sys proc; do umount \"\$r/\$m\" 2>/dev/null || true; done" EXIT
    mount -t proc proc "$r/proc"
    mount -t sysfs sysfs "$r/sys"
    mount --bind /dev "$r/dev"
    mount --bind /dev/pts "$r/dev/pts"
    mount -t tmpfs tmpfs "$r/dev/shm"
    mount -t tmpfs tmpfs "$r/tmp"
    chroot "$r" /usr/bin/env --default-signal -i HOME=/root TERM="${TERM:-dumb}" \
        PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
        /bin/bash -c "cd /root/loom && exec tools/test.sh \"\$@\"" test.sh "$@"
' fresh-check "$ROOT" "$@" >&3 2>&1 &
NS=$!
status=0
wait "$NS" || status=$?
NS=
exec 3>&-
wait "$TEE" || true
phase test
# The example game built against the installed package, run, and its links checked.
grep -E 'Test +#[0-9]+: (example_game\.build|KeywordGame\.)' "$LOG" ||
    echo "fresh-check: the example game's tests did not run (see $LOG)"
grep -E '^[0-9]+% tests passed|^Total Test time' "$LOG" || echo "fresh-check: no ctest summary (see $LOG)"
exit "$status"
}
