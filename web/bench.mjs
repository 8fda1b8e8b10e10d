// The explorer's speed in headless Chromium on this machine: the time from a
// parameter change to the new frame, for the default scene and the 235k
// bunny at 640x480 in phong shading, beside native glint's one-thread time
// for the same frames, measured in the same run. Prints figures; run by
// web/bench.sh.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { openPage, root, glint } from './test/browser.mjs';

const frames = Number(process.env.FRAMES || 30);
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const bunnyObj = path.join(root, 'build/bench/bunny-235k.obj');
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'glint-web-bench-'));

// The bench scene of the 235k bunny, at the explorer's size, as a reader drops it.
const bunny = JSON.parse(fs.readFileSync(path.join(root, 'bench/scenes/bunny-235k-phong.json'), 'utf8'));
Object.assign(bunny, { width: 640, height: 480 });
bunny.objects[0].mesh = 'bunny-235k.obj';
fs.writeFileSync(path.join(dir, 'bunny.json'), JSON.stringify(bunny));
fs.symlinkSync(bunnyObj, path.join(dir, 'bunny-235k.obj'));
const defaultScene = JSON.parse(fs.readFileSync(path.join(root, 'web/scenes/default.json'), 'utf8'));
Object.assign(defaultScene, { width: 640, height: 480 });
fs.writeFileSync(path.join(dir, 'default.json'), JSON.stringify(defaultScene));

// Changes a material's shininess and waits for the frame on the canvas.
async function timeChanges(page, path_) {
  const render = [], wall = [];
  for (let i = 0; i <= frames; ++i) {
    const t = await page.evaluate(async (p, v) => {
      const start = performance.now();
      await window.glint.set(p, v);
      await window.glint.render();
      return { wall: performance.now() - start, render: window.glint.frameMs };
    }, path_, 20 + (i % 40));
    if (i === 0) continue;  // the first after a load warms up
    render.push(t.render);
    wall.push(t.wall);
  }
  // The same frames rendered back to back in the worker, nothing else running.
  const alone = await page.evaluate((n) => window.glint.benchmark(n), frames);
  const half = (xs) => xs.slice(Math.floor(frames / 2));
  const stages = {};
  for (const k of ['geometry', 'binning', 'raster', 'shading']) stages[k] = median(half(alone.stages).map((t) => t[k]));
  return { render: median(render), wall: median(wall), alone: median(half(alone.ms)), stages };
}

function native(scene) {
  const out = execFileSync(glint, ['bench', scene, '--threads', '1', '--frames', String(frames)], { encoding: 'utf8' });
  const stages = {};
  for (const k of ['geometry', 'binning', 'raster', 'shading']) stages[k] = Number(out.match(new RegExp(`${k}_ms: ([\\d.]+)`))[1]);
  return { ms: Number(out.match(/ms_per_frame: ([\d.]+)/)[1]), stages };
}

const { browser, page } = await openPage();
const results = [];
await page.evaluate((t) => window.glint.loadScene(t), fs.readFileSync(path.join(dir, 'default.json'), 'utf8'));
results.push(['default scene, 640x480, phong', await timeChanges(page, 'materials.metal.shininess'), native(path.join(dir, 'default.json')), 16]);
const picker = await page.$('#file-input');
await picker.uploadFile(path.join(dir, 'bunny.json'), path.join(dir, 'bunny-235k.obj'));
await page.waitForFunction(() => JSON.parse(window.glint.scene()).objects[0].mesh === 'bunny-235k.obj', { timeout: 120000 });
results.push(['235k bunny, 640x480, phong', await timeChanges(page, 'objects[0].material.shininess'), native(path.join(dir, 'bunny.json')), 33]);
const version = await browser.version();
await browser.close();
fs.rmSync(dir, { recursive: true, force: true });

console.log(`${version}, ${os.cpus().length} cores (${os.cpus()[0].model}); median of ${frames} frames after a change of shininess`);
console.log('render: the render in the worker after a change; change to frame: set() to the frame on the canvas;');
console.log('worker alone: back-to-back renders in the worker (its second half); native: glint bench --threads 1');
console.log('scene                              render  change to frame  worker alone  native 1 thread  alone/native  bar (change to frame)');
for (const [name, t, nat, bar] of results) {
  const n = nat.ms;
  console.log(`${name.padEnd(32)} ${t.render.toFixed(1).padStart(6)} ms ${t.wall.toFixed(1).padStart(13)} ms ${t.alone.toFixed(1).padStart(10)} ms ${n.toFixed(1).padStart(13)} ms ${(t.alone / n).toFixed(2).padStart(11)}x  ${t.wall <= bar ? 'within' : 'over'} ${bar} ms`);
}
console.log('stages (worker alone | native 1 thread), ms:');
for (const [name, t, nat] of results) {
  console.log(`  ${name.padEnd(32)} ${Object.keys(t.stages).map((k) => `${k} ${t.stages[k].toFixed(2)} | ${nat.stages[k].toFixed(2)}`).join('   ')}`);
}
