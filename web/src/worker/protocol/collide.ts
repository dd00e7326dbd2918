// The collide feature's messages. Pair lists leave as transferred Uint32Arrays (2 per pair:
// triangle of the first model, triangle of the second), never as JSON. The core uses each entry's
// placement and its cached trees, so a live drag only sends placements and asks again.

import type { CollideMethod, CollideReport, LevelsReport, ModelPair, ModelPairsReport } from '../../wasm/meshscope';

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
