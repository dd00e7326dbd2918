// Threads in the browser: the same operations on the threaded core (the isolated page, a pool of
// navigator.hardwareConcurrency workers) and on the plain one (the same page served without
// COOP/COEP, so one thread), in one run, alternating, min of N. Per scene: both trees (a fresh
// load each round, the build the first query makes), the first and the warm query, the sampled
// volume at side / 128 (tree cached) and the bounds levels 0–10 (box and sphere trees and
// their coverage; a fresh load each round). `node bench/threads.bench.mjs` after `npm run
// build`; BENCH_ROUNDS (default 5), BENCH_PORT (default 4226). Numbers only, no thresholds.

import { chromium } from '@playwright/test';
import { spawn } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { withoutIsolation } from '../tests/no-isolation.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const PORT = Number(process.env.BENCH_PORT ?? 4226);
const ROUNDS = Number(process.env.BENCH_ROUNDS ?? 5);
// The bench scenes of `npm run bench` (bench/collide.bench.mjs): B scaled about its origin, moved.
const SCENES = [
  { a: 'armadillo.obj', b: 'car.obj', scale: 0.02, position: [0, -0.3, 0], pairs: 1220 },
  { a: 'armadillo-100k.obj', b: 'stanford-bunny.obj', scale: 400, position: [0, 20, 0], pairs: 2548 },
];

async function page(browser, isolated) {
  const p = await browser.newPage();
  if (!isolated) await withoutIsolation(p);
  await p.goto(`http://localhost:${PORT}/?scene=empty`);
  await p.waitForSelector('body[data-ready="true"]');
  const threads = await p.evaluate(() => window.meshscope.app.core.call('memory', {}).then((m) => m.threads));
  return { p, threads };
}

/** One round of every operation on one scene, in the page: ms figures. */
function round(p, scene) {
  return p.evaluate(async ({ scene }) => {
    const core = window.meshscope.app.core;
    const files = window.__bench;
    const ident = { position: [0, 0, 0], rotation: [0, 0, 0], scale: 1 };
    const load = (name, placement) => core.call('load', { name, bytes: files[name].slice().buffer, materials: [], placement });
    const drop = async (id) => {
      await core.call('delete', { id });
      await core.call('purge', { id });
    };
    const a = (await load(scene.a, ident)).info.id;
    const b = (await load(scene.b, { position: scene.position, rotation: [0, 0, 0], scale: scene.scale })).info.id;
    const first = await core.call('collide', { a, b, method: { kind: 'bvtt' } });
    let warm = Infinity;
    for (let i = 0; i < 5; i++) warm = Math.min(warm, (await core.call('collide', { a, b, method: { kind: 'bvtt' } })).report.ms);
    const box = await core.call('placedBox', { id: a });
    const side = Math.max(...box.max.map((v, i) => v - box.min[i]));
    let t0 = performance.now();
    const conv = await core.call('boundsConvergence', { id: a, steps: [side / 128] });
    const volume = performance.now() - t0;
    t0 = performance.now();
    await core.call('bounds', { id: a, options: { levels: 10 }, all: false });
    const bounds = performance.now() - t0;
    await drop(a);
    await drop(b);
    return { build: first.report.buildMs, built: first.report.built, first: first.report.ms, warm, volume, bounds, pairs: first.report.count, points: conv.points[0].volume };
  }, { scene });
}

if (!existsSync(join(root, 'dist', 'index.html'))) throw new Error('no dist/: run npm run build first');
const server = spawn(process.execPath, [join(root, 'node_modules', 'vite', 'bin', 'vite.js'), 'preview', '--port', String(PORT), '--strictPort', '--bypass-lock'], { cwd: root, stdio: 'ignore' });
try {
  await new Promise((r) => setTimeout(r, 1500));
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
  const threaded = await page(browser, true);
  const plain = await page(browser, false);
  console.log(`threaded page: ${threaded.threads} threads; plain page: ${plain.threads}; load average ${loadavg().map((x) => x.toFixed(1)).join(' ')}`);
  const bytes = Object.fromEntries(SCENES.flatMap((s) => [s.a, s.b]).map((f) => [f, [...readFileSync(join(models, f))]]));
  for (const { p } of [threaded, plain]) {
    await p.evaluate((b) => {
      window.__bench = Object.fromEntries(Object.entries(b).map(([k, v]) => [k, new Uint8Array(v)]));
    }, bytes);
  }
  const OPS = ['build', 'first', 'warm', 'volume', 'bounds'];
  console.log('scene                              op       plain ms  threads ms  speed-up');
  for (const scene of SCENES) {
    const best = { plain: {}, threaded: {} };
    for (let r = 0; r < ROUNDS; r++) {
      /** @type {[string, { p: import('playwright').Page }][]} */
      const order = r % 2 ? [['plain', plain], ['threaded', threaded]] : [['threaded', threaded], ['plain', plain]];
      for (const [name, { p }] of order) {
        const x = await round(p, scene);
        if (x.pairs !== scene.pairs || x.built !== 2) throw new Error(`${name}: ${x.pairs} pairs, ${x.built} trees built (want ${scene.pairs}, 2)`);
        for (const op of OPS) best[name][op] = Math.min(best[name][op] ?? Infinity, x[op]);
        best[name].points ??= x.points;
        if (best[name].points !== x.points) throw new Error('the sampled volume changed between rounds');
      }
    }
    if (best.plain.points !== best.threaded.points) throw new Error('plain and threaded sampled volumes differ');
    for (const op of OPS) {
      const [s, t] = [best.plain[op], best.threaded[op]];
      console.log(`${`${scene.a} × ${scene.b}`.padEnd(34)} ${op.padEnd(7)} ${s.toFixed(1).padStart(9)} ${t.toFixed(1).padStart(11)} ${`${(s / t).toFixed(2)}×`.padStart(9)}`);
    }
  }
  console.log(`load average ${loadavg().map((x) => x.toFixed(1)).join(' ')}`);
  await browser.close();
} finally {
  server.kill();
}
