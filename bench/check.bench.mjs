// Self-intersections: our WASM core's exact query on the shared models — the first call in a
// fresh Node process (tree build apart; the WASM code still in V8's baseline tier) and the warm
// query (min and median of BENCH_RUNS calls, tree cached) — beside a same-process peer:
// three-mesh-bvh 0.9.18 `bvhcast` of the mesh against itself with a triangle-box cull, skipping
// pairs that share a vertex index and counting `Triangle.intersectsTriangle` (floating point, and
// a simpler neighbour rule, so its count need not equal ours: it is a timing reference only).
// The published figures of native libraries are printed beside them. No thresholds: numbers only.

import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as THREE from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import { loadGlue, wasmDir } from '../cli/glue.mjs';

const here = fileURLToPath(import.meta.url);
const root = join(dirname(here), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const RUNS = Number(process.env.BENCH_RUNS ?? 15);
const BLOCK = 5;
const WARMUP_MS = Number(process.env.BENCH_WARMUP_MS ?? 1000);

const { Workspace } = await loadGlue(wasmDir);

const MODELS = ['armadillo.obj', 'armadillo-100k.obj', 'stanford-bunny.obj', 'fandisk.obj', 'spot.obj', 'car-infiniti-q50.obj'];

/** Published or measured-here figures of native libraries (from issue 17). */
const QUOTED = [
  'MeshLib findSelfCollidingTriangles, native, 2 cores (measured here): 49 ms for a 100k scan, 76 ms for 124k',
  'trueform, 16 threads (published): 18 ms for 142k',
  "CGAL's shipped check (published): 1.2 s for 703k",
  'libigl exact (published): about 1 s for 142k',
];

function load(name) {
  const ws = new Workspace();
  const id = ws.loadObj(name, readFileSync(join(models, name))).id;
  return { ws, id };
}

// A child run: the first query of a fresh process on one model, as one JSON line.
if (process.argv[2] === '--first') {
  const { ws, id } = load(process.argv[3]);
  const r = ws.selfIntersections(id);
  process.stdout.write(JSON.stringify({ ms: r.ms, buildMs: r.buildMs, count: r.count }) + '\n');
  process.exit(0);
}

function stats(times) {
  const s = [...times].sort((x, y) => x - y);
  return { median: s[Math.floor(s.length / 2)], min: s[0] };
}

/** three-mesh-bvh against itself: non-neighbour pairs (no shared vertex index) that intersect. */
function peerSelf(bvh, index) {
  let count = 0;
  const box1 = new THREE.Box3();
  const box2 = new THREE.Box3();
  const identity = new THREE.Matrix4();
  bvh.bvhcast(bvh, identity, {
    intersectsTriangles(t1, t2, i1, i2) {
      if (i1 >= i2) return false;
      const a = 3 * i1;
      const b = 3 * i2;
      for (let u = 0; u < 3; u++) for (let v = 0; v < 3; v++) if (index[a + u] === index[b + v]) return false;
      box1.setFromPoints([t1.a, t1.b, t1.c]);
      box2.setFromPoints([t2.a, t2.b, t2.c]);
      if (!box1.intersectsBox(box2)) return false;
      if (t1.intersectsTriangle(t2)) count++;
      return false;
    },
  });
  return count;
}

const fmt = (x) => (x < 10 ? x.toFixed(2) : x.toFixed(1));

if (!existsSync(models)) {
  console.log(`bench: ${models} not found; set MESHSCOPE_MODELS`);
  process.exit(0);
}

console.log(`\nSelf-intersections (ms). First: one call in a fresh process; warm: ${RUNS} calls after a warm-up of ${WARMUP_MS} ms, tree cached (min / median; cpu min: process CPU time per call, the best of ${RUNS} blocks of ${BLOCK}).`);
console.log(`load average: ${loadavg().map((x) => x.toFixed(2)).join(' ')}`);
console.log(
  'model'.padEnd(24),
  'triangles'.padStart(10),
  'pairs'.padStart(7),
  'build'.padStart(8),
  'first'.padStart(8),
  'warm min'.padStart(9),
  'median'.padStart(8),
  'cpu min'.padStart(8),
  '| three-mesh-bvh'.padStart(16),
  'pairs'.padStart(7),
  'ours/peer'.padStart(10),
);
for (const name of MODELS) {
  if (!existsSync(join(models, name))) {
    console.log(`${name}: missing, skipped`);
    continue;
  }
  const child = spawnSync(process.execPath, [here, '--first', name], { encoding: 'utf8' });
  const first = JSON.parse(child.stdout);
  const { ws, id } = load(name);
  const r0 = ws.selfIntersections(id); // tree build
  // V8 swaps a WASM function to its optimised code only between calls, and compiles it in the
  // background: the first dozen or so calls can still run baseline code. Warm means both the tree
  // cached and the code optimised, so call until WARMUP_MS have passed (and at least RUNS times).
  for (let i = 0, t0 = performance.now(); i < RUNS || performance.now() - t0 < WARMUP_MS; i++) ws.selfIntersections(id);
  const warm = [];
  for (let i = 0; i < RUNS; i++) warm.push(ws.selfIntersections(id).ms);
  const ours = stats(warm);
  // The same query in process CPU time (blocks of BLOCK calls): on a machine shared with other
  // builds, wall time counts the waits for a core, CPU time does not.
  const cpu = [];
  for (let i = 0; i < RUNS; i++) {
    const c0 = process.cpuUsage();
    for (let k = 0; k < BLOCK; k++) ws.selfIntersections(id);
    const c = process.cpuUsage(c0);
    cpu.push((c.user + c.system) / 1000 / BLOCK);
  }
  const oursCpu = stats(cpu);
  // The peer on the same arrays.
  const positions = ws.positions(id);
  const index = ws.indices(id);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.setIndex(new THREE.BufferAttribute(index.slice(), 1));
  const bvh = new MeshBVH(g);
  const reordered = bvh.geometry.index.array;
  let peerCount = peerSelf(bvh, reordered);
  const peerTimes = [];
  for (let i = 0; i < Math.max(3, Math.ceil(RUNS / 3)); i++) {
    const t0 = performance.now();
    peerCount = peerSelf(bvh, reordered);
    peerTimes.push(performance.now() - t0);
  }
  const peer = stats(peerTimes);
  console.log(
    name.padEnd(24),
    String(index.length / 3).padStart(10),
    String(r0.count).padStart(7),
    fmt(first.buildMs).padStart(8),
    fmt(first.ms).padStart(8),
    fmt(ours.min).padStart(9),
    fmt(ours.median).padStart(8),
    fmt(oursCpu.min).padStart(8),
    `| ${fmt(peer.median)}`.padStart(16),
    String(peerCount).padStart(7),
    `${(ours.median / peer.median).toFixed(2)}×`.padStart(10),
  );
  ws.free();
}
console.log('\nNative figures of other libraries, beside ours (single thread, WASM, this machine):');
for (const q of QUOTED) console.log(`  ${q}`);
