// The 2012 report's collision experiments on our core, for the README and the closing note:
// armadillo × car (car ×0.02, moved (0, −0.3, 0)) at LoD 0/1/2 (both models simplified to
// 100%, 50%, 10% by QEM) and with N = 1, 5, 10 copies of the pair side by side. `node
// bench/experiments.mjs` after `npm run build`. Numbers only.

import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { initSync, setPanicLogging, Workspace } from '../web/src/wasm/meshscope.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
initSync({ module: readFileSync(join(root, 'web', 'src', 'wasm', 'meshscope_bg.wasm')) });
setPanicLogging(false);

/** Scale s, then translate t. */
const place = (s, t) => ({ position: t, rotation: [0, 0, 0], scale: s });

const ws = new Workspace();
const arm = ws.loadObj('armadillo.obj', readFileSync(join(models, 'armadillo.obj'))).id;
const car = ws.loadObj('car.obj', readFileSync(join(models, 'car.obj'))).id;
const tris = (id) => ws.info(id).stats.triangles;

console.log('LoD  ratio  armadillo   car   N   pairs   query ms (all N pairs, bvtt)');
for (const [lod, ratio] of [[0, 1], [1, 0.5], [2, 0.1]]) {
  const [a, b] = ratio === 1 ? [arm, car] : [arm, car].map((id) => ws.simplify(id, { method: 'qem', target: { ratio } }).id);
  for (const n of [1, 5, 10]) {
    const pairs = [];
    for (let i = 0; i < n; i++) {
      const ai = i === 0 ? a : ws.copy(a).id;
      const bi = i === 0 ? b : ws.copy(b).id;
      ws.update(ai, { placement: place(1, [3 * i, 0, 0]) });
      ws.update(bi, { placement: place(0.02, [3 * i, -0.3, 0]) });
      pairs.push([ai, bi]);
    }
    for (const [ai, bi] of pairs) ws.collide(ai, bi, { kind: 'bvtt' }); // trees built, warm
    const t0 = performance.now();
    let count = 0;
    const reps = 20;
    for (let r = 0; r < reps; r++) {
      count = 0;
      for (const [ai, bi] of pairs) count += ws.collide(ai, bi, { kind: 'bvtt' }).count;
    }
    const ms = (performance.now() - t0) / reps;
    console.log(`${lod}    ${String(ratio).padEnd(5)} ${String(tris(a)).padStart(9)} ${String(tris(b)).padStart(6)} ${String(n).padStart(3)} ${String(count).padStart(7)}   ${ms.toFixed(2)}`);
    for (const [ai, bi] of pairs.slice(1)) {
      ws.purge(ai);
      ws.purge(bi);
    }
  }
}
