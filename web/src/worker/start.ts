// The worker's WASM start-up: which build of the core runs, and its thread pool.
//
// The threaded build (web/src/wasm-threads, scripts/build-wasm.mjs) needs shared memory, which a
// page has only when cross-origin isolated (COOP/COEP, vite.config.ts and public/_headers). Then
// it starts `navigator.hardwareConcurrency` pool workers on the instance's memory before the
// first call; otherwise, or when that fails, the plain build runs on this thread alone. Both
// builds export the same API and give bit-identical results (crate/src/par.rs).

import type * as PlainGlue from '../wasm/meshscope.js';

/** Pool workers start in well under a second; a hung one means the pool will never come. */
const POOL_TIMEOUT_MS = 30_000;

export type Glue = typeof PlainGlue;

export interface Started {
  glue: Glue;
  memory: WebAssembly.Memory;
  /** Threads the core's parallel work runs on: the pool's size, or 1 (single thread). */
  threads: number;
}

/** Whether this context may run the threaded build (shared memory is available). */
export function canThread(): boolean {
  return typeof SharedArrayBuffer !== 'undefined' && globalThis.crossOriginIsolated === true;
}

async function plain(): Promise<Started> {
  const glue = await import('../wasm/meshscope.js');
  const instance = await glue.default();
  return { glue, memory: instance.memory, threads: 1 };
}

async function threaded(): Promise<Started | null> {
  const [{ threadsBuilt }, glue] = await Promise.all([import('../wasm-threads/built.js'), import('../wasm-threads/meshscope.js')]);
  if (!threadsBuilt) return null;
  const instance = await glue.default();
  const n = Math.max(1, navigator.hardwareConcurrency || 1);
  // A pool worker that cannot load never answers: give up on the pool rather than wait.
  let timer: ReturnType<typeof setTimeout> | undefined;
  const late = new Promise<never>((_, reject) => (timer = setTimeout(() => reject(new Error(`no thread pool after ${POOL_TIMEOUT_MS / 1000} s`)), POOL_TIMEOUT_MS)));
  await Promise.race([glue.initThreadPool(n), late]).finally(() => clearTimeout(timer));
  glue.threadPoolStarted();
  // The two glues declare the same classes and functions; TypeScript keeps them apart only
  // because each file declares its own.
  return { glue: glue as unknown as Glue, memory: instance.memory, threads: n };
}

/** Starts the core: threaded where the page allows it (and it starts), else plain. */
export async function startCore(): Promise<Started> {
  if (canThread()) {
    try {
      const started = await threaded();
      if (started) return started;
    } catch (err) {
      console.warn(`[meshscope] the threaded core did not start (${String(err)}); running single-threaded`);
    }
  }
  return plain();
}
