// Wires the pieces: files → worker client → scene state → viewer and panels. Holds no
// geometry itself. Every scene operation goes through here and onto the undo stack.

import * as THREE from 'three';
import { CoreClient, CoreError } from './worker/client';
import type { MeshBuffers, ModelInfo, NamedBytes } from './worker/protocol';
import { History } from './state/history';
import { SceneState, type ModelEntry, type Transform } from './state/scene';
import { applyTransform, buildModelObject, cloneModelObject, paletteColor, setModelColor } from './viewer/model-view';
import type { Shading, Viewer } from './viewer/viewer';
import type { ModelsPanel, PendingCard } from './panels/models';

const extension = (name: string) => name.slice(name.lastIndexOf('.') + 1).toLowerCase();

export type SizeMode = 'diagonal' | 'longest';

export class App {
  readonly scene = new SceneState();
  readonly core = new CoreClient();
  readonly history = new History();
  private shading: Shading = 'smooth';
  private loaded = 0;
  /** Models whose removal is on its way: a second click must not send a second remove. */
  private readonly removing = new Set<number>();
  /** Deleted models kept (hidden, in the core too) while undo can still bring them back. */
  private readonly trash = new Map<number, { model: ModelEntry; object: THREE.Object3D }>();

  constructor(
    readonly viewer: Viewer,
    private readonly panel: ModelsPanel,
  ) {
    this.scene.subscribe((e) => {
      if (e.kind === 'removed') this.panel.removeModel(e.id);
      if (e.kind === 'selected') {
        this.panel.markSelected(e.id);
        this.viewer.setSelected(e.id);
      }
      if (e.kind === 'changed') {
        const m = this.scene.get(e.id);
        if (m) this.panel.updateModel(m);
      }
    });
  }

  setShading(s: Shading): void {
    this.shading = s;
    this.viewer.setShading(s);
  }

  get currentShading(): Shading {
    return this.shading;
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
    const taken = new Set([...this.scene.models, ...[...this.trash.values()].map((t) => t.model)].map((m) => m.name));
    if (!taken.has(name)) return name;
    const base = name.replace(/ \(\d+\)$/, '');
    let n = 2;
    while (taken.has(`${base} (${n})`)) n++;
    return `${base} (${n})`;
  }

  /** Loads one OBJ; a failure leaves an error card and every other model as it was; a
   * cancelled load leaves nothing at all. */
  async load(fileName: string, read: () => Promise<ArrayBuffer>, materials: NamedBytes[] = [], transform?: Transform): Promise<number | null> {
    const name = this.uniqueName(fileName);
    const abort = new AbortController();
    const card = this.panel.addPending(name, this.core.canCancel ? () => abort.abort() : null);
    try {
      const bytes = await read();
      const color = paletteColor(this.loaded++);
      const { info, buffers } = await this.core.call(
        'load',
        { name: fileName, bytes, materials, color, ...(transform ? { placement: transform } : {}) },
        { transfer: [bytes, ...materials.map((m) => m.bytes)], onProgress: (s, f) => card.progress(s, f), signal: abort.signal },
      );
      if (info.name !== name) await this.core.call('update', { id: info.id, patch: { name } });
      const t = info.placement;
      const model: ModelEntry = { id: info.id, name, stats: info.stats, warnings: info.warnings, color, transform: t, visible: true, up: 'y' };
      this.viewer.add(info.id, buildModelObject(buffers, info.stats, t, color, this.shading));
      // The card first: adding selects the model, and the selection marks its card.
      this.panel.showModel(model, card);
      this.scene.add(model);
      this.viewer.frameAll();
      return info.id;
    } catch (err) {
      if (err instanceof CoreError && err.cancelled) card.element.remove();
      else this.fail(name, err, card);
      return null;
    }
  }

  /** Moves a model without recording it (drags in progress, undo itself). */
  async setTransformNow(id: number, transform: Transform): Promise<void> {
    const model = this.scene.get(id);
    if (!model) return;
    await this.core.call('update', { id, patch: { placement: transform } });
    model.transform = transform;
    const object = this.viewer.object(id);
    if (object) applyTransform(object, transform);
    this.viewer.requestRender();
    this.scene.changed(id);
  }

  /** Moves a model as one undoable step (`before`: where it stood, if it already moved live). */
  async setTransform(id: number, transform: Transform, label = 'move', before?: Transform): Promise<void> {
    const model = this.scene.get(id);
    if (!model) return;
    const old = before ?? model.transform;
    try {
      await this.setTransformNow(id, transform);
    } catch (err) {
      this.fail(model.name, err);
      return;
    }
    this.history.push({ label: `${label} ${model.name}`, undo: () => this.setTransformNow(id, old), redo: () => this.setTransformNow(id, transform) });
  }

  async remove(id: number): Promise<void> {
    const model = this.scene.get(id);
    if (this.removing.has(id) || !model) return;
    const object = this.viewer.detach(id);
    if (!object) return;
    this.trash.set(id, { model, object });
    this.scene.remove(id);
    this.viewer.frameAll();
    this.history.push({
      label: `delete ${model.name}`,
      undo: () => this.restore(id),
      redo: () => {
        this.viewer.detach(id);
        this.scene.remove(id);
      },
      forget: () => void this.purge(id),
    });
  }

  private restore(id: number): void {
    const t = this.trash.get(id);
    if (!t) return;
    this.viewer.attach(id, t.object);
    this.panel.showModel(t.model);
    this.scene.add(t.model);
  }

  /** Frees a deleted model in the core once undo can no longer bring it back. */
  private async purge(id: number): Promise<void> {
    if (this.scene.get(id) || this.removing.has(id)) return;
    const t = this.trash.get(id);
    this.trash.delete(id);
    if (!t) return;
    this.removing.add(id);
    try {
      await this.core.call('purge', { id });
      this.viewer.dispose(t.object);
    } catch (err) {
      this.fail(t.model.name, err);
    } finally {
      this.removing.delete(id);
    }
  }

  /** A copy beside its source: shares the core's immutable mesh (and its trees), nothing else. */
  async copy(id: number): Promise<number | null> {
    const src = this.scene.get(id);
    const object = this.viewer.object(id);
    if (!src || !object) return null;
    try {
      const color = paletteColor(this.loaded++);
      const { info } = await this.core.call('copy', { id, color });
      const name = info.name;
      const t: Transform = info.placement;
      const model: ModelEntry = { ...src, id: info.id, name, transform: t, color, visible: true };
      const clone = cloneModelObject(object);
      setModelColor(clone, model.stats, color);
      applyTransform(clone, t);
      this.viewer.add(info.id, clone);
      this.panel.showModel(model);
      this.scene.add(model);
      this.viewer.frameAll();
      this.history.push({
        label: `copy ${src.name}`,
        undo: () => {
          this.viewer.detach(info.id);
          this.trash.set(info.id, { model, object: clone });
          this.scene.remove(info.id);
        },
        redo: () => this.restore(info.id),
        forget: () => void this.purge(info.id),
      });
      return info.id;
    } catch (err) {
      this.fail(src.name, err);
      return null;
    }
  }

  /** Shows an entry the core made from `sourceId` (a simplified level) the way `load` shows a
   * file: at the source's transform and colour, selected, with the source hidden so the two do
   * not overlap. One undo step (`label`, e.g. "simplify"): undo takes the level away and shows
   * the source again. */
  async addDerived(sourceId: number, info: ModelInfo, buffers: MeshBuffers, label: string): Promise<number | null> {
    const src = this.scene.get(sourceId);
    if (!src) return null;
    const id = info.id;
    try {
      const name = info.name;
      const t = info.placement;
      const model: ModelEntry = { id, name, stats: info.stats, warnings: info.warnings, color: src.color, transform: t, visible: true, up: src.up };
      const object = buildModelObject(buffers, info.stats, t, src.color, this.shading);
      const showSource = (visible: boolean) => {
        const s = this.scene.get(sourceId);
        if (!s || s.visible === visible) return;
        s.visible = visible;
        this.viewer.setVisible(sourceId, visible);
        this.scene.changed(sourceId);
      };
      this.viewer.add(id, object);
      this.panel.showModel(model);
      this.scene.add(model);
      showSource(false);
      this.history.push({
        label: `${label} ${src.name}`,
        undo: () => {
          const o = this.viewer.detach(id);
          if (o) this.trash.set(id, { model, object: o });
          this.scene.remove(id);
          showSource(true);
          this.scene.select(sourceId);
        },
        redo: () => {
          this.restore(id);
          showSource(false);
        },
        forget: () => void this.purge(id),
      });
      return id;
    } catch (err) {
      this.fail(src.name, err);
      if (!this.scene.get(id)) void this.core.call('purge', { id }).catch(() => {});
      return null;
    }
  }

  /** Puts the model on its principal axes (largest spread along x), standing on the ground. */
  async align(id: number): Promise<void> {
    const model = this.scene.get(id);
    if (!model) return;
    try {
      const t = await this.core.call('alignedPlacement', { id });
      await this.setTransform(id, await this.seated(id, t), 'align');
    } catch (err) {
      this.fail(model.name, err);
    }
  }

  /** Scales the model uniformly so its placed box's diagonal (or longest side) is `value`. */
  async setSize(id: number, value: number, mode: SizeMode): Promise<void> {
    const model = this.scene.get(id);
    if (!model || !(value > 0)) return;
    const current = sizeOf(await this.core.call('placedBox', { id }), mode);
    if (!(current > 0)) return;
    const t = { ...model.transform, scale: model.transform.scale * (value / current) };
    await this.setTransform(id, await this.seated(id, t), 'resize');
  }

  /** Every model gets the selected one's size (the 2012 scene put the armadillo and the car
   * together this way). One undo step for all. */
  async sameSizeForAll(id: number, mode: SizeMode): Promise<void> {
    const target = sizeOf(await this.core.call('placedBox', { id }), mode);
    const before = new Map(this.scene.models.map((m) => [m.id, m.transform]));
    for (const m of this.scene.models) {
      if (m.id === id) continue;
      const current = sizeOf(await this.core.call('placedBox', { id: m.id }), mode);
      if (current > 0) await this.setTransformNow(m.id, await this.seated(m.id, { ...m.transform, scale: m.transform.scale * (target / current) }));
    }
    const after = new Map(this.scene.models.map((m) => [m.id, m.transform]));
    const setAll = async (map: Map<number, Transform>) => {
      for (const [mid, t] of map) await this.setTransformNow(mid, t);
    };
    this.history.push({ label: 'same size for all', undo: () => setAll(before), redo: () => setAll(after) });
  }

  /** Y-up (as most files are) or Z-up (scanners, CAD): a quarter turn about x, re-seated. */
  async setUp(id: number, up: 'y' | 'z'): Promise<void> {
    const model = this.scene.get(id);
    if (!model || model.up === up) return;
    const before = model.transform;
    const t: Transform = { ...model.transform, rotation: up === 'z' ? [-Math.PI / 2, 0, 0] : [0, 0, 0] };
    const seated = await this.seated(id, t);
    const apply = async (u: 'y' | 'z', tt: Transform) => {
      const m = this.scene.get(id);
      if (m) m.up = u;
      await this.setTransformNow(id, tt);
    };
    await apply(up, seated);
    const was = up === 'z' ? 'y' : 'z';
    this.history.push({ label: `${up.toUpperCase()}-up ${model.name}`, undo: () => apply(was, before), redo: () => apply(up, seated) });
  }

  /** The same transform moved so the model stands on the ground (y = 0) where it stood. */
  private async seated(id: number, t: Transform): Promise<Transform> {
    const box = await this.core.call('placedBox', { id, placement: t });
    return { ...t, position: [t.position[0], t.position[1] - box.min[1], t.position[2]] };
  }

  setVisible(id: number, visible: boolean): void {
    const m = this.scene.get(id);
    if (!m || m.visible === visible) return;
    const apply = (v: boolean) => {
      const mm = this.scene.get(id);
      if (!mm) return;
      mm.visible = v;
      void this.core.call('update', { id, patch: { visible: v } }).catch(() => {});
      this.viewer.setVisible(id, v);
      this.scene.changed(id);
    };
    apply(visible);
    this.history.push({ label: `${visible ? 'show' : 'hide'} ${m.name}`, undo: () => apply(!visible), redo: () => apply(visible) });
  }

  async rename(id: number, name: string): Promise<void> {
    const m = this.scene.get(id);
    const clean = name.trim();
    if (!m || !clean || clean === m.name) return;
    const old = m.name;
    const apply = async (n: string) => {
      const { info } = await this.core.call('update', { id, patch: { name: n } });
      const mm = this.scene.get(id);
      if (mm) mm.name = info.name;
      this.scene.changed(id);
    };
    await apply(clean);
    this.history.push({ label: `rename ${old}`, undo: () => apply(old), redo: () => apply(clean) });
  }

  setColor(id: number, color: number): void {
    const m = this.scene.get(id);
    const object = this.viewer.object(id);
    if (!m || !object) return;
    const old = m.color;
    const apply = (c: number) => {
      const mm = this.scene.get(id);
      const o = this.viewer.object(id);
      if (!mm || !o) return;
      mm.color = c;
      void this.core.call('update', { id, patch: { color: c } }).catch(() => {});
      setModelColor(o, mm.stats, c);
      this.viewer.requestRender();
      this.scene.changed(id);
    };
    apply(color);
    this.history.push({ label: `colour ${m.name}`, undo: () => apply(old), redo: () => apply(color) });
  }

  /** The model under a canvas point, by a ray through the core's BVHs (visible models only). */
  async pickAt(ndcX: number, ndcY: number): Promise<number | null> {
    const ray = this.viewer.rayAt(ndcX, ndcY);
    const ids = this.scene.models.filter((m) => m.visible).map((m) => m.id);
    if (ids.length === 0) return null;
    const hit = await this.core.call('pick', { ids, origin: ray.origin, dir: ray.direction });
    return hit?.id ?? null;
  }

  async exportObj(id: number, placed: boolean): Promise<Blob | null> {
    const m = this.scene.get(id);
    if (!m) return null;
    const bytes = await this.core.call('exportObj', { id, placed });
    return new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'model/obj' });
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
    if (err instanceof CoreError) {
      for (const id of err.lost) {
        this.viewer.detach(id);
        this.scene.remove(id);
      }
    }
  }
}

export function sizeOf(box: { min: number[]; max: number[] }, mode: SizeMode): number {
  const d = [0, 1, 2].map((k) => (box.max[k] ?? 0) - (box.min[k] ?? 0));
  return mode === 'longest' ? Math.max(...d) : Math.hypot(...d);
}
