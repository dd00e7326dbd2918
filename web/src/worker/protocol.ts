// The messages between the worker client (main thread) and the worker. Both sides import only
// types from here, so the protocol is checked at compile time on both ends.

export type Vec3Tuple = [number, number, number];

export interface PartInfo {
  /** The `o`/`g` name; null for faces before any name. */
  name: string | null;
  /** Diffuse colour of the part's material, when its .mtl was given. */
  color: Vec3Tuple | null;
  triangles: number;
}

/** What the core measured; mirrors `stats_object` in crate/src/wasm.rs. */
export interface MeshStats {
  name: string;
  vertices: number;
  triangles: number;
  parts: number;
  bbox: { min: Vec3Tuple; max: Vec3Tuple };
  area: number;
  /** Signed enclosed volume; null when the surface does not enclose one. */
  volume: number | null;
  /** Why `volume` is null. */
  volumeReason: string | null;
  closed: boolean;
  boundaryEdges: number;
  nonManifoldEdges: number;
  inconsistentEdges: number;
  degenerateTriangles: number;
  warnings: string[];
  partList: PartInfo[];
}

/** What the viewer draws, copied out of WASM memory and transferred. */
export interface MeshBuffers {
  positions: Float32Array;
  indices: Uint32Array;
  normals: Float32Array;
  triangleParts: Uint32Array;
}

export interface NamedBytes {
  name: string;
  bytes: ArrayBuffer;
}

/** Every command the worker takes: its arguments and its result. */
export interface Methods {
  load: {
    /** `materials`: .mtl files given with the .obj; kept for later loads too. */
    args: { name: string; bytes: ArrayBuffer; materials: NamedBytes[] };
    result: { id: number; stats: MeshStats; buffers: MeshBuffers };
  };
  remove: { args: { id: number }; result: null };
  /** Panics inside the core on purpose (tests and the crash-recovery path). */
  debugPanic: { args: { message: string }; result: null };
}

export type Method = keyof Methods;

export interface Call<M extends Method = Method> {
  type: 'call';
  seq: number;
  method: M;
  args: Methods[M]['args'];
}

export type Reply =
  | { type: 'result'; seq: number; result: Methods[Method]['result'] }
  | {
      type: 'error';
      seq: number;
      message: string;
      /** The core panicked; the worker restarted it and reloaded every model but `lost`. */
      crashed: boolean;
      lost: number[];
    }
  | { type: 'progress'; seq: number; stage: string; fraction: number };
