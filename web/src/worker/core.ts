// What the worker's handlers share: the call context, the recipes that rebuild an entry after a
// trap, and the typed arrays a mesh is drawn from.

import type { Workspace } from '../wasm/meshscope.js';
import type { MeshBuffers } from './protocol';

export interface Context {
  /** The core's progress callback for this call: `false` means cancelled. */
  progress: (stage: string, fraction: number) => boolean;
}

/** How an entry was made, so a fresh instance can make it again with the same id. */
export type Recipe =
  | { kind: 'load'; name: string; bytes: ArrayBuffer }
  | { kind: 'copy'; source: number; name: string }
  | { kind: 'derived'; source: number; replay: (ws: Workspace) => number };

/** What a feature's handlers get from the worker: the live instance (it is replaced after a
 * trap, so always go through `ws()`), and `remember` to record how a new entry was made. */
export interface Env {
  ws: () => Workspace;
  remember: (id: number, recipe: Recipe) => void;
}

/** A handler: the call's arguments → its result and the buffers to transfer with it. */
export type Handler<T extends { [K in keyof T]: { args: unknown; result: unknown } }, M extends keyof T> = (
  args: T[M]['args'],
  ctx: Context,
) => [T[M]['result'], Transferable[]];

export function buffersOf(ws: Workspace, id: number): MeshBuffers {
  return {
    positions: ws.positions(id),
    indices: ws.indices(id),
    normals: ws.normals(id),
    triangleMaterials: ws.triangleMaterials(id),
  };
}

export function transferOf(b: MeshBuffers): Transferable[] {
  return [b.positions.buffer, b.indices.buffer, b.normals.buffer, b.triangleMaterials.buffer];
}
