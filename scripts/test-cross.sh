#!/usr/bin/env bash
# Cross-builds glint for aarch64 (Highway then compiles its NEON target and
# the scalar one), runs its unit and example tests under qemu-user, and checks
# that its renders of every conformance scene and gallery example equal the
# native x86-64 build's bit for bit, on qemu's default CPU and on a Cortex-A72.
# Needs the native build (build/, scripts/test.sh makes it). Without assimp
# (-DGLINT_MODELS=OFF): Debian's libassimp-dev cannot be installed for arm64
# beside the native one.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
arm_packages=(libhwy-dev libtbb-dev libpng-dev libturbojpeg0-dev libtinyobjloader-dev libgtest-dev libcairo2-dev libfreetype-dev)
dpkg --print-foreign-architectures | grep -qx arm64 || dpkg --add-architecture arm64
bash scripts/setup.sh crossbuild-essential-arm64 qemu-user "${arm_packages[@]/%/:arm64}"

build=build-arm64
cmake -S . -B "$build" -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake \
  -DGLINT_REFERENCE=OFF -DGLINT_MODELS=OFF -DGLINT_WERROR=ON >/dev/null
cmake --build "$build"
(cd "$build" && ctest -L 'unit|examples' --output-on-failure -j2)

native=$(mktemp -d)
trap 'rm -rf "$native"' EXIT
GLINT="$root/build/glint" bash scripts/render-all.sh "$native/x86-64"
status=0
for cpu in max cortex-a72; do
  # One thread under qemu-user: pixels do not depend on the thread count, and
  # its emulation of a multithreaded guest once died in CI ("free(): corrupted
  # unsorted chunks", then SIGSEGV in qemu) where thousands of the same renders
  # under qemu, and native ones under ASan with 4- and 16-lane SIMD, never did.
  QEMU_CPU=$cpu THREADS=1 GLINT="qemu-aarch64 $root/$build/glint" bash scripts/render-all.sh "$native/$cpu"
  same=0 differ=()
  for f in "$native"/x86-64/*.png; do
    if cmp -s "$f" "$native/$cpu/$(basename "$f")"; then same=$((same + 1)); else differ+=("$(basename "$f" .png)"); fi
  done
  echo "test-cross: aarch64 ($cpu) renders equal x86-64 bit for bit: $same of $((same + ${#differ[@]}))"
  if [ ${#differ[@]} -gt 0 ]; then
    echo "test-cross: differing: ${differ[*]}"
    status=1
  fi
done
exit $status
