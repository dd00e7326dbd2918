// Simplification: our WASM core's two qem engines (`quality: "best"` and `"fast"`) against meshoptimizer 1.3's
// `MeshoptSimplifier.simplify` with its `Prune` flag (as its docs recommend), same process, same
// input arrays (our welded positions and triangle indices), at 10% and 1% of the triangles.
// Both warm (a first run of each is thrown away), then the minimum of BENCH_RUNS runs each,
// interleaved so a busy machine slows both alike; ours is the core's own `ms` (simplification
// alone, performance.now inside the call), theirs is timed around the call.
// Both outputs are measured by the same code: our two-sided sampled surface distance to the
// input (`Workspace.surfaceDistance`), max and mean as % of the input's bbox diagonal. No
// thresholds: numbers only.

import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { MeshoptSimplifier } from 'meshoptimizer';
import { loadGlue } from '../cli/glue.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
// BENCH_WASM=DIR runs another build's glue and module (e.g. a copy of main's web/src/wasm), so
// two builds can be alternated in fresh processes from one checkout.
const wasmDir = process.env.BENCH_WASM ?? join(root, 'web', 'src', 'wasm');
const { Workspace } = await loadGlue(wasmDir);
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const FILES = ['armadillo.obj', 'armadillo-100k.obj', 'stanford-bunny.obj', 'fandisk.obj'];
const RATIOS = [0.1, 0.01];
const RUNS = Number(process.env.BENCH_RUNS ?? 7);
// BENCH_ENGINES=fast skips the best engine (its columns print '-') for a quicker fast-vs-theirs run.
const ENGINES = /** @type {import('../web/src/wasm/meshscope.js').SimplifyQuality[]} */ ((process.env.BENCH_ENGINES ?? 'best,fast').split(','));

await MeshoptSimplifier.ready;

if (!existsSync(models)) {
  console.log(`bench: ${models} not found; set MESHSCOPE_MODELS`);
  process.exit(0);
}


/** OBJ text of the triangles `indices` over `positions`, only the vertices they use. */
function objText(positions, indices) {
  const remap = new Int32Array(positions.length / 3).fill(-1);
  const lines = [];
  let next = 0;
  for (const v of indices) {
    if (remap[v] !== -1) continue;
    remap[v] = next++;
    lines.push(`v ${positions[3 * v]} ${positions[3 * v + 1]} ${positions[3 * v + 2]}`);
  }
  for (let t = 0; t < indices.length; t += 3) lines.push(`f ${remap[indices[t]] + 1} ${remap[indices[t + 1]] + 1} ${remap[indices[t + 2]] + 1}`);
  return lines.join('\n') + '\n';
}

const pct = (x) => (Number.isFinite(x) ? (x * 100).toFixed(3) : '-');

console.log(`Simplify, minimum of ${RUNS} warm runs — meshscope qem (best, fast) vs meshoptimizer 1.3 simplify + Prune (same input arrays, same process)`);
console.log('speed: their ms / ours (above 1: ours is faster); error: two-sided sampled surface distance to the input, % of its bbox diagonal (same code for all)');
console.log(
  [
    'file'.padEnd(20),
    'target'.padStart(6),
    'tris in'.padStart(8),
    'best'.padStart(6),
    'fast'.padStart(6),
    'theirs'.padStart(6),
    'ms best'.padStart(8),
    'fast'.padStart(6),
    'theirs'.padStart(7),
    'speed best'.padStart(11),
    'fast'.padStart(6),
    'max best'.padStart(9),
    'fast'.padStart(6),
    'theirs'.padStart(7),
    'mean best'.padStart(10),
    'fast'.padStart(6),
    'theirs'.padStart(7),
  ].join(' '),
);

for (const file of FILES) {
  const path = join(models, file);
  if (!existsSync(path)) {
    console.log(`${file.padEnd(20)} skipped: not in ${models}`);
    continue;
  }
  const ws = new Workspace();
  const id = ws.loadObj(file, readFileSync(path)).id;
  const positions = ws.positions(id);
  const indices = ws.indices(id);
  const n = indices.length / 3;
  for (const ratio of RATIOS) {
    // Ours: a level per run, `ms` the simplification alone; theirs: the same arrays, the same
    // triangle count, no error limit. Run 0 of each warms up the JIT and the allocator.
    const targetIndices = Math.round(ratio * n) * 3;
    const ms = { best: [], fast: [], theirs: [] };
    const ours = { best: null, fast: null };
    let out = null;
    for (let i = 0; i <= RUNS; i++) {
      // Interleaved, so a busy machine slows all three alike; run 0 of each warms up.
      for (const quality of ENGINES) {
        const r = ws.simplify(id, { method: 'qem', quality, target: { ratio } });
        if (i > 0) ms[quality].push(r.ms);
        if (ours[quality]) ws.purge(ours[quality].id);
        ours[quality] = r;
      }
      const t0 = performance.now();
      const [idx] = MeshoptSimplifier.simplify(indices, positions, 3, targetIndices, 1.0, ['Prune']);
      const dt = performance.now() - t0;
      if (i > 0) ms.theirs.push(dt);
      out = idx;
    }
    const theirsId = ws.loadObj(`${file} (meshoptimizer)`, Buffer.from(objText(positions, out))).id;
    const theirs = ws.surfaceDistance(id, theirsId);
    const theirsTris = out.length / 3;
    ws.purge(theirsId);
    const [mb, mf, mt] = [ms.best, ms.fast, ms.theirs].map((m) => Math.min(...m));
    // An engine left out prints '-' in its columns.
    const none = { trianglesOut: '-', error: { max: NaN, mean: NaN } };
    const [best, fast] = [ours.best ?? none, ours.fast ?? none];
    const fix = (x, d) => (Number.isFinite(x) ? x.toFixed(d) : '-');
    console.log(
      [
        file.padEnd(20),
        `${ratio * 100}%`.padStart(6),
        String(n).padStart(8),
        String(best.trianglesOut).padStart(6),
        String(fast.trianglesOut).padStart(6),
        String(theirsTris).padStart(6),
        fix(mb, 1).padStart(8),
        fix(mf, 1).padStart(6),
        mt.toFixed(1).padStart(7),
        `${Number.isFinite(mb) ? fix(mt / mb, 2) : '-'}×`.padStart(11),
        `${Number.isFinite(mf) ? fix(mt / mf, 2) : '-'}×`.padStart(6),
        pct(best.error.max).padStart(9),
        pct(fast.error.max).padStart(6),
        pct(theirs.max).padStart(7),
        pct(best.error.mean).padStart(10),
        pct(fast.error.mean).padStart(6),
        pct(theirs.mean).padStart(7),
      ].join(' '),
    );
    for (const r of Object.values(ours)) if (r) ws.purge(r.id);
  }
  ws.free();
}

// Attribute-weighted costs (issue 13): spot.obj (v/vt) at 25%, weights 0 against the defaults,
// same process, interleaved; the UV error of the outputs is scripts/uv-error.py's to measure.
if (existsSync(join(models, 'spot.obj'))) {
  const ws = new Workspace();
  const id = ws.loadObj('spot.obj', readFileSync(join(models, 'spot.obj'))).id;
  /** @type {[import('../web/src/wasm/meshscope.js').SimplifyQuality, { uv: number, normal: number } | undefined][]} */
  const cases = [['best', { uv: 0, normal: 0 }], ['best', undefined], ['fast', { uv: 0, normal: 0 }], ['fast', undefined]];
  const ms = cases.map(() => []);
  const last = cases.map(() => null);
  for (let i = 0; i <= RUNS; i++) {
    cases.forEach(([quality, attributeWeights], k) => {
      if (last[k]) ws.purge(last[k].id);
      last[k] = ws.simplify(id, { method: 'qem', quality, target: { ratio: 0.25 }, ...(attributeWeights ? { attributeWeights } : {}) });
      if (i > 0) ms[k].push(last[k].ms);
    });
  }
  cases.forEach(([quality, w], k) =>
    console.log(`spot.obj 25% ${quality} ${w ? 'weights 0      ' : 'default weights'} ${Math.min(...ms[k]).toFixed(1).padStart(7)} ms  max ${pct(last[k].error.max)} mean ${pct(last[k].error.mean)}`),
  );
  ws.free();
}
