// Worker side of the collide feature (messages in protocol/collide.ts), over the WASM Workspace:
// routes only, the core does the work; pair lists are transferred, not copied.

import type { CollideMethods } from '../protocol';
import type { Env, Handlers } from '../core';

export function collideHandlers(env: Env): Handlers<keyof CollideMethods> {
  return {
    collide({ a, b, method }, ctx) {
      const { pairs, segments, ...report } = env.ws().collide(a, b, method, ctx.progress);
      return [{ report, pairs, segments }, [pairs.buffer, segments.buffer]];
    },
    collideScene({ focus, ids, method, list }, ctx) {
      const t0 = performance.now();
      const r = env.ws().collideScene(focus, new Uint32Array(ids), method, list, ctx.progress);
      return [{ ...r, workerMs: performance.now() - t0 }, r.hits.flatMap((h) => [h.pairs.buffer, h.segments.buffer])];
    },
    collidingModels({ ids, method }, ctx) {
      return [env.ws().collidingModels(new Uint32Array(ids), method, ctx.progress), []];
    },
    collideLevels({ a, b, options }, ctx) {
      return [env.ws().collideLevels(a, b, options ?? null, ctx.progress), []];
    },
    experiments({ a, b, options }, ctx) {
      return [env.ws().experiments(a, b, options ?? null, ctx.progress), []];
    },
  };
}
