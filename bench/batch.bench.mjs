// `meshscope batch simplify --ratio 0.1` over every model of ../shared/models: files per second
// with 1 and 2 worker threads, the two runs alternated in the same process tree (so both see
// the same machine load), the best of BENCH_RUNS (default 3) each. The wall time includes
// starting the threads and their WASM instances, as a user's run does. No thresholds.

import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, rmSync } from 'node:fs';
import { availableParallelism, tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const RUNS = Number(process.env.BENCH_RUNS ?? 3);

if (!existsSync(models)) {
  console.log(`bench: ${models} not found; set MESHSCOPE_MODELS`);
  process.exit(0);
}

const files = readdirSync(models).filter((n) => /\.(obj|stl|ply|glb|gltf|3mf)$/i.test(n)).length;

function once(jobs) {
  const out = mkdtempSync(join(tmpdir(), 'meshscope-batch-bench-'));
  const t0 = performance.now();
  const r = spawnSync(process.execPath, [join(root, 'cli', 'meshscope.mjs'), 'batch', 'simplify', models, '-o', out, '--ratio', '0.1', '--jobs', String(jobs)], { encoding: 'utf8' });
  const s = (performance.now() - t0) / 1000;
  rmSync(out, { recursive: true, force: true });
  if (r.status !== 0) throw new Error(`batch failed: ${r.stderr}`);
  const lines = r.stdout.trim().split('\n').map((l) => JSON.parse(l));
  return { s, ok: lines.filter((l) => l.status === 'ok').length, failed: lines.filter((l) => l.status === 'failed').length };
}

const best = { 1: Infinity, 2: Infinity };
let last = {};
for (let i = 0; i < RUNS; i++) {
  for (const jobs of [1, 2]) {
    last[jobs] = once(jobs);
    best[jobs] = Math.min(best[jobs], last[jobs].s);
  }
}
console.log(`batch simplify --ratio 0.1 over ${models}: ${files} files (${last[1].ok} ok, ${last[1].failed} failed), best of ${RUNS}, ${availableParallelism()} CPUs`);
for (const jobs of [1, 2]) {
  console.log(`  --jobs ${jobs}  ${best[jobs].toFixed(2)} s  ${(files / best[jobs]).toFixed(2)} files/s`);
}
console.log(`  speed-up with 2 jobs: ×${(best[1] / best[2]).toFixed(2)}`);
