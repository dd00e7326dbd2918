// What the worker's handlers share: the call context, the live instance, and the typed arrays a
// mesh is drawn from.

import type { DrawArrays, Workspace } from '../wasm/meshscope.js';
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

/** The split draw arrays of the core (`drawArrays`, or the ones `loadDrawn` made: file normals
 * where it has them, UVs, colours) and the texture images the model's materials name. */
export function buffersOf(ws: Workspace, id: number, d: DrawArrays = ws.drawArrays(id)): MeshBuffers {
  const b: MeshBuffers = {
    positions: d.positions,
    indices: d.indices,
    normals: d.normals,
    groups: d.groups,
    bounds: d.bounds,
  };
  if (d.uvs) b.uvs = d.uvs;
  if (d.colors) b.colors = d.colors;
  if (d.vertexMap) b.vertexMap = d.vertexMap;
  const textures = ws.textures(id);
  if (textures.length > 0) b.textures = textures.map((t) => ({ name: t.name, mime: t.mime, bytes: t.bytes.slice().buffer }));
  return b;
}

export function transferOf(b: MeshBuffers): Transferable[] {
  const optional = [b.uvs, b.colors, b.vertexMap].flatMap((a) => (a ? [a.buffer] : []));
  return [b.positions.buffer, b.indices.buffer, b.normals.buffer, b.groups.buffer, b.bounds.buffer, ...optional, ...(b.textures ?? []).map((t) => t.bytes)];
}
