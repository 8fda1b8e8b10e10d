// The page in Debian's headless Chromium (puppeteer-core drives it; it
// downloads no browser), opened from file:// as a reader would open it.
import puppeteer from 'puppeteer-core';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

export const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
export const glint = process.env.GLINT || path.join(root, 'build/glint');
export const pageUrl = `file://${path.join(root, 'web/dist/index.html')}`;

export async function openPage({ width = 1400, height = 1000 } = {}) {
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--allow-file-access-from-files', ...(process.env.CHROMIUM_FLAGS || '').split(' ').filter(Boolean)],
  });
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.setViewport({ width, height });
  await page.goto(pageUrl);
  await page.waitForFunction(() => Boolean(window.glint && window.glint.ready), { timeout: 30000 });
  await page.evaluate(() => window.glint.ready.then(() => window.glint.render()));
  return { browser, page, errors };
}

// The canvas's pixels as RGB bytes, with its size.
export async function canvasRgb(page) {
  const { width, height, data } = await page.evaluate(() => {
    const c = document.getElementById('view');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    return { width: c.width, height: c.height, data: Array.from(d) };
  });
  const rgb = Buffer.alloc(width * height * 3);
  for (let i = 0, j = 0; i < data.length; i += 4, j += 3) {
    rgb[j] = data[i], rgb[j + 1] = data[i + 1], rgb[j + 2] = data[i + 2];
  }
  return { width, height, rgb };
}

// Native `glint render` of a scene file's text, as RGB bytes. The text is
// written into `dir` (made to hold the scene's relative paths).
export function nativeRgb(text, dir, name = 'scene') {
  const scene = path.join(dir, `${name}.json`), out = path.join(dir, `${name}.ppm`);
  fs.writeFileSync(scene, text);
  execFileSync(glint, ['render', scene, '-o', out]);
  const ppm = fs.readFileSync(out);
  const header = ppm.toString('latin1', 0, 40).match(/^P6\s+(\d+)\s+(\d+)\s+255\s/);
  return { width: Number(header[1]), height: Number(header[2]), rgb: ppm.subarray(header[0].length) };
}

// How two RGB images differ: pixels and the largest channel difference.
export function differ(a, b) {
  if (a.width !== b.width || a.height !== b.height) return { size: true, pixels: Infinity, max: Infinity };
  let pixels = 0, max = 0;
  for (let i = 0; i < a.rgb.length; i += 3) {
    let d = 0;
    for (let c = 0; c < 3; ++c) d = Math.max(d, Math.abs(a.rgb[i + c] - b.rgb[i + c]));
    if (d) ++pixels;
    max = Math.max(max, d);
  }
  return { pixels, max, ppm: (1e6 * pixels) / (a.width * a.height) };
}
