// A batch worker thread: one WASM instance, jobs one at a time from the pool. A core trap
// poisons the instance, so after one the thread reports the file failed and exits; the pool
// starts a fresh thread for the next file.

import { parentPort } from 'node:worker_threads';
import { loadCore } from '../core.mjs';
import { runJob } from './work.mjs';

const core = await loadCore();

parentPort.on('message', (job) => {
  const start = performance.now();
  try {
    const r = runJob(core, job);
    parentPort.postMessage({ seq: job.seq, ok: true, ...r, ms: performance.now() - start });
  } catch (e) {
    const trapped = e instanceof WebAssembly.RuntimeError || /^internal error in the core/.test(e?.message ?? '');
    parentPort.postMessage({ seq: job.seq, ok: false, fatal: trapped, error: e instanceof Error ? e.message : String(e), ms: performance.now() - start });
  }
});
parentPort.postMessage({ ready: true });
