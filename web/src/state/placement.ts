// Where a model stands: position, rotation (radians, applied x then y then z about the fixed axes:
// R = Rz·Ry·Rx, three.js Euler order 'ZYX') and a uniform positive scale — the core's
// `Placement`. The page keeps the math it needs to draw and to propose new placements (a
// quarter turn, a size); the core derives the matrix it uses from the same three fields.

import { Euler, Matrix4, Quaternion, Vector3 } from 'three';
import type { BoxStats, MeshStats, Vec3Tuple } from '../worker/protocol';

export interface Placement {
  position: Vec3Tuple;
  rotation: Vec3Tuple;
  scale: number;
}

export type SizeMode = 'diagonal' | 'longest';

/** Column-major 4×4 (three.js `Matrix4.elements`): scale, then rotate, then translate. */
export function matrixOf(p: Placement): number[] {
  return new Matrix4().compose(new Vector3(...p.position), quaternionOf(p), new Vector3(p.scale, p.scale, p.scale)).elements.slice();
}

/** A column-major rigid-with-scale matrix as a placement. */
export function placementOf(matrix: ArrayLike<number>): Placement {
  const p = new Vector3();
  const q = new Quaternion();
  const s = new Vector3();
  new Matrix4().fromArray(Array.from(matrix)).decompose(p, q, s);
  return { position: [p.x, p.y, p.z], rotation: eulerOf(q), scale: s.x };
}

/** A quarter turn about the world x axis through the model's origin, on top of whatever turn it
 * already has (an alignment is kept, not overwritten): `sign` −1 brings a Z-up file's z to y. */
export function quarterTurnX(p: Placement, sign: 1 | -1): Placement {
  const turn = new Quaternion().setFromAxisAngle(new Vector3(1, 0, 0), (sign * Math.PI) / 2);
  return { ...p, rotation: eulerOf(turn.multiply(quaternionOf(p))) };
}

/** The same placement moved up or down so that `box` (the model's box under `p`) stands on
 * the ground plane y = 0. */
export function seatedOn(p: Placement, box: BoxStats): Placement {
  return { ...p, position: [p.position[0], p.position[1] - (box.min[1] ?? 0), p.position[2]] };
}

export function sizeOf(box: { min: number[]; max: number[] }, mode: SizeMode): number {
  const d = [0, 1, 2].map((k) => (box.max[k] ?? 0) - (box.min[k] ?? 0));
  return mode === 'longest' ? Math.max(...d) : Math.hypot(...d);
}

export function samePlacement(a: Placement, b: Placement): boolean {
  return a.scale === b.scale && a.position.every((v, k) => v === b.position[k]) && a.rotation.every((v, k) => v === b.rotation[k]);
}

/** Models are shown at a common size, as the 2012 scene did: the largest side of each box is
 * one scene unit, whatever the file's units (the car is ~50× the armadillo in its file). */
export const MODEL_SIZE = 1;
const GAP = 0.35;

/** Where a new model goes: right of everything already placed, standing on the ground plane
 * (y = 0), centred in depth. */
export function placeNext(existing: Iterable<{ placement: Placement; stats: MeshStats }>, stats: MeshStats): Placement {
  let right = -Infinity;
  for (const m of existing) right = Math.max(right, m.placement.position[0] + m.stats.bbox.max[0] * m.placement.scale);
  const { min, max } = stats.bbox;
  const longest = Math.max(max[0] - min[0], max[1] - min[1], max[2] - min[2]);
  const scale = longest > 0 ? MODEL_SIZE / longest : 1;
  const left = right === -Infinity ? 0 : right + GAP;
  const centreZ = (min[2] + max[2]) / 2;
  return { position: [left - min[0] * scale, -min[1] * scale, -centreZ * scale], rotation: [0, 0, 0], scale };
}

function quaternionOf(p: Placement): Quaternion {
  return new Quaternion().setFromEuler(new Euler(p.rotation[0], p.rotation[1], p.rotation[2], 'ZYX'));
}

function eulerOf(q: Quaternion): Vec3Tuple {
  const e = new Euler().setFromQuaternion(q, 'ZYX');
  return [e.x, e.y, e.z];
}
