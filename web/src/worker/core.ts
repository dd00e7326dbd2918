// What the worker's handlers share: the call context, the live instance, and the typed arrays a
// mesh is drawn from.

import type { Workspace } from '../wasm/meshscope.js';
import type { Args, MeshBuffers, Method, ProgressStage, Result } from './protocol';

export interface Context {
  /** The core's progress callback for this call: `false` means cancelled. */
  progress: (stage: ProgressStage, fraction: number) => boolean;
}

/** What a feature's handlers get from the worker: the live instance (it is replaced after a
 * trap, so always go through `ws()`). */
export interface Env {
  ws: () => Workspace;
}

/** A handler: the call's arguments → its result and the buffers to transfer with it. */
export type Handler<M extends Method> = (args: Args<M>, ctx: Context) => [Result<M>, Transferable[]];

/** The handlers of a set of methods. */
export type Handlers<M extends Method> = { [K in M]: Handler<K> };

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
