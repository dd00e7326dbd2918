// Worker side of the collide feature (messages in protocol/collide.ts), over the WASM Workspace.

import type { CollideMethods, ModelPair, SceneHit } from '../protocol';
import type { Env, Handlers } from '../core';

export function collideHandlers(env: Env): Handlers<keyof CollideMethods> {
  return {
    collide({ a, b, method }, ctx) {
      const r = env.ws().collide(a, b, method, ctx.progress);
      const { pairs, ...report } = r;
      return [{ report, pairs }, [pairs.buffer]];
    },
    collideScene({ focus, ids, method, list }, ctx) {
      const ws = env.ws();
      const others = [...new Set(ids)].filter((id) => id !== focus);
      const hits: SceneHit[] = [];
      let ms = 0;
      let buildMs = 0;
      let total = 0;
      for (const id of others) {
        if (!ws.placedBoxesOverlap(focus, id)) continue;
        const r = ws.collide(focus, id, method, ctx.progress);
        hits.push({ id, count: r.count, ms: r.ms, pairs: r.pairs });
        ms += r.ms;
        buildMs += r.buildMs;
        total += r.count;
      }
      let models: ModelPair[] | null = null;
      if (list) {
        // The focus model's pairs are known; the rest among the others.
        const rest = ws.collidingModels(new Uint32Array(others), method, ctx.progress);
        ms += rest.ms;
        buildMs += rest.buildMs;
        const mine: ModelPair[] = hits.filter((h) => h.count > 0).map((h) => (focus < h.id ? { a: focus, b: h.id, count: h.count } : { a: h.id, b: focus, count: h.count }));
        models = [...mine, ...rest.pairs].sort((x, y) => x.a - y.a || x.b - y.b);
      }
      return [{ focus, hits, total, ms, buildMs, models }, hits.map((h) => h.pairs.buffer)];
    },
    collidingModels({ ids, method }, ctx) {
      return [env.ws().collidingModels(new Uint32Array(ids), method, ctx.progress), []];
    },
    collideLevels({ a, b, maxLevels, limit }, ctx) {
      return [env.ws().collideLevels(a, b, maxLevels ?? null, limit ?? null, ctx.progress), []];
    },
  };
}
