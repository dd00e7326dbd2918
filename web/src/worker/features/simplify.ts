// Worker side of the simplify feature (messages in protocol/simplify.ts): a level is a new entry
// of the core, which also records how to make it again after a trap (its scene recipe).

import type { SimplifyMethods } from '../protocol';
import { buffersOf, transferOf, type Env, type Handlers } from '../core';

export function simplifyHandlers(env: Env): Handlers<keyof SimplifyMethods> {
  return {
    simplify({ id, options }, ctx) {
      const ws = env.ws();
      const report = ws.simplify(id, options, ctx.progress);
      const buffers = buffersOf(ws, report.id);
      return [{ report, info: ws.info(report.id), buffers }, transferOf(buffers)];
    },
    surfaceDistance({ a, b, samples }) {
      return [env.ws().surfaceDistance(a, b, samples ?? null), []];
    },
  };
}
