#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (warnings are errors), then
# builds the consumer example against the installed package.
# GLINT_VARIANT picks another build of the same suite:
#   asan    ASan + UBSan (build-asan)
#   clang   clang++ instead of g++ (build-clang)
#   serial  -DGLINT_THREADS=OFF -DGLINT_PLATFORM=portable: no oneTBB, the
#           platform layer's standard C++ fallback (build-serial)
# (GLINT_SANITIZE=1 is the same as GLINT_VARIANT=asan.)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
variant=${GLINT_VARIANT:-}
[ "${GLINT_SANITIZE:-0}" = 1 ] && variant=asan
if [ "$variant" = clang ]; then bash scripts/setup.sh clang; else bash scripts/setup.sh; fi
bash scripts/fetch-bunny.sh
args=(-G Ninja -DGLINT_WERROR=ON)
case "$variant" in
  "")
    build=build
    args+=(-DGLINT_PYTHON=ON)  # the Python module, its tests and the notebook
    ;;
  asan)
    build=build-asan
    args+=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DGLINT_SANITIZE=ON)
    export ASAN_OPTIONS=detect_leaks=0  # Mesa's llvmpipe keeps allocations for the process lifetime
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    ;;
  clang)
    build=build-clang
    export CC=clang CXX=clang++
    ;;
  serial)
    build=build-serial
    args+=(-DGLINT_THREADS=OFF -DGLINT_PLATFORM=portable)
    ;;
  *) echo "test.sh: unknown GLINT_VARIANT '$variant' (asan, clang, serial)" >&2; exit 2 ;;
esac
cmake -S . -B "$build" "${args[@]}"
cmake --build "$build"
(cd "$build" && ctest --output-on-failure -j2)
if [ -z "$variant" ]; then
  bash scripts/test-consumer.sh "$build"
  bash web/test.sh "$build"
fi
