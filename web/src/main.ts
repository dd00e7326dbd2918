// Boot: build the viewer, panels and app, then load the default scene (the armadillo and the
// car of the 2012 project) unless the URL asks for an empty one (`?scene=empty`).

import './style.css';
import { App } from './app';
import { ModelsPanel } from './panels/models';
import { setupOpen } from './panels/open';
import { setupToolbar } from './panels/toolbar';
import { setupTabs } from './panels/tools';
import { Viewer } from './viewer/viewer';

function byId<T extends HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`#${id} missing from index.html`);
  return el as T;
}

const viewer = new Viewer(byId<HTMLCanvasElement>('canvas'));
let app: App;
const panel = new ModelsPanel(
  byId('models'),
  byId('messages'),
  (id) => void app.remove(id),
  (id) => app.scene.select(id),
);
app = new App(viewer, panel);
const tabs = setupTabs(byId('tools'));
const note = byId('selection-note');
app.scene.subscribe((e) => {
  if (e.kind === 'selected') note.hidden = e.id !== null;
});

const input = byId<HTMLInputElement>('file-input');
setupOpen(input, byId('open'), byId('drop-overlay'), (files) => void app.openFiles(files));
setupToolbar(byId('toolbar'), { setShading: (s) => app.setShading(s), frame: () => viewer.frameAll(), open: () => input.click() });
byId('renderer').textContent = viewer.rendererInfo();

declare global {
  interface Window {
    /** Test hooks: not an API. */
    meshscope?: { app: App; tabs: ReturnType<typeof setupTabs>; rendererInfo: () => string; inView: () => [number, boolean][] };
  }
}
window.meshscope = { app, tabs, rendererInfo: () => viewer.rendererInfo(), inView: () => [...viewer.inView()] };

async function fetchBytes(path: string): Promise<ArrayBuffer> {
  const res = await fetch(new URL(path, document.baseURI));
  if (!res.ok) throw new Error(`${path}: HTTP ${res.status}`);
  return res.arrayBuffer();
}

async function defaultScene(): Promise<void> {
  const mtl = { name: 'car.mtl', bytes: await fetchBytes('models/car.mtl').catch(() => new ArrayBuffer(0)) };
  await app.load('armadillo.obj', () => fetchBytes('models/armadillo.obj'));
  await app.load('car.obj', () => fetchBytes('models/car.obj'), mtl.bytes.byteLength > 0 ? [mtl] : []);
  document.body.dataset.ready = 'true';
}

if (new URLSearchParams(location.search).get('scene') === 'empty') document.body.dataset.ready = 'true';
else void defaultScene();
