// The bounds feature's messages. One `bounds` call gives the panel everything for its settings:
// the report and the boxes and spheres to draw, as Float32Arrays transferred, not copied. Trees
// are cached in the core per mesh, so changing the level, the step or the view reuses them.

import type { BoundsOptions, BoundsReport, ColliderProxies, ConvergenceReport } from '../../wasm/meshscope';

export type { BoundsOptions, BoundsReport, ColliderProxies, ConvergenceReport, ConvergencePoint, LevelBounds, Split, Fit, SphereFit, Sphere } from '../../wasm/meshscope';

/** The core's options with the depth always given. */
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
  /** Every level's boxes and spheres as collider proxies: the JSON download, the same object
   * `meshscope bounds --proxies` writes. */
  colliderProxies: { args: { id: number; options: BoundsRequest }; result: ColliderProxies };
  /** The default sampling step (the bbox's longest side / 128). */
  boundsDefaultStep: { args: { id: number }; result: number };
}
