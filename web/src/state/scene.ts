// The page's mirror of the core's scene: what each live model is called, where it stands, whether
// it shows, its colour. Nothing here decides anything: the editor (commands/editor.ts) writes
// what the worker answered, and the viewer, the cards and the panels draw from it. Models are
// kept in id order, the core's order, so a model brought back by undo takes its old place.

import type { MeshStats } from '../worker/protocol';
import type { Placement } from './placement';

export interface ModelEntry {
  id: number;
  name: string;
  stats: MeshStats;
  warnings: string[];
  placement: Placement;
  color: number;
  visible: boolean;
  /** Which file axis points up in the scene (Z-up files get a quarter turn about x). */
  up: 'y' | 'z';
}

/** The attributes an `update` changes; the undo of an update is an update with the old values. */
export type ModelPatch = Partial<Pick<ModelEntry, 'name' | 'placement' | 'visible' | 'color' | 'up'>>;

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

  /** A model the core has (again): the newest model becomes the selected one. */
  add(model: ModelEntry): void {
    const had = this.entries.has(model.id);
    this.entries.set(model.id, model);
    if (!had) this.entries = new Map([...this.entries].sort((a, b) => a[0] - b[0]));
    this.emit(had ? { kind: 'changed', id: model.id, patch: model } : { kind: 'added', model });
    this.select(model.id);
  }

  /** Attributes of a live model changed in the core. */
  patch(id: number, patch: ModelPatch): void {
    const m = this.entries.get(id);
    if (!m) return;
    Object.assign(m, patch);
    this.emit({ kind: 'changed', id, patch });
  }

  remove(id: number): void {
    if (!this.entries.delete(id)) return;
    this.emit({ kind: 'removed', id });
    if (this.selectedId === id) this.select(this.models.at(-1)?.id ?? null);
  }

  private emit(e: SceneEvent): void {
    for (const l of this.listeners) l(e);
  }
}
