// Turning and scaling about a pivot. A placement is M = T(p)·R·s, so it turns about the file's
// origin; a scan far from its origin then swings out of view. Turning about a point c given in
// the file's coordinates (the box centre) keeps c's world position M·c where it was: the new
// position is p' = p + R·s·c − R'·s'·c. Changing which point is the pivot changes no placement,
// so the model never jumps when the user switches it.

import { Euler, Quaternion, Vector3 } from 'three';
import type { Placement, Vec3Tuple } from '../worker/protocol';

export type PivotMode = 'centre' | 'origin';

/** Where the file-coordinate point `c` lands under placement `p`. */
export function worldOf(p: Placement, c: Vec3Tuple): Vector3 {
  const q = new Quaternion().setFromEuler(new Euler(p.rotation[0], p.rotation[1], p.rotation[2], 'ZYX'));
  return new Vector3(...c).multiplyScalar(p.scale).applyQuaternion(q).add(new Vector3(...p.position));
}

/** `next`'s rotation and scale, with the position that keeps `c` where `before` had it. */
export function aboutPivot(before: Placement, next: Placement, c: Vec3Tuple): Placement {
  const w = worldOf(before, c);
  const moved = worldOf({ ...next, position: [0, 0, 0] }, c);
  return { ...next, position: w.sub(moved).toArray() as Vec3Tuple };
}

/** The placement whose pivot `c` stands at `world`, turned by `q` and scaled by `s`. */
export function placementAt(world: Vector3, q: Quaternion, s: number, c: Vec3Tuple): Placement {
  const e = new Euler().setFromQuaternion(q, 'ZYX');
  const rotation: Vec3Tuple = [e.x, e.y, e.z];
  const moved = worldOf({ position: [0, 0, 0], rotation, scale: s }, c);
  return { position: world.clone().sub(moved).toArray() as Vec3Tuple, rotation, scale: s };
}

/** The pivot in file coordinates: the box centre, or the origin. */
export function pivotPoint(mode: PivotMode, bbox: { min: number[]; max: number[] }): Vec3Tuple {
  if (mode === 'origin') return [0, 0, 0];
  return [0, 1, 2].map((k) => ((bbox.min[k] ?? 0) + (bbox.max[k] ?? 0)) / 2) as Vec3Tuple;
}
