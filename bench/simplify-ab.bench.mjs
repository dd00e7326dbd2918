// Fast simplify, two WASM builds of the core and meshoptimizer 1.3 (`simplify` + Prune) in one
// Node process: `AB_A=DIR AB_B=DIR node bench/simplify-ab.bench.mjs` (each DIR a copy of a
// build's web/src/wasm). Per row, after one warm-up of each, AB_RUNS (default 11) rounds of the
// three, the two builds' order swapped every round so a busy machine slows both alike. Each run is
// the process's CPU time (`process.cpuUsage`, user + system), not wall time: the machine is
// shared. Ours is timed up to its "measuring error" report, which cancels the call (the distance
// measurement is not the simplifier's). Prints the minimum of each, B / A, and meshoptimizer / each
// (above 1: ours is faster), and whether the two builds' whole (uncancelled) outputs hash the
// same (positions' bits and indices; `DIFF` when not). No thresholds: numbers only.

import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { MeshoptSimplifier } from 'meshoptimizer';
import { loadGlue } from '../cli/glue.mjs';
import { pairHash } from './ab.mjs';

const dirs = [process.env.AB_A, process.env.AB_B];
if (!dirs[0] || !dirs[1]) {
  console.log('usage: AB_A=DIR AB_B=DIR node bench/simplify-ab.bench.mjs (DIR: a copy of web/src/wasm)');
  process.exit(1);
}
const models = process.env.MESHSCOPE_MODELS ?? join(import.meta.dirname, '..', '..', 'shared', 'models');
const FILES = (process.env.AB_FILES ?? 'armadillo.obj,armadillo-100k.obj,stanford-bunny.obj,fandisk.obj').split(',');
const RATIOS = (process.env.AB_RATIOS ?? '0.1,0.01').split(',').map(Number);
const RUNS = Number(process.env.AB_RUNS ?? 11);

const builds = [await loadGlue(dirs[0]), await loadGlue(dirs[1])];
await MeshoptSimplifier.ready;

const cpuMs = (f) => {
  const c0 = process.cpuUsage();
  f();
  const c = process.cpuUsage(c0);
  return (c.user + c.system) / 1000;
};

/** FNV-1a of a whole fast simplify's output: its positions' bits, then its indices. */
function outputHash(ws, id, ratio) {
  const r = ws.simplify(id, { method: 'qem', quality: 'fast', target: { ratio } });
  const pos = ws.positions(r.id);
  const hash = pairHash([...new Uint32Array(pos.buffer, pos.byteOffset, pos.length), ...ws.indices(r.id)]);
  ws.delete(r.id);
  return hash;
}

/** Fast simplify of entry `id` to `ratio`, cancelled at its error measurement (so it throws). */
function fast(ws, id, ratio) {
  try {
    ws.simplify(id, { method: 'qem', quality: 'fast', target: { ratio } }, (stage) => stage !== 'measuring error');
  } catch {
    // The cancel.
  }
}

console.log(`fast simplify, A = ${dirs[0]}, B = ${dirs[1]}; min of ${RUNS} CPU ms each, load ${(await import('node:os')).loadavg().map((l) => l.toFixed(1)).join(' ')}`);
console.log(['file'.padEnd(20), 'target', 'A ms'.padStart(7), 'B ms'.padStart(7), 'mo ms'.padStart(7), 'B/A'.padStart(6), 'mo/A'.padStart(6), 'mo/B'.padStart(6), 'output'].join(' '));
for (const file of FILES) {
  const path = join(models, file);
  if (!existsSync(path)) {
    console.log(`${file} skipped: not in ${models} (set MESHSCOPE_MODELS)`);
    continue;
  }
  const bytes = readFileSync(path);
  const ws = builds.map((b) => new b.Workspace());
  const ids = ws.map((w) => w.loadObj(file, bytes).id);
  const positions = ws[0].positions(ids[0]);
  const indices = ws[0].indices(ids[0]);
  for (const ratio of RATIOS) {
    const target = Math.round(ratio * (indices.length / 3)) * 3;
    const ms = [[], [], []];
    for (let i = 0; i <= RUNS; i++) {
      const order = i % 2 ? [1, 0] : [0, 1];
      for (const k of order) {
        const t = cpuMs(() => fast(ws[k], ids[k], ratio));
        if (i > 0) ms[k].push(t);
      }
      const t = cpuMs(() => MeshoptSimplifier.simplify(indices, positions, 3, target, 1.0, ['Prune']));
      if (i > 0) ms[2].push(t);
    }
    const [a, b, mo] = ms.map((m) => Math.min(...m));
    const hashes = ws.map((w, k) => outputHash(w, ids[k], ratio));
    const same = hashes[0] === hashes[1] ? `same ${hashes[0]}` : `DIFF ${hashes.join(' ')}`;
    console.log(
      [file.padEnd(20), `${ratio * 100}%`.padStart(6), ...[a, b, mo].map((x) => x.toFixed(1).padStart(7)), ...[b / a, mo / a, mo / b].map((x) => x.toFixed(3).padStart(6)), same].join(' '),
    );
  }
  ws.forEach((w) => w.free());
}
console.log(`load at the end ${(await import('node:os')).loadavg().map((l) => l.toFixed(1)).join(' ')}`);
