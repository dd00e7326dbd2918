// Where a model stands: the core's `Placement` — position, rotation (radians, applied x then y
// then z about the fixed axes: R = Rz·Ry·Rx, three.js Euler order 'ZYX') and a uniform positive
// scale. The page keeps the math it needs to draw and to propose new placements (a quarter turn,
// a size); the core derives the matrix it uses from the same three fields.

import { Euler, Quaternion, Vector3 } from 'three';
import type { BoxStats, Placement, Vec3Tuple } from '../worker/protocol';

export type { Placement } from '../worker/protocol';

export type SizeMode = 'diagonal' | 'longest';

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

function quaternionOf(p: Placement): Quaternion {
  return new Quaternion().setFromEuler(new Euler(p.rotation[0], p.rotation[1], p.rotation[2], 'ZYX'));
}

function eulerOf(q: Quaternion): Vec3Tuple {
  const e = new Euler().setFromQuaternion(q, 'ZYX');
  return [e.x, e.y, e.z];
}
