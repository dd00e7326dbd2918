// Wires the pieces: files → worker client → scene state → viewer and panels. Holds no
// geometry itself.

import { CoreClient, CoreError } from './worker/client';
import type { NamedBytes } from './worker/protocol';
import { placeNext, SceneState } from './state/scene';
import { buildModelObject, paletteColor } from './viewer/model-view';
import type { Shading, Viewer } from './viewer/viewer';
import type { ModelsPanel, PendingCard } from './panels/models';

const extension = (name: string) => name.slice(name.lastIndexOf('.') + 1).toLowerCase();

export class App {
  readonly scene = new SceneState();
  private readonly core = new CoreClient();
  private shading: Shading = 'smooth';
  private loaded = 0;

  constructor(
    private readonly viewer: Viewer,
    private readonly panel: ModelsPanel,
  ) {
    this.scene.subscribe((e) => {
      if (e.kind === 'removed') {
        this.viewer.remove(e.id);
        this.panel.removeModel(e.id);
      }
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

  /** Loads one OBJ; a failure leaves an error card and every other model as it was. */
  async load(name: string, read: () => Promise<ArrayBuffer>, materials: NamedBytes[] = []): Promise<number | null> {
    const card = this.panel.addPending(name);
    try {
      const bytes = await read();
      const { id, stats, buffers } = await this.core.call(
        'load',
        { name, bytes, materials },
        { transfer: [bytes, ...materials.map((m) => m.bytes)], onProgress: (s, f) => card.progress(s, f) },
      );
      const color = paletteColor(this.loaded++);
      const model = { id, name, stats, color, transform: placeNext(this.scene.models, stats) };
      this.viewer.add(id, buildModelObject(buffers, stats, model.transform, color, this.shading));
      this.scene.add(model);
      this.panel.showModel(model, card);
      this.viewer.frameAll();
      return id;
    } catch (err) {
      this.fail(name, err, card);
      return null;
    }
  }

  async remove(id: number): Promise<void> {
    try {
      await this.core.call('remove', { id });
      this.scene.remove(id);
      this.viewer.frameAll();
    } catch (err) {
      this.fail(this.scene.get(id)?.name ?? `model ${id}`, err);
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

  private fail(name: string, err: unknown, card?: PendingCard): void {
    const message = err instanceof Error ? err.message : String(err);
    this.panel.showError(name, message, card);
    if (err instanceof CoreError) for (const id of err.lost) this.scene.remove(id);
  }
}
