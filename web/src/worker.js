// The explorer's worker: glint's WebAssembly module (createGlint, from
// glint.js, comes before this file in the worker's script) behind messages
// {id, op, args}, answered {id, result} or {id, error}, one at a time and in
// order, so that the page never waits on a render.
'use strict';

let glint = null;
let explorer = null;
let uploads = 0;
const started = createGlint().then((module) => {
  glint = module;
  explorer = new module.Explorer();
});

// Writes files ({name, bytes}) into a fresh folder of the module's file
// system; returns the folder.
function writeFiles(files) {
  const dir = `/files/${++uploads}`;
  glint.FS.mkdirTree(dir);
  for (const f of files) {
    const name = f.name.replace(/^\/+/, '');
    if (!name || name.split('/').some((part) => part === '..' || part === '')) throw new Error(`${f.name}: not a file name`);
    const parent = name.includes('/') ? `${dir}/${name.slice(0, name.lastIndexOf('/'))}` : dir;
    glint.FS.mkdirTree(parent);
    glint.FS.writeFile(`${dir}/${name}`, typeof f.bytes === 'string' ? f.bytes : new Uint8Array(f.bytes));
  }
  return dir;
}

function checked(error) {
  if (error) throw new Error(error);
}

// Reads a scene from folder `dir`, made the working folder so that errors
// name the files as the reader knows them; a failure goes back to the folder
// of the scene that stays.
function inFolder(dir, read) {
  const previous = glint.FS.cwd();
  glint.FS.chdir(dir);
  try {
    checked(read());
  } catch (e) {
    glint.FS.chdir(previous);
    throw e;
  }
}

// Buffers the page has drawn and sent back, to copy the next frames into:
// a fresh 1 MB buffer a frame costs more than the copy.
const spare = [];

function image(slot) {
  const view = explorer.pixels(slot);  // into the module's memory, valid until the next call
  const at = spare.findIndex((b) => b.byteLength === view.length);
  const buffer = at >= 0 ? spare.splice(at, 1)[0] : new ArrayBuffer(view.length);
  new Uint8Array(buffer).set(view);
  return { width: explorer.width(slot), height: explorer.height(slot), pixels: buffer };
}

const ops = {
  // The gallery's files, under their paths in the repository.
  gallery({ files }) {
    for (const [name, text] of Object.entries(files)) {
      const path = `/gallery/${name}`;
      glint.FS.mkdirTree(path.slice(0, path.lastIndexOf('/')));
      glint.FS.writeFile(path, text);
    }
    return { version: glint.version(), presets: JSON.parse(glint.presets()) };
  },
  // A scene file's text, read as the file `name` in folder `dir` (its
  // relative paths from there): the gallery's, or one's own.
  load({ text, dir, name }) {
    glint.FS.mkdirTree(dir);
    inFolder(dir, () => explorer.load(text, name));
    return state();
  },
  // Files dropped or picked: a scene JSON followed by the files it names, or a model alone.
  files({ files }) {
    const dir = writeFiles(files);
    const first = files[0].name.replace(/^\/+/, '');
    // A model is read from the file system; only a scene's text is decoded here.
    const text = (bytes) => (typeof bytes === 'string' ? bytes : new TextDecoder().decode(new Uint8Array(bytes)));
    inFolder(dir, () => (/\.obj$/i.test(first) ? explorer.loadModel(first) : explorer.load(text(files[0].bytes), first)));
    return state();
  },
  set({ path, value }) {
    checked(explorer.set(path, value));
    return state();
  },
  // Renders views into slots; with `difference`, also glint compare's
  // amplified difference of slots 0 and 1 into slot 2.
  render({ views, difference, amplify }) {
    let ms = 0;
    const images = [];
    views.forEach((view, slot) => {
      checked(explorer.render(view, slot));
      ms += explorer.ms();
      images.push(image(slot));
    });
    let diff = null;
    if (difference) {
      diff = JSON.parse(explorer.difference(0, 1, 2, amplify || 0));
      if (diff.error) throw new Error(diff.error);
      diff.image = image(2);
    }
    return { images, ms, diff };
  },
  // The scene rendered `frames` times in a row, nothing else: each render's ms.
  benchmark({ frames }) {
    const ms = [], stages = [];
    for (let i = 0; i < frames; ++i) {
      checked(explorer.render('render', 0));
      ms.push(explorer.ms());
      stages.push(JSON.parse(explorer.timings()));
    }
    return { ms, stages };
  },
  probe({ x, y }) {
    return JSON.parse(explorer.probe(x, y));
  },
  lobe({ object, thetaIn, cosine, steps }) {
    return JSON.parse(explorer.lobe(object, thetaIn, cosine, steps || 360));
  },
};

function state() {
  return { scene: explorer.scene(), file: explorer.file(), values: JSON.parse(explorer.values()) };
}

self.onmessage = async (event) => {
  const { id, op, args } = event.data;
  if (op === 'recycle') {
    spare.push(...args.buffers);
    spare.splice(0, Math.max(0, spare.length - 8));
    return;
  }
  await started;
  try {
    const result = ops[op](args || {});
    const transfer = [];
    if (result && result.images) {
      for (const i of result.images) transfer.push(i.pixels);
      if (result.diff) transfer.push(result.diff.image.pixels);
    }
    self.postMessage({ id, result }, transfer);
  } catch (e) {
    self.postMessage({ id, error: String(e.message || e) });
  }
};
