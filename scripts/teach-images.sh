#!/usr/bin/env bash
# Renders the teaching tools' pictures in the README (docs/images/teach/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
glint=${GLINT:-build/glint}
out=docs/images/teach
mkdir -p "$out"
"$glint" terms examples/iteration-4-lights.json -D 'lights[1].ambient=[0.15,0.08,0.04]' --width 240 --height 150 \
  --boost -o "$out/terms"
rm -f "$out"/terms-{emission,ambient-global,ambient-lights,diffuse,specular,sum}.png
"$glint" brdf --model phong,blinn-phong --ns 20 --theta-in 40 -o "$out/lobe-models.svg"
"$glint" brdf --ns 1,10,100 -o "$out/lobe-ns.png"
"$glint" brdf --3d --ns 5,50 --theta-in 40 --width 360 --height 270 -o "$out/lobe-3d.png"
"$glint" sweep examples/interpolation-phong.json -D 'objects[0].sphere.slices=48' -D 'objects[0].sphere.stacks=24' \
  --vary 'objects[0].material.shininess=5,20,80,320' --vary model=blinn-phong,phong --width 140 --height 140 \
  -o "$out/sweep.png"
"$glint" compare examples/interpolation-phong.json --by shading -o "$out/compare-shading.png"
"$glint" compare examples/highlight-phong-ns20.json --by model -o "$out/compare-model.png"
