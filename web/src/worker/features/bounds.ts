// Worker side of the bounds feature (messages in protocol/bounds.ts), over the WASM Workspace.

import type { BoundsMethods, BoundsRequest, LevelData } from '../protocol';
import type { Context, Env, Handlers } from '../core';

export function boundsHandlers(env: Env): Handlers<keyof BoundsMethods> {
  const everyLevel = (id: number, options: BoundsRequest, progress: Context['progress']): { boxes: LevelData; spheres: LevelData } => {
    const ws = env.ws();
    const levels = Array.from({ length: options.levels + 1 }, (_, k) => k);
    const b = ws.boundsAllBoxes(id, options, progress);
    const s = ws.boundsAllSpheres(id, options, progress);
    const boxes = { levels, counts: Array.from(b.counts), data: b.data };
    const spheres = { levels, counts: Array.from(s.counts), data: s.data };
    b.free();
    s.free();
    return { boxes, spheres };
  };
  return {
    bounds({ id, options, all }, ctx) {
      const ws = env.ws();
      const report = ws.boundsReport(id, options, ctx.progress);
      let boxes: LevelData;
      let spheres: LevelData;
      if (all) ({ boxes, spheres } = everyLevel(id, options, ctx.progress));
      else {
        const b = ws.boundsBoxes(id, options, options.levels, ctx.progress);
        const s = ws.boundsSpheres(id, options, options.levels, ctx.progress);
        boxes = { levels: [options.levels], counts: [b.length / 6], data: b };
        spheres = { levels: [options.levels], counts: [s.length / 4], data: s };
      }
      return [{ report, boxes, spheres }, [boxes.data.buffer, spheres.data.buffer]];
    },
    boundsConvergence({ id, steps }, ctx) {
      const r = env.ws().boundsConvergence(id, steps ? new Float64Array(steps) : undefined, ctx.progress);
      return [r, []];
    },
    colliderProxies({ id, options }, ctx) {
      return [env.ws().colliderProxies(id, options, ctx.progress), []];
    },
    boundsDefaultStep({ id }) {
      return [env.ws().boundsDefaultStep(id), []];
    },
  };
}
