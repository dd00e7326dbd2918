// The scene's primitive edits, each one worker round trip whose answer is written to the page's
// mirror: load, update (name, placement, visibility, colour, up axis), delete (a tombstone the
// core keeps), restore, purge (frees it), copy, simplify into a new level. Commands compose
// these; nothing else writes to the mirror.

import type { CallOptions, CoreClient } from '../worker/client';
import type { BoxStats, MeshBuffers, MeshStats, NamedBytes, SimplifyOptions, SimplifyReport } from '../worker/protocol';
import type { Placement } from '../state/placement';
import type { ModelEntry, ModelPatch, SceneState } from '../state/scene';
import { paletteColor } from '../viewer/model-view';

/** Where the editor gets the drawn objects for the models it adds. */
export interface ModelObjects {
  prepare(id: number, buffers: MeshBuffers, stats: MeshStats, placement: Placement, color: number): void;
  prepareCopy(id: number, source: number): boolean;
  dispose(id: number): void;
}

export class SceneEditor {
  /** Deleted entries: the core keeps their mesh so undo can bring them back. */
  private readonly tombstones = new Map<number, ModelEntry>();
  private colours = 0;

  constructor(
    readonly core: CoreClient,
    readonly scene: SceneState,
    private readonly objects: ModelObjects,
    /** Failures of work nobody waits for (freeing a model the history let go of). */
    private readonly failed: (err: unknown) => void,
  ) {}

  /** Runs `work` without waiting for it; a failure is reported, not thrown. */
  background(work: Promise<unknown>): void {
    work.catch(this.failed);
  }

  /** Opens one file as a new model, placed next to the others unless `placement` says where. */
  async load(name: string, bytes: ArrayBuffer, materials: NamedBytes[], options: CallOptions, placement?: Placement): Promise<number> {
    const unique = this.uniqueName(name);
    const color = paletteColor(this.colours++);
    const args = { name, bytes, materials, color, ...(placement ? { placement } : {}) };
    const { info, buffers } = await this.core.call('load', args, { ...options, transfer: [bytes, ...materials.map((m) => m.bytes)] });
    if (info.name !== unique) await this.core.call('update', { id: info.id, patch: { name: unique } });
    const p = info.placement;
    this.objects.prepare(info.id, buffers, info.stats, p, color);
    this.scene.add({ id: info.id, name: unique, stats: info.stats, warnings: info.warnings, color, placement: p, visible: true, up: 'y' });
    return info.id;
  }

  async update(id: number, patch: ModelPatch): Promise<void> {
    const m = this.scene.get(id);
    if (!m) throw new Error(`model ${id} is not in the scene`);
    const { info } = await this.core.call('update', { id, patch });
    this.scene.patch(id, patch.name !== undefined ? { ...patch, name: info.name } : patch);
  }

  async delete(id: number): Promise<void> {
    const m = this.scene.get(id);
    if (!m) throw new Error(`model ${id} is not in the scene`);
    await this.core.call('delete', { id });
    this.tombstones.set(id, m);
    this.scene.remove(id);
  }

  async restore(id: number): Promise<void> {
    const m = this.tombstones.get(id);
    if (!m) throw new Error(`model ${id} can no longer be brought back`);
    await this.core.call('restore', { id });
    this.tombstones.delete(id);
    this.scene.add(m);
  }

  /** Frees a deleted model once nothing can bring it back. */
  async purge(id: number): Promise<void> {
    if (!this.tombstones.delete(id)) return;
    this.objects.dispose(id);
    await this.core.call('purge', { id });
  }

  /** A copy beside its source: shares the core's immutable mesh (and its trees), nothing else. */
  async copy(id: number): Promise<number> {
    const src = this.scene.get(id);
    if (!src) throw new Error(`model ${id} is not in the scene`);
    const color = paletteColor(this.colours++);
    const { info } = await this.core.call('copy', { id, color });
    const { name, placement } = info;
    this.objects.prepareCopy(info.id, id);
    this.scene.add({ ...src, id: info.id, name, placement, color, visible: true });
    return info.id;
  }

  /** Simplifies `source` into a new model (a level) standing where the source stands. */
  async simplify(source: number, options: SimplifyOptions, call: CallOptions): Promise<SimplifyReport> {
    const src = this.scene.get(source);
    if (!src) throw new Error(`model ${source} is not in the scene`);
    const { report, info, buffers } = await this.core.call('simplify', { id: source, options }, call);
    const id = info.id;
    try {
      const name = info.name;
      this.objects.prepare(id, buffers, info.stats, src.placement, src.color);
      this.scene.add({ id, name, stats: info.stats, warnings: info.warnings, color: src.color, placement: src.placement, visible: true, up: src.up });
      return report;
    } catch (err) {
      void this.core.call('purge', { id }).catch(() => {});
      throw err;
    }
  }

  /** The box around model `id` as placed, or as it would be under `placement` (nothing moves). */
  placedBox(id: number, placement?: Placement): Promise<BoxStats> {
    return this.core.call('placedBox', placement ? { id, placement } : { id });
  }

  /** The placement that puts model `id` on its principal axes (scale and centroid kept). */
  async alignedPlacement(id: number): Promise<Placement> {
    return this.core.call('alignedPlacement', { id });
  }

  /** The crash replay could not rebuild these: they are gone from the core. */
  lost(ids: number[]): void {
    for (const id of ids) {
      this.tombstones.delete(id);
      this.scene.remove(id);
      this.objects.dispose(id);
    }
  }

  /** "spot.obj", then "spot.obj (2)", "spot.obj (3)": two cards must never look the same. */
  private uniqueName(name: string): string {
    const taken = new Set([...this.scene.models, ...this.tombstones.values()].map((m) => m.name));
    if (!taken.has(name)) return name;
    const base = name.replace(/ \(\d+\)$/, '');
    let n = 2;
    while (taken.has(`${base} (${n})`)) n++;
    return `${base} (${n})`;
  }
}
