#!/usr/bin/env bash
# Installs what glint needs to build and test on Debian 12 (run as root),
# and any further Debian packages named as arguments.
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config nlohmann-json3-dev libtinyobjloader-dev libpng-dev
          libturbojpeg0-dev libcli11-dev libglm-dev libgtest-dev libosmesa6-dev libglu1-mesa-dev libhwy-dev libtbb-dev
          libfast-float-dev libbenchmark-dev libcairo2-dev libfreetype-dev fonts-dejavu-core
          libjs-three emscripten node-acorn chromium colord-data libassimp-dev
          python3 python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-dask
          python3-distributed jupyter-nbconvert python3-nbformat python3-ipykernel python3-ipywidgets)
packages+=("$@")
command -v npm >/dev/null 2>&1 || packages+=(npm)
command -v node >/dev/null 2>&1 || packages+=(nodejs)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
