// Worker side of the bounds feature: its messages (types only, imported by protocol.ts) and its
// handlers (run in the worker, over the WASM Workspace).
//
// One `bounds` call gives the panel everything for its settings: the report (levels 0…L with
// box and sphere coverage, the two bounding spheres, exact and sampled volume) and the boxes and
// spheres to draw (the leaf level, or every level), as Float32Arrays transferred, not copied.
// Trees are cached in the core per mesh, so changing the level, the step or the view reuses them.

import type { BoundsOptions, BoundsReport, ConvergenceReport } from '../../wasm/meshscope';
import type { Env, Handler } from '../core';

export type { BoundsOptions, BoundsReport, ConvergenceReport, ConvergencePoint, LevelBounds, Split, Fit, SphereFit, Sphere } from '../../wasm/meshscope';

/** The core's options with the depth always given (the core's own default is 3). */
export type BoundsRequest = BoundsOptions & { levels: number };

/** Boxes (6 floats each: min xyz, max xyz) or spheres (4 each: centre xyz, radius) of several
 * levels, concatenated; `levels[k]` has `counts[k]` of them. Model coordinates. */
export interface LevelData {
  levels: number[];
  counts: number[];
  data: Float32Array;
}

export interface BoundsMethods {
  /** The report for `options`, and the boxes and spheres of level `options.levels` (or of every
   * level 0…L when `all`). Cancellable; a cancelled build caches nothing. */
  bounds: {
    args: { id: number; options: BoundsRequest; all: boolean };
    result: { report: BoundsReport; boxes: LevelData; spheres: LevelData };
  };
  /** Sampled volume at each step (model units; default: longest side / 16 … 256) and the exact one. */
  boundsConvergence: { args: { id: number; steps: number[] | null }; result: ConvergenceReport };
  /** Every level's boxes and spheres (for the JSON download). */
  boundsExport: { args: { id: number; options: BoundsRequest }; result: { boxes: LevelData; spheres: LevelData } };
  /** The default sampling step (the bbox's longest side / 128). */
  boundsDefaultStep: { args: { id: number }; result: number };
}

export function boundsHandlers(env: Env): { [M in keyof BoundsMethods]: Handler<BoundsMethods, M> } {
  const everyLevel = (id: number, options: BoundsRequest, progress: (s: string, f: number) => boolean): { boxes: LevelData; spheres: LevelData } => {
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
    boundsExport({ id, options }, ctx) {
      const r = everyLevel(id, options, ctx.progress);
      return [r, [r.boxes.data.buffer, r.spheres.data.buffer]];
    },
    boundsDefaultStep({ id }) {
      return [env.ws().boundsDefaultStep(id), []];
    },
  };
}
