// A/B of the BVH build between two WASM builds of the core, for a loaded machine: both glue
// directories (wasm-bindgen output: meshscope.js + meshscope_bg.wasm, e.g. a copy of
// web/src/wasm made on main and this branch's) load into this one Node process, and their
// builds alternate (order flipped every round), each in a fresh workspace after a warm-up.
// Per build: the core's wall `buildMs`, and this thread's CPU time for the first collide call
// minus the second (the trees, without the query), from /proc/thread-self/schedstat. That
// clock moves in scheduler ticks (4 ms here), so only its mean over many builds means anything;
// the wall min and 10th percentile are the unpreempted runs. Pair sets and box-test counts are
// printed for both, so a change that should keep the tree can be seen to.
//
// node bench/build-ab.mjs DIR_A DIR_B [ROUNDS=40] [SCENE=0]   (0: armadillo × car,
// 1: armadillo-100k × bunny). No thresholds: numbers only.

import { loadGlue } from '../cli/glue.mjs';
import { abArgs, openScene, pairHash, summary, threadMs } from './ab.mjs';

const args = abArgs('build-ab.mjs', 40);
const { dirA, dirB, scene: s } = args;
const ROUNDS = args.rounds;

function build(core) {
  const { ws, a, b } = openScene(core, args);
  const t0 = threadMs();
  const r = ws.collide(a, b, { kind: 'bvtt' });
  const t1 = threadMs();
  ws.collide(a, b, { kind: 'bvtt' });
  const t2 = threadMs();
  ws.free();
  return { cpu: t1 - t0 - (t2 - t1), wall: r.buildMs, pairs: r.count, boxTests: r.stats.boxTests, hash: pairHash(r.pairs) };
}

const cores = [await loadGlue(dirA), await loadGlue(dirB)];
for (let i = 0; i < 5; i++) cores.forEach(build);
const runs = [[], []];
for (let i = 0; i < ROUNDS; i++) for (const k of i % 2 ? [1, 0] : [0, 1]) runs[k].push(build(cores[k]));

const [a, b] = runs.map((r) => ({ wall: summary(r.map((x) => x.wall)), cpu: summary(r.map((x) => x.cpu)), first: r[0] }));
const f = (x) => `min ${x.min.toFixed(2)}, p10 ${x.p10.toFixed(2)}, median ${x.median.toFixed(2)}`;
console.log(`${s.a} × ${s.b}, ${ROUNDS} rounds; A ${dirA}, B ${dirB}`);
for (const [name, r] of Object.entries({ A: a, B: b })) {
  console.log(`  ${name}: pairs ${r.first.pairs} (hash ${r.first.hash}), box tests ${r.first.boxTests}; wall ${f(r.wall)}; thread CPU mean ${r.cpu.mean.toFixed(2)} ms`);
}
const q = (x, y) => (y / x).toFixed(3);
console.log(`  B / A: wall min ${q(a.wall.min, b.wall.min)}, p10 ${q(a.wall.p10, b.wall.p10)}, median ${q(a.wall.median, b.wall.median)}; thread CPU mean ${q(a.cpu.mean, b.cpu.mean)}`);
