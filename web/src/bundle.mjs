// Writes web/dist/index.html: the page with everything inlined (the panel
// library, the worker with glint's WebAssembly, the gallery), so that it opens
// from file:// as from any static host.
// Usage: node bundle.mjs GLINT_JS DIST
import fs from 'node:fs';
import path from 'node:path';

const here = path.dirname(new URL(import.meta.url).pathname);
const web = path.dirname(here), root = path.dirname(web);
const [glintJs, dist] = process.argv.slice(2);
const read = (f) => fs.readFileSync(f, 'utf8');

// The gallery: the default scene, every example, and the files they name,
// under their paths in the repository.
const files = {};
const scenes = [{ name: 'default', path: 'web/scenes/default.json' }];
for (const f of fs.readdirSync(path.join(root, 'examples')).sort()) {
  if (f.endsWith('.json')) scenes.push({ name: f.replace(/\.json$/, ''), path: `examples/${f}` });
}
for (const s of scenes) {
  const text = read(path.join(root, s.path));
  files[s.path] = text;
  for (const m of JSON.stringify(JSON.parse(text)).matchAll(/"mesh":"([^"]+)"/g)) {
    const file = path.posix.normalize(path.posix.join(path.posix.dirname(s.path), m[1]));
    files[file] = read(path.join(root, file));
    const mtl = files[file].match(/^mtllib\s+(\S+)/m);
    if (mtl) {
      const lib = path.posix.join(path.posix.dirname(file), mtl[1]);
      if (fs.existsSync(path.join(root, lib))) files[lib] = read(path.join(root, lib));
    }
  }
}

// Inside an inline <script>, "</script" would end it early.
const inline = (text) => text.replace(/<\/(script)/gi, '<\\/$1');
const parts = {
  STYLE: read(path.join(here, 'style.css')),
  LIL_GUI: inline(read(path.join(web, 'node_modules/lil-gui/dist/lil-gui.umd.min.js'))),
  WORKER: inline(`${read(glintJs)}\n${read(path.join(here, 'worker.js'))}`),
  GALLERY: inline(JSON.stringify({ scenes, files })),
  APP: inline(read(path.join(here, 'app.js'))),
};
let html = read(path.join(here, 'index.html'));
for (const [key, text] of Object.entries(parts)) html = html.replace(`/*${key}*/`, () => text);
fs.mkdirSync(dist, { recursive: true });
fs.writeFileSync(path.join(dist, 'index.html'), html);
console.log(`wrote ${path.relative(process.cwd(), path.join(dist, 'index.html'))} (${(html.length / 1e6).toFixed(1)} MB)`);
