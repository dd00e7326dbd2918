// OBJ load: our WASM core (parse, merge identical points, topology, stats) against three.js's
// OBJLoader (parse to non-indexed buffers, nothing measured), same process, same files.
// Prints medians and our time as a ratio of the peer's. No thresholds: numbers only.

import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { initSync, setPanicLogging, Workspace } from '../web/src/wasm/meshscope.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const FILES = ['armadillo-100k.obj', 'stanford-bunny.obj', 'armadillo.obj', 'car.obj'];
const RUNS = Number(process.env.BENCH_RUNS ?? 7);

initSync({ module: readFileSync(join(root, 'web', 'src', 'wasm', 'meshscope_bg.wasm')) });
setPanicLogging(false);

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

console.log(`OBJ load, median of ${RUNS} runs (ms) — meshscope: bytes → welded mesh + stats; three.js OBJLoader: text → buffers`);
console.log('file'.padEnd(22), 'triangles'.padStart(10), 'meshscope'.padStart(11), 'OBJLoader'.padStart(11), 'ratio'.padStart(8));
for (const file of FILES) {
  const path = join(models, file);
  if (!existsSync(path)) continue;
  const bytes = readFileSync(path);
  const text = bytes.toString('utf8');
  let triangles = 0;
  const ours = median(() => {
    const ws = new Workspace();
    const id = ws.loadObj(file, bytes);
    triangles = ws.stats(id).triangles;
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
  );
}
