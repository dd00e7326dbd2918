// The worker owns the WASM instance and every mesh in it. It answers calls from client.ts (routes
// only: the core owns the scene and its logic) and knows nothing of three.js.
//
// Crash recovery: one id space, the core's. After every call the worker keeps the core's scene
// recipe (`sceneRecipe()`: every entry's origin, attributes and state, and the next id) and, in
// JS, only what the core cannot rebuild by itself: the bytes of the loaded files (by id) and of
// the material libraries. When a panic traps the instance it starts a fresh one and calls the
// core's `replay(recipe, sources)`, which rebuilds every entry under its id; what cannot be
// rebuilt is reported `lost` with the error (code `crashed`). A panic on a pool worker never
// reaches this thread (it waits in a join): the core's panic hook posts it on the page's
// `BroadcastChannel` (`panicChannel` in the first init), and the page replaces this worker.

import type { SceneRecipe, Workspace } from '../wasm/meshscope.js';
import { startCore, type Glue } from './start';
import type { Call, ErrorCode, Init, Method, NamedBytes, ProgressStage, Reply, SceneMethods } from './protocol';
import { buffersOf, transferOf, type Context, type Env, type Handler, type Handlers } from './core';
import { boundsHandlers } from './features/bounds';
import { checkHandlers } from './features/check';
import { collideHandlers } from './features/collide';
import { formatsHandlers } from './features/formats';
import { simplifyHandlers } from './features/simplify';

let ws: Workspace;
/** The core's recipe after the last call, and as last sent to the page (JSON). */
let recipe: SceneRecipe | null = null;
let recipeSent = JSON.stringify(null);
/** File bytes of the loaded entries the recipe names, by id. */
const files = new Map<number, ArrayBuffer>();
/** Material libraries in the order the core registered them. */
const libraries: NamedBytes[] = [];
/** The page's cancel flags, 64 slots per page. */
const flagPages: (Int32Array | null)[] = [];

let memory: WebAssembly.Memory | null = null;
/** The glue in use (plain or threaded, see start.ts) and its pool's size (1: single thread). */
let core: Glue;
let threads = 1;
post({ type: 'started' });
const ready = startCore().then((started) => {
  ({ glue: core, memory, threads } = started);
  ws = new core.Workspace();
});

function post(reply: Reply, transfer: Transferable[] = []): void {
  self.postMessage(reply, { transfer });
}

function cancelled(slot: number | null): boolean {
  if (slot === null) return false;
  const page = flagPages[slot >> 6];
  return page !== null && page !== undefined && Atomics.load(page, slot & 63) !== 0;
}

/** The core's progress callback for one call: posts progress (at most every 30 ms, and at
 * every new stage) and answers `false` once the page raised the call's cancel flag. */
function progressFor(seq: number, slot: number | null): (stage: ProgressStage, fraction: number) => boolean {
  let lastStage = '';
  let lastPost = 0;
  return (stage, fraction) => {
    const now = performance.now();
    if (stage !== lastStage || now - lastPost > 30 || fraction >= 1) {
      lastStage = stage;
      lastPost = now;
      post({ type: 'progress', seq, stage, fraction });
    }
    return !cancelled(slot);
  };
}

const sceneHandlers: Handlers<keyof SceneMethods> = {
  defaults() {
    return [core.defaults(), []];
  },
  load({ name, bytes, materials, placement, color }, ctx) {
    for (const lib of materials) {
      ws.addMaterialLibrary(lib.name, new Uint8Array(lib.bytes));
      libraries.push(lib);
    }
    // The core makes the draw arrays beside the stats (on the pool) and frees its copy of the
    // bytes once parsed; these stay here for a replay.
    const { info, draw } = ws.loadDrawn(name, new Uint8Array(bytes), { placement: placement ?? null, color: color ?? null, arrange: placement === undefined }, ctx.progress);
    files.set(info.id, bytes);
    const buffers = buffersOf(ws, info.id, draw);
    return [{ info, buffers }, transferOf(buffers)];
  },
  prepareLoad({ bytes }) {
    return [{ ready: ws.prepareLoad(bytes) }, []];
  },
  copy({ id, placement, color }) {
    return [{ info: ws.copy(id, { placement: placement ?? null, color: color ?? null }) }, []];
  },
  update({ id, patch }) {
    return [{ info: ws.update(id, patch) }, []];
  },
  delete({ id }) {
    return [{ info: ws.delete(id) }, []];
  },
  restore({ id }) {
    return [{ info: ws.restore(id) }, []];
  },
  purge({ id }) {
    return [{ removed: ws.purge(id) }, []];
  },
  scene() {
    return [ws.scene(), []];
  },
  placedBox({ id, placement }) {
    return [ws.placedBox(id, placement), []];
  },
  alignedPlacement({ id }) {
    return [ws.alignedPlacement(id), []];
  },
  pick({ ids, origin, dir }) {
    return [ws.pick(new Uint32Array(ids), new Float64Array(origin), new Float64Array(dir)) ?? null, []];
  },
  exportObj({ id, placed }) {
    const bytes = ws.exportObj(id, placed);
    return [bytes, [bytes.buffer]];
  },
  buffers({ id }) {
    const buffers = buffersOf(ws, id);
    return [buffers, transferOf(buffers)];
  },
  memory() {
    return [{ wasmBytes: memory?.buffer.byteLength ?? 0, cache: core.cacheUsage(), threads }, []];
  },
  replay({ recipe: saved, files: bytes, libraries: libs }) {
    const sources = new core.ReplaySources();
    try {
      for (const lib of libs) sources.addLibrary(lib.name, new Uint8Array(lib.bytes));
      for (const f of bytes) sources.addFile(f.id, new Uint8Array(f.bytes));
      const lost = Array.from(ws.replay(saved, sources).lost);
      // What a later trap replays from: the same bytes.
      libraries.length = 0;
      libraries.push(...libs.slice(0, saved.libraries.length));
      for (const f of bytes) files.set(f.id, f.bytes);
      return [{ lost, models: ws.scene().models }, []];
    } finally {
      sources.free();
    }
  },
  debugPanic({ message, parallel }) {
    if (parallel) core.debugPanicParallel(message);
    else core.debugPanic(message);
    return [null, []];
  },
  debugBusy({ ms, silentMs }, ctx) {
    ws.debugBusy(ms, silentMs ?? null, ctx.progress);
    return [null, []];
  },
};

const env: Env = { ws: () => ws };
const handlers: Handlers<Method> = { ...sceneHandlers, ...simplifyHandlers(env), ...boundsHandlers(env), ...collideHandlers(env), ...checkHandlers(env), ...formatsHandlers(env) };

/** Keeps the core's recipe, and of the file bytes only those it names. Returns the recipe
 * when the page has not seen it yet (or always, `force`). */
function remember(force = false): SceneRecipe | undefined {
  if (!memory) return undefined; // the instance never started
  recipe = ws.sceneRecipe();
  const loaded = new Set(recipe.entries.filter((e) => e.origin.kind === 'loaded').map((e) => e.id));
  for (const id of [...files.keys()]) if (!loaded.has(id)) files.delete(id);
  const json = JSON.stringify(recipe);
  if (!force && json === recipeSent) return undefined;
  recipeSent = json;
  return recipe;
}

/** A fresh instance, then the core's replay of the last recipe. Returns the ids lost. */
function restartCore(): number[] {
  const shown = (recipe?.entries ?? []).filter((e) => e.state !== 'retained').map((e) => e.id);
  core.__wbg_reset_state();
  ws = new core.Workspace();
  if (!recipe) return [];
  // A library registered by the call that trapped is not in the recipe.
  libraries.length = Math.min(libraries.length, recipe.libraries.length);
  const sources = new core.ReplaySources();
  try {
    for (const lib of libraries) sources.addLibrary(lib.name, new Uint8Array(lib.bytes));
    for (const [id, bytes] of files) sources.addFile(id, new Uint8Array(bytes));
    return Array.from(ws.replay(recipe, sources).lost);
  } catch {
    // The replay itself failed (or trapped): an empty scene, everything lost.
    core.__wbg_reset_state();
    ws = new core.Workspace();
    libraries.length = 0;
    files.clear();
    return shown;
  } finally {
    try {
      sources.free();
    } catch {
      // Freed with the instance it belonged to.
    }
  }
}

const CORE_CODES = new Set<string>(['bad-input', 'invalid-argument', 'unknown-model', 'cancelled', 'limit', 'internal']);

function fail(seq: number, code: ErrorCode, message: string, extra: { line?: number; lost?: number[] } = {}, recipe = remember()): void {
  post({ type: 'error', seq, code, message, ...extra, ...(recipe ? { recipe } : {}) });
}

function handle(call: Call): void {
  const ctx: Context = { progress: progressFor(call.seq, call.cancelSlot) };
  try {
    const [result, transfer] = (handlers[call.method] as Handler<Method>)(call.args, ctx);
    const changed = remember();
    post({ type: 'result', seq: call.seq, result, ...(changed ? { recipe: changed } : {}) }, transfer);
  } catch (err) {
    if (err instanceof WebAssembly.RuntimeError) {
      let panic: string | undefined;
      try {
        panic = core.takePanicMessage() ?? undefined;
      } catch {
        // The trapped instance may refuse even this; the trap's own message will do.
      }
      if (threads > 1) {
        // Shared memory cannot be reset under the pool's threads: the page ends this worker
        // and its pool and replays the recipe into a fresh one, from the bytes sent here.
        const why = `internal error in the core (${panic ?? err.message})`;
        const bytes = { files: [...files].map(([id, b]) => ({ id, bytes: b })), libraries: [...libraries] };
        post({ type: 'error', seq: call.seq, code: 'crashed', message: why, respawn: bytes }, [...bytes.files.map((f) => f.bytes), ...bytes.libraries.map((l) => l.bytes)]);
        return;
      }
      const lost = restartCore();
      fail(call.seq, 'crashed', `internal error in the core (${panic ?? err.message}); the core was restarted`, { lost }, remember(true));
      return;
    }
    const e = err as { code?: unknown; line?: unknown; message?: unknown };
    const code = typeof e.code === 'string' && CORE_CODES.has(e.code) ? (e.code as ErrorCode) : 'internal';
    const message = typeof e.message === 'string' ? e.message : String(err);
    fail(call.seq, code, message, typeof e.line === 'number' ? { line: e.line } : {});
  }
}

self.onmessage = (event: MessageEvent<Call | Init>) => {
  const msg = event.data;
  if (msg.type === 'init') {
    flagPages[msg.page] = msg.cancelFlags;
    const channel = msg.panicChannel;
    if (channel) void ready.then(() => core.setPanicChannel(channel));
    return;
  }
  // Calls wait for the instance; once it is ready each runs to completion in arrival order.
  void ready.then(
    () => handle(msg),
    (err: unknown) => fail(msg.seq, 'internal', `the core failed to start: ${String(err)}`),
  );
};
