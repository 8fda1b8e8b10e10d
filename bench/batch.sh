#!/usr/bin/env bash
# glint batch against one glint render process per item (xargs -P, one per
# core), on N small OBJ models made here, both in the same run, twice:
#   bash bench/batch.sh [BUILD_DIR]   (COUNT=1000 SIZE=256 by default)
# Prints each run's seconds and the ratio, and checks that both ways wrote
# the same images.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
count=${COUNT:-1000}
size=${SIZE:-256}
cores=$(nproc)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Small models: spheres of 200 to 2000 triangles, each its own shape (a
# random bump), as the model libraries people thumbnail are.
/usr/bin/python3 - "$work/models" "$count" <<'PY'
import math, os, random, sys
out, count = sys.argv[1], int(sys.argv[2])
os.makedirs(out)
rng = random.Random(1)
for k in range(count):
    slices = rng.randint(10, 32)
    stacks = max(5, slices // 2 + rng.randint(-2, 2))
    bump, freq = rng.uniform(0, 0.25), rng.randint(1, 5)
    lines = []
    for i in range(stacks + 1):
        phi = math.pi * i / stacks
        for j in range(slices):
            theta = 2 * math.pi * j / slices
            r = 1 + bump * math.sin(freq * theta) * math.sin(phi)
            lines.append(f"v {r * math.sin(phi) * math.cos(theta):.5f} {r * math.cos(phi):.5f} "
                         f"{r * math.sin(phi) * math.sin(theta):.5f}\n")
    for i in range(stacks):
        for j in range(slices):
            a, b = i * slices + j + 1, i * slices + (j + 1) % slices + 1
            c, d = a + slices, b + slices
            lines.append(f"f {a} {c} {d} {b}\n")
    with open(os.path.join(out, f"model{k:05d}.obj"), "w") as f:
        f.writelines(lines)
PY
triangles=$(cat "$work"/models/*.obj | grep -c '^f ' || true)
echo "models: $count OBJ files, $((triangles * 2)) triangles in all, ${size}x${size} each, $cores cores"
echo "models/*.obj" > "$work/list.txt"
glint="$build/glint"

run_batch() {
  rm -rf "$work/batch"
  local t0 t1
  t0=$(date +%s.%N)
  "$glint" batch "$work/list.txt" -o "$work/batch" --width "$size" --height "$size" 2>/dev/null
  t1=$(date +%s.%N)
  awk "BEGIN { print $t1 - $t0 }"
}
run_processes() {
  rm -rf "$work/processes"
  mkdir -p "$work/processes/models"
  local t0 t1
  t0=$(date +%s.%N)
  (cd "$work" && ls models/*.obj | xargs -P "$cores" -I{} "$glint" render {} -o processes/{}.png \
    --width "$size" --height "$size")
  t1=$(date +%s.%N)
  awk "BEGIN { print $t1 - $t0 }"
}

for round in 1 2; do
  b=$(run_batch)
  p=$(run_processes)
  printf 'round %d: glint batch %.2f s (%.0f items/s); %d glint render processes (xargs -P %d) %.2f s; ratio %.1fx\n' \
    "$round" "$b" "$(awk "BEGIN { print $count / $b }")" "$count" "$cores" "$p" "$(awk "BEGIN { print $p / $b }")"
done
if [ -d "$build/python/glint" ]; then
  # The same items through glint.batch: in this process, and on a Dask
  # LocalCluster of one worker process per core (one thread each).
  PYTHONPATH="$build/python" /usr/bin/python3 "$root/bench/batch_dask.py" "$work" "$size" "$cores"
fi
same=0
for f in "$work"/batch/models/*.png; do
  name=$(basename "$f" .png)
  cmp -s "$f" "$work/processes/models/$name.obj.png" && same=$((same + 1))
done
echo "images: $same of $count identical both ways"
[ "$same" = "$count" ]
