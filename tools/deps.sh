#!/usr/bin/env bash
# Installs the Debian 12 packages Loom needs to build, run and test, when any is missing.
# As root, or through sudo. Used by tools/run.sh and tools/test.sh.
set -euo pipefail

PACKAGES=(
    build-essential cmake ninja-build pkg-config git
    libglfw3-dev libglm-dev libtinygltf-dev libstb-dev nlohmann-json3-dev libpng-dev
    libopenimageio-dev glslang-dev glslang-tools spirv-tools libembree-dev libimgui-dev libcli11-dev
    libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libgtest-dev
    libdraco-dev libmeshoptimizer-dev draco gltfpack
    xvfb xauth xdotool clang-format
)

missing=()
for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "loom: installing Debian packages: ${missing[*]}"
SUDO=()
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "loom: need root or sudo to install packages" >&2; exit 1; }
    SUDO=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
