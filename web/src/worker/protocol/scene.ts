// The scene's messages: the core owns the scene (names, lineage, placement, visibility, colour,
// up axis, tombstones); every call that changes it answers with the entry's `ModelInfo`.

import type { BoxStats, CacheUsage, Defaults, ModelInfo, Pick, Placement, SceneRecipe, ScenePatch } from '../../wasm/meshscope';
import type { MeshBuffers, NamedBytes, Vec3Tuple } from './index';

export interface SceneMethods {
  /** Every default and limit of the core (`schema::DEFAULTS`): read once at boot. */
  defaults: { args: Record<string, never>; result: Defaults };
  /** Loads an OBJ named after its file (numbered when taken: "spot.obj (2)"). `materials`:
   * .mtl files given with it, kept for later loads too. Without `placement` it is arranged:
   * right of the live models, one scene unit long, on the ground. */
  load: {
    args: { name: string; bytes: ArrayBuffer; materials: NamedBytes[]; placement?: Placement; color?: number };
    result: { info: ModelInfo; buffers: MeshBuffers };
  };
  /** Readies the core's memory for a file of `bytes` bytes that is still being read (sent
   * before the read, so the first copy into WASM memory meets mapped pages); `ready: false`
   * when nothing was done (a size the load would refuse). */
  prepareLoad: { args: { bytes: number }; result: { ready: boolean } };
  /** A second entry over the same mesh (nothing mutable is shared): named by the core, beside
   * its source and in its colour unless given. */
  copy: { args: { id: number; placement?: Placement; color?: number }; result: { info: ModelInfo } };
  /** One route for every attribute change; the undo of an update is an update with the old values. */
  update: { args: { id: number; patch: ScenePatch }; result: { info: ModelInfo } };
  /** A tombstone: out of the scene, mesh kept so `restore` brings it back under its id. */
  delete: { args: { id: number }; result: { info: ModelInfo } };
  restore: { args: { id: number }; result: { info: ModelInfo } };
  /** Frees an entry; `removed: false` when there was none (a double click, a race). */
  purge: { args: { id: number }; result: { removed: boolean } };
  /** The live entries in id order. */
  scene: { args: Record<string, never>; result: { models: ModelInfo[] } };
  /** The box around the model as placed, or as it would be at `placement` (nothing moves). */
  placedBox: { args: { id: number; placement?: Placement }; result: BoxStats };
  /** The placement that puts the model on its principal axes (scale and centroid kept). */
  alignedPlacement: { args: { id: number }; result: Placement };
  /** The nearest of `ids` under a scene-space ray, through the core's BVHs. */
  pick: { args: { ids: number[]; origin: Vec3Tuple; dir: Vec3Tuple }; result: Pick | null };
  /** OBJ text (UTF-8), in file coordinates or (`placed`) as the model stands. */
  exportObj: { args: { id: number; placed: boolean }; result: Uint8Array };
  /** The draw buffers of an entry (after a crash rebuilt it, or to draw it again). */
  buffers: { args: { id: number }; result: MeshBuffers };
  /** Size of the WASM instance's memory (it only grows) and what the core's tree caches hold
   * of it (bounded by `limits.maxCacheBytes`, least recently used dropped first), and the threads
   * the core runs on (1: the plain build, see worker/start.ts). */
  memory: { args: Record<string, never>; result: { wasmBytes: number; cache: CacheUsage; threads: number } };
  /** Rebuilds a saved scene in this (empty) core under its ids (after the worker died, or on a
   * reload): `files` are the loaded entries' bytes by id, `libraries` in the recipe's order.
   * `models` are the live entries afterwards; `lost` what could not be rebuilt. */
  replay: {
    args: { recipe: SceneRecipe; files: { id: number; bytes: ArrayBuffer }[]; libraries: NamedBytes[] };
    result: { lost: number[]; models: ModelInfo[] };
  };
  /** Panics inside the core on purpose (tests and the crash-recovery path). */
  /** `parallel`: inside a parallel section (on a pool worker in the threaded core). */
  debugPanic: { args: { message: string; parallel?: boolean }; result: null };
  /** Spins in the core until cancelled or `ms` pass, reporting progress after the first
   * `silentMs` (tests of cancel and of timeouts). */
  debugBusy: { args: { ms: number; silentMs?: number }; result: null };
}
