// "Same pair set as three-mesh-bvh" (README, Measured: collision), asserted rather than printed
// by the bench: on the bench's two scenes our core's bvtt pairs (the plain WASM core, as the
// worker runs it, in Node) are exactly the pairs three-mesh-bvh's bvhcast finds with three.js's
// own triangle test, which shares no code with ours. Its ids are mapped back to file order by
// each triangle's vertex triple, since the peer reorders the index it is given.

import { expect, test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import * as THREE from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import { SCENES } from '../bench/scenes.mjs';
import { loadGlue, wasmDir } from '../cli/glue.mjs';
import { modelPath, skipWithoutModels } from './shared';


/** Every pair three-mesh-bvh reports, as "a,b" in file-order triangle ids. */
function peerPairs(posA: Float32Array, ixA: Uint32Array, posB: Float32Array, ixB: Uint32Array, bToA: THREE.Matrix4): Set<string> {
  const geometry = (pos: Float32Array, ix: Uint32Array) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setIndex(new THREE.BufferAttribute(ix.slice(), 1));
    return g;
  };
  const fileOrder = (original: Uint32Array, reordered: ArrayLike<number>) => {
    const key = (ix: ArrayLike<number>, t: number) => `${ix[3 * t]},${ix[3 * t + 1]},${ix[3 * t + 2]}`;
    const byKey = new Map<string, number>();
    for (let t = 0; t < original.length / 3; t++) byKey.set(key(original, t), t);
    return Array.from({ length: reordered.length / 3 }, (_, t) => byKey.get(key(reordered, t))!);
  };
  const [bvhA, bvhB] = [new MeshBVH(geometry(posA, ixA)), new MeshBVH(geometry(posB, ixB))];
  const [idsA, idsB] = [fileOrder(ixA, bvhA.geometry.index!.array), fileOrder(ixB, bvhB.geometry.index!.array)];
  const pairs = new Set<string>();
  bvhA.bvhcast(bvhB, bToA, {
    intersectsTriangles(t1, t2, i1, i2) {
      if (t1.intersectsTriangle(t2)) pairs.add(`${idsA[i1]},${idsB[i2]}`);
      return false;
    },
  });
  return pairs;
}

for (const s of SCENES) {
  test(`${s.a} × ${s.b}: bvtt finds exactly three-mesh-bvh's pair set`, async () => {
    test.skip(...skipWithoutModels());
    test.setTimeout(120_000);
    const glue = await loadGlue(wasmDir);
    const ws = new glue.Workspace();
    const a = ws.loadObj(s.a, readFileSync(modelPath(s.a))).id;
    const b = ws.loadObj(s.b, readFileSync(modelPath(s.b))).id;
    ws.update(b, { placement: { position: s.move, rotation: [0, 0, 0], scale: s.scale } });
    const hit = ws.collide(a, b, { kind: 'bvtt' }, () => true);
    const ours = new Set(Array.from({ length: hit.pairs.length / 2 }, (_, k) => `${hit.pairs[2 * k]},${hit.pairs[2 * k + 1]}`));
    expect(ours.size).toBe(s.want);
    const bToA = new THREE.Matrix4().compose(new THREE.Vector3(...s.move), new THREE.Quaternion(), new THREE.Vector3(s.scale, s.scale, s.scale));
    const peer = peerPairs(ws.positions(a), ws.indices(a), ws.positions(b), ws.indices(b), bToA);
    expect([...ours].filter((p) => !peer.has(p)), 'ours, not three-mesh-bvh\'s').toEqual([]);
    expect([...peer].filter((p) => !ours.has(p)), 'three-mesh-bvh\'s, not ours').toEqual([]);
    ws.free();
  });
}
