#!/usr/bin/env bash
# Installs every build and test dependency from Debian 12's archive (there is no pip).
# Safe to re-run: when everything is already installed it does nothing.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libtorch-dev libopenblas0-pthread   # OpenBLAS explicitly: the reference BLAS is ~20x slower
  libeigen3-dev libhdf5-dev libcxxopts-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev libminizip-dev libpng-dev
  libtinygltf-dev librecast-dev libtinyobjloader-dev  # GLB export, navmeshes, scene OBJs
  libgloo-dev                         # c10d Gloo headers: data-parallel training (--nproc)
  python3-numpy python3-h5py          # tests check that numpy and h5py read what we write
  libcpp-httplib-dev chromium         # `gamma view`'s server; its test drives headless Chromium
)
# The viewer's three.js and the tests' Khronos glTF validator come from npm (pinned in
# src/view/web/package-lock.json and tests/gltf/package-lock.json).
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

install_npm() {
  if [ ! -f "$ROOT/src/view/web/node_modules/three/build/three.module.js" ]; then
    echo "install-deps: installing three.js (npm ci --prefix src/view/web)"
    npm ci --prefix "$ROOT/src/view/web" --no-audit --no-fund
  fi
  if [ ! -f "$ROOT/tests/gltf/node_modules/gltf-validator/package.json" ]; then
    echo "install-deps: installing the glTF validator (npm ci --prefix tests/gltf)"
    npm ci --prefix "$ROOT/tests/gltf" --no-audit --no-fund
  fi
}

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  install_npm
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
install_npm
