// A pool of batch worker threads (worker_threads, not a scheduler: the engines past one machine
// are Slurm, Kubernetes and Ray, each running this per shard). Each job has a timeout: a thread
// that overruns it is terminated, its file is a failed result, and a fresh thread takes the
// next file. A thread that dies (a trap, out of memory) fails its file the same way.

import { Worker } from 'node:worker_threads';

const WORKER = new URL('./worker.mjs', import.meta.url);

/** Runs every job of `jobs` on `threads` threads; `onResult(job, result)` is called as each
 * ends, with `result` { ok, output?, figures?, warnings?, error?, ms }. Resolves when all have. */
export function runPool(jobs, { threads, timeoutMs, onResult }) {
  return new Promise((resolve, reject) => {
    let next = 0;
    let done = 0;
    let seq = 0;
    if (jobs.length === 0) {
      resolve();
      return;
    }
    const finish = (job, result) => {
      onResult(job, result);
      done++;
      if (done === jobs.length) resolve();
    };
    const start = () => {
      const w = new Worker(WORKER);
      let current = null;
      let timer = null;
      let started = 0;
      const settle = (result) => {
        clearTimeout(timer);
        const job = current;
        current = null;
        if (job) finish(job, result);
      };
      const feed = () => {
        if (next >= jobs.length) {
          void w.terminate();
          return;
        }
        current = jobs[next++];
        started = performance.now();
        const mine = ++seq;
        w.postMessage({ ...current, seq: mine });
        if (timeoutMs > 0) {
          timer = setTimeout(() => {
            settle({ ok: false, error: `timed out after ${timeoutMs / 1000} s (worker terminated)`, ms: performance.now() - started });
            replace();
          }, timeoutMs);
        }
      };
      let replaced = false;
      const replace = () => {
        if (replaced) return;
        replaced = true;
        w.removeAllListeners();
        void w.terminate();
        if (next < jobs.length) start();
      };
      w.on('message', (m) => {
        if (m.ready) return feed();
        if (current === null) return;
        const { fatal, seq: _, ...result } = m;
        settle(result);
        // After a trap the thread's instance is unusable: a fresh thread takes the next file.
        if (fatal) replace();
        else feed();
      });
      w.on('error', (e) => {
        if (current) settle({ ok: false, error: `worker failed: ${e.message}`, ms: performance.now() - started });
        else if (done === 0 && next === 0) return reject(e);
        replace();
      });
      w.on('exit', (code) => {
        if (current) settle({ ok: false, error: `worker exited (code ${code})`, ms: performance.now() - started });
        replace();
      });
    };
    for (let i = 0; i < Math.min(threads, jobs.length); i++) start();
  });
}
