#!/usr/bin/env bash
# Renders every conformance scene and gallery example with one glint binary
# into OUTDIR (conformance-NAME.png, example-NAME.png), for comparing builds
# bit for bit. GLINT names the binary, possibly behind an emulator
# (GLINT="qemu-aarch64 build-arm64/glint").
# Usage: scripts/render-all.sh OUTDIR
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: render-all.sh OUTDIR}
read -r -a glint <<<"${GLINT:-$root/build/glint}"
mkdir -p "$out"
for scene in "$root"/tests/conformance/*.json "$root"/examples/*.json; do
  kind=$([[ $scene == */examples/* ]] && echo example || echo conformance)
  "${glint[@]}" render "$scene" -o "$out/$kind-$(basename "$scene" .json).png" --threads "${THREADS:-2}"
done
