// The worker owns the WASM instance and every mesh in it. It answers calls from client.ts and
// knows nothing of three.js. A panic in the core traps the instance; the worker then starts a
// fresh one and replays every load from the bytes it kept, so the session survives.

import init, { __wbg_reset_state, takePanicMessage, debugPanic, Workspace } from '../wasm/meshscope.js';
import type { Call, MeshBuffers, MeshStats, Method, Methods, NamedBytes, Reply } from './protocol';

interface Source {
  name: string;
  bytes: ArrayBuffer;
}

let ws: Workspace;
/** Ids the client sees, stable across a restart of the core (the core's own ids are not). */
const coreIds = new Map<number, number>();
const sources = new Map<number, Source>();
const libraries: NamedBytes[] = [];
let nextId = 1;

const ready = init().then(() => {
  ws = new Workspace();
});

function post(reply: Reply, transfer: Transferable[] = []): void {
  self.postMessage(reply, { transfer });
}

function coreId(id: number): number {
  const core = coreIds.get(id);
  if (core === undefined) throw new Error(`no model with id ${id}`);
  return core;
}

function buffersOf(core: number): MeshBuffers {
  return {
    positions: ws.positions(core),
    indices: ws.indices(core),
    normals: ws.normals(core),
    triangleParts: ws.triangleParts(core),
  };
}

type Handler<M extends Method> = (args: Methods[M]['args'], seq: number) => [Methods[M]['result'], Transferable[]];

const handlers: { [M in Method]: Handler<M> } = {
  load({ name, bytes, materials }, seq) {
    for (const lib of materials) {
      ws.addMaterialLibrary(lib.name, new Uint8Array(lib.bytes));
      libraries.push(lib);
    }
    const core = ws.loadObj(name, new Uint8Array(bytes), (stage: string, fraction: number) =>
      post({ type: 'progress', seq, stage, fraction }),
    );
    const id = nextId++;
    coreIds.set(id, core);
    sources.set(id, { name, bytes });
    const stats = ws.stats(core) as MeshStats;
    const buffers = buffersOf(core);
    const transfer = [buffers.positions.buffer, buffers.indices.buffer, buffers.normals.buffer, buffers.triangleParts.buffer];
    return [{ id, stats, buffers }, transfer];
  },
  remove({ id }) {
    ws.remove(coreId(id));
    coreIds.delete(id);
    sources.delete(id);
    return [null, []];
  },
  debugPanic({ message }) {
    debugPanic(message);
    return [null, []];
  },
};

/** A fresh instance, then every model reloaded in its original order. Returns the ids lost. */
function restartCore(): number[] {
  __wbg_reset_state();
  ws = new Workspace();
  for (const lib of libraries) ws.addMaterialLibrary(lib.name, new Uint8Array(lib.bytes));
  const lost: number[] = [];
  for (const [id, src] of sources) {
    try {
      coreIds.set(id, ws.loadObj(src.name, new Uint8Array(src.bytes), undefined));
    } catch {
      lost.push(id);
      coreIds.delete(id);
      sources.delete(id);
    }
  }
  return lost;
}

function handle(call: Call): void {
  try {
    const [result, transfer] = (handlers[call.method] as Handler<Method>)(call.args, call.seq);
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
      post({
        type: 'error',
        seq: call.seq,
        message: `internal error in the core (${panic ?? err.message}); the core was restarted`,
        crashed: true,
        lost,
      });
    } else {
      post({ type: 'error', seq: call.seq, message: err instanceof Error ? err.message : String(err), crashed: false, lost: [] });
    }
  }
}

self.onmessage = (event: MessageEvent<Call>) => {
  // Calls wait for the instance; once it is ready each runs to completion in arrival order.
  void ready.then(
    () => handle(event.data),
    (err: unknown) =>
      post({ type: 'error', seq: event.data.seq, message: `the core failed to start: ${String(err)}`, crashed: false, lost: [] }),
  );
};
