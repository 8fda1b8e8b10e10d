// The page in a real browser: controls, files, the probe, the keyboard, and
// the same pixels as `glint render` of the scene the page exports.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { openPage, canvasRgb, nativeRgb, differ, root } from './browser.mjs';

let browser, page, errors, dir;
before(async () => {
  ({ browser, page, errors } = await openPage());
  // Exported scenes are rendered from here; tests/ is linked in so that the
  // gallery's relative paths (../tests/conformance/meshes) resolve.
  dir = fs.mkdtempSync(path.join(os.tmpdir(), 'glint-page-'));
  fs.mkdirSync(path.join(dir, 'examples'));
  fs.mkdirSync(path.join(dir, 'web/scenes'), { recursive: true });
  fs.symlinkSync(path.join(root, 'tests'), path.join(dir, 'tests'));
});
after(async () => {
  await browser?.close();
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

// Bit for bit, but for the channels WebAssembly rounds the other way for want
// of a fused multiply-add (web/test/same-pixels.test.mjs names them).
function assertSamePixels(name, canvas, native) {
  const d = differ(canvas, native);
  assert.ok(!d.size, `${name}: the canvas is ${canvas.width}x${canvas.height}, glint render's ${native.width}x${native.height}`);
  if (d.pixels) console.log(`${name}: ${d.pixels} pixels differ from glint render, by at most ${d.max}`);
  assert.ok(d.max <= 2 && d.ppm <= 100, `${name}: ${d.pixels} pixels differ from glint render, by up to ${d.max}`);
}

// A lil-gui controller's widget, found by its folder and name.
async function control(folder, name) {
  const handle = await page.evaluateHandle((folder, name) => {
    for (const f of document.querySelectorAll('#panel .lil-gui')) {
      const title = f.querySelector(':scope > .lil-title');
      if (!title || title.textContent.trim() !== folder) continue;
      if (f.classList.contains('lil-closed')) title.click();
      for (const c of f.querySelectorAll(':scope > .lil-children > .lil-controller')) {
        if (c.querySelector('.lil-name').textContent.trim() === name) return c;
      }
    }
    return null;
  }, folder, name);
  assert.ok(await handle.evaluate((c) => c !== null), `no control '${name}' in '${folder}'`);
  return handle;
}

// Types into a control's text field, as a reader would: all of it replaced.
async function typeInto(input, text) {
  await input.focus();
  await page.keyboard.down('Control');
  await page.keyboard.press('KeyA');
  await page.keyboard.up('Control');
  await page.keyboard.type(text);
  await page.keyboard.press('Enter');
}

async function scene() {
  return JSON.parse(await page.evaluate(() => window.glint.scene()));
}

async function settle() {
  await page.evaluate(() => window.glint.render());
}

test('the default scene opens and matches glint render', async () => {
  const text = await page.evaluate(() => window.glint.scene());
  assertSamePixels('default', await canvasRgb(page), nativeRgb(text, path.join(dir, 'web/scenes'), 'default'));
  assert.deepEqual(errors, []);
});

test('changes through the controls, then the exported JSON renders the same pixels', async () => {
  const shading = await control('Scene', 'shading');
  await (await shading.$('select')).select('gouraud');
  const width = await control('Scene', 'width');
  await typeInto(await width.$('input'), '320');
  await typeInto(await (await control('object 1', 'shininess n_s')).$('input'), '12');
  await typeInto(await (await control('object 0', 'specular k_s')).$('input[type=text]'), '#40ff80');
  await page.waitForFunction(() => {
    const s = JSON.parse(window.glint.scene());
    return s.width === 320 && s.shading === 'gouraud';
  });
  await settle();
  const s = await scene();
  assert.equal(s.shading, 'gouraud');
  assert.equal(s.width, 320);
  // A named material's field changed in the panel is that object's alone, the named one its base.
  assert.deepEqual(s.objects[1].material, { base: 'metal', shininess: 12 });
  assert.equal(s.objects[0].material.base, 'plastic');
  assert.deepEqual(s.objects[0].material.specular.map((c) => Math.round(c * 255)), [0x40, 0xff, 0x80]);
  const canvas = await canvasRgb(page);
  assert.equal(canvas.width, 320);
  assertSamePixels('default, changed in the panel', canvas,
    nativeRgb(await page.evaluate(() => window.glint.scene()), path.join(dir, 'web/scenes'), 'changed'));
});

test('spectral color from the panel renders as glint render renders the exported JSON', async () => {
  await (await (await control('Scene', 'color (per channel or wavelength)')).$('select')).select('spectral');
  await page.waitForFunction(() => JSON.parse(window.glint.scene()).color === 'spectral');
  await page.evaluate(() => window.glint.set('lights[0].diffuse', 'spectrum:F2'));
  await settle();
  const text = await page.evaluate(() => window.glint.scene());
  assert.equal(JSON.parse(text).lights[0].diffuse, 'spectrum:F2');
  assertSamePixels('default, spectral', await canvasRgb(page), nativeRgb(text, path.join(dir, 'web/scenes'), 'spectral'));
  await page.evaluate(() => window.glint.set('color', 'rgb').then(() => window.glint.set('lights[0].diffuse', [0.8, 0.8, 0.8])));
  await settle();
});

test('set() takes -D paths and resizes the canvas', async () => {
  await page.evaluate(async () => {
    await window.glint.set('width', 640);
    await window.glint.set('height', 480);
    await window.glint.set('lights[1].diffuse', [0.2, 1, 0.2]);
    await window.glint.set('model', 'phong');
    await window.glint.render();
  });
  const size = await page.evaluate(() => [document.getElementById('view').width, document.getElementById('view').height]);
  assert.deepEqual(size, [640, 480]);
  const s = await scene();
  assert.deepEqual(s.lights[1].diffuse, [0.2, 1, 0.2]);
  const rejected = await page.evaluate(() => window.glint.set('lights[0].spotCutoff', 100).then(() => '', (e) => e.message));
  assert.match(rejected, /must be in \[0, 90\] or exactly 180, found 100 at lights\[0\]\.spotCutoff/);
  assert.deepEqual((await scene()).lights[0].spotCutoff, undefined);
});

test('every gallery example renders as glint render renders it', async () => {
  const names = await page.evaluate(() => window.GLINT_GALLERY.scenes.map((s) => s.name));
  assert.ok(names.length >= 20);
  for (const name of names.filter((n) => n !== 'default')) {
    await page.evaluate((n) => window.glint.loadGallery(n), name);
    const text = await page.evaluate(() => window.glint.scene());
    assertSamePixels(name, await canvasRgb(page), nativeRgb(text, path.join(dir, 'examples'), name));
  }
});

test('a bad scene or model shows the one-line error and keeps the scene and image', async () => {
  await page.evaluate(() => window.glint.loadGallery('spotlights'));
  const before = { scene: await page.evaluate(() => window.glint.scene()), image: await canvasRgb(page) };
  const keeps = async (what) => {
    assert.equal(await page.evaluate(() => window.glint.scene()), before.scene, `${what}: the scene changed`);
    assert.equal(differ(await canvasRgb(page), before.image).pixels, 0, `${what}: the image changed`);
  };
  // Through the API.
  const bad = await page.evaluate(() => window.glint.loadScene('{"objects": [{"sphere": {}}], "lights": [{"spotCutof": 20}]}')
    .then(() => '', (e) => e.message));
  assert.match(bad, /^scene\.json: unknown key 'spotCutof' \(did you mean 'spotCutoff'\?\) at lights\[0\]\.spotCutof/);
  await keeps('loadScene');
  // Through the page's file picker, as a reader drops them.
  const files = path.join(dir, 'dropped');
  fs.mkdirSync(files, { recursive: true });
  fs.writeFileSync(path.join(files, 'broken.json'), '{\n  "objects": [\n    {"sphere": {"radius": }}\n  ]\n}\n');
  const picker = await page.$('#file-input');
  await picker.uploadFile(path.join(files, 'broken.json'));
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  const shown = await page.$eval('#error', (e) => e.textContent);
  assert.match(shown, /^broken\.json:3:27: invalid JSON/);
  assert.equal(shown.split('\n').length, 1);
  await keeps('a broken scene file');
  fs.writeFileSync(path.join(files, 'broken.obj'), 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n');
  await page.evaluate(() => { document.getElementById('error').hidden = true; });
  await picker.uploadFile(path.join(files, 'broken.obj'));
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  assert.match(await page.$eval('#error', (e) => e.textContent), /^broken\.obj:4:\d+: .*9/);
  await keeps('a broken OBJ');
  // Names that would leave the page's folder, and files that are no scene.
  const escape = await page.evaluate(() => window.glint.loadFiles([{ name: 'a.json', bytes: '{}' }, { name: '../../x.obj', bytes: '' }])
    .then(() => '', (e) => e.message));
  assert.match(escape, /\.\.\/\.\.\/x\.obj: not a file name/);
  const png = await page.evaluate(() => window.glint.loadFiles([{ name: 'photo.png', bytes: new Uint8Array([137, 80, 78, 71]) }])
    .then(() => '', (e) => e.message));
  assert.match(png, /^photo\.png:1:\d+: invalid JSON/);
  await keeps('hostile file names');
});

test('a model with its MTL opens framed as glint render frames it', async () => {
  const files = path.join(dir, 'model');
  fs.mkdirSync(files, { recursive: true });
  const obj = fs.readFileSync(path.join(root, 'tests/conformance/meshes/torus.obj'), 'utf8').replace(/^mtllib.*$/m, '');
  fs.writeFileSync(path.join(files, 'ring.obj'), `mtllib ring.mtl\nusemtl gold\n${obj}`);
  fs.writeFileSync(path.join(files, 'ring.mtl'), 'newmtl gold\nKa 0.25 0.2 0.07\nKd 0.75 0.6 0.23\nKs 0.63 0.56 0.37\nNs 51.2\n');
  await page.evaluate((obj, mtl) => window.glint.loadFiles([{ name: 'ring.obj', bytes: obj }, { name: 'ring.mtl', bytes: mtl }]),
    fs.readFileSync(path.join(files, 'ring.obj'), 'utf8'), fs.readFileSync(path.join(files, 'ring.mtl'), 'utf8'));
  const canvas = await canvasRgb(page);
  const out = path.join(files, 'ring.ppm');
  const { execFileSync } = await import('node:child_process');
  execFileSync(process.env.GLINT || path.join(root, 'build/glint'), ['render', path.join(files, 'ring.obj'), '-o', out]);
  const native = nativeRgb(await page.evaluate(() => window.glint.scene()), files, 'exported');
  assertSamePixels('ring.obj', canvas, native);
  const direct = fs.readFileSync(out);
  assert.equal(Buffer.compare(direct, fs.readFileSync(path.join(files, 'exported.ppm'))), 0,
    'the exported scene renders differently from glint render ring.obj');
});

// gl_pow as the library defines it: x^0 = 1, 0^y = 0 for y > 0.
const glPow = (x, y) => (y === 0 ? 1 : x === 0 ? 0 : Math.pow(x, y));
const close = (a, b, what, eps = 2e-5) => assert.ok(Math.abs(a - b) <= eps * Math.max(1, Math.abs(b)), `${what}: ${a} != ${b}`);
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const normalize = (a) => { const l = Math.hypot(...a); return a.map((x) => x / l); };

test('the probe\'s numbers are the closed forms at the pixel', async () => {
  await page.evaluate(() => window.glint.loadGallery('default'));
  for (const shading of ['phong', 'gouraud', 'flat']) {
    await page.evaluate((s) => window.glint.set('shading', s).then(() => window.glint.render()), shading);
    const s = await scene();
    const p = await page.evaluate(() => window.glint.probe(560, 250));
    assert.ok(p.hit, `${shading}: the probe missed the sphere`);
    assert.equal(p.object, 1);
    const m = s.materials.metal;
    const points = p.point ? [p.point] : p.face ? [p.face] : p.vertices;
    for (const q of points) {
      close(Math.hypot(...q.N), 1, 'N is unit');
      close(Math.hypot(...q.V), 1, 'V is unit');
      let diffuse = [0, 0, 0], specular = [0, 0, 0];
      q.lights.forEach((l, j) => {
        const light = s.lights[j];
        close(l.NdotL, dot(q.N, l.L), `light ${j}: N·L`);
        assert.equal(l.B, l.NdotL > 0 ? 1 : 0);
        const H = normalize(l.L.map((x, k) => x + q.V[k]));
        H.forEach((h, k) => close(l.H[k], h, `light ${j}: H`));
        close(l.NdotH, dot(q.N, H), `light ${j}: N·H`);
        close(l.fs, l.B * glPow(Math.max(l.NdotH, 0), m.shininess), `light ${j}: f_s`, 1e-4);
        const att = light.attenuation || [1, 0, 0];
        close(l.attenuation, light.position[3] === 0 ? 1 : 1 / (att[0] + att[1] * l.distance + att[2] * l.distance ** 2), `light ${j}: attenuation`);
        const ld = light.diffuse || [1, 1, 1], ls = light.specular || [1, 1, 1];
        for (let c = 0; c < 3; ++c) {
          const scale = l.attenuation * l.spot;
          close(l.diffuse[c], scale * l.B * m.diffuse[c] * ld[c] * Math.max(l.NdotL, 0), `light ${j}: diffuse`);
          close(l.specular[c], scale * m.specular[c] * ls[c] * l.fs, `light ${j}: specular`, 1e-4);
          diffuse[c] += l.diffuse[c];
          specular[c] += l.specular[c];
        }
      });
      for (let c = 0; c < 3; ++c) {
        close(q.diffuse[c], diffuse[c], 'Σ diffuse');
        close(q.specular[c], specular[c], 'Σ specular', 1e-4);
        close(q.globalAmbient[c], m.ambient[c] * s.lightModel.ambient[c], 'k_a I_La');
        close(q.sum[c], q.emission[c] + q.globalAmbient[c] + q.lightsAmbient[c] + q.diffuse[c] + q.specular[c], 'the sum');
        close(q.color[c], Math.min(1, Math.max(0, q.sum[c])), 'clamped');
      }
    }
    // The color the probe computes is the pixel drawn.
    p.color.forEach((c, k) => assert.ok(Math.abs(Math.round(c * 255) - p.pixel[k]) <= 1,
      `${shading}: the probe's color ${p.color} is not the pixel ${p.pixel}`));
    const drawn = await page.evaluate(() => Array.from(document.getElementById('view').getContext('2d').getImageData(560, 250, 1, 1).data).slice(0, 3));
    assert.deepEqual(p.pixel, drawn);
  }
});

test('every control can be reached and changed from the keyboard', async () => {
  await page.evaluate(() => window.glint.loadGallery('default'));
  // Open every folder from the keyboard: its title is a button.
  for (;;) {
    const closed = await page.$('#panel .lil-title[aria-expanded=false]');
    if (!closed) break;
    await closed.focus();
    await page.keyboard.press('Enter');
    await page.waitForFunction((t) => t.getAttribute('aria-expanded') === 'true', {}, closed);
  }
  const widgets = await page.$$eval('#panel .lil-controller', (cs) => cs.length);
  // Tab from the panel's first control through all of them.
  await page.focus('#panel .lil-title');
  const reached = new Set();
  for (let i = 0; i < 600; ++i) {
    const id = await page.evaluate(() => {
      const c = document.activeElement.closest('.lil-controller');
      if (!c) return null;
      if (!c.dataset.probe) c.dataset.probe = String(Math.random());
      return c.dataset.probe;
    });
    if (id) reached.add(id);
    if (reached.size === widgets) break;
    await page.keyboard.press('Tab');
  }
  assert.equal(reached.size, widgets, `${widgets - reached.size} of ${widgets} controls cannot be reached with Tab`);
  // Change two from the keyboard: a menu with the arrow keys, a number typed.
  const model = await (await control('Scene', 'model')).$('select');
  await model.focus();
  await page.keyboard.press('ArrowDown');
  await page.waitForFunction(() => JSON.parse(window.glint.scene()).model === 'phong');
  await typeInto(await (await control('Camera', 'fovy °')).$('input'), '30');
  await page.waitForFunction(() => JSON.parse(window.glint.scene()).camera.fovy === 30);
  // The view orbits from the keyboard.
  const eye = (await scene()).camera.eye;
  await page.focus('#view');
  await page.keyboard.press('ArrowLeft');
  await page.waitForFunction((e) => JSON.stringify(JSON.parse(window.glint.scene()).camera.eye) !== JSON.stringify(e), {}, eye);
});

test('compare: a split view of two settings, and the amplified difference as glint compare makes it', async () => {
  await page.evaluate(() => window.glint.loadGallery('interpolation-phong'));
  const text = await page.evaluate(() => window.glint.scene());
  const doc = JSON.parse(text);
  const gouraud = nativeRgb(JSON.stringify({ ...doc, shading: 'gouraud' }), path.join(dir, 'examples'), 'cmp-gouraud');
  const phong = nativeRgb(JSON.stringify({ ...doc, shading: 'phong' }), path.join(dir, 'examples'), 'cmp-phong');
  // Through the panel: the split view on, the divider at a quarter.
  await (await control('Compare', 'split view')).$eval('input', (box) => box.click());
  await typeInto(await (await control('Compare', 'divider')).$('input'), '0.25');
  await settle();
  const split = await canvasRgb(page);
  const w = split.width, cut = Math.round(0.25 * w);
  const side = (img, x0, x1) => {
    const rows = [];
    for (let y = 0; y < img.height; ++y) rows.push(img.rgb.subarray((y * w + x0) * 3, (y * w + x1) * 3));
    return { width: x1 - x0, height: img.height, rgb: Buffer.concat(rows) };
  };
  assertSamePixels('left of the divider: gouraud', side(split, 0, cut), side(gouraud, 0, cut));
  assertSamePixels('right of the divider: phong', side(split, cut + 1, w), side(phong, cut + 1, w));
  // The difference, amplified by the largest power of two up to 64 that keeps it in range.
  await (await control('Compare', 'amplified difference')).$eval('input', (box) => box.click());
  await settle();
  const diff = await canvasRgb(page);
  let max = 0;
  for (let i = 0; i < phong.rgb.length; ++i) max = Math.max(max, Math.abs(gouraud.rgb[i] - phong.rgb[i]));
  let amplify = 1;
  while (amplify < 64 && max * amplify * 2 <= 255) amplify *= 2;
  const expected = Buffer.alloc(phong.rgb.length);
  for (let i = 0; i < phong.rgb.length; ++i) expected[i] = Math.min(255, Math.abs(gouraud.rgb[i] - phong.rgb[i]) * amplify);
  const d = differ(diff, { width: phong.width, height: phong.height, rgb: expected });
  assert.ok(d.max <= 2 * amplify && d.ppm <= 100, `the difference image differs in ${d.pixels} pixels, by up to ${d.max}`);
  assert.match(await page.$eval('#legend', (e) => e.textContent), new RegExp(`×${amplify}: largest ${max}/255`));
  await page.evaluate(() => { window.glint.view.compare = false; window.glint.view.difference = false; });
});

test('a link reopens the same view', async () => {
  await page.evaluate(async () => {
    await window.glint.loadGallery('colored-lights');
    await window.glint.set('objects[0].material.shininess', 7);
    await window.glint.render();
  });
  const url = await page.evaluate(() => window.glint.link());
  assert.match(url, /#.*scene=/);
  const text = await page.evaluate(() => window.glint.scene());
  const image = await canvasRgb(page);
  const other = await browser.newPage();
  await other.setViewport({ width: 1400, height: 1000 });
  await other.goto(url);
  await other.waitForFunction(() => Boolean(window.glint && window.glint.ready), { timeout: 30000 });
  await other.evaluate(() => window.glint.ready.then(() => window.glint.render()));
  assert.equal(await other.evaluate(() => window.glint.scene()), text);
  assert.equal(differ(await canvasRgb(other), image).pixels, 0);
  await other.close();
});

test('the frame time is shown, and a screenshot for the docs', async () => {
  await page.evaluate(() => window.glint.loadGallery('default'));
  await page.evaluate(() => window.glint.probe(420, 300));
  const ms = await page.evaluate(() => window.glint.frameMs);
  assert.ok(ms > 0);
  assert.match(await page.$eval('#frame', (e) => e.textContent), /\d+\.\d ms/);
  const shot = process.env.GLINT_WEB_SCREENSHOT;
  if (shot) await page.screenshot({ path: shot });
});

test('the six-panel sheet keeps the render\'s aspect, as glint terms\' sheet does', async () => {
  await page.evaluate(() => window.glint.loadGallery('default'));
  const single = await canvasRgb(page);
  await page.evaluate(() => { window.glint.view.show = 'sheet'; return window.glint.render(); });
  const layout = await page.evaluate(() => window.glint.sheetLayout());
  const s = await scene();
  const w = s.width || 640, h = s.height || 480;
  assert.equal(layout.cells.length, 6);
  for (const c of layout.cells) {
    // Each cell is the term's render pixel for pixel, as in the CLI's sheet: its aspect is the render's.
    assert.equal(c.width, w);
    assert.equal(c.height, h);
  }
  // The canvas is shown unsqueezed, and its last cell is the render itself.
  const shown = await page.$eval('#view', (v) => { const r = v.getBoundingClientRect(); return [r.width / r.height, v.width / v.height]; });
  assert.ok(Math.abs(shown[0] - shown[1]) < 0.01, `the sheet is shown at aspect ${shown[0]}, drawn at ${shown[1]}`);
  const last = layout.cells[5];
  const cell = await page.evaluate((c) => Array.from(document.getElementById('view').getContext('2d')
    .getImageData(c.x, c.y, c.width, c.height).data), last);
  let differ = 0;
  for (let i = 0, j = 0; i < cell.length; i += 4, j += 3)
    if (cell[i] !== single.rgb[j] || cell[i + 1] !== single.rgb[j + 1] || cell[i + 2] !== single.rgb[j + 2]) ++differ;
  assert.equal(differ, 0, 'the sheet\'s render differs from the render');
  await page.evaluate(() => { window.glint.view.show = 'sum'; return window.glint.render(); });
});

test('colors are shown and edited as numbers, above 1 too, and each light has an intensity', async () => {
  await page.evaluate(() => window.glint.loadGallery('default'));
  await page.evaluate(() => window.glint.set('lights[0].diffuse', [2, 2, 2]));
  const field = await (await control('light 0', 'diffuse I_Ld (numbers)')).$('input');
  assert.equal(await field.evaluate((i) => i.value), '2, 2, 2');
  await typeInto(await (await control('light 0', 'specular I_Ls (numbers)')).$('input'), '0.25, 1.5, 0');
  await page.waitForFunction(() => JSON.stringify(JSON.parse(window.glint.scene()).lights[0].specular) === '[0.25,1.5,0]');
  await typeInto(await (await control('light 0', 'intensity I_L (× its colors)')).$('input'), '1.5');
  await page.waitForFunction(() => JSON.parse(window.glint.scene()).lights[0].intensity === 1.5);
  await typeInto(await (await control('light 0', 'ambient I_La (numbers)')).$('input'), 'bright');
  assert.match(await page.$eval('#error', (e) => e.textContent), /'bright' is not three numbers/);
  assert.deepEqual(errors, []);
});

test('a refused value is not kept: a cutoff of 100 shows the CLI\'s message and the control goes back', async () => {
  await page.evaluate(() => window.glint.loadGallery('default'));
  const before = (await scene()).lights[2].spotCutoff;
  const input = await (await control('light 2', 'spot cutoff ° (0-90, or 180: none)')).$('input');
  await typeInto(input, '100');
  await input.evaluate((i) => i.blur());  // a slider's number is finished when it loses the focus
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  assert.match(await page.$eval('#error', (e) => e.textContent), /must be in \[0, 90\] or exactly 180, found 100 at lights\[2\]\.spotCutoff/);
  assert.equal((await scene()).lights[2].spotCutoff, before);
  assert.equal(Number(await input.evaluate((i) => i.value)), before);
});

test('a preset\'s field is varied for its object alone, with set() and the panel', async () => {
  await page.evaluate(() => window.glint.loadGallery('default'));
  const s0 = await scene();
  const named = s0.objects[1].material;
  await page.evaluate(() => window.glint.set('objects[1].material.shininess', 10));
  const s1 = await scene();
  assert.deepEqual(s1.objects[1].material, { base: named, shininess: 10 });
  await page.evaluate(() => window.glint.set('objects[0].material', 'preset:gold'));
  await typeInto(await (await control('object 0', 'shininess n_s')).$('input'), '12');
  await page.waitForFunction(() => JSON.stringify(JSON.parse(window.glint.scene()).objects[0].material) ===
    JSON.stringify({ base: 'preset:gold', shininess: 12 }));
});

test('the probe works the equation out, marks its pixel and fills its fields', async () => {
  await page.evaluate(() => { window.glint.view.show = 'sum'; return window.glint.loadGallery('default'); });
  await page.evaluate(() => window.glint.set('shading', 'phong').then(() => window.glint.render()));
  const p = await page.evaluate(() => window.glint.probe(560, 250));
  const text = await page.$eval('#probe', (e) => e.textContent);
  assert.match(text, /diffuse = k_d · I_Ld · B · \(N·L\) · att · spot = /);
  assert.match(text, /round\(255 · .*\) = \d+ \d+ \d+/);
  assert.match(text, /L \(eye\)/);
  assert.match(text, /distance r/);
  assert.ok(text.includes(p.worked.byte));
  assert.equal(Number(await (await (await control('Probe', 'x')).$('input')).evaluate((i) => i.value)), 560);
  assert.equal(Number(await (await (await control('Probe', 'y')).$('input')).evaluate((i) => i.value)), 250);
  const marked = await page.evaluate(() => document.getElementById('marker').getContext('2d').getImageData(552, 250, 4, 1).data[3]);
  assert.ok(marked > 0, 'no marker at the probed pixel');
  // Gouraud: the triangle and its corners are marked, and the three vertices' blocks sit in the grid.
  await page.evaluate(() => window.glint.set('shading', 'gouraud').then(() => window.glint.render()));
  const g = await page.evaluate(() => window.glint.probe(560, 250));
  assert.equal(g.corners.length, 3);
  const corner = await page.evaluate(([x, y]) => document.getElementById('marker').getContext('2d')
    .getImageData(Math.round(x), Math.round(y), 1, 1).data[3], g.corners[0]);
  assert.ok(corner > 0, 'no marker at the triangle\'s corner');
  const overflow = await page.$$eval('#probe section', (ss) => ss.some((s) => s.scrollWidth > s.clientWidth + 1));
  assert.ok(!overflow, 'a probe block spills out of its column');
  await page.evaluate(() => window.glint.set('shading', 'phong').then(() => window.glint.render()));
});

test('the BRDF plot\'s labels never overlap', async () => {
  await page.evaluate(() => window.glint.loadGallery('default'));
  for (const thetaIn of [0, 30, 60, 89.9]) {
    const [folder] = [await control('BRDF', 'θ_in °')];
    await typeInto(await folder.$('input'), String(thetaIn));
    await page.waitForFunction((t) => window.glint.lobeLabels().some((l) => l.text.includes(`θ_in ${t.toFixed(1)}°`)), {}, thetaIn);
    const labels = await page.evaluate(() => window.glint.lobeLabels());
    assert.ok(labels.length >= 4);
    for (let i = 0; i < labels.length; ++i)
      for (let j = i + 1; j < labels.length; ++j) {
        const a = labels[i], b = labels[j];
        assert.ok(!(a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1), `θ_in ${thetaIn}: '${a.text}' and '${b.text}' overlap`);
      }
  }
});
