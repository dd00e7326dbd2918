// Worker side of the inspection feature (messages in protocol/check.ts): routes only. A section
// leaves as flat typed arrays (outline segments, cap corners and indices) so the page draws it
// without walking nested point lists.

import type { CheckMethods, SectionCut } from '../protocol';
import type { Env, Handlers } from '../core';

export function checkHandlers(env: Env): Handlers<keyof CheckMethods> {
  return {
    check({ id }, ctx) {
      return [env.ws().check(id, ctx.progress), []];
    },
    selfIntersections({ id }, ctx) {
      const { pairs, ...report } = env.ws().selfIntersections(id, ctx.progress);
      return [{ report, pairs }, [pairs.buffer]];
    },
    section({ id, plane }) {
      const r = env.ws().section(id, plane);
      const s = r.section;
      let segments = 0;
      for (const l of s.polylines) segments += l.closed ? l.points.length : Math.max(0, l.points.length - 1);
      const lines = new Float32Array(segments * 6);
      let k = 0;
      for (const l of s.polylines) {
        const n = l.points.length;
        for (let i = 0; i < (l.closed ? n : n - 1); i++) {
          for (const p of [l.points[i]!, l.points[(i + 1) % n]!]) {
            lines.set(p, k);
            k += 3;
          }
        }
      }
      const capPositions = Float32Array.from(s.capPoints.flat());
      const capIndices = Uint32Array.from(s.capTriangles.flat());
      const cut: SectionCut = {
        id,
        lines,
        capPositions,
        capIndices,
        length: s.length,
        area: s.area,
        loops: s.polylines.filter((l) => l.closed).length,
        openPolylines: s.polylines.filter((l) => !l.closed).length,
        cutTriangles: s.cutTriangles,
        ms: r.ms,
      };
      return [cut, [lines.buffer, capPositions.buffer, capIndices.buffer]];
    },
    clearance({ a, b }) {
      return [env.ws().clearance(a, b), []];
    },
    vertexDistances({ a, b }) {
      const { distances, ...report } = env.ws().vertexDistances(a, b);
      return [{ report, distances }, [distances.buffer]];
    },
  };
}
