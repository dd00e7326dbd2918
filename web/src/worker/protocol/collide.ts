// The collide feature's messages. Pair lists leave as transferred Uint32Arrays (2 per pair:
// triangle of the first model, triangle of the second), never as JSON. The core uses each entry's
// placement and its cached trees, so a live drag only sends placements and asks again.

import type {
  CollideMethod,
  CollideReport,
  ExperimentsOptions,
  ExperimentsReport,
  LevelsOptions,
  LevelsReport,
  ModelPairsReport,
  SceneCollisionResult,
} from '../../wasm/meshscope';

export type {
  CollideMethod,
  CollideReport,
  CopiesCell,
  ExperimentsOptions,
  ExperimentsReport,
  LevelsOptions,
  LevelsReport,
  LevelTiming,
  LodRow,
  ModelPair,
  ModelPairsReport,
  SceneCollisionResult as SceneCollision,
  SceneHitResult as SceneHit,
} from '../../wasm/meshscope';

export interface CollideMethods {
  /** Every intersecting triangle pair of `a` and `b` as placed. */
  collide: { args: { a: number; b: number; method: CollideMethod }; result: { report: CollideReport; pairs: Uint32Array; segments: Float32Array } };
  /** The focus model against every other of `ids` (their pairs for the highlight), and with
   * `list` every colliding pair of models among `ids` (the scene list). */
  collideScene: { args: { focus: number; ids: number[]; method: CollideMethod; list: boolean }; result: SceneCollisionResult & { workerMs: number } };
  /** Which pairs of `ids` collide. */
  collidingModels: { args: { ids: number[]; method: CollideMethod }; result: ModelPairsReport };
  /** The 2012 levels experiment on one pair (bvtt, classic fixed and varying at levels 0…max);
   * cancellable, with progress. Options default to the core's. */
  collideLevels: { args: { a: number; b: number; options?: LevelsOptions }; result: LevelsReport };
  /** The 2012 LoD × N table on one pair (qem levels of detail, N copies side by side; nothing
   * added to the scene); cancellable. Options default to the core's. */
  experiments: { args: { a: number; b: number; options?: ExperimentsOptions }; result: ExperimentsReport };
}
