// The core's first worker, started before the rest of the page is evaluated: main.ts imports
// this first and vite.config.ts gives it a chunk of its own, which runs before three.js's chunk
// is evaluated. A worker takes a second or more to start on a loaded machine, and the WASM fetch
// and compile then run on its thread while the page builds its WebGL context.

import { moduleWorker, type WorkerPort } from './client';

let first: WorkerPort | null = moduleWorker();

/** The worker started at load, once; after that a fresh one. */
export function firstWorker(): WorkerPort {
  const w = first ?? moduleWorker();
  first = null;
  return w;
}
