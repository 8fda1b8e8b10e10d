#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (warnings are errors).
# GLINT_SANITIZE=1 builds into build-asan with ASan + UBSan instead.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/setup.sh
bash scripts/fetch-bunny.sh
if [ "${GLINT_SANITIZE:-0}" = 1 ]; then
  build=build-asan
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGLINT_SANITIZE=ON -DGLINT_WERROR=ON
  export ASAN_OPTIONS=detect_leaks=0  # Mesa's llvmpipe keeps allocations for the process lifetime
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build=build
  cmake -S . -B "$build" -G Ninja -DGLINT_WERROR=ON
fi
cmake --build "$build"
cd "$build"
ctest --output-on-failure -V
