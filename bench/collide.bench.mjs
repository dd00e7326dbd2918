// Collision: our WASM core (bvtt over SAH trees, and the 2012 classic leaf-box walk) against
// three-mesh-bvh 0.9.18 (`bvhcast` collecting every intersecting triangle pair, plain and with a
// per-triangle box cull), same Node process, same position and index arrays (copied out of our
// core), and MeshLib (native, TBB; bench/meshlib_collide.py in the venv scripts/bench-peers.mjs
// makes, else as quoted in issue 14 for this machine kind). Per scene: both trees' build, the
// first query and the warm one, for each. Ours are all measured in
// FIRST_RUNS (default 5) fresh processes (its own WASM instance each): one loads both models,
// builds both trees and queries once (the first query, what a user meets), then builds
// BENCH_RUNS more times in fresh workspaces and queries BENCH_RUNS more times on the cached
// trees; the table gives the min and median over the processes of each process's first query,
// build median and warm median. Like for like: a Node process settles at one of two query
// speeds for its whole life (README, "Collision, current"), so one process's warm median is
// one draw, and a min over processes is comparable only with a min over processes.
// three-mesh-bvh's first likewise, in its own fresh processes: min. MeshLib's fresh Python
// processes run interleaved with ours (one of each variant after each of ours) and are
// summarised the same way: on every core and on one, with B's pose given to the query as ours is
// (rigidB2A) and with B's points placed first (its faster path); the ratios take the faster
// MeshLib variant of each column unless a row says otherwise. Then classic at levels 0–12 beside
// bvtt. No thresholds: numbers only. BENCH_RUNS (default 7) sets the repeats.
//
// `node bench/collide.bench.mjs --first N` is the child: scene N, one fresh instance, prints
// JSON {buildMs, firstMs, builds, warm, warmCall, pairs, trianglesA, trianglesB, memory:
// {start, loaded, trees}} (`builds`, `warm`, `warmCall`: that process's medians);
// `--peer-first N` (with `--cull`) the same for three-mesh-bvh (first build and query only).

import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as THREE from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import { meshlibPython } from '../scripts/bench-peers.mjs';
import { SCENES } from './scenes.mjs';
import { initGlue, wasmDir } from '../cli/glue.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const RUNS = Number(process.env.BENCH_RUNS ?? 7);
const FIRST_RUNS = Number(process.env.FIRST_RUNS ?? 5);

const { glue: { Workspace }, exports: wasm } = await initGlue(wasmDir);
const memoryBytes = () => wasm.memory.buffer.byteLength;

function stats(times) {
  const s = [...times].sort((x, y) => x - y);
  return { median: s[Math.floor(s.length / 2)], min: s[0] };
}

function timeRuns(fn, runs = RUNS) {
  fn(); // warm-up: JIT, WASM tier-up, allocator growth
  const times = [];
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    fn();
    times.push(performance.now() - t0);
  }
  return stats(times);
}

const pose = (scale, move) => new THREE.Matrix4().compose(new THREE.Vector3(...move), new THREE.Quaternion(), new THREE.Vector3(scale, scale, scale));

/** File-order triangle id of each triangle of a BVH's (reordered) index, by its vertex triple. */
function originalIds(original, geometry) {
  const key = (ix, t) => `${ix[3 * t]},${ix[3 * t + 1]},${ix[3 * t + 2]}`;
  const byKey = new Map();
  for (let t = 0; t < original.length / 3; t++) byKey.set(key(original, t), t);
  const now = geometry.index.array;
  return Uint32Array.from({ length: now.length / 3 }, (_, t) => byKey.get(key(now, t)));
}

/** Every intersecting pair by bvhcast; `cull`: a box test of the two triangles first. */
function peerQuery(bvhA, bvhB, toA, cull) {
  const pairs = [];
  const box1 = new THREE.Box3();
  const box2 = new THREE.Box3();
  bvhA.bvhcast(bvhB, toA, {
    intersectsTriangles(t1, t2, i1, i2) {
      if (cull) {
        box1.setFromPoints([t1.a, t1.b, t1.c]);
        box2.setFromPoints([t2.a, t2.b, t2.c]);
        if (!box1.intersectsBox(box2)) return false;
      }
      if (t1.intersectsTriangle(t2)) pairs.push(i1, i2);
      return false;
    },
  });
  return pairs;
}

/** A fresh geometry for three-mesh-bvh (it reorders the index it is given). */
function geometry(pos, ix) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setIndex(new THREE.BufferAttribute(ix.slice(), 1));
  return g;
}

const fmt = (x) => (x === null || x === undefined ? '—' : x < 10 ? x.toFixed(2) : x.toFixed(1));
const ratio = (ours, theirs) => `${(ours / theirs).toFixed(2)}×`;

if (!existsSync(models)) {
  console.log(`bench: ${models} not found; set MESHSCOPE_MODELS`);
  process.exit(0);
}

const firstArg = process.argv.indexOf('--first');
if (firstArg > 0) {
  // The child: everything this instance does is the first time (but the warm-up at start).
  const s = SCENES[Number(process.argv[firstArg + 1])];
  const start = memoryBytes();
  const ws = new Workspace();
  const a = ws.loadObj(s.a, readFileSync(join(models, s.a))).id;
  const b = ws.loadObj(s.b, readFileSync(join(models, s.b))).id;
  ws.update(b, { placement: { position: s.move, rotation: [0, 0, 0], scale: s.scale } });
  const loaded = memoryBytes();
  const r = ws.collide(a, b, { kind: 'bvtt' });
  const trianglesA = ws.indices(a).length / 3;
  const trianglesB = ws.indices(b).length / 3;
  const trees = memoryBytes();
  const bytesA = readFileSync(join(models, s.a));
  const bytesB = readFileSync(join(models, s.b));
  const builds = [];
  for (let i = 0; i < RUNS; i++) {
    const w = new Workspace();
    const x = w.loadObj(s.a, bytesA).id;
    const y = w.loadObj(s.b, bytesB).id;
    w.update(y, { placement: { position: s.move, rotation: [0, 0, 0], scale: s.scale } });
    builds.push(w.collide(x, y, { kind: 'bvtt' }).buildMs);
    w.free();
  }
  const core = [];
  const calls = [];
  for (let i = 0; i < RUNS; i++) {
    const t0 = performance.now();
    core.push(ws.collide(a, b, { kind: 'bvtt' }).ms);
    calls.push(performance.now() - t0);
  }
  const med = (x) => stats(x).median;
  console.log(JSON.stringify({ buildMs: r.buildMs, firstMs: r.ms, builds: med(builds), warm: med(core), warmCall: med(calls), pairs: r.count, trianglesA, trianglesB, memory: { start, loaded, trees } }));
  process.exit(0);
}

const peerArg = process.argv.indexOf('--peer-first');
if (peerArg > 0) {
  // The peer's child: arrays from our core, then three-mesh-bvh's first build and query.
  const s = SCENES[Number(process.argv[peerArg + 1])];
  const cull = process.argv.includes('--cull');
  const ws = new Workspace();
  const a = ws.loadObj(s.a, readFileSync(join(models, s.a))).id;
  const b = ws.loadObj(s.b, readFileSync(join(models, s.b))).id;
  let t0 = performance.now();
  const bvhA = new MeshBVH(geometry(ws.positions(a), ws.indices(a)));
  const bvhB = new MeshBVH(geometry(ws.positions(b), ws.indices(b)));
  const buildMs = performance.now() - t0;
  t0 = performance.now();
  const pairs = peerQuery(bvhA, bvhB, pose(s.scale, s.move), cull).length / 2;
  console.log(JSON.stringify({ buildMs, firstMs: performance.now() - t0, pairs }));
  process.exit(0);
}

/** Fresh processes' JSON lines summarised: min and median of each figure over the processes
 * (`cpu`: MeshLib's process CPU time of each, every thread's). */
function summary(runs) {
  const over = (get) => (get(runs[0]) === undefined ? null : stats(runs.map(get)));
  const cpu = runs[0].cpu ? { builds: over((r) => r.cpu.builds), first: over((r) => r.cpu.first), warm: over((r) => r.cpu.warm) } : null;
  return { build: over((r) => r.buildMs), first: over((r) => r.firstMs), builds: over((r) => r.builds), warm: over((r) => r.warm), warmCall: over((r) => r.warmCall), cpu, count: runs.length, last: runs[runs.length - 1] };
}

/** One fresh process of this script (`args`: the child's mode and scene); its JSON line. */
const child = (args) => JSON.parse(execFileSync(process.execPath, [fileURLToPath(import.meta.url), ...args], { encoding: 'utf8' }).trim().split('\n').pop());

/** FIRST_RUNS rounds, each running every runner once in turn, so that the machine's drift
 * over the rounds (the load here moves by minutes) falls on each alike. A runner returns its
 * process's JSON, or null to be left out; the summary of each (null if none ran). */
function interleaved(runners) {
  const runs = runners.map(() => []);
  for (let k = 0; k < FIRST_RUNS; k++) {
    runners.forEach((run, r) => {
      const out = run();
      if (out) runs[r].push(out);
    });
  }
  return runs.map((r) => (r.length ? summary(r) : null));
}

/** FIRST_RUNS fresh processes of scene `i` (`mode`: the peer plain or culled). */
const firstRuns = (i, ...mode) => interleaved([() => child([...mode, String(i)])])[0];

/** MeshLib in fresh Python processes (bench/meshlib_collide.py): as shipped (TBB) and pinned
 * to one core; B's pose given to the query (rigidB2A, as our core takes it) or applied to its
 * points first. */
const MESHLIB_VARIANTS = [
  { label: 'TBB, rigidB2A', placed: false, threads: 0 },
  { label: 'TBB, B placed', placed: true, threads: 0 },
  { label: '1 thread, rigidB2A', placed: false, threads: 1 },
  { label: '1 thread, B placed', placed: true, threads: 1 },
];
const meshlib = meshlibPython();
/** @type {string | null} */ let meshlibFailed = null;

/** One fresh MeshLib process of scene `s`; null once it has failed (the bench then quotes). */
function meshlibRun(s, variant) {
  if (!meshlib.python || meshlibFailed) return null;
  const scene = { a: s.a, b: s.b, scale: s.scale, move: s.move, runs: RUNS, placed: variant.placed, threads: variant.threads };
  try {
    const out = execFileSync(meshlib.python, [join(root, 'bench', 'meshlib_collide.py'), models, JSON.stringify(scene)], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
    return JSON.parse(out.trim().split('\n').pop());
  } catch (e) {
    meshlibFailed = `MeshLib (${variant.label}) failed: ${String(e?.stderr || e?.message || e).trim().split('\n').pop()}`;
    return null;
  }
}

console.log(`\nCollision (ms). Query = all intersecting triangle pairs; build = both trees. Ours: ${FIRST_RUNS} fresh processes, each loading, building and querying once (first), then ${RUNS} builds in fresh workspaces and ${RUNS} warm queries; the columns are the min over the processes of the first query, of each process's build median and of its warm median (medians over the processes beside). three-mesh-bvh: build and warm in this process (median of ${RUNS}), first the min of ${FIRST_RUNS} fresh processes. MeshLib: ${meshlib.python ? `like ours, over ${FIRST_RUNS} fresh Python processes of each variant run in turn with ours (${meshlib.python})` : `issue 14's quoted figures (${meshlib.why})`}.`);
for (const [index, s] of SCENES.entries()) {
  const pa = join(models, s.a);
  const pb = join(models, s.b);
  if (!existsSync(pa) || !existsSync(pb)) {
    console.log(`${s.a} × ${s.b}: missing, skipped`);
    continue;
  }
  const bytesA = readFileSync(pa);
  const bytesB = readFileSync(pb);
  const matrix = pose(s.scale, s.move);
  const load = () => {
    const ws = new Workspace();
    const a = ws.loadObj(s.a, bytesA).id;
    const b = ws.loadObj(s.b, bytesB).id;
    ws.update(b, { placement: { position: s.move, rotation: [0, 0, 0], scale: s.scale } });
    return { ws, a, b };
  };

  // Ours: the pairs and arrays here; every timing from fresh processes (below).
  const { ws, a, b } = load();
  const first = ws.collide(a, b, { kind: 'bvtt' });

  // three-mesh-bvh on the same arrays.
  const positionsA = ws.positions(a);
  const positionsB = ws.positions(b);
  const indicesA = ws.indices(a);
  const indicesB = ws.indices(b);
  /** @type {MeshBVH} */ let bvhA;
  /** @type {MeshBVH} */ let bvhB;
  const peerBuild = timeRuns(() => {
    bvhA = new MeshBVH(geometry(positionsA, indicesA));
    bvhB = new MeshBVH(geometry(positionsB, indicesB));
  });
  let plain = [];
  let culled = [];
  const peerPlain = timeRuns(() => (plain = peerQuery(bvhA, bvhB, matrix, false)));
  const peerCulled = timeRuns(() => (culled = peerQuery(bvhA, bvhB, matrix, true)));

  // Same set? Map the peer's reordered triangle ids back to file order (outside the timing).
  const idsA = originalIds(indicesA, bvhA.geometry);
  const idsB = originalIds(indicesB, bvhB.geometry);
  const asSet = (p) => new Set(Array.from({ length: p.length / 2 }, (_, k) => `${idsA[p[2 * k]]},${idsB[p[2 * k + 1]]}`));
  const oursSet = new Set(Array.from({ length: first.pairs.length / 2 }, (_, k) => `${first.pairs[2 * k]},${first.pairs[2 * k + 1]}`));
  const peerSet = asSet(plain);
  const same = oursSet.size === peerSet.size && [...oursSet].every((k) => peerSet.has(k));
  const best = Math.min(peerPlain.median, peerCulled.median);

  const [fresh1, ...meshlibRuns] = interleaved([() => child(['--first', String(index)]), ...MESHLIB_VARIANTS.map((v) => () => meshlibRun(s, v))]);
  const peerPlainFirst = firstRuns(index, '--peer-first').first.min;
  const peerCulledFirst = firstRuns(index, '--cull', '--peer-first').first.min;
  const m = s.meshlib;
  const nA = fresh1.last.trianglesA;
  const nB = fresh1.last.trianglesB;
  const perTri = (bytes) => (bytes / (nA + nB)).toFixed(0);
  const mem = fresh1.last.memory;

  // MeshLib's face ids are file order, as ours are.
  const measured = MESHLIB_VARIANTS.map((v, k) => ({ ...v, m: meshlibRuns[k] })).filter((v) => v.m);
  const meshlibSets = measured.map(({ label, m }) => {
    const list = m.last.pairList;
    return { label, count: list.length, same: list.length === oursSet.size && list.every(([x, y]) => oursSet.has(`${x},${y}`)) };
  });
  const meshlibNote = !measured.length ? ''
    : meshlibSets.every((v) => v.same) ? `; MeshLib ${meshlibSets[0].count} in every variant, the same set as ours`
    : `; MeshLib ${meshlibSets.map((v) => `${v.label} ${v.count}${v.same ? '' : ' (SET DIFFERS)'}`).join(', ')}`;
  console.log(`\n${s.a} (${nA} triangles) × ${s.b} (${nB}) (B ×${s.scale}, moved ${s.move.join(', ')}): ours ${first.count} pairs (reference ${s.want}${first.count === s.want ? ', ok' : ', MISMATCH'}); three-mesh-bvh ${plain.length / 2} / ${culled.length / 2}${same ? ' — the same set' : ' — sets differ'}${meshlibNote}`);
  const row = (name, build, firstQ, warm, note = '') =>
    console.log('  ' + name.padEnd(34) + fmt(build).padStart(9) + fmt(firstQ).padStart(9) + fmt(warm).padStart(9) + (note ? '   ' + note : ''));
  console.log('  '.padEnd(36) + 'build'.padStart(9) + 'first'.padStart(9) + 'warm'.padStart(9));
  const f = fresh1;
  row('meshscope bvtt (WASM, core clock)', f.builds.min, f.first.min, f.warm.min,
    `build ${((nA + nB) / f.builds.min / 1e3).toFixed(1)} M triangles/s; medians over ${FIRST_RUNS} processes: build ${fmt(f.builds.median)}, first ${fmt(f.first.median)}, warm ${fmt(f.warm.median)}; a process's first build min / median ${fmt(f.build.min)} / ${fmt(f.build.median)}`);
  row('meshscope bvtt (WASM, JS call)', null, null, f.warmCall.min, `median over processes ${fmt(f.warmCall.median)}`);
  row('three-mesh-bvh bvhcast', peerBuild.median, peerPlainFirst, peerPlain.median);
  row('three-mesh-bvh bvhcast + box cull', peerBuild.median, peerCulledFirst, peerCulled.median);
  const peerRatios = `ours / three-mesh-bvh best (our medians over processes, theirs in this process): build ${ratio(f.builds.median, peerBuild.median)}, warm ${ratio(f.warmCall.median, best)}`;
  if (measured.length) {
    for (const { label, m: g } of measured) {
      row(`MeshLib (${label})`, g.builds.min, g.first.min, g.warm.min,
        `medians over ${g.count} processes: build ${fmt(g.builds.median)}, first ${fmt(g.first.median)}, warm ${fmt(g.warm.median)}; CPU (every thread) min ${fmt(g.cpu.builds.min)} / ${fmt(g.cpu.first.min)} / ${fmt(g.cpu.warm.min)}; ${g.last.threads} thread${g.last.threads > 1 ? 's' : ''}; a process's first build min ${fmt(g.build.min)}`);
    }
    // Both placements build the same trees, so a build's ratio takes the faster of the two.
    const tbb = measured.filter((v) => v.threads === 0);
    const one = measured.filter((v) => v.threads === 1);
    const against = (key, ours, list, name) => {
      if (!list.length) return `— ${name}`;
      const v = list.reduce((x, y) => (y.m[key].min < x.m[key].min ? y : x));
      return `${ratio(ours, v.m[key].min)} ${name ?? `(${v.label})`}`;
    };
    const each = (key, ours) => tbb.map((v) => `${ratio(ours, v.m[key].min)} ${v.placed ? 'placed' : 'rigidB2A'}`).join(', ');
    console.log(`  ours / MeshLib measured in this run (mins; queries against its faster TBB variant): build ${against('builds', f.builds.min, tbb, 'TBB')}, ${against('builds', f.builds.min, one, 'one thread')}; first ${against('first', f.first.min, tbb)} [${each('first', f.first.min)}]; warm ${against('warm', f.warm.min, tbb)} [${each('warm', f.warm.min)}]; ${peerRatios}`);
    if (meshlibFailed) console.log(`  (${meshlibFailed}: the rows above count only the processes before it)`);
  } else {
    row('MeshLib (native, quoted)', m.build, m.first, m.warm, `issue 14's figures from another day, not this run: ${meshlibFailed ?? meshlib.why}`);
    console.log(`  ours / MeshLib (mins): build ${ratio(f.builds.min, m.build)}, first ${ratio(f.first.min, m.first)}, warm ${ratio(f.warm.min, m.warm)}; ${peerRatios}`);
  }
  console.log(`  WASM memory in the fresh process: ${perTri(mem.loaded - mem.start)} bytes per triangle after loading both, ${perTri(mem.trees - mem.start)} with both trees (${perTri(mem.trees)} with the instance's start)`);

  // The 2012 table: classic at levels 0–12 beside bvtt; a level whose exact-test estimate
  // would take over ~2 s is skipped.
  const t0 = performance.now();
  const levels = ws.collideLevels(a, b, { maxLevels: 12 }, null);
  const byKey = new Map(levels.rows.filter((r) => r.levels !== null).map((r) => [`${r.split}${r.levels}`, r]));
  console.log(`  classic level tree (shrunk boxes), best query ms per level; bvtt ${fmt(levels.rows[0].ms)} ms; skipped (—) when the estimate passes ${levels.limit.toExponential(1)} exact tests`);
  console.log('  levels  '.padEnd(10) + [...Array(13).keys()].map((l) => String(l).padStart(7)).join(''));
  for (const split of ['fixed', 'varying']) {
    const row = [...Array(13).keys()].map((l) => {
      const r = byKey.get(`${split}${l}`);
      return (r && !r.skipped ? fmt(r.ms) : '—').padStart(7);
    });
    console.log(`  ${split.padEnd(8)}` + row.join(''));
  }
  const wrong = levels.rows.filter((r) => !r.skipped && r.count !== s.want);
  console.log(`  (every timed level found ${wrong.length === 0 ? s.want : 'DIFFERENT counts: ' + wrong.map((r) => `${r.split}${r.levels}=${r.count}`).join(' ')} pairs; table took ${((performance.now() - t0) / 1e3).toFixed(1)} s)`);
  ws.free();
}
