#!/usr/bin/env bash
# glint's benchmark suite, one command: bash bench/run.sh
# Builds, makes the meshes, then in one run measures glint against Mesa's
# llvmpipe (same scenes, same run, LP_NUM_THREADS = cores), the per-stage
# breakdown, multisampling, how the cost grows with triangles and pixels
# (with the limit line), the cold thumbnail against f3d, peak memory, the
# kernels, and glint batch against a process per item (bench/batch.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/setup.sh
extra=()
for p in libbenchmark-dev hyperfine f3d xvfb xauth; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || extra+=("$p")
done
if [ ${#extra[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq --no-install-recommends "${extra[@]}" >/dev/null
fi
bash scripts/fetch-bunny.sh
cmake -S . -B build -G Ninja >/dev/null
cmake --build build >/dev/null
[ -s build/bench/bunny-940k.obj ] || build/bench/make_bench_meshes tests/conformance/meshes/bunny.obj build/bench
cores=$(nproc)
frames=${FRAMES:-10}

echo "== machine"
echo "date: $(date -u +%Y-%m-%d)"
echo "cpu: $(lscpu | sed -n 's/^Model name: *//p') ($cores cores; $(lscpu | grep -o 'avx512f' | head -1 || true) $(lscpu | grep -o ' avx2 ' | head -1 || true))"
echo "memory: $(free -g | awk '/Mem:/ {print $2}') GiB"

echo
echo "== glint against llvmpipe (ms per frame, $frames frames after a warm-up)"
LP_NUM_THREADS=$cores build/bench/glint_vs_mesa --frames "$frames" bench/scenes/*.json

echo
echo "== multisampling: 1 and 4 samples, glint and llvmpipe (4x framebuffer object, resolved by glBlitFramebuffer)"
LP_NUM_THREADS=$cores build/bench/glint_vs_mesa --multisample --frames "$frames" bench/scenes/*.json

echo
echo "== how the cost grows: triangle count and resolution, glint and llvmpipe, with the limit line"
LP_NUM_THREADS=$cores build/bench/glint_growth --frames "$frames" bench/scenes/bunny-235k-phong.json

echo
echo "== glint bench: stages of one frame (ms)"
for s in bench/scenes/*.json; do
  printf '%-28s ' "$(basename "$s" .json)"
  build/glint bench "$s" --frames "$frames" | tr '\n' ' '
  echo
done

echo
echo "== spectral color: the 1080p 235k bunny in phong, RGB and spectral frames interleaved (ms per frame)"
scene=bench/scenes/bunny-235k-phong.json
# The scene's RGB colors as Smits spectra, then named spectra in every slot.
named=(-D 'lights[0].diffuse="spectrum:D65"' -D 'lights[1].diffuse="spectrum:A"' -D 'lights[2].diffuse="spectrum:F2"'
       -D 'objects[0].material.diffuse="spectrum:TCS05"')
ms() { build/glint bench "$@" --frames "$frames" | sed -n 's/^ms_per_frame: //p'; }
for round in 1 2 3; do
  rgb=$(ms "$scene")
  smits=$(ms "$scene" --color spectral)
  spectra=$(ms "$scene" --color spectral "${named[@]}")
  awk -v r="$rgb" -v s="$smits" -v n="$spectra" -v k="$round" 'BEGIN {
    printf "round %d: rgb %.2f, spectral %.2f (%.2fx), spectral with named spectra %.2f (%.2fx)\n", k, r, s, s / r, n, n / r }'
done

echo
echo "== cold thumbnail: a bare 235k-triangle OBJ (18 MB) to a 1920x1080 PNG, 4x anti-aliased (glint: 4 samples; f3d: --fxaa, what Debian 12's f3d 1.3 calls --anti-aliasing), whole process"
Xvfb :97 -screen 0 1920x1080x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true' EXIT
sleep 1
out=$(mktemp -d)
hyperfine --warmup 1 --runs 5 --export-json "$out/cold.json" \
  "build/glint render build/bench/bunny-235k.obj -o $out/glint.png" \
  "DISPLAY=:97 f3d --output=$out/f3d.png --resolution=1920,1080 --fxaa build/bench/bunny-235k.obj" 2>&1 | grep -E "Time|±|faster|Benchmark" || true
python3 - "$out/cold.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["results"]
g, f = r[0]["mean"], r[1]["mean"]
print(f"cold thumbnail: glint {g*1000:.0f} ms, f3d {f*1000:.0f} ms: glint {f/g:.1f}x faster")
PY

echo
echo "== desktop thumbnail: the 940k-triangle bunny OBJ (79 MB) to a 256x256 PNG, whole process"
hyperfine --warmup 1 --runs 5 "build/glint thumbnail --size 256 build/bench/bunny-940k.obj $out/thumb.png" 2>&1 |
  grep -E "Time|±" || true

echo
echo "== peak memory: 1080p phong render of the 940k-triangle mesh (the largest of 8 runs)"
# Peak memory varies from run to run (which thread allocates what, whether
# the kernel finds huge pages): the largest of several runs is the figure.
rss=""
for _ in 1 2 3 4 5 6 7 8; do
  rss="$rss $( { /usr/bin/time -f "%M" build/glint render bench/scenes/bunny-940k-phong.json -o "$out/m.png" ; } 2>&1 | tail -1)"
done
python3 - build/bench/bunny-940k.obj $rss <<'PY'
import sys
runs = [int(r) for r in sys.argv[2:]]
rss_kib = max(runs)
verts = tris = 0
with open(sys.argv[1]) as f:
    for line in f:
        if line.startswith('v '): verts += 1
        elif line.startswith('f '): tris += 1
mesh = verts * 24 + tris * 12            # positions + normals (float) + indices (uint32)
frame = 1920 * 1080 * (4 + 4)            # RGBA color + 32-bit depth
print(f"peak RSS {rss_kib/1024:.1f} MiB (runs {min(runs)/1024:.1f}-{rss_kib/1024:.1f}); mesh {mesh/2**20:.1f} MiB"
      f" + framebuffers {frame/2**20:.1f} MiB = {(mesh+frame)/2**20:.1f} MiB; ratio {rss_kib*1024/(mesh+frame):.2f}")
PY

echo
echo "== micro-benchmarks"
build/bench/glint_kernels_bench --benchmark_min_time=0.2 2>/dev/null | grep -E "^BM_|Benchmark"

echo
echo "== batches: glint batch against a glint render process per item"
bash bench/batch.sh build
