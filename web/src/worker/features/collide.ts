// Worker side of the collide feature (messages in protocol/collide.ts), over the WASM Workspace:
// routes only, the core does the work; pair lists are transferred, not copied.

import type { CollideMethods } from '../protocol';
import type { Env, Handlers } from '../core';

export function collideHandlers(env: Env): Handlers<keyof CollideMethods> {
  return {
    collide({ a, b, method }, ctx) {
      const { pairs, ...report } = env.ws().collide(a, b, method, ctx.progress);
      return [{ report, pairs }, [pairs.buffer]];
    },
    collideScene({ focus, ids, method, list }, ctx) {
      const r = env.ws().collideScene(focus, new Uint32Array(ids), method, list, ctx.progress);
      return [r, r.hits.map((h) => h.pairs.buffer)];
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
