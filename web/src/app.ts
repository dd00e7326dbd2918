// Wires the pieces: files → worker client → scene state → viewer and panels. Holds no
// geometry itself.

import { CoreClient, CoreError } from './worker/client';
import type { NamedBytes } from './worker/protocol';
import { placeNext, SceneState, transformMatrix, type ModelEntry, type Transform } from './state/scene';
import { applyTransform, buildModelObject, paletteColor } from './viewer/model-view';
import type { Shading, Viewer } from './viewer/viewer';
import type { ModelsPanel, PendingCard } from './panels/models';

const extension = (name: string) => name.slice(name.lastIndexOf('.') + 1).toLowerCase();

export class App {
  readonly scene = new SceneState();
  readonly core = new CoreClient();
  private shading: Shading = 'smooth';
  private loaded = 0;
  /** Models whose removal is on its way: a second click must not send a second remove. */
  private readonly removing = new Set<number>();

  constructor(
    readonly viewer: Viewer,
    private readonly panel: ModelsPanel,
  ) {
    this.scene.subscribe((e) => {
      if (e.kind === 'removed') {
        this.viewer.remove(e.id);
        this.panel.removeModel(e.id);
      }
      if (e.kind === 'selected') this.panel.markSelected(e.id);
    });
  }

  setShading(s: Shading): void {
    this.shading = s;
    this.viewer.setShading(s);
  }

  /** A batch from the picker or a drop: its .mtl files serve every .obj in it (and later ones). */
  async openFiles(files: File[]): Promise<void> {
    const materials: NamedBytes[] = [];
    const objs: File[] = [];
    for (const f of files) {
      const ext = extension(f.name);
      if (ext === 'mtl') materials.push({ name: f.name, bytes: await f.arrayBuffer() });
      else if (ext === 'obj') objs.push(f);
      else this.panel.showError(f.name, 'not an OBJ model (.obj) or material library (.mtl)');
    }
    if (objs.length === 0 && materials.length > 0) {
      this.panel.showError(materials.map((m) => m.name).join(', '), 'a material library alone shows nothing: open it together with its .obj');
    }
    for (const [i, f] of objs.entries()) {
      await this.load(f.name, () => f.arrayBuffer(), i === 0 ? materials : []);
    }
  }

  /** "spot.obj", then "spot.obj (2)", "spot.obj (3)": two cards must never look the same. */
  uniqueName(name: string): string {
    const taken = new Set(this.scene.models.map((m) => m.name));
    if (!taken.has(name)) return name;
    let n = 2;
    while (taken.has(`${name} (${n})`)) n++;
    return `${name} (${n})`;
  }

  /** Loads one OBJ; a failure leaves an error card and every other model as it was; a
   * cancelled load leaves nothing at all. */
  async load(fileName: string, read: () => Promise<ArrayBuffer>, materials: NamedBytes[] = []): Promise<number | null> {
    const name = this.uniqueName(fileName);
    const abort = new AbortController();
    const card = this.panel.addPending(name, this.core.canCancel ? () => abort.abort() : null);
    try {
      const bytes = await read();
      const { info, buffers } = await this.core.call(
        'load',
        { name, bytes, materials },
        { transfer: [bytes, ...materials.map((m) => m.bytes)], onProgress: (s, f) => card.progress(s, f), signal: abort.signal },
      );
      const color = paletteColor(this.loaded++);
      const transform = placeNext(this.scene.models, info.stats);
      await this.core.call('setTransform', { id: info.id, matrix: transformMatrix(transform) });
      const model: ModelEntry = { id: info.id, name, stats: info.stats, warnings: info.warnings, color, transform };
      this.viewer.add(info.id, buildModelObject(buffers, info.stats, transform, color, this.shading));
      this.scene.add(model);
      this.panel.showModel(model, card);
      this.viewer.frameAll();
      return info.id;
    } catch (err) {
      if (err instanceof CoreError && err.cancelled) card.element.remove();
      else this.fail(name, err, card);
      return null;
    }
  }

  /** Moves a model: the core gets the matrix (collision queries use it), the viewer the pose. */
  async setTransform(id: number, transform: Transform): Promise<void> {
    const model = this.scene.get(id);
    if (!model) return;
    await this.core.call('setTransform', { id, matrix: transformMatrix(transform) });
    model.transform = transform;
    const object = this.viewer.object(id);
    if (object) applyTransform(object, transform);
    this.viewer.requestRender();
    this.scene.changed(id);
  }

  async remove(id: number): Promise<void> {
    if (this.removing.has(id) || !this.scene.get(id)) return;
    this.removing.add(id);
    try {
      await this.core.call('remove', { id });
      this.scene.remove(id);
      this.viewer.frameAll();
    } catch (err) {
      this.fail(this.scene.get(id)?.name ?? `model ${id}`, err);
    } finally {
      this.removing.delete(id);
    }
  }

  /** For the crash-recovery test: makes the core panic. */
  async debugPanic(message: string): Promise<void> {
    try {
      await this.core.call('debugPanic', { message });
    } catch (err) {
      this.fail('core', err);
    }
  }

  fail(name: string, err: unknown, card?: PendingCard): void {
    const message = err instanceof Error ? err.message : String(err);
    this.panel.showError(name, message, card);
    if (err instanceof CoreError) for (const id of err.lost) this.scene.remove(id);
  }
}
