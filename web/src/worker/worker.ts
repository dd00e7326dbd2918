// The worker owns the WASM instance and every mesh in it. It answers calls from client.ts and
// knows nothing of three.js.
//
// One id space: the ids the UI holds are the core's own. The worker keeps the recipe of every
// entry (the source bytes, or "copy of", "simplified from" with its options) and its transform;
// when a panic traps the instance it starts a fresh one and replays the recipes in id order
// with the same ids (`restoreNextId`), so every model survives with its id. A recipe that no
// longer replays is reported as lost.

import init, { __wbg_reset_state, takePanicMessage, debugPanic, Workspace } from '../wasm/meshscope.js';
import type { Call, CoreMethods, ErrorKind, Init, Matrix, Method, Methods, NamedBytes, Reply } from './protocol';
import { buffersOf, transferOf, type Context, type Env, type Recipe } from './core';
import { boundsHandlers } from './features/bounds';
import { collideHandlers } from './features/collide';
import { simplifyHandlers } from './features/simplify';

interface Record {
  recipe: Recipe;
  transform: Matrix | null;
  /** Removed by the user, kept only while a live entry's recipe depends on it. */
  removed: boolean;
}

let ws: Workspace;
const records = new Map<number, Record>();
const libraries: NamedBytes[] = [];
let cancelFlags: Int32Array | null = null;

let memory: WebAssembly.Memory | null = null;
const ready = init().then((instance) => {
  memory = instance.memory;
  ws = new Workspace();
});

function post(reply: Reply, transfer: Transferable[] = []): void {
  self.postMessage(reply, { transfer });
}

/** The core's progress callback for one call: posts progress (at most every 30 ms, and at
 * every new stage) and answers `false` once the page raised the call's cancel flag. */
function progressFor(seq: number, slot: number | null): (stage: string, fraction: number) => boolean {
  let lastStage = '';
  let lastPost = 0;
  return (stage, fraction) => {
    const now = performance.now();
    if (stage !== lastStage || now - lastPost > 30 || fraction >= 1) {
      lastStage = stage;
      lastPost = now;
      post({ type: 'progress', seq, stage, fraction });
    }
    return !(cancelFlags && slot !== null && Atomics.load(cancelFlags, slot) !== 0);
  };
}

function remember(id: number, recipe: Recipe): void {
  records.set(id, { recipe, transform: null, removed: false });
}

/** Drops removed records that no live recipe needs any more. */
function collect(): void {
  const needed = new Set<number>();
  const need = (id: number) => {
    if (needed.has(id)) return;
    needed.add(id);
    const r = records.get(id);
    if (r && 'source' in r.recipe) need(r.recipe.source);
  };
  for (const [id, r] of records) if (!r.removed) need(id);
  for (const id of [...records.keys()]) if (!needed.has(id)) records.delete(id);
}

type Handler<M extends Method> = (args: Methods[M]['args'], ctx: Context) => [Methods[M]['result'], Transferable[]];
type Handlers = { [M in Method]: Handler<M> };

const coreHandlers = {
  load({ name, bytes, materials }, ctx) {
    for (const lib of materials) {
      ws.addMaterialLibrary(lib.name, new Uint8Array(lib.bytes));
      libraries.push(lib);
    }
    const id = ws.loadObj(name, new Uint8Array(bytes), ctx.progress);
    remember(id, { kind: 'load', name, bytes });
    const buffers = buffersOf(ws, id);
    return [{ info: ws.info(id), buffers }, transferOf(buffers)];
  },
  copy({ id, name }) {
    const copy = ws.copy(id, name);
    remember(copy, { kind: 'copy', source: id, name });
    const t = records.get(id)?.transform;
    if (t) {
      ws.setTransform(copy, new Float64Array(t));
      records.get(copy)!.transform = t;
    }
    return [{ info: ws.info(copy) }, []];
  },
  remove({ id }) {
    const r = records.get(id);
    if (!r || r.removed) return [{ removed: false }, []];
    ws.remove(id);
    r.removed = true;
    collect();
    return [{ removed: true }, []];
  },
  rename({ id, name }) {
    ws.rename(id, name);
    const r = records.get(id);
    if (r && 'name' in r.recipe) r.recipe = { ...r.recipe, name };
    return [null, []];
  },
  setTransform({ id, matrix }) {
    ws.setTransform(id, new Float64Array(matrix));
    const r = records.get(id);
    if (r) r.transform = matrix;
    return [null, []];
  },
  placedBox({ id, matrix }) {
    return [ws.placedBox(id, matrix ? new Float64Array(matrix) : undefined), []];
  },
  alignedTransform({ id }) {
    return [Array.from(ws.alignedTransform(id)), []];
  },
  pick({ ids, origin, dir }) {
    return [ws.pick(new Uint32Array(ids), new Float64Array(origin), new Float64Array(dir)) ?? null, []];
  },
  exportObj({ id, placed }) {
    const bytes = ws.exportObj(id, placed);
    return [bytes, [bytes.buffer]];
  },
  memory() {
    return [{ wasmBytes: memory?.buffer.byteLength ?? 0 }, []];
  },
  debugPanic({ message }) {
    debugPanic(message);
    return [null, []];
  },
  debugBusy({ ms }, ctx) {
    ws.debugBusy(ms, ctx.progress);
    return [null, []];
  },
} satisfies { [M in keyof CoreMethods]: Handler<M> };

const env: Env = { ws: () => ws, remember };
const handlers: Handlers = { ...coreHandlers, ...simplifyHandlers(env), ...boundsHandlers(env), ...collideHandlers(env) };

/** A fresh instance, then every recipe replayed with its id. Returns the ids lost. */
function restartCore(): number[] {
  __wbg_reset_state();
  ws = new Workspace();
  for (const lib of libraries) ws.addMaterialLibrary(lib.name, new Uint8Array(lib.bytes));
  const lost: number[] = [];
  const replayed = new Set<number>();
  for (const [id, r] of records) {
    try {
      ws.restoreNextId(id);
      const got = replay(r.recipe);
      if (got !== id) throw new Error(`replay gave id ${got} for ${id}`);
      if (r.transform) ws.setTransform(id, new Float64Array(r.transform));
      replayed.add(id);
    } catch {
      if (!r.removed) lost.push(id);
    }
  }
  for (const [id, r] of records) if (r.removed && replayed.has(id)) ws.remove(id);
  for (const id of lost) records.delete(id);
  collect();
  return lost;
}

function replay(recipe: Recipe): number {
  switch (recipe.kind) {
    case 'load':
      return ws.loadObj(recipe.name, new Uint8Array(recipe.bytes), undefined);
    case 'copy':
      return ws.copy(recipe.source, recipe.name);
    case 'derived':
      return recipe.replay(ws);
  }
}

function fail(seq: number, message: string, kind: ErrorKind, lost: number[] = []): void {
  post({ type: 'error', seq, message, kind, lost });
}

function handle(call: Call): void {
  const ctx: Context = { progress: progressFor(call.seq, call.cancelSlot) };
  try {
    const [result, transfer] = (handlers[call.method] as Handler<Method>)(call.args, ctx);
    post({ type: 'result', seq: call.seq, result }, transfer);
  } catch (err) {
    if (err instanceof WebAssembly.RuntimeError) {
      let panic: string | undefined;
      try {
        panic = takePanicMessage() ?? undefined;
      } catch {
        // The trapped instance may refuse even this; the trap's own message will do.
      }
      const lost = restartCore();
      fail(call.seq, `internal error in the core (${panic ?? err.message}); the core was restarted`, 'crashed', lost);
    } else {
      const message = err instanceof Error ? err.message : String(err);
      fail(call.seq, message, message === 'cancelled' ? 'cancelled' : 'error');
    }
  }
}

self.onmessage = (event: MessageEvent<Call | Init>) => {
  const msg = event.data;
  if (msg.type === 'init') {
    cancelFlags = msg.cancelFlags;
    return;
  }
  // Calls wait for the instance; once it is ready each runs to completion in arrival order.
  void ready.then(
    () => handle(msg),
    (err: unknown) => fail(msg.seq, `the core failed to start: ${String(err)}`, 'error'),
  );
};
