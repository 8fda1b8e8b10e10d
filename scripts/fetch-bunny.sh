#!/usr/bin/env bash
# Fetches the Stanford bunny (npm package `bunny`) and writes it as an OBJ with
# area-weighted vertex normals: tests/conformance/meshes/bunny.obj.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out="$root/tests/conformance/meshes/bunny.obj"
[ -s "$out" ] && exit 0
npm_dir="$root/build/npm"
mkdir -p "$npm_dir"
if [ ! -d "$npm_dir/node_modules/bunny" ]; then
  npm install --silent --no-audit --no-fund --prefix "$npm_dir" bunny@1.0.1 >/dev/null
fi
NODE_PATH="$npm_dir/node_modules" node - "$out" <<'JS'
const fs = require('fs');
const { positions, cells } = require('bunny');
const normals = positions.map(() => [0, 0, 0]);
for (const [a, b, c] of cells) {
  const p = positions[a], q = positions[b], r = positions[c];
  const u = [q[0] - p[0], q[1] - p[1], q[2] - p[2]], v = [r[0] - p[0], r[1] - p[1], r[2] - p[2]];
  const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  for (const i of [a, b, c]) for (let k = 0; k < 3; ++k) normals[i][k] += n[k];
}
const lines = ['# Stanford bunny (npm package bunny), area-weighted vertex normals'];
for (const p of positions) lines.push(`v ${p[0]} ${p[1]} ${p[2]}`);
for (const n of normals) {
  const l = Math.hypot(n[0], n[1], n[2]) || 1;
  lines.push(`vn ${(n[0] / l).toFixed(7)} ${(n[1] / l).toFixed(7)} ${(n[2] / l).toFixed(7)}`);
}
for (const [a, b, c] of cells) lines.push(`f ${a + 1}//${a + 1} ${b + 1}//${b + 1} ${c + 1}//${c + 1}`);
fs.writeFileSync(process.argv[2], lines.join('\n') + '\n');
JS
echo "wrote $out"
