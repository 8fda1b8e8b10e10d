#!/usr/bin/env bash
# Builds the shading explorer: web/dist/, self-contained (it opens from
# file:// and from any static host). Needs emscripten and node-acorn
# (scripts/setup.sh installs them) and npm's lil-gui (package-lock.json).
set -euo pipefail
web=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$web")
build="$root/build/web"
# Debian's emscripten runs its JavaScript tools with Debian's node modules.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
emcmake cmake -S "$web" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build"
# The page: one HTML file with everything inlined (scripts, the worker with
# the WebAssembly in it, the gallery), since browsers load neither module
# scripts nor workers from file://.
(cd "$web" && npm ci --silent --no-audit --no-fund)
node "$web/src/bundle.mjs" "$build/glint.js" "$web/dist"
