// Worker side of the simplify feature: its messages (types only, imported by protocol.ts) and its
// handlers (run in the worker, over the WASM Workspace).
//
// A level is a new entry of the core ("simplified from"): the handler returns its report, its
// info and its buffers, and records the recipe (source + options) so crash recovery makes the
// same level again with the same id.

import type { Distance, ModelInfo, Options, SimplifyReport } from '../../wasm/meshscope';
import type { MeshBuffers } from '../protocol';
import { buffersOf, transferOf, type Env, type Handler } from '../core';

export type { Distance, Options as SimplifyOptions, SimplifyReport, StageReport } from '../../wasm/meshscope';

export interface SimplifyMethods {
  /** Simplifies entry `id` into a new entry (the source is unchanged); cancellable. The error is
   * the distance to the original the chain of levels started from. */
  simplify: {
    args: { id: number; options: Options };
    result: { report: SimplifyReport; info: ModelInfo; buffers: MeshBuffers };
  };
  /** Two-sided sampled surface distance of two entries, relative to `a`'s bbox diagonal. */
  surfaceDistance: { args: { a: number; b: number; samples?: number }; result: Distance };
}

export function simplifyHandlers(env: Env): { [M in keyof SimplifyMethods]: Handler<SimplifyMethods, M> } {
  return {
    simplify({ id, options }, ctx) {
      const ws = env.ws();
      const report = ws.simplify(id, options, ctx.progress);
      // Structured-clone the options now: the recipe must not change if the caller's object does.
      const recipe: Options = structuredClone(options);
      env.remember(report.id, { kind: 'derived', source: id, replay: (w) => w.simplify(id, recipe, undefined).id });
      const buffers = buffersOf(ws, report.id);
      return [{ report, info: ws.info(report.id), buffers }, transferOf(buffers)];
    },
    surfaceDistance({ a, b, samples }) {
      return [env.ws().surfaceDistance(a, b, samples ?? null), []];
    },
  };
}
