// The page's mirror of the core's scene: each live model's `ModelInfo` as the worker last
// answered it (name, lineage, placement, visibility, colour, up axis, stats, download name).
// Nothing here decides anything: the editor (commands/editor.ts) writes every answer in with
// `apply`, and the viewer, the cards and the panels draw from it. Models are kept in id order,
// the core's order, so a model brought back by undo takes its old place.

import type { ModelInfo, ScenePatch } from '../worker/protocol';
import { samePlacement } from './placement';

export type ModelEntry = ModelInfo;

/** The attributes an `update` changes; the undo of an update is an update with the old values. */
export type ModelPatch = ScenePatch;

export type SceneEvent =
  | { kind: 'added'; model: ModelEntry }
  | { kind: 'removed'; id: number }
  | { kind: 'changed'; id: number; patch: ModelPatch }
  | { kind: 'selected'; id: number | null };

export class SceneState {
  private entries = new Map<number, ModelEntry>();
  private readonly listeners: ((e: SceneEvent) => void)[] = [];
  private selectedId: number | null = null;

  /** The model the tool panels work on. */
  get selected(): ModelEntry | undefined {
    return this.selectedId === null ? undefined : this.entries.get(this.selectedId);
  }

  select(id: number | null): void {
    const next = id !== null && this.entries.has(id) ? id : null;
    if (next === this.selectedId) return;
    this.selectedId = next;
    this.emit({ kind: 'selected', id: next });
  }

  /** Live models in id order. */
  get models(): ModelEntry[] {
    return [...this.entries.values()];
  }

  get(id: number): ModelEntry | undefined {
    return this.entries.get(id);
  }

  subscribe(listener: (e: SceneEvent) => void): void {
    this.listeners.push(listener);
  }

  /** What the core said about an entry: a model that is new here (loaded, copied, made, or
   * brought back) is added and selected, a deleted one leaves, any other is updated. */
  apply(info: ModelInfo): void {
    if (info.deleted) return this.remove(info.id);
    const old = this.entries.get(info.id);
    this.entries.set(info.id, info);
    if (!old) {
      this.entries = new Map([...this.entries].sort((a, b) => a[0] - b[0]));
      this.emit({ kind: 'added', model: info });
      this.select(info.id);
      return;
    }
    const patch = changes(old, info);
    if (Object.keys(patch).length > 0) this.emit({ kind: 'changed', id: info.id, patch });
  }

  /** The core lost or freed the entry. */
  remove(id: number): void {
    if (!this.entries.delete(id)) return;
    this.emit({ kind: 'removed', id });
    if (this.selectedId === id) this.select(this.models.at(-1)?.id ?? null);
  }

  private emit(e: SceneEvent): void {
    for (const l of this.listeners) l(e);
  }
}

/** The attributes that differ from `a` to `b`, with `b`'s values. */
function changes(a: ModelEntry, b: ModelEntry): ModelPatch {
  const patch: ModelPatch = {};
  if (a.name !== b.name) patch.name = b.name;
  if (a.visible !== b.visible) patch.visible = b.visible;
  if (a.color !== b.color) patch.color = b.color;
  if (a.up !== b.up) patch.up = b.up;
  if (!samePlacement(a.placement, b.placement)) patch.placement = b.placement;
  return patch;
}
