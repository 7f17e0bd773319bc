#!/usr/bin/env bash
# hostile_big_file.sh LOOM DIR: a material past the 16 MiB text-file limit is refused with
# limit.file_size before it is read.
set -u
loom=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
printf '{"shader": "x.shader"}' >"$dir/big.mat"
truncate -s 17M "$dir/big.mat"
exec "$(dirname "$0")/hostile.sh" "$loom" "$dir/big.mat" limit.file_size
