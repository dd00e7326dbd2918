// Boot: build the viewer, panels and app, then bring back the scene saved in this browser, or
// load the default scene (the armadillo and the car of the 2012 project) unless the URL asks
// for an empty one (`?scene=empty`) or carries a shared scene in its hash. A saved scene wins
// over the hash it wrote itself (a reload), not over another one (a shared link).

// Marks (`meshscope:…`, read with performance.getEntriesByType('mark')): where the start-up goes.
performance.mark('meshscope:main');
// First: it starts the core's worker (see early.ts).
import { firstWorker } from './worker/early';
import './style.css';
import { App } from './app';
import { CoreClient, moduleWorker } from './worker/client';
import { SceneStore } from './state/persist';
import { copy, remove, removeAll } from './commands/lifecycle';
import { rename, setColor, toggleVisible } from './commands/update';
import { download, fileName } from './panels/download';
import { setupHelp } from './panels/help';
import { addShortcut, setupKeys } from './panels/keys';
import { ModelsPanel } from './panels/models';
import { setupOpen } from './panels/open';
import { setupTheme } from './panels/theme';
import { setupToolbar } from './panels/toolbar';
import { setupTools } from './panels/tools';
import { setupTransformPanel } from './panels/transform';
import { boundsTool } from './panels/bounds';
import { checkTool, showVolumeBlockers } from './panels/check';
import { collideTool } from './panels/collide';
import { compareTool } from './panels/compare';
import { measureTool, takeCanvasClick } from './panels/measure';
import { sectionTool } from './panels/section';
import { simplifyTool } from './panels/simplify';
import { onSettingChange, persist, readHash, writeHash, type ModelState } from './state/url';
import { Viewer, type Shading } from './viewer/viewer';

function byId<T extends HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`#${id} missing from index.html`);
  return el as T;
}

/** The built-in models (public/models/) a shared URL may name, with the files each one names. */
const BUILT_IN: Record<string, string[]> = { 'armadillo.obj': [], 'car.obj': ['car.mtl'] };
const DEFAULT_SCENE = ['armadillo.obj', 'car.obj'];

// The client before the viewer: the worker (started by early.ts) fetches and compiles the WASM,
// and starts its pool, on its own thread while this one creates the WebGL context, which takes
// seconds on a software renderer.
const core = new CoreClient({ worker: firstWorker(), spawn: moduleWorker });
// A worker needs this thread to start, and the WebGL context and the first frame hold it for
// seconds on a software renderer: let the worker start first (not for long if it cannot).
await Promise.race([core.started, new Promise((r) => setTimeout(r, 2000))]);
performance.mark('meshscope:worker');
// What the boot will load is known before the core is up (the saved scene, the URL): its
// requests go out now rather than after the core's first answer.
const query = new URLSearchParams(location.search).get('scene');
const store = new SceneStore();
const shared = readHash();
// The saved scene the boot restores, if any (the hash is written only after the boot, so this
// is decided once, here); else it loads `bootModels`.
const restoring = (query === 'empty' ? Promise.resolve(null) : store.read()).then((saved) =>
  saved && (!shared || saved.hash === location.hash) ? saved : null,
);
const bootModels = shared ? shared.models.map((m) => m.file) : query === 'empty' ? [] : DEFAULT_SCENE;
const prefetched = new Map<string, Promise<Blob>>();
void restoring.then((saved) => {
  if (saved) return;
  for (const file of bootModels.filter((f) => BUILT_IN[f])) {
    for (const path of [file, ...BUILT_IN[file]!]) {
      const blob = fetch(new URL(`models/${path}`, document.baseURI)).then((res) => {
        if (!res.ok) throw new Error(`models/${path}: HTTP ${res.status}`);
        return res.blob();
      });
      // Read (and its failure reported) by loadBuiltIn; unread, it is no page error.
      blob.catch(() => undefined);
      prefetched.set(path, blob);
    }
  }
});
const viewer = new Viewer(byId<HTMLCanvasElement>('canvas'));
performance.mark('meshscope:viewer');
const panel = new ModelsPanel(byId('models'), byId('messages'));
const app = new App(viewer, panel, core, store);
const files = new Map<number, string>();
const ed = app.editor;
const nameOf = (id: number) => app.scene.get(id)?.name;

const copyModel = (id: number) =>
  void app.run(() => copy(ed, id), nameOf(id)).then((c) => {
    const f = files.get(id);
    if (c?.copy != null && f) files.set(c.copy, f);
  });
const removeModel = (id: number) => void app.run(() => remove(ed, id), nameOf(id));
const toggleModel = (id: number) => void app.run(() => toggleVisible(ed, id), nameOf(id));

panel.actions = {
  remove: removeModel,
  select: (id) => app.scene.select(id),
  focus: (id) => viewer.focus(id),
  toggleVisible: toggleModel,
  copy: copyModel,
  rename: (id, name) => void app.run(() => rename(ed, id, name), nameOf(id)),
  setColor: (id, c) => void app.run(() => setColor(ed, id, c), nameOf(id)),
  download: (id, placed, format) =>
    void app.exportFiles(id, format, placed).then((out) => {
      const m = app.scene.get(id);
      if (!m) return;
      // The model file under the card's download name; an OBJ's MTL and images under the names it gives them.
      out.forEach((f, i) => setTimeout(() => download(i === 0 ? fileName(m.fileName, placed ? 'placed' : '', format) : f.name, f.blob), i * 150));
    }),
  inspect: (id) => {
    tabs.select('check');
    tabChanged();
    showVolumeBlockers(id);
  },
};

// The core's defaults and limits, once, before any panel is built from them.
const defaults = await app.core.defaults().catch((err: unknown) => {
  app.fail('core', err);
  throw err;
});
performance.mark('meshscope:core');
// The hash was read before: panels registering a persisted setting get its shared value at once.
const note = byId('selection-note');
setupTransformPanel(byId('panel-transform'), app);
// The tool tabs, in this order: a new tool is its panel file and one entry here.
const tabs = setupTools(byId('tools'), [simplifyTool, boundsTool, collideTool, checkTool, sectionTool, measureTool, compareTool], app, defaults);

const input = byId<HTMLInputElement>('file-input');
setupOpen(input, byId('open'), byId('drop-overlay'), (list) => void app.openFiles(list));
let shading: Shading = 'smooth';
let shadingChanged = () => {};
const toolbar = setupToolbar(byId('toolbar'), {
  setShading: (s) => {
    shading = s;
    viewer.setShading(s);
    shadingChanged();
  },
  frame: () => viewer.frameAll(),
  frameSelected: () => viewer.frameSelected(app.scene.selected?.id ?? null),
  view: (v) => viewer.setView(v),
  open: () => input.click(),
});
const help = setupHelp(byId('help-button'));
const theme = setupTheme(byId('theme'), (t) => viewer.setTheme(t));
// The renderer string is long ("WebGL 2.0 (OpenGL ES 3.0 Chromium) · ANGLE (…SwiftShader…)"):
// a tooltip, not the footer's width.
const rendererInfo = viewer.rendererInfo();
byId('renderer').title = `WebGL: ${rendererInfo}`;
byId('renderer').setAttribute('aria-label', `WebGL: ${rendererInfo}`);

const undoButton = byId<HTMLButtonElement>('undo');
const redoButton = byId<HTMLButtonElement>('redo');
undoButton.addEventListener('click', () => app.undo());
redoButton.addEventListener('click', () => app.redo());
app.history.subscribe(() => {
  undoButton.disabled = !app.history.canUndo;
  redoButton.disabled = !app.history.canRedo;
  undoButton.title = app.history.nextUndo ? `Undo ${app.history.nextUndo} (Ctrl+Z)` : 'Nothing to undo';
  redoButton.title = app.history.nextRedo ? `Redo ${app.history.nextRedo} (Ctrl+Shift+Z)` : 'Nothing to redo';
});
byId('snapshot').addEventListener('click', (e) => void viewer.snapshot(e.shiftKey).then((b) => download('meshscope-view.png', b)));

const selectedId = () => app.scene.selected?.id;
const onSelected = (f: (id: number) => void) => () => {
  const id = selectedId();
  if (id !== undefined) f(id);
};
addShortcut({ keys: 'Ctrl+Z', key: 'z', ctrl: true, shift: false, label: 'undo', run: () => app.undo() });
addShortcut({ keys: 'Ctrl+Shift+Z', key: 'z', ctrl: true, shift: true, label: 'redo', run: () => app.redo() });
addShortcut({ keys: 'Ctrl+Y', key: 'y', ctrl: true, label: 'redo', run: () => app.redo() });
addShortcut({ keys: 'Delete', key: 'delete', label: 'delete the selected model', run: onSelected(removeModel) });
addShortcut({ keys: 'Backspace', key: 'backspace', label: 'delete the selected model', run: onSelected(removeModel) });
addShortcut({ keys: 'Ctrl+D', key: 'd', ctrl: true, label: 'copy the selected model', run: onSelected(copyModel) });
addShortcut({ keys: 'H', key: 'h', label: 'hide / show the selected model', run: onSelected(toggleModel) });
for (const [key, mode, label] of [['w', 'translate', 'move'], ['e', 'rotate', 'rotate'], ['r', 'scale', 'scale']] as const) {
  addShortcut({ keys: key.toUpperCase(), key, label: `gizmo: ${label}`, run: () => app.gizmo.setMode(mode) });
}
addShortcut({ keys: 'Escape', key: 'escape', label: 'deselect', run: () => app.scene.select(null) });
addShortcut({ keys: 'T', key: 't', label: 'light / dark theme', run: () => theme.toggle() });
addShortcut({ keys: '?', key: '?', shift: true, label: 'this help', run: () => help.toggle() });
setupKeys();

// Click to select through the core's BVHs; a drag (orbit) is not a click.
const canvas = byId<HTMLCanvasElement>('canvas');
let down: [number, number] | null = null;
canvas.addEventListener('pointerdown', (e) => (down = [e.clientX, e.clientY]));
canvas.addEventListener('pointerup', (e) => {
  if (!down || e.button !== 0 || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
  down = null;
  if (app.gizmo.consumeClick()) return;
  const r = canvas.getBoundingClientRect();
  const x = ((e.clientX - r.left) / r.width) * 2 - 1, y = -((e.clientY - r.top) / r.height) * 2 + 1;
  if (takeCanvasClick(x, y)) return;
  // Empty space deselects, as in the three.js editor and Blender.
  void app.pickAt(x, y).then((id) => app.scene.select(id));
});
canvas.addEventListener('dblclick', (e) => {
  const r = canvas.getBoundingClientRect();
  void app.pickAt(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1).then((id) => {
    if (id !== null) viewer.focus(id);
  });
});

app.scene.subscribe((e) => {
  if (e.kind === 'selected') note.hidden = e.id !== null;
  scheduleHash();
});

onSettingChange(() => scheduleHash());
const tabChanged = persist('tab', () => tabs.current(), (v) => typeof v === 'string' && tabs.select(v));
tabs.onChange(tabChanged);
shadingChanged = persist('shading', () => shading, (v) => (v === 'smooth' || v === 'flat' || v === 'wireframe') && toolbar.select(v));

let hashTimer: ReturnType<typeof setTimeout> | null = null;
/** Rewrites the hash a moment after the last change (a drag changes it sixty times a second). */
function scheduleHash(): void {
  if (!booted) return;
  if (hashTimer) clearTimeout(hashTimer);
  hashTimer = setTimeout(() => {
    const models: ModelState[] = [];
    let selected: number | null = null;
    for (const m of app.scene.models) {
      const file = files.get(m.id);
      if (!file) continue;
      if (m.id === app.scene.selected?.id) selected = models.length;
      models.push({ file, name: m.name, placement: m.placement, up: m.up, visible: m.visible, color: m.color });
    }
    writeHash(models, selected);
    app.store.pageChanged(location.hash, Object.fromEntries(files));
  }, 150);
}

declare global {
  interface Window {
    /** Test hooks: not an API. */
    meshscope?: { app: App; store: App['store']; gizmo: App['gizmo']; tabs: ReturnType<typeof setupTools>; rendererInfo: () => string; inView: () => [number, boolean][]; nextFrame: () => Promise<void> };
  }
}
window.meshscope = { app, store: app.store, gizmo: app.gizmo, tabs, rendererInfo: () => viewer.rendererInfo(), inView: () => [...viewer.inView()], nextFrame: () => viewer.nextFrame() };

/** A built-in file's bytes: a fresh copy each call (a load hands its copy to the worker). */
async function fetchBytes(name: string): Promise<ArrayBuffer> {
  const early = prefetched.get(name);
  if (early) return (await early).arrayBuffer();
  const res = await fetch(new URL(`models/${name}`, document.baseURI));
  if (!res.ok) throw new Error(`models/${name}: HTTP ${res.status}`);
  return res.arrayBuffer();
}

async function loadBuiltIn(file: string, state?: ModelState): Promise<number | null> {
  const libs = await Promise.all(
    (BUILT_IN[file] ?? []).map(async (name) => ({ name, bytes: await fetchBytes(name).catch(() => new ArrayBuffer(0)) })),
  );
  performance.mark(`meshscope:load ${file}`);
  const id = await app.load(file, () => fetchBytes(file), libs.filter((l) => l.bytes.byteLength > 0), state?.placement);
  if (id === null) return null;
  files.set(id, file);
  // Restoring is not an edit: straight to the editor, past the history.
  if (state) await ed.update(id, { name: state.name, up: state.up, visible: state.visible, color: state.color });
  return id;
}

let booted = false;

// The footer's memory line, from the core: its WASM memory and what its caches hold.
const memoryLine = byId('memory');
const mb = (b: number) => `${(b / 2 ** 20).toFixed(b < 10 * 2 ** 20 ? 1 : 0)} MB`;
async function showMemory(): Promise<void> {
  if (document.hidden) return;
  const m = await app.core.call('memory', {}).catch(() => null);
  if (!m) return;
  // Which build runs (web/src/worker/start.ts): the threaded one only on an isolated page.
  const threads = m.threads > 1 ? `threads: ${m.threads}` : 'single thread';
  memoryLine.textContent = `memory: WASM ${mb(m.wasmBytes)} · caches ${mb(m.cache.bytes)} / ${mb(m.cache.budget)} · ${threads}`;
  memoryLine.dataset.threads = String(m.threads);
  memoryLine.dataset.wasmBytes = String(m.wasmBytes);
  memoryLine.dataset.cacheBytes = String(m.cache.bytes);
}
setInterval(() => void showMemory(), 2000);
app.history.subscribe(() => void showMemory());

const savedNote = byId('saved-note');
const emptyHint = byId('empty-hint');
const showEmptyHint = () => (emptyHint.hidden = !booted || app.scene.models.length > 0);
app.scene.subscribe(showEmptyHint);

byId('clear-saved').addEventListener('click', () =>
  void app.store.clear().then(() => {
    savedNote.textContent = 'Saved scene cleared: a reload starts with the default scene (this page saves nothing more).';
  }),
);
// One undoable step takes every model away, then the built-in models are loaded (loading is no step).
byId('default-scene').addEventListener('click', () =>
  void app
    .run(() => removeAll(ed, app.scene.models.map((m) => m.id)))
    .then(async () => {
      for (const file of DEFAULT_SCENE) await loadBuiltIn(file);
      viewer.frameAll();
    }),
);

async function boot(): Promise<void> {
  const saved = await restoring;
  if (saved) {
    for (const [id, file] of Object.entries(saved.builtIn)) files.set(Number(id), file);
    await app.restore(saved);
    const n = app.scene.models.length;
    savedNote.textContent = `Restored the scene saved in this browser (${n} model${n === 1 ? '' : 's'}).`;
    if (shared?.selected != null) {
      const builtIn = app.scene.models.filter((m) => files.has(m.id));
      app.scene.select(builtIn[shared.selected]?.id ?? null);
    }
  } else if (shared) {
    const ids: (number | null)[] = [];
    for (const m of shared.models) ids.push(BUILT_IN[m.file] ? await loadBuiltIn(m.file, m) : null);
    if (shared.selected !== null) app.scene.select(ids[shared.selected] ?? null);
  } else {
    for (const file of bootModels) await loadBuiltIn(file);
  }
  performance.mark('meshscope:scene');
  viewer.frameAll();
  booted = true;
  showEmptyHint();
  scheduleHash();
  document.body.dataset.ready = 'true';
  performance.mark('meshscope:ready');
  prefetched.clear();
}

void boot();
