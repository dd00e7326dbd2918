// Worker side of the collide feature: its messages (types only, imported by protocol.ts) and its
// handlers (run in the worker, over the WASM Workspace).
//
// Pair lists leave as transferred Uint32Arrays (2 per pair: triangle of the first model, triangle
// of the second), never as JSON. The core uses each entry's transform (set by setTransform) and
// its cached trees, so a live drag only sends matrices and asks again.

import type { CollideMethod, CollideReport, LevelsReport, ModelPair, ModelPairsReport } from '../../wasm/meshscope';
import type { Env, Handler } from '../core';

export type { CollideMethod, CollideReport, LevelsReport, LevelTiming, ModelPair, ModelPairsReport } from '../../wasm/meshscope';

/** One other model's collision with the focus model. */
export interface SceneHit {
  id: number;
  count: number;
  ms: number;
  /** 2 per pair: triangle of the focus model, triangle of `id`. */
  pairs: Uint32Array;
}

export interface SceneCollision {
  focus: number;
  /** One per other model whose placed box meets the focus model's (colliding or not). */
  hits: SceneHit[];
  /** Triangle pairs of the focus model against all the others. */
  total: number;
  /** Query time of all the calls, ms (not the tree builds). */
  ms: number;
  /** Tree building done by this call, ms (0 once every tree is cached). */
  buildMs: number;
  /** Every colliding pair of models among `ids` (when asked for `list`), else null. */
  models: ModelPair[] | null;
}

export interface CollideMethods {
  /** Every intersecting triangle pair of `a` and `b` as placed. */
  collide: { args: { a: number; b: number; method: CollideMethod }; result: { report: CollideReport; pairs: Uint32Array } };
  /** The focus model against every other of `ids` (their pairs for the highlight), and with
   * `list` every colliding pair of models among `ids` (the scene list). */
  collideScene: { args: { focus: number; ids: number[]; method: CollideMethod; list: boolean }; result: SceneCollision };
  /** Which pairs of `ids` collide. */
  collidingModels: { args: { ids: number[]; method: CollideMethod }; result: ModelPairsReport };
  /** The 2012 levels experiment on one pair (bvtt, classic fixed and varying at 0..maxLevels);
   * cancellable, with progress. */
  collideLevels: { args: { a: number; b: number; maxLevels?: number; limit?: number }; result: LevelsReport };
}

export function collideHandlers(env: Env): { [M in keyof CollideMethods]: Handler<CollideMethods, M> } {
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
      return [env.ws().collideLevels(a, b, maxLevels ?? 12, limit ?? null, ctx.progress), []];
    },
  };
}
