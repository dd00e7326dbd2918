// The scene's primitive edits, each one worker round trip whose answer (the entry's `ModelInfo`)
// is written to the page's mirror: load, update (name, placement, visibility, colour, up axis),
// delete (a tombstone the core keeps), restore, purge (frees it), copy, simplify into a new
// level. Commands compose these; nothing else writes to the mirror. Names, placements of new
// models and lineage are the core's; the page only picks colours from its palette.

import type { CallOptions, CoreClient, ReplayBytes } from '../worker/client';
import type { BoxStats, MeshBuffers, MeshStats, NamedBytes, SceneRecipe, SimplifyOptions, SimplifyReport } from '../worker/protocol';
import type { Placement } from '../state/placement';
import type { ModelPatch, SceneState } from '../state/scene';
import { paletteColor } from '../viewer/model-view';

/** Where the editor gets the drawn objects for the models it adds. */
export interface ModelObjects {
  prepare(id: number, buffers: MeshBuffers, stats: MeshStats, placement: Placement, color: number | null): void;
  prepareCopy(id: number, source: number): boolean;
  dispose(id: number): void;
}

export class SceneEditor {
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

  /** Opens one file as a new model: the core names it and, without `placement`, stands it
   * right of the others. */
  async load(name: string, bytes: ArrayBuffer, materials: NamedBytes[], options: CallOptions, placement?: Placement): Promise<number> {
    const color = paletteColor(this.colours++);
    const { info, buffers } = await this.core.call(
      'load',
      { name, bytes, materials, color, ...(placement ? { placement } : {}) },
      { ...options, transfer: [bytes, ...materials.map((m) => m.bytes)] },
    );
    this.objects.prepare(info.id, buffers, info.stats, info.placement, info.color);
    this.scene.apply(info);
    return info.id;
  }

  async update(id: number, patch: ModelPatch): Promise<void> {
    this.scene.apply((await this.core.call('update', { id, patch })).info);
  }

  async delete(id: number): Promise<void> {
    this.scene.apply((await this.core.call('delete', { id })).info);
  }

  async restore(id: number): Promise<void> {
    this.scene.apply((await this.core.call('restore', { id })).info);
  }

  /** Frees a deleted model once nothing can bring it back. */
  async purge(id: number): Promise<void> {
    this.objects.dispose(id);
    await this.core.call('purge', { id });
  }

  /** A copy beside its source (the core places and names it): shares the core's immutable mesh
   * (and its trees), nothing else. */
  async copy(id: number): Promise<number> {
    const { info } = await this.core.call('copy', { id, color: paletteColor(this.colours++) });
    this.objects.prepareCopy(info.id, id);
    this.scene.apply(info);
    return info.id;
  }

  /** Simplifies `source` into a new model (a level), which the core stands where the source
   * stands, in its colour. */
  async simplify(source: number, options: SimplifyOptions, call: CallOptions): Promise<SimplifyReport> {
    const { report, info, buffers } = await this.core.call('simplify', { id: source, options }, call);
    this.objects.prepare(info.id, buffers, info.stats, info.placement, info.color);
    this.scene.apply(info);
    return report;
  }

  /** The box around model `id` as placed, or as it would be under `placement` (nothing moves). */
  placedBox(id: number, placement?: Placement): Promise<BoxStats> {
    return this.core.call('placedBox', placement ? { id, placement } : { id });
  }

  /** The placement that puts model `id` on its principal axes (scale and centroid kept). */
  alignedPlacement(id: number): Promise<Placement> {
    return this.core.call('alignedPlacement', { id });
  }

  /** Rebuilds a saved scene in the (empty) core and draws it; tombstones are freed (no
   * history survives a reload to bring them back). Returns the ids the core could not rebuild. */
  async replay(recipe: SceneRecipe, bytes: ReplayBytes): Promise<number[]> {
    const { lost, models } = await this.core.call('replay', { recipe, ...bytes });
    for (const e of recipe.entries) if (e.state === 'deleted' && !lost.includes(e.id)) await this.core.call('purge', { id: e.id });
    for (const info of models) {
      const buffers = await this.core.call('buffers', { id: info.id });
      this.colours++;
      this.objects.prepare(info.id, buffers, info.stats, info.placement, info.color);
      this.scene.apply(info);
    }
    return lost;
  }

  /** The crash replay could not rebuild these: they are gone from the core. */
  lost(ids: number[]): void {
    for (const id of ids) {
      this.scene.remove(id);
      this.objects.dispose(id);
    }
  }
}
