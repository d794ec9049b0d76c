#!/usr/bin/env bash
# Installs the Debian 12 packages motiondb builds, tests and fuzzes with.
# Idempotent: a machine that has them all skips apt entirely.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkgconf
  liblmdb-dev lmdb-utils libflatbuffers-dev flatbuffers-compiler
  libeigen3-dev libspectra-dev libzstd-dev zstd libxxhash-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtinygltf-dev
  clang-14 libclang-rt-14-dev llvm-14
  python3-numpy python3-sklearn python3-dev python3-pytest pybind11-dev
  libpng-dev libgif-dev libstb-dev fonts-dejavu-core
  libcpp-httplib-dev chromium
)
# npm fetches three.js (the web page's 3D view) and playwright-core (the
# browser test) at build time; a machine with Node.js's own npm keeps it.
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
