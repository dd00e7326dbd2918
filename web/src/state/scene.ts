// Scene state: the models on screen and where they stand. Geometry stays in file units in the
// core; the scene gives each model a transform, so later features (collision, set size, gizmo)
// send the core a matrix, never a mesh.

import { Euler, Matrix4, Quaternion, Vector3 } from 'three';
import type { MeshStats, Vec3Tuple } from '../worker/protocol';

export interface Transform {
  position: Vec3Tuple;
  /** Euler angles in radians, applied x, then y, then z about the fixed axes (three.js order
   * 'ZYX', R = Rz·Ry·Rx), the same convention as the CLI's --rotate-b. */
  rotation: Vec3Tuple;
  /** Uniform scale from file units to scene units. */
  scale: number;
}

/** Column-major 4×4 (three.js `Matrix4.elements`): scale, then rotate, then translate. */
export function transformMatrix(t: Transform): number[] {
  const q = new Quaternion().setFromEuler(new Euler(t.rotation[0], t.rotation[1], t.rotation[2], 'ZYX'));
  return new Matrix4().compose(new Vector3(...t.position), q, new Vector3(t.scale, t.scale, t.scale)).elements.slice();
}

export interface ModelEntry {
  id: number;
  name: string;
  stats: MeshStats;
  warnings: string[];
  transform: Transform;
  color: number;
  visible: boolean;
  /** Which file axis points up in the scene (Z-up files get a quarter turn about x). */
  up: 'y' | 'z';
}

/** Models are shown at a common size, as the 2012 scene did: the largest side of each box is
 * one scene unit, whatever the file's units (the car is ~50× the armadillo in its file). */
export const MODEL_SIZE = 1;
const GAP = 0.35;

/** Where a new model goes: right of everything already placed, standing on the ground plane
 * (y = 0), centred in depth. */
export function placeNext(existing: Iterable<ModelEntry>, stats: MeshStats): Transform {
  let right = -Infinity;
  for (const m of existing) right = Math.max(right, rightEdge(m));
  const { min, max } = stats.bbox;
  const longest = Math.max(max[0] - min[0], max[1] - min[1], max[2] - min[2]);
  const scale = longest > 0 ? MODEL_SIZE / longest : 1;
  const left = right === -Infinity ? 0 : right + GAP;
  const centreZ = (min[2] + max[2]) / 2;
  return { position: [left - min[0] * scale, -min[1] * scale, -centreZ * scale], rotation: [0, 0, 0], scale };
}

function rightEdge(m: ModelEntry): number {
  return m.transform.position[0] + m.stats.bbox.max[0] * m.transform.scale;
}

export type SceneEvent =
  | { kind: 'added'; model: ModelEntry }
  | { kind: 'removed'; id: number }
  | { kind: 'changed'; id: number }
  | { kind: 'selected'; id: number | null };

export class SceneState {
  private readonly entries = new Map<number, ModelEntry>();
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

  get models(): ModelEntry[] {
    return [...this.entries.values()];
  }

  get(id: number): ModelEntry | undefined {
    return this.entries.get(id);
  }

  subscribe(listener: (e: SceneEvent) => void): void {
    this.listeners.push(listener);
  }

  /** Adds a model; the newest model becomes the selected one. */
  add(model: ModelEntry): void {
    this.entries.set(model.id, model);
    this.emit({ kind: 'added', model });
    this.select(model.id);
  }

  /** A model's transform (or name, colour) changed in place. */
  changed(id: number): void {
    if (this.entries.has(id)) this.emit({ kind: 'changed', id });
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
