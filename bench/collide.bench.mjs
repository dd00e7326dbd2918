// Collision: our WASM core (bvtt over SAH trees, and the 2012 classic leaf-box walk) against
// three-mesh-bvh 0.9.18 (`bvhcast` collecting every intersecting triangle pair, plain and with a
// per-triangle box cull), same Node process, same position and index arrays (copied out of our
// core). Prints medians, the pair counts (ours must be the reference count) and our time as a
// ratio of theirs; then classic at levels 0–12, fixed and varying split, beside bvtt. No
// thresholds: numbers only. BENCH_RUNS (default 7) sets the repeats.

import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as THREE from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import { initSync, setPanicLogging, Workspace } from '../web/src/wasm/meshscope.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const RUNS = Number(process.env.BENCH_RUNS ?? 7);

initSync({ module: readFileSync(join(root, 'web', 'src', 'wasm', 'meshscope_bg.wasm')) });
setPanicLogging(false);

/** B scaled about its origin, then moved (the issue's scenes); MeshLib/FCL quoted from issue 8. */
const SCENES = [
  { a: 'armadillo.obj', b: 'car.obj', scale: 0.02, move: [0, -0.3, 0], want: 1220, quoted: 'MeshLib 2.5–2.8 / 22, FCL 6.1 / 90 (native)' },
  { a: 'armadillo-100k.obj', b: 'stanford-bunny.obj', scale: 400, move: [0, 20, 0], want: 2548, quoted: 'MeshLib 7.9 / 123, FCL 12.5 / 518 (native)' },
];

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

const fmt = (x) => (x === null || x === undefined ? '—' : x < 10 ? x.toFixed(2) : x.toFixed(1));
const ratio = (ours, theirs) => `${(ours / theirs).toFixed(2)}×`;

if (!existsSync(models)) {
  console.log(`bench: ${models} not found; set MESHSCOPE_MODELS`);
  process.exit(0);
}

console.log(`\nCollision, median of ${RUNS} runs (ms). Query = all intersecting triangle pairs; build = both trees.`);
for (const s of SCENES) {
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

  // Ours: build (fresh workspace each run, the core's own build clock), then queries on cached trees.
  const builds = [];
  for (let i = 0; i <= RUNS; i++) {
    const { ws, a, b } = load();
    const r = ws.collide(a, b, { kind: 'bvtt' });
    if (i > 0) builds.push(r.buildMs);
    ws.free();
  }
  const { ws, a, b } = load();
  const first = ws.collide(a, b, { kind: 'bvtt' });
  const coreMs = [];
  const ours = timeRuns(() => coreMs.push(ws.collide(a, b, { kind: 'bvtt' }).ms));
  const ourBuild = stats(builds);
  const ourCore = stats(coreMs.slice(1));

  // three-mesh-bvh on the same arrays.
  const positionsA = ws.positions(a);
  const positionsB = ws.positions(b);
  const indicesA = ws.indices(a);
  const indicesB = ws.indices(b);
  const fresh = (pos, ix) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setIndex(new THREE.BufferAttribute(ix.slice(), 1));
    return g;
  };
  let bvhA = null;
  let bvhB = null;
  const peerBuild = timeRuns(() => {
    bvhA = new MeshBVH(fresh(positionsA, indicesA));
    bvhB = new MeshBVH(fresh(positionsB, indicesB));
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

  console.log(`\n${s.a} × ${s.b} (B ×${s.scale}, moved ${s.move.join(', ')}): ours ${first.count} pairs (reference ${s.want}${first.count === s.want ? ', ok' : ', MISMATCH'}); three-mesh-bvh ${plain.length / 2} / ${culled.length / 2}${same ? ' — the same set' : ' — sets differ'}`);
  console.log('  '.padEnd(36), 'query'.padStart(9), 'build'.padStart(9));
  console.log('  meshscope bvtt (WASM, call)'.padEnd(36), fmt(ours.median).padStart(9), fmt(ourBuild.median).padStart(9));
  console.log('  meshscope bvtt (core clock)'.padEnd(36), fmt(ourCore.median).padStart(9), ''.padStart(9), `min ${fmt(ourCore.min)}`);
  console.log('  three-mesh-bvh bvhcast'.padEnd(36), fmt(peerPlain.median).padStart(9), fmt(peerBuild.median).padStart(9));
  console.log('  three-mesh-bvh bvhcast + box cull'.padEnd(36), fmt(peerCulled.median).padStart(9), fmt(peerBuild.median).padStart(9));
  console.log(`  ours / three-mesh-bvh best: query ${ratio(ours.median, best)}, build ${ratio(ourBuild.median, peerBuild.median)}   (quoted: ${s.quoted})`);

  // The 2012 table: classic at levels 0–12 beside bvtt; a level whose exact-test estimate
  // would take over ~2 s is skipped.
  const t0 = performance.now();
  const levels = ws.collideLevels(a, b, 12, null);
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
