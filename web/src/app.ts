// Wires the pieces: the worker client, the page's mirror of the core's scene, the editor that
// writes to both, the history of commands, the viewer (and the gizmo on the selected model) and
// the model cards. It holds no geometry and decides no scene state: every change is a command
// run through `run`, and what a command changes reaches the screen through the mirror's events.

import { CoreClient, CoreError } from './worker/client';
import type { ExportFormat, NamedBytes } from './worker/protocol';
import { COMPANION_EXTENSIONS, MODEL_EXTENSIONS, sortFiles } from './panels/open';
import { History, type Command } from './commands/history';
import { SceneEditor } from './commands/editor';
import { move } from './commands/update';
import { SceneState } from './state/scene';
import { SceneStore, type SavedScene } from './state/persist';
import type { Placement } from './state/placement';
import { Gizmo } from './viewer/gizmo';
import { SceneView } from './viewer/scene-view';
import type { Viewer } from './viewer/viewer';
import type { ModelsPanel } from './panels/models';

const extension = (name: string) => name.slice(name.lastIndexOf('.') + 1).toLowerCase();
const EXPORT_MIME: Record<string, string> = { obj: 'model/obj', mtl: 'model/mtl', stl: 'model/stl', ply: 'application/octet-stream', glb: 'model/gltf-binary', png: 'image/png', jpg: 'image/jpeg', jpeg: 'image/jpeg', webp: 'image/webp' };

export class App {
  readonly scene = new SceneState();
  readonly history = new History();
  readonly views: SceneView;
  readonly editor: SceneEditor;
  readonly gizmo: Gizmo;

  constructor(
    readonly viewer: Viewer,
    private readonly panel: ModelsPanel,
    /** Made before the viewer by main.ts: the worker fetches and compiles the WASM while the
     * page creates its WebGL context. */
    readonly core = new CoreClient(),
    /** The scene saved in this browser: what a reload, or a worker that died, rebuilds from. */
    readonly store = new SceneStore(),
  ) {
    this.views = new SceneView(viewer, this.scene);
    this.editor = new SceneEditor(this.core, this.scene, this.views, (err) => this.fail('core', err));
    panel.bind(this.scene);
    this.core.recovery = (recipe) => this.store.bytes(recipe);
    this.core.onRecipe((recipe) => this.store.recipeChanged(recipe));
    // The one report of a restart: the calls it failed (code `crashed`) are not shown again.
    this.core.onRestart((lost, message) => {
      this.panel.showError('core', message);
      this.editor.lost(lost);
    });
    this.gizmo = new Gizmo(viewer, {
      placement: (id) => this.scene.get(id)?.placement,
      bbox: (id) => this.scene.get(id)?.stats.bbox,
      preview: (id, p) => void this.preview(id, p),
      commit: (id, before, after) => void this.run(() => move(this.editor, id, before, after)),
    });
    // After the views have drawn the event: the gizmo sits on the selected model while it shows.
    this.scene.subscribe(() => {
      const m = this.scene.selected;
      this.gizmo.attach(m && this.views.drawn(m.id) ? m.id : null, m && this.viewer.object(m.id));
    });
  }

  /** Runs a command built from the scene as every earlier step left it (see History.run); a
   * failure is shown under `what` (a model's name), not thrown (null). */
  async run<C extends Command>(build: () => C | null | Promise<C | null>, what = 'scene'): Promise<C | null> {
    try {
      return await this.history.run(build);
    } catch (err) {
      if (!(err instanceof CoreError && err.cancelled)) this.fail(what, err);
      return null;
    }
  }

  undo(): void {
    this.history.undo().catch((err: unknown) => this.fail('undo', err));
  }

  redo(): void {
    this.history.redo().catch((err: unknown) => this.fail('redo', err));
  }

  /** Moves a model without recording it (a drag in progress: its end is the undo step). */
  async preview(id: number, placement: Placement): Promise<void> {
    try {
      await this.editor.update(id, { placement });
    } catch (err) {
      this.fail('move', err);
    }
  }

  /** A batch from the picker or a drop: its .mtl files serve every .obj in it (and later ones). */
  async openFiles(files: File[]): Promise<void> {
    const { models, companions, other } = sortFiles(files);
    for (const f of other) this.panel.showError(f.name, `not a model file (${MODEL_EXTENSIONS.map((e) => `.${e}`).join(' ')}) or a file one names (${COMPANION_EXTENSIONS.map((e) => `.${e}`).join(' ')})`);
    const materials: NamedBytes[] = [];
    for (const f of companions) materials.push({ name: f.name, bytes: await f.arrayBuffer() });
    if (models.length === 0 && materials.length > 0) {
      this.panel.showError(materials.map((m) => m.name).join(', '), 'a material library, buffer or image alone shows nothing: open it together with its model');
    }
    for (const [i, f] of models.entries()) {
      await this.load(f.name, () => f.arrayBuffer(), i === 0 ? materials : [], undefined, f.size);
    }
  }

  /** Loads one OBJ; a failure leaves an error card and every other model as it was; a
   * cancelled load leaves nothing at all. Loading is not an undo step. `size`: the file's
   * bytes when known before the read (a picked or dropped file). */
  async load(fileName: string, read: () => Promise<ArrayBuffer>, materials: NamedBytes[] = [], placement?: Placement, size?: number): Promise<number | null> {
    // While the page reads the file the worker is idle: it readies the memory the bytes will
    // be copied into. A hint: the load itself reports whatever goes wrong.
    if (size !== undefined) this.core.call('prepareLoad', { bytes: size }).catch(() => undefined);
    // The read starts before the pending card is built, so the two overlap (its failure is
    // awaited below; until then it must not count as unhandled).
    const reading = read();
    reading.catch(() => undefined);
    const abort = new AbortController();
    const card = this.panel.addPending(fileName, this.core.canCancel ? () => abort.abort() : null);
    try {
      const bytes = await reading;
      this.store.stageLibraries(materials);
      const id = await this.editor.load(fileName, bytes, materials, { onProgress: (s, f) => card.progress(s, f), signal: abort.signal }, placement);
      card.element.remove();
      this.viewer.frameAll();
      // For autosave, read again once the card is drawn: off the pick's critical path. (A
      // hidden page draws no frames: then after a moment.)
      const drawn = new Promise<void>((resolve) => {
        requestAnimationFrame(() => setTimeout(resolve, 0));
        setTimeout(resolve, 250);
      });
      this.store.keepFile(id, drawn.then(read));
      return id;
    } catch (err) {
      if (err instanceof CoreError && err.cancelled) card.element.remove();
      else this.fail(fileName, err, card);
      return null;
    }
  }

  /** The model under a canvas point, by a ray through the core's BVHs (drawn models only). */
  async pickAt(ndcX: number, ndcY: number): Promise<number | null> {
    const ray = this.viewer.rayAt(ndcX, ndcY);
    // In a split view, the model drawn on the pointer's side (drawn there even when hidden).
    const ids = ray.only !== null ? (this.scene.get(ray.only) ? [ray.only] : []) : this.scene.models.filter((m) => this.views.drawn(m.id)).map((m) => m.id);
    if (ids.length === 0) return null;
    const hit = await this.core.call('pick', { ids, origin: ray.origin, dir: ray.direction });
    return hit?.id ?? null;
  }

  async exportObj(id: number, placed: boolean): Promise<Blob | null> {
    if (!this.scene.get(id)) return null;
    const bytes = await this.core.call('exportObj', { id, placed });
    return new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'model/obj' });
  }

  /** Rebuilds the scene saved in this browser (on boot, before anything else is loaded). */
  async restore(saved: SavedScene): Promise<void> {
    this.store.adopt(saved);
    try {
      const lost = await this.editor.replay(saved.recipe, await this.store.bytes(saved.recipe));
      this.store.restored(true);
      if (lost.length > 0) this.panel.showError('saved scene', `${lost.length} saved model(s) could not be rebuilt (their files are missing from this browser's storage)`);
    } catch (err) {
      this.store.restored(false);
      this.fail('saved scene', err);
    }
    this.viewer.frameAll();
  }

  /** The files of a model in `format` (the model file first; an OBJ's MTL and images after). */
  async exportFiles(id: number, format: ExportFormat, placed: boolean): Promise<{ name: string; blob: Blob }[]> {
    if (!this.scene.get(id)) return [];
    const { files } = await this.core.call('exportFiles', { id, options: { format, placed } });
    return files.map((f) => ({ name: f.name, blob: new Blob([f.bytes], { type: EXPORT_MIME[extension(f.name)] ?? 'application/octet-stream' }) }));
  }

  /** For the crash-recovery tests: makes the core panic (`parallel`: on a pool worker). */
  async debugPanic(message: string, parallel = false): Promise<void> {
    try {
      await this.core.call('debugPanic', { message, parallel });
    } catch (err) {
      this.fail('core', err);
    }
  }

  fail(name: string, err: unknown, card?: { element: HTMLElement }): void {
    if (err instanceof CoreError && err.code === 'crashed') {
      // The restart's own report (onRestart) says it, with what was lost.
      card?.element.remove();
      return;
    }
    const message = err instanceof Error ? err.message : String(err);
    this.panel.showError(name, message, card);
    if (err instanceof CoreError) this.editor.lost(err.lost);
  }
}
