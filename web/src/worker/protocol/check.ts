// The inspection feature's messages: defects by location, self-intersections, sections,
// clearance and per-vertex distances. Pair lists, section outlines and caps, and distances
// leave as transferred typed arrays; the rest is the core's own reports.

import type { CheckReport, ClearanceReport, Plane, SelfIntersectReport, VertexDistanceReport } from '../../wasm/meshscope';

export type {
  CheckReport,
  Clearance,
  ClearanceReport,
  Defect,
  DefectCounts,
  DefectGroup,
  DefectKind,
  Defects,
  Plane,
  SelfIntersectReport,
  VertexDistanceReport,
  VolumeCheck,
} from '../../wasm/meshscope';

/** A section of one entry as placed, in scene coordinates, ready to draw. */
export interface SectionCut {
  id: number;
  /** Two points per outline segment (x, y, z each): one `LineSegments`. */
  lines: Float32Array;
  /** The cap: its corners and three indices per triangle (facing +n). */
  capPositions: Float32Array;
  capIndices: Uint32Array;
  length: number;
  area: number;
  loops: number;
  openPolylines: number;
  cutTriangles: number;
  ms: number;
}

export interface CheckMethods {
  /** Every defect of entry `id` (in its own frame), grouped and counted; cancellable. */
  check: { args: { id: number }; result: CheckReport };
  /** Every self-intersecting pair of entry `id`: 2 triangle ids per pair, a < b. */
  selfIntersections: { args: { id: number }; result: { report: SelfIntersectReport; pairs: Uint32Array } };
  /** The section of entry `id` as placed by a scene-space plane. */
  section: { args: { id: number; plane: Plane }; result: SectionCut };
  /** Minimum distance between `a` and `b` as placed, with the closest points. */
  clearance: { args: { a: number; b: number }; result: ClearanceReport };
  /** The distance of every vertex of `a` to `b`'s surface, both as placed. */
  vertexDistances: { args: { a: number; b: number }; result: { report: VertexDistanceReport; distances: Float32Array } };
}
