// The same app served without cross-origin isolation: no SharedArrayBuffer, so the plain
// (single-threaded) core, and no cancel. The one copy is plain JavaScript (no-isolation.mjs) so
// the benches (bench/threads.bench.mjs, bench/browser-load.bench.mjs) run it under Node too.

export { withoutIsolation } from './no-isolation.mjs';
