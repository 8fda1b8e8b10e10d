// The shading explorer's page: the panel (lil-gui), the view, the probe, the
// BRDF plot, compare and share. Every number comes from glint in the worker;
// the page only lays out what it is sent.
'use strict';

(() => {
  const GUI = lil.GUI;
  const gallery = window.GLINT_GALLERY;  // {scenes: [{name, path}], files: {path: text}}

  // ---- the worker -------------------------------------------------------
  const worker = new Worker(URL.createObjectURL(
    new Blob([document.getElementById('glint-worker').textContent], { type: 'text/javascript' })));
  let nextId = 0;
  const pending = new Map();
  worker.onmessage = (event) => {
    const { id, result, error } = event.data;
    const p = pending.get(id);
    pending.delete(id);
    if (error !== undefined) p.reject(new Error(error));
    else p.resolve(result);
  };
  function call(op, args, transfer) {
    return new Promise((resolve, reject) => {
      const id = ++nextId;
      pending.set(id, { resolve, reject });
      worker.postMessage({ id, op, args }, transfer || []);
    });
  }

  // ---- the page's state -------------------------------------------------
  const el = (id) => document.getElementById(id);
  const canvas = el('view');
  const context = canvas.getContext('2d');
  const state = {
    scene: '',        // the scene file's text, as glint keeps it
    file: '',         // the file it is read as (its relative paths from there)
    base: '',         // the gallery scene it came from, for links ('' for one's own files)
    values: null,     // every value of the scene, defaults included
    presets: [],
    frameMs: 0,
  };
  // What the view shows: the render, one term, the sheet, or a comparison.
  const view = {
    show: 'sum',
    compare: false,
    key: 'shading',
    a: 'gouraud',
    b: 'phong',
    split: 0.5,
    difference: false,
    amplify: 0,
    zoom: 'fit',
  };
  const brdf = { object: 0, thetaIn: 45, fromProbe: false, cosine: false };
  let lastProbe = null;
  let lobeDirty = false;
  let lastFrame = null;  // the last frame's images, to redraw when only the divider moves

  const terms = [
    ['sum', 'the sum (the render)', 'I'],
    ['emission', 'emission', 'k_e'],
    ['ambient-global', 'global ambient', 'k_a I_La'],
    ['ambient-lights', 'the lights\' ambient', 'Σ att spot k_a I_La,j'],
    ['diffuse', 'diffuse', 'Σ att spot B k_d I_Ld,j (N·L)'],
    ['specular', 'specular', 'Σ att spot B k_s I_Ls,j f_s'],
  ];

  function showError(message) {
    const box = el('error');
    box.textContent = message || '';
    box.hidden = !message;
  }

  function adopt(result) {
    state.scene = result.scene;
    state.file = result.file;
    state.values = result.values;
  }

  // ---- rendering: one frame at a time, the newest request wins ----------
  let rendering = null;  // the frame in flight
  let again = false;     // another change came while it ran
  let waiters = [];      // render() callers waiting for the next frame drawn

  function views() {
    if (view.compare) {
      const a = `${view.key}=${view.a}`, b = `${view.key}=${view.b}`;
      return { views: [a, b], difference: view.difference, amplify: view.amplify };
    }
    if (view.show === 'sheet') return { views: terms.slice(1).map((t) => t[0]).concat(['render']) };
    return { views: [view.show === 'sum' ? 'render' : view.show] };
  }

  function frame() {
    if (rendering) {
      again = true;
      return rendering;
    }
    const mine = waiters;
    waiters = [];
    rendering = call('render', views()).then((r) => {
      draw(r);
      drawMarker();
      // The split view keeps its two renders to move the divider over; other
      // frames hand their buffers back to the worker.
      if (lastFrame && lastFrame !== r && !view.compare) recycle(lastFrame);
      lastFrame = r;
      state.frameMs = r.ms;
      el('frame').textContent = `${r.ms.toFixed(1)} ms (${r.images.length > 1 ? `${r.images.length} renders` : 'render'}, one thread, WebAssembly)`;
      showError('');
      for (const w of mine) w.resolve();
      if (lobeDirty) {
        lobeDirty = false;
        drawLobe();
      }
    }, (e) => {
      showError(e.message);
      for (const w of mine) w.reject(e);
    }).finally(() => {
      rendering = null;
      if (again || waiters.length) {
        again = false;
        frame();
      }
    });
    return rendering;
  }
  function requestFrame() {
    return new Promise((resolve, reject) => {
      waiters.push({ resolve, reject });
      if (!rendering) frame();
      else again = true;
    });
  }

  function recycle(frame) {
    const buffers = frame.images.map((i) => i.pixels);
    if (frame.diff) buffers.push(frame.diff.image.pixels);
    worker.postMessage({ op: 'recycle', args: { buffers } }, buffers);
  }

  // The divider moved: the same renders, split elsewhere.
  function redraw() {
    if (lastFrame && view.compare && !view.difference && lastFrame.images.length === 2) draw(lastFrame);
    else requestFrame().catch(() => {});
  }

  // The view's zoom: the canvas shown at a multiple of its pixels (or fitted
  // to the page's width), for figures and a class's projector.
  function applyZoom() {
    const z = view.zoom === 'fit' ? null : Number(view.zoom);
    canvas.style.width = z ? `${Math.round(canvas.width * z)}px` : '';
    canvas.style.maxWidth = z ? 'none' : '';
  }

  function imageData(i) {
    return new ImageData(new Uint8ClampedArray(i.pixels), i.width, i.height);
  }

  // The sheet's layout: three by two cells, each the render's own size (its
  // aspect kept, pixel for pixel, as glint terms' sheet has them), a strip
  // for two lines of label under each.
  const sheetLabelH = 40;
  function sheetLayout(w, h) {
    const cells = [];
    for (let k = 0; k < 6; ++k) cells.push({ x: (k % 3) * w, y: Math.floor(k / 3) * (h + sheetLabelH), width: w, height: h });
    return { width: 3 * w, height: 2 * (h + sheetLabelH), cells };
  }
  let shownLayout = null;  // the sheet's layout as last drawn, or null

  function draw(r) {
    const first = r.images[0];
    const sheet = !view.compare && r.images.length > 1;
    const size = sheet ? sheetLayout(first.width, first.height) : first;
    if (canvas.width !== size.width || canvas.height !== size.height) {
      canvas.width = size.width;
      canvas.height = size.height;
    }
    shownLayout = sheet ? size : null;
    applyZoom();
    el('legend').textContent = '';
    if (view.compare) {
      const a = view.difference ? r.diff.image : r.images[0];
      context.putImageData(imageData(a), 0, 0);
      if (!view.difference) {
        const split = Math.round(view.split * first.width);
        const b = imageData(r.images[1]);
        context.putImageData(b, 0, 0, split, 0, first.width - split, first.height);
        context.fillStyle = '#fff';
        context.fillRect(split, 0, 1, first.height);
        el('legend').textContent = `left: ${view.key} ${view.a}   |   right: ${view.key} ${view.b}`;
      } else {
        el('legend').textContent = `|${view.key} ${view.a} − ${view.key} ${view.b}| ×${r.diff.amplify}: ` +
          `largest ${r.diff.max}/255, ${r.diff.pixels} px differ`;
      }
      return;
    }
    if (r.images.length === 1) {
      context.putImageData(imageData(first), 0, 0);
      return;
    }
    // The sheet: the five terms and their render, three by two, labelled
    // under each in two lines (the name, then the formula), never squeezed:
    // a line too long for its cell is set in smaller type.
    context.fillStyle = '#111';
    context.fillRect(0, 0, size.width, size.height);
    const labels = terms.slice(1).map((t) => [t[1], t[2]]).concat([['the render', 'I, clamped']]);
    r.images.forEach((img, k) => {
      const cell = size.cells[k];
      context.putImageData(imageData(img), cell.x, cell.y);
      context.fillStyle = '#eee';
      labels[k].forEach((line, n) => {
        let px = 14;
        context.font = `${px}px sans-serif`;
        while (px > 7 && context.measureText(line).width > cell.width - 8) context.font = `${--px}px sans-serif`;
        context.fillText(line, cell.x + 4, cell.y + cell.height + 16 + 18 * n);
      });
    });
  }

  // ---- the scene: loading and changing ----------------------------------
  async function loadGallery(name) {
    const entry = gallery.scenes.find((s) => s.name === name);
    if (!entry) throw new Error(`${name}: no such gallery scene`);
    const result = await call('load', { text: gallery.files[entry.path], dir: '/gallery', name: entry.path });
    state.base = entry.path;
    adopt(result);
    rebuild();
    return requestFrame();
  }

  async function loadScene(text, base) {
    const where = base ? { dir: '/gallery', name: base } : { dir: '/files', name: 'scene.json' };
    const result = await call('load', { text, ...where });
    state.base = base || '';
    adopt(result);
    rebuild();
    return requestFrame();
  }

  async function loadFiles(files) {
    const result = await call('files', {
      files: files.map((f) => ({ name: f.name, bytes: typeof f.bytes === 'string' ? f.bytes : toBuffer(f.bytes) })),
    });
    state.base = '';
    adopt(result);
    rebuild();
    return requestFrame();
  }
  function toBuffer(bytes) {
    if (bytes instanceof ArrayBuffer) return bytes.slice(0);
    if (ArrayBuffer.isView(bytes)) return bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
    return new Uint8Array(bytes).buffer;
  }

  // A value as `-D` takes it: JSON text, or a bare string.
  function asValue(value) {
    return typeof value === 'string' ? value : JSON.stringify(value);
  }

  async function set(path, value) {
    const result = await call('set', { path, value: asValue(value) });
    adopt(result);
    refresh();
    updateLink();
  }

  // A change from a control: kept and drawn, or the error shown and the
  // control put back.
  function change(path, value, structural) {
    set(path, value).then(() => {
      showError('');
      if (structural) rebuild();
      requestFrame().catch(() => {});
    }, (e) => {
      showError(e.message);
      refresh();
    });
  }

  // ---- the panel --------------------------------------------------------
  let gui = null;
  let bound = {};  // the objects the controllers edit, refilled from state.values

  const round = (v) => Math.round(v * 1e6) / 1e6;
  const rgb = (c) => [c[0], c[1], c[2]];
  // A color as the panel's numbers field shows it: "0.25, 0.25, 0.25", any
  // real values (2 is 2); and back, or null for text that is not three numbers.
  const colorText = (c) => c.slice(0, 3).map((v) => String(round(v))).join(', ');
  const parseColor = (text) => {
    const v = text.split(/[\s,]+/).filter(Boolean).map(Number);
    return v.length === 3 && v.every(Number.isFinite) ? v : null;
  };
  const clamp01 = (c) => c.map((v) => Math.min(1, Math.max(0, v)));
  // Each color key of `b` gets its picker's copy (clamped to [0, 1], which
  // is all a picker can show) and its numbers.
  function colorViews(b, keys) {
    for (const k of keys) {
      b[`${k}Picker`] = clamp01(b[k]);
      b[`${k}Text`] = colorText(b[k]);
    }
  }
  // A color's two controls: the picker, and its numbers, editable.
  function addColor(folder, b, key, name, apply) {
    folder.addColor(b, `${key}Picker`).name(name).onChange((x) => apply(x.map(round)));
    folder.add(b, `${key}Text`).name(`${name} (numbers)`).onFinishChange((text) => {
      const v = parseColor(text);
      if (!v) {
        showError(`${name}: '${text}' is not three numbers, such as 0.25, 0.25, 0.25`);
        refresh();
        return;
      }
      apply(v);
    });
  }

  function fill() {
    const v = state.values;
    bound.scene.width = v.width;
    bound.scene.height = v.height;
    bound.scene.samples = v.samples;
    bound.scene.model = v.model;
    bound.scene.shading = v.shading;
    bound.scene.color = v.color;
    bound.scene.background = rgb(v.background);
    colorViews(bound.scene, ['background']);
    Object.assign(bound.lightModel, v.lightModel, { ambient: rgb(v.lightModel.ambient) });
    colorViews(bound.lightModel, ['ambient']);
    Object.assign(bound.camera, {
      fovy: v.camera.fovy,
      orthographic: Boolean(v.camera.orthographic),
      height: v.camera.orthographic ? v.camera.orthographic.height : 4,
      near: v.camera.near,
      far: v.camera.far,
    });
    v.lights.forEach((l, i) => {
      const b = bound.lights[i];
      if (!b) return;
      Object.assign(b, {
        enabled: l.enabled, space: l.space,
        x: l.position[0], y: l.position[1], z: l.position[2], w: l.position[3],
        ambient: rgb(l.ambient), diffuse: rgb(l.diffuse), specular: rgb(l.specular),
        constant: l.attenuation[0], linear: l.attenuation[1], quadratic: l.attenuation[2],
        sx: l.spotDirection[0], sy: l.spotDirection[1], sz: l.spotDirection[2],
        cutoff: l.spotCutoff, exponent: l.spotExponent, intensity: l.intensity,
      });
      colorViews(b, ['ambient', 'diffuse', 'specular']);
    });
    v.objects.forEach((o, i) => {
      const b = bound.materials[i];
      if (!b) return;
      const m = o.material;
      Object.assign(b, {
        emission: rgb(m.emission), ambient: rgb(m.ambient), diffuse: rgb(m.diffuse),
        specular: rgb(m.specular), shininess: m.shininess,
      });
      colorViews(b, ['emission', 'ambient', 'diffuse', 'specular']);
    });
  }

  function refresh() {
    if (!gui || !state.values) return;
    fill();
    for (const c of gui.controllersRecursive()) c.updateDisplay();
    lobeDirty = true;  // drawn after the next frame, which goes first
  }

  // A change to object i's material is that object's alone: a preset or a
  // named material becomes its base (as -D objects[i].material.KEY does);
  // a model's MTL material is written out whole with the key changed.
  function setMaterialKey(i, key, value) {
    const doc = JSON.parse(state.scene);
    const m = doc.objects && doc.objects[i] && doc.objects[i].material;
    if (m === undefined) change(`objects[${i}].material`, { ...state.values.objects[i].material, [key]: value });
    else change(`objects[${i}].material.${key}`, value);
  }

  function rebuild() {
    updateLink();
    lastProbe = null;  // a new panel: its scene's marker goes with the old one
    if (gui) gui.destroy();
    gui = new GUI({ container: el('panel'), title: 'glint', width: 320 });
    const v = state.values;
    bound = { scene: {}, lightModel: {}, camera: {}, lights: v.lights.map(() => ({})), materials: v.objects.map(() => ({})) };
    fill();

    const sceneFolder = gui.addFolder('Scene');
    const pick = { gallery: state.base ? gallery.scenes.find((s) => s.path === state.base)?.name || '' : '' };
    sceneFolder.add(pick, 'gallery', [''].concat(gallery.scenes.map((s) => s.name))).name('gallery')
      .onChange((name) => name && loadGallery(name).catch((e) => showError(e.message)));
    sceneFolder.add({ open: () => el('file-input').click() }, 'open').name('open scene or model…');
    sceneFolder.add(bound.scene, 'width', 1, 4096, 1).onFinishChange((x) => change('width', x));
    sceneFolder.add(bound.scene, 'height', 1, 4096, 1).onFinishChange((x) => change('height', x));
    sceneFolder.add(bound.scene, 'samples', [1, 4]).name('samples (4: anti-aliased)')
      .onChange((x) => change('samples', Number(x)));
    sceneFolder.add(bound.scene, 'model', ['emissive', 'ambient', 'lambert', 'blinn-phong', 'phong'])
      .onChange((x) => change('model', x));
    sceneFolder.add(bound.scene, 'shading', ['flat', 'gouraud', 'phong', 'normals']).onChange((x) => change('shading', x));
    sceneFolder.add(bound.scene, 'color', ['rgb', 'spectral']).name('color (per channel or wavelength)')
      .onChange((x) => change('color', x));
    addColor(sceneFolder, bound.scene, 'background', 'background', (x) => change('background', x));

    const viewFolder = gui.addFolder('View');
    viewFolder.add(view, 'show', Object.fromEntries(terms.map((t) => [t[1], t[0]]).concat([['the six-panel sheet', 'sheet']])))
      .name('terms').onChange(() => requestFrame().catch(() => {}));
    viewFolder.add(view, 'zoom', ['fit', '0.5', '1', '2', '3', '4']).name('zoom (fit: the page\'s width)')
      .onChange(() => { applyZoom(); drawMarker(); });
    const cmp = viewFolder.addFolder('Compare');
    cmp.add(view, 'compare').name('split view').onChange(() => requestFrame().catch(() => {}));
    cmp.add(view, 'key').name('key (JSON path)').onFinishChange(() => requestFrame().catch(() => {}));
    cmp.add(view, 'a').name('left value').onFinishChange(() => requestFrame().catch(() => {}));
    cmp.add(view, 'b').name('right value').onFinishChange(() => requestFrame().catch(() => {}));
    cmp.add(view, 'split', 0, 1, 0.01).name('divider').onChange(redraw);
    cmp.add(view, 'difference').name('amplified difference').onChange(() => requestFrame().catch(() => {}));
    cmp.add(view, 'amplify', 0, 64, 1).name('amplify (0: auto)').onFinishChange(() => requestFrame().catch(() => {}));
    cmp.close();

    const lm = gui.addFolder('Light model');
    addColor(lm, bound.lightModel, 'ambient', 'global ambient I_La', (x) => change('lightModel.ambient', x));
    lm.add(bound.lightModel, 'localViewer').name('local viewer').onChange((x) => change('lightModel.localViewer', x));
    lm.add(bound.lightModel, 'twoSided').name('two-sided').onChange((x) => change('lightModel.twoSided', x));
    lm.add(bound.lightModel, 'separateSpecular').name('separate specular').onChange((x) => change('lightModel.separateSpecular', x));
    lm.close();

    const cam = gui.addFolder('Camera');
    cam.add(bound.camera, 'fovy', 1, 179, 0.5).name('fovy °').onChange((x) => change('camera.fovy', x));
    cam.add(bound.camera, 'orthographic').onChange((on) => {
      const camera = JSON.parse(state.scene).camera || {};
      if (on) camera.orthographic = { height: bound.camera.height };
      else delete camera.orthographic;
      change('camera', camera);
    });
    cam.add(bound.camera, 'height', 0.01, 100, 0.01).name('ortho height').onFinishChange((x) => {
      if (bound.camera.orthographic) change('camera.orthographic.height', x);
    });
    cam.add(bound.camera, 'near', 0.001, 100, 0.001).onFinishChange((x) => change('camera.near', x));
    cam.add(bound.camera, 'far', 0.01, 10000, 0.01).onFinishChange((x) => change('camera.far', x));
    cam.add({ reset: () => loadScene(state.scene, state.base) }, 'reset').name('(drag: orbit, shift/right: pan, wheel: zoom)');
    cam.close();

    const lightsFolder = gui.addFolder('Lights');
    v.lights.forEach((l, i) => {
      const f = lightsFolder.addFolder(`light ${i}`);
      const b = bound.lights[i];
      const p = `lights[${i}]`;
      f.add(b, 'enabled').onChange((x) => change(`${p}.enabled`, x));
      f.add(b, 'space', ['world', 'eye']).onChange((x) => change(`${p}.space`, x));
      const position = () => change(`${p}.position`, [b.x, b.y, b.z, b.w]);
      for (const k of ['x', 'y', 'z']) f.add(b, k, -20, 20, 0.01).name(`position ${k}`).onChange(position);
      f.add(b, 'w', [0, 1]).name('w (0: directional)').onChange((x) => { b.w = Number(x); position(); });
      f.add(b, 'intensity', 0, 10, 0.01).name('intensity I_L (× its colors)')
        .onChange((x) => change(`${p}.intensity`, x));
      for (const k of ['ambient', 'diffuse', 'specular']) addColor(f, b, k, `${k} I_L${k[0]}`, (x) => change(`${p}.${k}`, x));
      const att = () => change(`${p}.attenuation`, [b.constant, b.linear, b.quadratic]);
      f.add(b, 'constant', 0, 4, 0.001).name('attenuation a').onChange(att);
      f.add(b, 'linear', 0, 4, 0.001).name('attenuation b').onChange(att);
      f.add(b, 'quadratic', 0, 4, 0.001).name('attenuation c').onChange(att);
      const dir = () => change(`${p}.spotDirection`, [b.sx, b.sy, b.sz]);
      for (const k of ['sx', 'sy', 'sz']) f.add(b, k, -10, 10, 0.01).name(`spot direction ${k[1]}`).onChange(dir);
      // Kept as given: a cutoff OpenGL refuses (not in [0, 90] nor 180) is
      // refused with the CLI's message and the control put back.
      f.add(b, 'cutoff', 0, 180, 0.5).name('spot cutoff ° (0-90, or 180: none)')
        .onFinishChange((x) => change(`${p}.spotCutoff`, x));
      f.add(b, 'exponent', 0, 128, 0.1).name('spot exponent').onChange((x) => change(`${p}.spotExponent`, x));
      f.add({ remove: () => removeLight(i) }, 'remove').name('remove this light');
      f.close();
    });
    lightsFolder.add({ add: addLight }, 'add').name('add a light');

    const materialsFolder = gui.addFolder('Materials');
    v.objects.forEach((o, i) => {
      const f = materialsFolder.addFolder(`object ${i}`);
      const b = bound.materials[i];
      const preset = { preset: '' };
      f.add(preset, 'preset', [''].concat(state.presets.map((p) => p.name))).onChange((name) => {
        if (name) change(`objects[${i}].material`, `preset:${name}`);
      });
      for (const k of ['emission', 'ambient', 'diffuse', 'specular']) {
        const letter = { emission: 'e', ambient: 'a', diffuse: 'd', specular: 's' }[k];
        addColor(f, b, k, `${k} k_${letter}`, (x) => setMaterialKey(i, k, x));
      }
      f.add(b, 'shininess', 0, 256, 0.1).name('shininess n_s').onChange((x) => setMaterialKey(i, 'shininess', x));
      if (i > 0) f.close();
    });

    if (Number(brdf.object) >= v.objects.length) brdf.object = 0;
    const brdfFolder = gui.addFolder('BRDF');
    brdfFolder.add(brdf, 'object', v.objects.map((_, i) => i)).name('material of object').onChange(drawLobe);
    brdfFolder.add(brdf, 'thetaIn', 0, 89.9, 0.1).name('θ_in °').onChange(drawLobe);
    brdfFolder.add(brdf, 'fromProbe').name('θ_in from the probe').onChange(drawLobe);
    brdfFolder.add(brdf, 'cosine').name('× N·L').onChange(drawLobe);

    const probeFolder = gui.addFolder('Probe');
    const at = probeAt.fields;
    probeFolder.add(at, 'x', 0, 4096, 1).onFinishChange(() => probeAt(at.x, at.y));
    probeFolder.add(at, 'y', 0, 4096, 1).onFinishChange(() => probeAt(at.x, at.y));
    probeFolder.add({ go: () => probeAt(at.x, at.y) }, 'go').name('probe (or click the view)');

    const share = gui.addFolder('Share');
    share.add({ link: () => { writeLink(); navigator.clipboard?.writeText(location.href).catch(() => {}); } }, 'link')
      .name('copy link to this view');
    share.add({ json: () => download(new Blob([state.scene], { type: 'application/json' }), 'scene.json') }, 'json')
      .name('download scene JSON');
    share.add({ png: () => canvas.toBlob((blob) => download(blob, 'glint.png'), 'image/png') }, 'png')
      .name('download PNG of the view');
    drawLobe();
  }

  function addLight() {
    const n = state.values.lights.length;
    change(`lights[${n}]`, { position: [1, 1, 1, 0] }, true);
  }
  function removeLight(i) {
    const doc = JSON.parse(state.scene);
    doc.lights.splice(i, 1);
    change('lights', doc.lights, true);
  }

  function download(blob, name) {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = name;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  }

  // ---- the probe --------------------------------------------------------
  const fmt = (x) => (x === null || x === undefined ? '–' : typeof x === 'number' ? (Math.abs(x) < 1e-4 && x !== 0 ? x.toExponential(2) : x.toFixed(4)) : String(x));
  const vec = (v) => (v ? `(${v.map(fmt).join(', ')})` : '–');

  const esc = (t) => String(t).replace(/&/g, '&amp;').replace(/</g, '&lt;');
  const row = (name, value) => `<tr><th>${name}</th><td>${value}</td></tr>`;
  const worked = (text) => `<p class="worked">${esc(text)}</p>`;

  // One point's variables, every vector named with its frame (eye space), and
  // each term worked out with its numbers.
  function pointTable(p, title) {
    let html = `<section><h3>${title}</h3><table>${row('P (eye)', vec(p.P))}${row('N (eye)', vec(p.N))}` +
      `${row('V (eye)', vec(p.V))}</table>`;
    const m = p.material;
    if (m) {
      html += `<h4>material</h4><table>${row('k_e', vec(m.emission))}${row('k_a', vec(m.ambient))}` +
        `${row('k_d', vec(m.diffuse))}${row('k_s', vec(m.specular))}${row('n_s', fmt(m.shininess))}` +
        `${row('I_La (global)', vec(p.globalAmbientLight))}</table>`;
    }
    html += '</section>';
    p.lights.forEach((l, j) => {
      const spec = l.H ? row('H (eye)', vec(l.H)) + row('N·H', fmt(l.NdotH)) : row('R (eye)', vec(l.R)) + row('R·V', fmt(l.RdotV));
      const li = l.light || {};
      html += `<section><h4>light ${j}</h4><table>${row('L (eye)', vec(l.L))}${row('N·L', fmt(l.NdotL))}` +
        `${row('B', fmt(l.B))}${spec}${row('f_s', fmt(l.fs))}` +
        `${row('distance r', l.distance === null ? '– (directional)' : fmt(l.distance))}` +
        `${row('spot angle', l.spotAngle === null ? '– (no spotlight)' : `${fmt(l.spotAngle)}° (cutoff ${fmt(li.spotCutoff)}°)`)}` +
        `${row('attenuation', fmt(l.attenuation))}${row('spot', fmt(l.spot))}` +
        `${row('I_La', vec(li.ambient))}${row('I_Ld', vec(li.diffuse))}${row('I_Ls', vec(li.specular))}</table>`;
      if (l.worked) {
        html += [l.worked.attenuation, l.worked.spot, l.worked.fs, l.worked.ambient.text, l.worked.diffuse.text,
          l.worked.specular.text].map(worked).join('');
      }
      html += '</section>';
    });
    html += '<section><h4>terms</h4><table>' +
      `${row('emission k_e', vec(p.emission))}${row('global ambient k_a I_La', vec(p.globalAmbient))}` +
      `${row('lights\' ambient', vec(p.lightsAmbient))}${row('diffuse', vec(p.diffuse))}` +
      `${row('specular', vec(p.specular))}${row('sum', vec(p.sum))}${row('clamped', vec(p.color))}</table>`;
    if (p.worked) html += [p.worked.sum, p.worked.clamp, p.worked.byte].map(worked).join('');
    return `${html}</section>`;
  }

  async function probe(x, y) {
    const px = Math.floor(x), py = Math.floor(y);
    probeAt.fields.x = px;
    probeAt.fields.y = py;
    if (gui) for (const c of gui.controllersRecursive()) if (c.object === probeAt.fields) c.updateDisplay();
    const p = await call('probe', { x: px, y: py });
    lastProbe = p;
    drawMarker();
    const box = el('probe');
    if (!p.hit) {
      box.innerHTML = `<p>pixel (${p.x}, ${p.y})${p.pixel ? `: ${p.pixel.join(' ')}` : ''}: no triangle here</p>`;
      return p;
    }
    let html = `<p>pixel (${p.x}, ${p.y}): ${p.pixel.join(' ')} drawn; object ${p.object}, triangle ${p.triangle}, ` +
      `${p.front ? 'front' : 'back'} face, ${p.shading} shading, ${p.model}; color ${vec(p.color)} ` +
      `(×255: ${p.color.map((c) => Math.round(c * 255)).join(' ')})</p>`;
    if (p.shading === 'normals' && p.worked) html += worked(p.worked.normals);
    html += '<div class="blocks">';
    if (p.point) html += pointTable(p.point, 'at the pixel');
    if (p.face) html += pointTable(p.face, 'at the face\'s centroid (flat)');
    if (p.vertices) p.vertices.forEach((v, k) => { html += pointTable(v, `vertex ${k}`); });
    html += '</div>';
    if (p.vertices) {
      html += `<p>weights ${vec(p.weights)}: the three vertices' clamped colors interpolated</p>` +
        worked(p.worked.interpolation) + worked(p.worked.byte);
    }
    if (p.revolve) {
      const r = p.revolve;
      html += '<section><h4>surface of revolution</h4><table>' +
        `${row('t', fmt(r.t))}${row('θ', `${fmt(r.theta)}°`)}${row('r(t), z(t)', vec([r.r, r.z]))}` +
        `${row('r′(t), z′(t)', vec([r.dr, r.dz]))}${row('N from the profile (object)', vec(r.Nobject))}` +
        `${row('N from the profile (eye)', vec(r.N))}${row('the renderer\'s N (eye)', vec(r.rendererN))}` +
        `${row('angle between them', `${fmt(r.angleToRenderer)}°`)}</table>${worked(r.worked)}</section>`;
    }
    box.innerHTML = html;
    if (brdf.fromProbe) drawLobe();
    return p;
  }
  function probeAt(x, y) {
    probe(x, y).catch((e) => showError(e.message));
  }
  probeAt.fields = { x: 0, y: 0 };  // the Probe panel's x and y, which follow each probe

  // The probed pixel marked on an overlay (the canvas's own pixels stay the
  // render's); in Gouraud shading, its triangle and three vertices too.
  function drawMarker() {
    const marker = el('marker');
    marker.width = canvas.width;
    marker.height = canvas.height;
    const g = marker.getContext('2d');
    g.clearRect(0, 0, marker.width, marker.height);
    const p = lastProbe;
    if (!p || view.compare) return;
    const cell = shownLayout ? shownLayout.cells[5] : { x: 0, y: 0 };  // the sheet: on its render
    const ox = cell.x, oy = cell.y;
    const cx = ox + p.x + 0.5, cy = oy + p.y + 0.5;
    g.lineWidth = 1;
    g.strokeStyle = '#ff0';
    g.beginPath();
    g.moveTo(cx - 9, cy); g.lineTo(cx - 3, cy); g.moveTo(cx + 3, cy); g.lineTo(cx + 9, cy);
    g.moveTo(cx, cy - 9); g.lineTo(cx, cy - 3); g.moveTo(cx, cy + 3); g.lineTo(cx, cy + 9);
    g.stroke();
    g.strokeRect(cx - 1.5, cy - 1.5, 3, 3);
    if (p.corners) {
      g.strokeStyle = '#0ff';
      g.beginPath();
      p.corners.forEach(([x, y], k) => (k ? g.lineTo(ox + x, oy + y) : g.moveTo(ox + x, oy + y)));
      g.closePath();
      g.stroke();
      g.fillStyle = '#0ff';
      g.font = '11px sans-serif';
      p.corners.forEach(([x, y], k) => {
        g.fillRect(ox + x - 2, oy + y - 2, 4, 4);
        g.fillText(String(k), ox + x + 4, oy + y - 4);
      });
    }
  }

  // ---- the BRDF plot ----------------------------------------------------
  let lobeToken = 0;
  async function drawLobe() {
    if (!state.values) return;
    let thetaIn = brdf.thetaIn;
    const point = lastProbe && (lastProbe.point || lastProbe.face || (lastProbe.vertices && lastProbe.vertices[0]));
    if (brdf.fromProbe && point && point.lights.length) {
      thetaIn = Math.acos(Math.max(-1, Math.min(1, point.lights[0].NdotL))) * 180 / Math.PI;
      thetaIn = Math.min(thetaIn, 89.9);
    }
    const token = ++lobeToken;
    const lobe = await call('lobe', { object: Number(brdf.object), thetaIn, cosine: brdf.cosine, steps: 360 });
    if (token !== lobeToken || !lobe) return;
    const c = el('brdf');
    const g = c.getContext('2d');
    // Two lines of title on top, the half-disc of the plot under them.
    const top = 30;
    const w = c.width, h = c.height, cx = w / 2, cy = h - 16;
    g.fillStyle = '#fff';
    g.fillRect(0, 0, w, h);
    const all = lobe.r.concat(lobe.g, lobe.b);
    const max = Math.max(1e-6, ...all);
    const r = Math.min(cx - 8, cy - top - 14);
    const scale = r / max;
    g.strokeStyle = '#ddd';
    for (let k = 1; k <= 4; ++k) {
      g.beginPath();
      g.arc(cx, cy, (k / 4) * max * scale, Math.PI, 2 * Math.PI);
      g.stroke();
    }
    g.strokeStyle = '#888';
    g.beginPath();
    g.moveTo(0, cy);
    g.lineTo(w, cy);
    g.moveTo(cx, cy);
    g.lineTo(cx, cy - r);
    g.stroke();
    const a = thetaIn * Math.PI / 180;
    g.strokeStyle = '#e0a000';
    g.beginPath();
    g.moveTo(cx, cy);
    g.lineTo(cx - Math.sin(a) * r, cy - Math.cos(a) * r);
    g.stroke();
    g.setLineDash([4, 4]);
    g.beginPath();
    g.moveTo(cx, cy);
    g.lineTo(cx + Math.sin(a) * r, cy - Math.cos(a) * r);
    g.stroke();
    g.setLineDash([]);
    const n = lobe.r.length - 1;
    for (const [channel, color] of [['r', '#d00'], ['g', '#0a0'], ['b', '#00d']]) {
      g.strokeStyle = color;
      g.beginPath();
      lobe[channel].forEach((f, s) => {
        const t = (-90 + 180 * s / n) * Math.PI / 180;
        const x = cx + Math.sin(t) * f * scale, y = cy - Math.cos(t) * f * scale;
        if (s === 0) g.moveTo(x, y);
        else g.lineTo(x, y);
      });
      g.stroke();
    }
    g.fillStyle = '#333';
    g.font = '11px sans-serif';
    // Each label where it covers none before it (their boxes: glint.lobeLabels()).
    lobeLabels = [];
    const label = (text, x, y) => {
      const m = g.measureText(text);
      let box;
      for (let k = 0; k < 12; ++k) {
        const yy = y + (k % 2 ? 1 : -1) * Math.ceil(k / 2) * 12;
        box = { text, x0: x - m.actualBoundingBoxLeft, x1: x + m.actualBoundingBoxRight,
          y0: yy - m.actualBoundingBoxAscent, y1: yy + m.actualBoundingBoxDescent };
        if (!lobeLabels.some((b) => box.x0 < b.x1 && b.x0 < box.x1 && box.y0 < b.y1 && b.y0 < box.y1)) break;
      }
      g.fillText(text, x, box.y0 + m.actualBoundingBoxAscent);
      lobeLabels.push(box);
    };
    label(`f_r${brdf.cosine ? ' · N·L' : ''}, θ_in ${thetaIn.toFixed(1)}°, ${state.values.model}`, 6, 12);
    label(`largest ${max.toPrecision(4)} (ring ${(max / 4).toPrecision(3)})`, 6, 25);
    label('N', cx + 4, cy - r + 8);
    label('ω_in', Math.max(2, cx - Math.sin(a) * r - 30), Math.max(top + 12, cy - Math.cos(a) * r));
  }
  let lobeLabels = [];

  // ---- the camera: orbit, pan, zoom with mouse and touch ----------------
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const add3 = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => mul(a, 1 / Math.hypot(...a));
  // Rodrigues: v turned by `angle` radians about the unit axis k.
  const rotate = (v, k, angle) => add3(add3(mul(v, Math.cos(angle)), mul(cross(k, v), Math.sin(angle))),
    mul(k, dot(k, v) * (1 - Math.cos(angle))));

  function moveCamera(kind, dx, dy) {
    const c = state.values.camera;
    let eye = c.eye, target = c.target;
    const up = norm(c.up);
    let offset = sub(eye, target);
    const dist = Math.hypot(...offset);
    const right = norm(cross(mul(offset, -1), up));
    if (kind === 'orbit') {
      offset = rotate(offset, up, -dx * 0.01);
      const turned = rotate(offset, norm(cross(offset, up)), dy * 0.01);
      if (Math.abs(dot(norm(turned), up)) < 0.995) offset = turned;
      eye = add3(target, offset);
    } else if (kind === 'pan') {
      const trueUp = norm(cross(right, mul(offset, -1)));
      const step = dist * 0.002;
      const shift = add3(mul(right, -dx * step), mul(trueUp, dy * step));
      eye = add3(eye, shift);
      target = add3(target, shift);
    } else {
      eye = add3(target, mul(offset, Math.exp(dy * 0.002)));
    }
    const r6 = (v) => v.map(round);
    state.values.camera.eye = r6(eye);
    state.values.camera.target = r6(target);
    change('camera', { ...JSON.parse(state.scene).camera, eye: r6(eye), target: r6(target) });
  }

  const pointers = new Map();
  let dragged = false, pinch = 0;
  // In the split view, a drag that starts on the divider moves it.
  const onDivider = (e) => {
    if (!view.compare || view.difference) return false;
    const rect = canvas.getBoundingClientRect();
    return Math.abs(e.clientX - rect.left - view.split * rect.width) <= 8;
  };
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, button: e.button, shift: e.shiftKey, divider: onDivider(e) });
    dragged = false;
    if (pointers.size === 2) {
      const [p, q] = [...pointers.values()];
      pinch = Math.hypot(p.x - q.x, p.y - q.y);
    }
  });
  canvas.addEventListener('pointermove', (e) => {
    canvas.style.cursor = onDivider(e) ? 'col-resize' : '';
    const p = pointers.get(e.pointerId);
    if (!p || !state.values) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    if (Math.abs(dx) + Math.abs(dy) < 2) return;
    dragged = true;
    if (pointers.size === 2) {
      p.x = e.clientX;
      p.y = e.clientY;
      const [a, b] = [...pointers.values()];
      const d = Math.hypot(a.x - b.x, a.y - b.y);
      if (pinch > 0) moveCamera('zoom', 0, (pinch - d) * 2);
      pinch = d;
      return;
    }
    p.x = e.clientX;
    p.y = e.clientY;
    if (p.divider) {
      const rect = canvas.getBoundingClientRect();
      view.split = Math.min(1, Math.max(0, (e.clientX - rect.left) / rect.width));
      for (const c of gui.controllersRecursive()) if (c.property === 'split') c.updateDisplay();
      redraw();
      return;
    }
    moveCamera(p.button === 2 || p.shift || e.shiftKey ? 'pan' : 'orbit', dx, dy);
  });
  const release = (e) => {
    const p = pointers.get(e.pointerId);
    pointers.delete(e.pointerId);
    if (p && !dragged && pointers.size === 0) {
      const rect = canvas.getBoundingClientRect();
      let x = (e.clientX - rect.left) * canvas.width / rect.width, y = (e.clientY - rect.top) * canvas.height / rect.height;
      if (shownLayout) {  // the sheet: the pixel of the cell clicked
        const cell = shownLayout.cells.find((c) => x >= c.x && x < c.x + c.width && y >= c.y && y < c.y + c.height);
        if (!cell) return;
        x -= cell.x;
        y -= cell.y;
      }
      probeAt(x, y);
    }
  };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', (e) => pointers.delete(e.pointerId));
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    if (state.values) moveCamera('zoom', 0, e.deltaY);
  }, { passive: false });
  // The keyboard: arrows orbit (with shift: pan), + and - zoom, Enter probes the center.
  canvas.addEventListener('keydown', (e) => {
    if (!state.values) return;
    const steps = { ArrowLeft: [-20, 0], ArrowRight: [20, 0], ArrowUp: [0, -20], ArrowDown: [0, 20] };
    if (steps[e.key]) {
      moveCamera(e.shiftKey ? 'pan' : 'orbit', ...steps[e.key]);
    } else if (e.key === '+' || e.key === '=') {
      moveCamera('zoom', 0, -100);
    } else if (e.key === '-') {
      moveCamera('zoom', 0, 100);
    } else if (e.key === 'Enter') {
      probeAt(canvas.width / 2, canvas.height / 2);
    } else {
      return;
    }
    e.preventDefault();
  });

  // ---- files: drop and pick ---------------------------------------------
  // A scene JSON goes first, then the files it names; else a model (OBJ
  // first, its MTL after).
  function ordered(list) {
    const files = [...list];
    const rank = (f) => (/\.json$/i.test(f.name) ? 0 : /\.obj$/i.test(f.name) ? 1 : 2);
    return files.sort((a, b) => rank(a) - rank(b));
  }
  async function openFiles(list) {
    const files = ordered(list);
    if (!files.length) return;
    const read = await Promise.all(files.map(async (f) => ({ name: f.name, bytes: await f.arrayBuffer() })));
    try {
      await loadFiles(read);
    } catch (e) {
      showError(e.message);
    }
  }
  el('file-input').addEventListener('change', (e) => openFiles(e.target.files));
  document.addEventListener('dragover', (e) => e.preventDefault());
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    openFiles(e.dataTransfer.files);
  });

  // ---- links ------------------------------------------------------------
  function encode(text) {
    return btoa(String.fromCharCode(...new TextEncoder().encode(text))).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  }
  function decode(text) {
    const bin = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
    return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
  }
  // The link follows the view, a quarter second behind: the browser keeps
  // each URL, which costs more than a frame while a parameter is dragged.
  let linkTimer = 0;
  function updateLink() {
    clearTimeout(linkTimer);
    linkTimer = setTimeout(writeLink, 250);
  }
  function writeLink() {
    const params = new URLSearchParams();
    if (state.base) params.set('base', state.base);
    params.set('scene', encode(JSON.stringify(JSON.parse(state.scene))));
    params.set('view', encode(JSON.stringify(view)));
    history.replaceState(null, '', `#${params.toString()}`);
  }
  async function fromLink() {
    const params = new URLSearchParams(location.hash.slice(1));
    if (!params.has('scene')) return false;
    if (params.has('view')) Object.assign(view, JSON.parse(decode(params.get('view'))));
    await loadScene(decode(params.get('scene')), params.get('base') || '');
    return true;
  }

  // ---- the test and scripting API ---------------------------------------
  window.glint = {
    loadScene: (text) => loadScene(text, ''),
    loadFiles: (files) => loadFiles(files),
    loadGallery,
    set,
    render: () => requestFrame(),
    scene: () => state.scene,
    link: () => { writeLink(); return location.href; },
    probe: (x, y) => probe(x, y),
    // The sheet's cells on the canvas ({width, height, cells: [{x, y, width, height}]}), or null.
    sheetLayout: () => shownLayout,
    // The BRDF plot's labels and their boxes, in the plot's pixels.
    lobeLabels: () => lobeLabels,
    benchmark: (frames) => call('benchmark', { frames }),
    view,
    get frameMs() { return state.frameMs; },
    ready: null,
  };

  window.glint.ready = call('gallery', { files: gallery.files }).then(async (info) => {
    state.presets = info.presets;
    el('version').textContent = `glint ${info.version}`;
    try {
      if (await fromLink()) return;
    } catch (e) {
      showError(`link: ${e.message}`);
    }
    await loadGallery('default');
  });
})();
