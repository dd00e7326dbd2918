// A/B of the warm collision query between two WASM builds of the core, for a loaded machine:
// both glue directories (wasm-bindgen output, e.g. a copy of web/src/wasm made on main and this
// branch's) load into this one Node process, each builds the scene's trees once, then their
// warm queries alternate in blocks (order flipped every round). Per query: the core's `ms`
// (wall time of the traversal alone, no result assembly) and the whole JS call; per block this
// thread's CPU time (/proc/thread-self/schedstat, which moves in scheduler ticks: only its mean
// means anything). Min and 10th percentile are the unpreempted calls. Pair hash and counters
// are printed for both, so a change that must keep the pair set can be seen to.
//
// node bench/query-ab.mjs DIR_A DIR_B [ROUNDS=60] [SCENE=0] [BLOCK=10]   (0: armadillo × car,
// 1: armadillo-100k × bunny). No thresholds: numbers only.

import { loadGlue } from '../cli/glue.mjs';
import { abArgs, openScene, pairHash, summary, threadMs } from './ab.mjs';

const args = abArgs('query-ab.mjs', 60, ' [BLOCK]');
const { dirA, dirB, scene: s } = args;
const ROUNDS = args.rounds;
const BLOCK = Number(process.argv[6] ?? 10);

function open(core) {
  const { ws, a, b } = openScene(core, args);
  const r = ws.collide(a, b, { kind: 'bvtt' });
  return { query: () => ws.collide(a, b, { kind: 'bvtt' }), pairs: r.count, stats: r.stats, hash: pairHash(r.pairs) };
}

const sides = [await loadGlue(dirA), await loadGlue(dirB)].map(open);
const runs = sides.map(() => ({ core: [], call: [], cpu: [] }));
function block(k) {
  const side = sides[k];
  const c0 = threadMs();
  for (let i = 0; i < BLOCK; i++) {
    const t0 = performance.now();
    const r = side.query();
    runs[k].call.push(performance.now() - t0);
    runs[k].core.push(r.ms);
  }
  runs[k].cpu.push((threadMs() - c0) / BLOCK);
}
for (let i = 0; i < 5; i++) [0, 1].forEach(block);
for (const r of runs) for (const v of Object.values(r)) v.length = 0;
for (let i = 0; i < ROUNDS; i++) for (const k of i % 2 ? [1, 0] : [0, 1]) block(k);

const sum = runs.map((r) => ({ core: summary(r.core), call: summary(r.call), cpu: summary(r.cpu) }));
const f = (x) => `min ${x.min.toFixed(3)}, p10 ${x.p10.toFixed(3)}, median ${x.median.toFixed(3)}`;
console.log(`${s.a} × ${s.b}, ${ROUNDS} rounds of ${BLOCK} queries; A ${dirA}, B ${dirB}`);
sides.forEach((side, k) => {
  const r = sum[k];
  console.log(`  ${'AB'[k]}: pairs ${side.pairs} (hash ${side.hash}), stats ${JSON.stringify(side.stats)}`);
  console.log(`     core ${f(r.core)}; call ${f(r.call)}; thread CPU per query mean ${r.cpu.mean.toFixed(3)} ms`);
});
const q = (x, y) => (y / x).toFixed(3);
const [a, b] = sum;
console.log(`  B / A: core min ${q(a.core.min, b.core.min)}, p10 ${q(a.core.p10, b.core.p10)}, median ${q(a.core.median, b.core.median)}; call min ${q(a.call.min, b.call.min)}; thread CPU mean ${q(a.cpu.mean, b.cpu.mean)}`);
