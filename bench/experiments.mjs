// The 2012 report's collision experiments on our core, for the README and the closing note:
// armadillo × car (car ×0.02, moved (0, −0.3, 0)): query time vs levels 0–12 (classic fixed
// and varying beside bvtt), and the pair at LoD 0/1/2 (both models simplified to 100%, 50%,
// 10% by QEM) × N = 1, 5, 10 copies side by side. The core runs both tables (the collide panel
// and `meshscope experiments` call the same functions); this prints them. `node
// bench/experiments.mjs` after `npm run build`. Numbers only.

import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadGlue, wasmDir } from '../cli/glue.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const { Workspace } = await loadGlue(wasmDir);

const ws = new Workspace();
const arm = ws.loadObj('armadillo.obj', readFileSync(join(models, 'armadillo.obj'))).id;
const car = ws.loadObj('car.obj', readFileSync(join(models, 'car.obj'))).id;
ws.update(car, { placement: { position: [0, -0.3, 0], rotation: [0, 0, 0], scale: 0.02 } });

const f = (x) => (x === null ? 'skipped' : x < 10 ? x.toFixed(2) : x.toFixed(1));
const levels = ws.collideLevels(arm, car);
const bvtt = levels.rows[0];
console.log(`Query ms by levels (armadillo × car; bvtt ${f(bvtt.ms)} ms, ${bvtt.count} pairs)`);
console.log('level   fixed  varying');
for (const l of [...new Set(levels.rows.filter((r) => r.levels !== null).map((r) => r.levels))]) {
  const at = (split) => levels.rows.find((r) => r.split === split && r.levels === l).ms;
  console.log(`${String(l).padStart(5)} ${f(at('fixed')).padStart(7)} ${f(at('varying')).padStart(8)}`);
}

const lod = ws.experiments(arm, car);
console.log(`\nLoD  ratio  armadillo   car   N   pairs   query ms (all N pairs, bvtt; copies ${lod.step.toFixed(3)} apart)`);
for (const r of lod.rows) {
  for (const c of r.cells) {
    console.log(`${r.lod}    ${String(r.ratio).padEnd(5)} ${String(r.trianglesA).padStart(9)} ${String(r.trianglesB).padStart(6)} ${String(c.copies).padStart(3)} ${String(c.pairs).padStart(7)}   ${c.ms.toFixed(2)}`);
  }
}
