// The messages between the worker client (main thread) and the worker: types only, so both
// sides check the protocol at compile time and nothing here imports code. Result shapes come
// from the core itself: the Rust structs are serialized once, and their TypeScript types are
// generated from the same structs (tsify) into the wasm-bindgen .d.ts re-exported below.
//
// One file per feature (scene, simplify, bounds, collide) declares its methods; `Methods` is
// their union. The handlers in worker/features/ implement them.

import type { ErrorCode as CoreErrorCode, ModelInfo, ProgressStage, SceneRecipe } from '../../wasm/meshscope';
import type { BoundsMethods } from './bounds';
import type { CheckMethods } from './check';
import type { CollideMethods } from './collide';
import type { FormatsMethods, TextureBytes } from './formats';
import type { SceneMethods } from './scene';
import type { SimplifyMethods } from './simplify';

export type * from './bounds';
export type * from './check';
export type * from './collide';
export type * from './formats';
export type * from './scene';
export type * from './simplify';
export type {
  BoxStats,
  CopyOptions,
  Defaults,
  LevelInfo,
  Limits,
  LoadOptions,
  MeshId,
  ModelInfo,
  Origin,
  Pick,
  Placement,
  ProgressStage,
  SceneRecipe,
  ScenePatch,
  Up,
} from '../../wasm/meshscope';

export type MeshStats = ModelInfo['stats'];
export type PartInfo = MeshStats['partList'][number];
export type Vec3Tuple = [number, number, number];

/** What a failed call says: the core's code, `crashed` (the core trapped and was rebuilt from
 * its recipe; `lost` lists what could not be), `timeout` (silence past the call's timeout) or
 * `worker-dead` (the worker itself is gone). */
export type ErrorCode = CoreErrorCode | 'crashed' | 'timeout' | 'worker-dead';

/** What the viewer draws, copied out of WASM memory and transferred. */
export interface MeshBuffers {
  positions: Float32Array;
  indices: Uint32Array;
  normals: Float32Array;
  /** (first index, index count, material) per run of triangles of one material: the
   * geometry's groups (colours follow `usemtl` runs, not `o`/`g` parts). */
  groups: Uint32Array;
  /** min xyz, max xyz, centre xyz, radius: three.js's bounding box and sphere of `positions`,
   * computed in the core (on the pool) instead of on the page's thread. */
  bounds: Float64Array;
  /** uv per drawn vertex, when the model has UVs. Drawn vertices are split where corners
   * differ in UV or file normal; triangle t is still core triangle t. */
  uvs?: Float32Array;
  /** rgb per drawn vertex, when the file has vertex colours. */
  colors?: Float32Array;
  /** The core vertex of each drawn vertex, when some were split (else drawn = core). */
  vertexMap?: Uint32Array;
  /** The texture images its materials name that the core has. */
  textures?: TextureBytes[];
}

export interface NamedBytes {
  name: string;
  bytes: ArrayBuffer;
}

/** Every command the worker takes: its arguments and its result. */
export interface Methods extends SceneMethods, SimplifyMethods, BoundsMethods, CollideMethods, CheckMethods, FormatsMethods {}

export type Method = keyof Methods;

/** A method's arguments and result, for handlers. */
export type Args<M extends Method> = Methods[M]['args'];
export type Result<M extends Method> = Methods[M]['result'];

export interface Call<M extends Method = Method> {
  type: 'call';
  seq: number;
  method: M;
  args: Methods[M]['args'];
  /** Index into the shared cancel flags (64 per page), when the page is cross-origin isolated. */
  cancelSlot: number | null;
}

/** The cancel flags, 64 slots per page: the first page at start, more when calls hold them all.
 * The page raises a slot's flag to cancel the call holding it. */
export interface Init {
  type: 'init';
  page: number;
  cancelFlags: Int32Array | null;
  /** With the first page: the `BroadcastChannel` a pool worker's panic is posted on. */
  panicChannel?: string;
}

/** Progress stages are the core's `ProgressStage`: each code is the label a bar shows. A reply
 * after which the core's scene recipe is not the one last sent carries it (`recipe`): the page
 * keeps it to rebuild the scene if the worker dies, and saves it for a reload. */
export type Reply =
  /** Posted once the worker's script runs (before the WASM is compiled): the page may then
   * busy its own thread (a worker needs the page's thread to start). */
  | { type: 'started' }
  | { type: 'result'; seq: number; result: Methods[Method]['result']; recipe?: SceneRecipe }
  | {
      type: 'error';
      seq: number;
      code: ErrorCode;
      message: string;
      line?: number;
      lost?: number[];
      recipe?: SceneRecipe;
      /** The threaded core trapped (its shared memory cannot be reset): the page ends the
       * worker and replays the last recipe into a fresh one from these bytes. */
      respawn?: { files: { id: number; bytes: ArrayBuffer }[]; libraries: NamedBytes[] };
    }
  | { type: 'progress'; seq: number; stage: ProgressStage; fraction: number };
