// The bounds the page sets on a loaded model's geometry (`setBounds`, a plain loop over the
// positions) are the ones three.js computes, bit for bit: frustum culling, framing and picking
// boxes see the same numbers. Node, no browser.

import { expect, test } from '@playwright/test';
import * as THREE from 'three';
import { setBounds } from '../web/src/viewer/model-view';

/** A deterministic spread of f32 positions (a far offset, negatives, zeros, a subnormal). */
function positions(n: number, seed: number): Float32Array {
  const p = new Float32Array(3 * n);
  let s = seed;
  for (let i = 0; i < p.length; i++) {
    s = (s * 1103515245 + 12345) % 2 ** 31;
    p[i] = (s / 2 ** 31 - 0.5) * 10 ** ((s % 7) - 2) + (i % 3 === 0 ? 1e4 : 0);
  }
  if (n > 2) p.set([0, -0, 1e-40], 3);
  return p;
}

test('setBounds gives computeBoundingBox and computeBoundingSphere exactly', () => {
  for (const [n, seed] of [[0, 1], [1, 2], [3, 3], [1000, 4], [100_001, 5]] as const) {
    const p = positions(n, seed);
    const ours = new THREE.BufferGeometry();
    ours.setAttribute('position', new THREE.BufferAttribute(p, 3));
    setBounds(ours, p);
    const three = new THREE.BufferGeometry();
    three.setAttribute('position', new THREE.BufferAttribute(p, 3));
    three.computeBoundingBox();
    three.computeBoundingSphere();
    const box = (g: THREE.BufferGeometry) => [...g.boundingBox!.min.toArray(), ...g.boundingBox!.max.toArray()];
    const sphere = (g: THREE.BufferGeometry) => [...g.boundingSphere!.center.toArray(), g.boundingSphere!.radius];
    expect(box(ours), `box of ${n}`).toEqual(box(three));
    expect(sphere(ours), `sphere of ${n}`).toEqual(sphere(three));
  }
});
