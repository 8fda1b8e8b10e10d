#!/usr/bin/env bash
# The explorer's benchmark (web/bench.mjs): builds the page and the 235k
# bunny (bench/run.sh's mesh), then prints the figures.
set -euo pipefail
web=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$web")
cd "$root"
bash scripts/setup.sh
bash scripts/fetch-bunny.sh
cmake -S . -B build -G Ninja >/dev/null
cmake --build build >/dev/null
[ -s build/bench/bunny-235k.obj ] || build/bench/make_bench_meshes tests/conformance/meshes/bunny.obj build/bench
bash "$web/build.sh" >/dev/null
GLINT="$root/build/glint" node "$web/bench.mjs"
