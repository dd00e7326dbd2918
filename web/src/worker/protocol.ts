// The messages between the worker client (main thread) and the worker. Both sides import only
// types from here, so the protocol is checked at compile time on both ends. Result shapes come
// from the core itself: the Rust result structs are serialized once, and their TypeScript types
// are generated from the same structs (tsify) into the wasm-bindgen .d.ts imported below.

import type { BoxStats, ModelInfo, Pick } from '../wasm/meshscope';
import type { BoundsMethods } from './features/bounds';
import type { CollideMethods } from './features/collide';
import type { SimplifyMethods } from './features/simplify';

export type { BoxStats, ModelInfo, Pick } from '../wasm/meshscope';
export type MeshStats = ModelInfo['stats'];
export type PartInfo = MeshStats['partList'][number];
export type Vec3Tuple = [number, number, number];

/** What the viewer draws, copied out of WASM memory and transferred. */
export interface MeshBuffers {
  positions: Float32Array;
  indices: Uint32Array;
  normals: Float32Array;
  /** Material index per triangle (colours follow `usemtl` runs, not `o`/`g` parts). */
  triangleMaterials: Uint32Array;
}

export interface NamedBytes {
  name: string;
  bytes: ArrayBuffer;
}

/** Column-major 4×4, as three.js `Matrix4.elements`. */
export type Matrix = number[];

/** Every command the worker takes: its arguments and its result. Features add theirs in
 * worker/features/. */
export interface Methods extends CoreMethods, SimplifyMethods, BoundsMethods, CollideMethods {}

export interface CoreMethods {
  load: {
    /** `materials`: .mtl files given with the .obj; kept for later loads too. */
    args: { name: string; bytes: ArrayBuffer; materials: NamedBytes[] };
    result: { info: ModelInfo; buffers: MeshBuffers };
  };
  /** A second entry over the same mesh (the core shares it; nothing mutable is shared). */
  copy: { args: { id: number; name: string }; result: { info: ModelInfo } };
  /** `removed`: false when it was already gone (a double click, a race): not an error. */
  remove: { args: { id: number }; result: { removed: boolean } };
  rename: { args: { id: number; name: string }; result: null };
  setTransform: { args: { id: number; matrix: Matrix }; result: null };
  /** The box around the model as placed in the scene (its transform applied), or as it would
   * be under `matrix` (nothing moves). */
  placedBox: { args: { id: number; matrix?: Matrix }; result: BoxStats };
  /** Column-major 4×4 that puts the model on its principal axes (scale and centroid kept). */
  alignedTransform: { args: { id: number }; result: number[] };
  /** The nearest of `ids` under a scene-space ray, through the core's BVHs. */
  pick: { args: { ids: number[]; origin: Vec3Tuple; dir: Vec3Tuple }; result: Pick | null };
  /** OBJ text (UTF-8), in file coordinates or (`placed`) as the model stands. */
  exportObj: { args: { id: number; placed: boolean }; result: Uint8Array };
  /** Size of the WASM instance's memory (it only grows). */
  memory: { args: Record<string, never>; result: { wasmBytes: number } };
  /** Panics inside the core on purpose (tests and the crash-recovery path). */
  debugPanic: { args: { message: string }; result: null };
  /** Spins in the core, reporting progress, until cancelled or `ms` pass (tests of cancel). */
  debugBusy: { args: { ms: number }; result: null };
}

export type Method = keyof Methods;

export interface Call<M extends Method = Method> {
  type: 'call';
  seq: number;
  method: M;
  args: Methods[M]['args'];
  /** Index into the shared cancel flags, when the page is cross-origin isolated. */
  cancelSlot: number | null;
}

/** Sent once, first: the shared flags the page raises to cancel a running call. */
export interface Init {
  type: 'init';
  cancelFlags: Int32Array | null;
}

export type ErrorKind = 'error' | 'cancelled' | 'crashed';

export type Reply =
  | { type: 'result'; seq: number; result: Methods[Method]['result'] }
  | {
      type: 'error';
      seq: number;
      message: string;
      /** `crashed`: the core trapped; the worker restarted it and rebuilt every model but `lost`. */
      kind: ErrorKind;
      lost: number[];
    }
  | { type: 'progress'; seq: number; stage: string; fraction: number };
