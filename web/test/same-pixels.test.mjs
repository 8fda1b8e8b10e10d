// The WebAssembly build renders every conformance scene and every gallery
// example with the same pixels as native glint (both follow the library's
// scalar definitions: bit for bit is expected). Run by web/test.sh:
//   node --no-experimental-fetch --test web/test/
// GLINT: the native CLI (build/glint); GLINT_WEB_BUILD: the emscripten build.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
const glint = process.env.GLINT || path.join(root, 'build/glint');
const webBuild = process.env.GLINT_WEB_BUILD || path.join(root, 'build/web');
const createGlint = createRequire(import.meta.url)(path.join(webBuild, 'glint-node.js'));
const module = await createGlint();
const out = fs.mkdtempSync(path.join(os.tmpdir(), 'glint-web-'));
// The WebAssembly renders, for the check against Mesa: NAME.ppm and a
// manifest of "scene-file ppm-file" lines.
const renders = process.env.GLINT_WEB_RENDERS;
if (renders) fs.mkdirSync(renders, { recursive: true });
const manifest = [];

function ppm(width, height, rgb) {
  return Buffer.concat([Buffer.from(`P6\n${width} ${height}\n255\n`), Buffer.from(rgb)]);
}

// Native glint's render of a scene file, as PPM bytes.
function native(scene, name) {
  const file = path.join(out, `${name}-native.ppm`);
  execFileSync(glint, ['render', scene, '-o', file]);
  return fs.readFileSync(file);
}

// Bit for bit is expected, but WebAssembly has no fused multiply-add, which
// native glint's SIMD kernels use where the CPU has one (as llvmpipe does):
// a channel may then round the other way. Each difference is named here, at
// most the conformance suite's tolerance, and the WebAssembly render is
// checked against Mesa itself by glint_conformance_tests (WebAssembly.*).
// Where surfaces cross, such a rounding can flip one sample's depth test; with
// 4 samples a pixel that moves the pixel by a quarter of the difference of
// the two surfaces: such pixels, over the tolerance, may be at most the
// conformance suite's bar, 100 per million.
const tolerance = 2;
const bar_ppm = 100;
const named = [];
function compare(name, wasm, expected) {
  if (wasm.equals(expected)) return;
  assert.equal(wasm.length, expected.length, `${name}: the WebAssembly render has another size`);
  const header = wasm.indexOf('\n255\n') + 5;
  let differ = 0, max = 0, over = 0;
  const diff = Buffer.from(wasm);
  for (let i = header; i + 2 < wasm.length; i += 3) {
    let d = 0;
    for (let c = 0; c < 3; ++c) d = Math.max(d, Math.abs(wasm[i + c] - expected[i + c]));
    if (d > 0) ++differ;
    if (d > tolerance) ++over;
    max = Math.max(max, d);
    diff[i] = diff[i + 1] = diff[i + 2] = d === 0 ? 0 : d <= tolerance ? 128 : 255;
  }
  const diffFile = path.join(out, `${name}-diff.ppm`);
  fs.writeFileSync(diffFile, diff);
  named.push(`${name}: ${differ} pixel${differ === 1 ? '' : 's'} differ from native glint, by at most ${max} level${max === 1 ? '' : 's'}`);
  const pixels = (wasm.length - header) / 3;
  assert.ok(max <= tolerance || (name.startsWith('msaa-') && over * 1e6 <= bar_ppm * pixels),
            `${name}: the WebAssembly render differs from native glint by ${max} levels in ${over} pixels (diff: ${diffFile})`);
}

const scenes = [];
for (const dir of ['tests/conformance', 'examples']) {
  for (const f of fs.readdirSync(path.join(root, dir)).sort()) {
    if (f.endsWith('.json')) scenes.push(path.join(root, dir, f));
  }
}
scenes.push(path.join(root, 'web/scenes/default.json'));

for (const scene of scenes) {
  const name = path.basename(scene, '.json');
  test(`same pixels: ${path.relative(root, scene)}`, () => {
    const explorer = new module.Explorer();
    if (name.includes('textures')) {
      // The page's build decodes no images (no libpng or libjpeg in WebAssembly here): a clear error.
      assert.match(explorer.load(fs.readFileSync(scene, 'utf8'), scene), /reads no (PNG|JPEG)/);
      explorer.delete();
      return;
    }
    assert.equal(explorer.load(fs.readFileSync(scene, 'utf8'), scene), '');
    assert.equal(explorer.render('render', 0), '');
    const wasm = ppm(explorer.width(0), explorer.height(0), explorer.rgb(0));
    fs.writeFileSync(path.join(out, `${name}-wasm.ppm`), wasm);
    if (renders) {
      const file = path.join(renders, `${path.basename(path.dirname(scene))}-${name}.ppm`);
      fs.writeFileSync(file, wasm);
      manifest.push(`${scene} ${file}`);
    }
    compare(name, wasm, native(scene, name));
    explorer.delete();
  });
}

test('the page\'s default scene is the CLI\'s built-in one', () => {
  const file = path.join(out, 'builtin.ppm');
  execFileSync(glint, ['render', '-o', file]);
  compare('default', native(path.join(root, 'web/scenes/default.json'), 'default-json'), fs.readFileSync(file));
});

test.after(() => {
  for (const line of named) console.log(line);
  if (renders) fs.writeFileSync(path.join(renders, 'manifest.txt'), manifest.join('\n') + '\n');
  fs.rmSync(out, { recursive: true, force: true });
});
