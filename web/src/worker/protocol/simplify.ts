// The simplify feature's messages. A level is a new entry of the core ("simplified from"), named
// and placed by the core from lineage; its report, info and buffers come back together.

import type { Distance, ModelInfo, SimplifyOptions, SimplifyReport } from '../../wasm/meshscope';
import type { MeshBuffers } from './index';

export type { AttributeWeights, Distance, SimplifyMethod, SimplifyOptions, SimplifyReport, StageReport, StopReason, Target } from '../../wasm/meshscope';

export interface SimplifyMethods {
  /** Simplifies entry `id` into a new entry (the source is unchanged); cancellable. The error is
   * the distance to the lineage root. */
  simplify: {
    args: { id: number; options: SimplifyOptions };
    result: { report: SimplifyReport; info: ModelInfo; buffers: MeshBuffers };
  };
  /** Two-sided sampled surface distance of two entries, relative to `a`'s bbox diagonal. */
  surfaceDistance: { args: { a: number; b: number; samples?: number }; result: Distance };
}
