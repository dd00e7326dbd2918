// OBJ load: our WASM core (parse, merge identical points, topology, stats) against three.js's
// OBJLoader (parse to non-indexed buffers, nothing measured), same process, same files.
// Prints medians and our time as a ratio of the peer's. No thresholds: numbers only.

import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { loadGlue, wasmDir } from '../cli/glue.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const FILES = ['armadillo-100k.obj', 'stanford-bunny.obj', 'armadillo.obj', 'car.obj'];
const RUNS = Number(process.env.BENCH_RUNS ?? 7);

const { Workspace } = await loadGlue(wasmDir);

function median(fn) {
  fn(); // warm-up: JIT, WASM tier-up, allocator growth
  const times = [];
  for (let i = 0; i < RUNS; i++) {
    const t0 = performance.now();
    fn();
    times.push(performance.now() - t0);
  }
  times.sort((a, b) => a - b);
  return times[Math.floor(times.length / 2)];
}

if (!existsSync(models)) {
  console.log(`bench: ${models} not found; set MESHSCOPE_MODELS`);
  process.exit(0);
}

/** A closed torus of about `triangles` triangles (nu × nv quads, two triangles each), as text. */
function torus(triangles) {
  const nv = Math.max(3, Math.round(Math.sqrt(triangles / 4)));
  const nu = Math.max(3, Math.floor(triangles / (2 * nv)));
  const lines = [];
  for (let i = 0; i < nu; i++) {
    const u = (i / nu) * 2 * Math.PI;
    for (let j = 0; j < nv; j++) {
      const v = (j / nv) * 2 * Math.PI;
      const r = 2 + 0.6 * Math.cos(v);
      lines.push(`v ${(r * Math.cos(u)).toFixed(6)} ${(r * Math.sin(u)).toFixed(6)} ${(0.6 * Math.sin(v)).toFixed(6)}`);
    }
  }
  const id = (i, j) => (i % nu) * nv + (j % nv) + 1;
  for (let i = 0; i < nu; i++) {
    for (let j = 0; j < nv; j++) {
      const [a, b, c, d] = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
      lines.push(`f ${a} ${b} ${c}`, `f ${a} ${c} ${d}`);
    }
  }
  return lines.join('\n') + '\n';
}

/** Triangle count of a loaded entry, whichever stats accessor this build has. */
function triangleCount(ws, id) {
  return typeof ws.info === 'function' ? ws.info(id).stats.triangles : ws.stats(id).triangles;
}

console.log(`OBJ load, median of ${RUNS} runs (ms) — meshscope: bytes → welded mesh + stats; three.js OBJLoader: text → buffers`);
console.log('file'.padEnd(22), 'triangles'.padStart(10), 'meshscope'.padStart(11), 'OBJLoader'.padStart(11), 'ratio'.padStart(8));
// Real models, then generated closed tori of 1M and 4M triangles (made here, never committed),
// so the trend at scale is visible. BENCH_TORI=0 skips the tori.
const cases = FILES.map((file) => ({ file, path: join(models, file) }))
  .filter((c) => existsSync(c.path))
  .map((c) => ({ file: c.file, bytes: () => readFileSync(c.path) }));
if (process.env.BENCH_TORI !== '0') {
  for (const [label, n] of /** @type {[string, number][]} */ ([['torus-1M (generated)', 1_000_000], ['torus-4M (generated)', 4_000_000]])) {
    cases.push({ file: label, bytes: () => Buffer.from(torus(n)) });
  }
}
for (const c of cases) {
  const file = c.file;
  const bytes = c.bytes();
  const text = bytes.toString('utf8');
  let triangles = 0;
  const ours = median(() => {
    const ws = new Workspace();
    const id = ws.loadObj(file, bytes).id;
    triangles = triangleCount(ws, id);
    ws.free();
  });
  const loader = new OBJLoader();
  const peer = median(() => loader.parse(text));
  console.log(
    file.padEnd(22),
    String(triangles).padStart(10),
    ours.toFixed(1).padStart(11),
    peer.toFixed(1).padStart(11),
    `${(ours / peer).toFixed(2)}×`.padStart(8),
    `${(bytes.length / 1e6 / (ours / 1e3)).toFixed(0)} MB/s`.padStart(10),
  );
}

// End to end, as a CLI user waits: `meshscope stats` on the generated 1M torus in a fresh Node
// process (start-up, file read, copy into WASM, parse, weld, topology, stats, JSON out), against
// OBJLoader's in-process parse of the same text (what the 0.33× goal compares with),
// and a one-triangle `stats` for the start-up alone. Minimum of E2E_RUNS runs each.
if (process.env.BENCH_TORI !== '0') {
  const { spawnSync } = await import('node:child_process');
  const { mkdtempSync, rmSync, writeFileSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const runs = Number(process.env.E2E_RUNS ?? 3);
  const dir = mkdtempSync(join(tmpdir(), 'meshscope-load-'));
  const big = join(dir, 'torus-1M.obj');
  const tiny = join(dir, 'tiny.obj');
  const text = torus(1_000_000);
  writeFileSync(big, text);
  writeFileSync(tiny, 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n');
  const cli = join(root, 'cli', 'meshscope.mjs');
  const wall = (file) => {
    let best = Infinity;
    for (let i = 0; i < runs; i++) {
      const t0 = performance.now();
      const r = spawnSync(process.execPath, [cli, 'stats', file], { stdio: ['ignore', 'ignore', 'inherit'] });
      if (r.status !== 0) throw new Error(`meshscope stats ${file} failed`);
      best = Math.min(best, performance.now() - t0);
    }
    return best;
  };
  const ours = wall(big);
  const start = wall(tiny);
  const loader = new OBJLoader();
  loader.parse(text);
  let peer = Infinity;
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    loader.parse(text);
    peer = Math.min(peer, performance.now() - t0);
  }
  rmSync(dir, { recursive: true, force: true });
  console.log(`\nmeshscope stats end to end, torus 1M, min of ${runs} (ms): ${ours.toFixed(0)} (one-triangle file: ${start.toFixed(0)}, beyond start-up: ${(ours - start).toFixed(0)})`);
  console.log(`OBJLoader parse of the same text, in process: ${peer.toFixed(0)} ms → ratio ${(ours / peer).toFixed(2)}× (${((ours - start) / peer).toFixed(2)}× beyond start-up)`);
}
