// Load speed as a user sees it: a generated closed torus chosen in the file picker of the built
// app (vite preview, Debian's Chromium on SwiftShader), timed from choosing the file to its card
// on screen, plus the worker's WASM memory per triangle. Each size on both cores, alternating, in
// the same run: the isolated page (threaded core, a pool of navigator.hardwareConcurrency) and the
// same page served without COOP/COEP (plain core, one thread); the best of BENCH_ROUNDS (default 3)
// fresh pages per step. `npm run bench:browser` (after `npm run build`). Numbers only, no thresholds.

import { chromium } from '@playwright/test';
import { spawn } from 'node:child_process';
import { rmSync, writeFileSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { withoutIsolation } from '../tests/no-isolation.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const PORT = Number(process.env.MESHSCOPE_PW_PORT ?? 4179);
const SIZES = (process.env.BENCH_TRIANGLES ?? '250000,1000000,4000000').split(',').map(Number);
const ROUNDS = Number(process.env.BENCH_ROUNDS ?? 3);
// Another build to time (a peer's `dist`, e.g. main's copied aside): `BENCH_DIST=/path/to/dist`.
const DIST = process.env.BENCH_DIST ? ['--outDir', process.env.BENCH_DIST] : [];

function torus(triangles) {
  const nv = Math.max(3, Math.round(Math.sqrt(triangles / 4)));
  const nu = Math.max(3, Math.floor(triangles / (2 * nv)));
  const parts = [];
  for (let i = 0; i < nu; i++) {
    const u = (i / nu) * 2 * Math.PI;
    for (let j = 0; j < nv; j++) {
      const v = (j / nv) * 2 * Math.PI;
      const r = 2 + 0.6 * Math.cos(v);
      parts.push(`v ${(r * Math.cos(u)).toFixed(6)} ${(r * Math.sin(u)).toFixed(6)} ${(0.6 * Math.sin(v)).toFixed(6)}\n`);
    }
  }
  const id = (i, j) => (i % nu) * nv + (j % nv) + 1;
  for (let i = 0; i < nu; i++) {
    for (let j = 0; j < nv; j++) {
      const [a, b, c, d] = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
      parts.push(`f ${a} ${b} ${c}\nf ${a} ${c} ${d}\n`);
    }
  }
  return { text: Buffer.from(parts.join('')), triangles: 2 * nu * nv };
}

/** Marks in the page for one load: the pick (the input's change event), the worker call's
 * start and end, the first and
 * last progress message of each core stage (the worker posts one at every new stage), and the
 * card's appearance. The app's calls are wrapped, not changed. */
function instrument(n) {
  const input = document.querySelector('#file-input');
  const { app } = window.meshscope;
  const core = app.core;
  const marks = (window.benchMarks = /** @type {any} */ ({ stages: {}, ends: {} }));
  input.addEventListener('change', () => (marks.pick = performance.now()), { capture: true });
  const call = core.call.bind(core);
  core.call = (method, args, options = {}) => {
    if (method !== 'load') return call(method, args, options);
    marks.callStart = performance.now();
    const onProgress = options.onProgress;
    const wrapped = {
      ...options,
      onProgress: (stage, fraction) => {
        marks.stages[stage] ??= performance.now();
        marks.ends[stage] = performance.now();
        onProgress?.(stage, fraction);
      },
    };
    return call(method, args, wrapped).then((r) => {
      marks.callEnd = performance.now();
      return r;
    });
  };
  new MutationObserver((_, observer) => {
    if (document.querySelector(`.card.model[data-triangles="${n}"]`)) {
      marks.card = performance.now();
      observer.disconnect();
    }
  }).observe(document.body, { childList: true, subtree: true, attributes: true });
}

/** The steps of one load from its marks, ms, plus the page's clock origin (to place the pick
 * and the card on the driver's clock). */
function steps() {
  const m = window.benchMarks;
  const s = m.stages;
  const at = (stage, fallback) => s[stage] ?? fallback;
  const parsing = at('parsing', m.callStart);
  const indexing = at('indexing', m.callEnd);
  const measuring = at('measuring', indexing);
  const measured = m.ends.measuring ?? measuring;
  // A stage ends with its `fraction 1` message (always posted); the draw buffers follow.
  return {
    read: m.callStart - m.pick,
    in: parsing - m.callStart,
    parse: indexing - parsing,
    mesh: measuring - indexing,
    stats: measured - measuring,
    out: m.callEnd - measured,
    page: m.card - m.callEnd,
    sum: m.card - m.pick,
    pickEpoch: performance.timeOrigin + m.pick,
    cardEpoch: performance.timeOrigin + m.card,
  };
}

const STEPS = ['read', 'in', 'parse', 'mesh', 'stats', 'out', 'page', 'sum', 'before', 'after', 'driver'];

/** One load of `file` (`triangles`) on a fresh page: its steps, the driver's figures, memory. */
async function loadOnce(browser, isolated, file, triangles) {
  // A fresh page per load: WASM memory only grows, and a fresh worker is what a user's first
  // load meets (V8 tiers functions up as they run).
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    if (!isolated) await withoutIsolation(page);
    await page.goto(`http://localhost:${PORT}/?scene=empty`);
    await page.waitForSelector('body[data-ready="true"]');
    const threads = await page.evaluate(() => window.meshscope.app.core.call('memory', {}).then((m) => m.threads));
    await page.evaluate(instrument, triangles);
    const t0 = Date.now();
    // From a file, as a user picks it: a buffer would go through the driver's protocol as
    // base64 and time that instead.
    await page.locator('#file-input').setInputFiles(file);
    await page.locator(`.card.model[data-triangles="${triangles}"]`).waitFor({ timeout: 120_000 });
    const t1 = Date.now();
    // Two frames: the model is drawn, not only listed (SwiftShader rasterises on the CPU).
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const drawn = Date.now() - t0;
    const memory = await page.evaluate(() => window.meshscope.app.core.call('memory', {}).catch(() => null));
    const s = await page.evaluate(steps);
    // The driver's part: from its call to the change event (the file chooser's work), and from
    // the card to its poll seeing it. A user's pick starts at the change event.
    return { ...s, before: s.pickEpoch - t0, after: t1 - s.cardEpoch, driver: t1 - t0, drawn, threads, bytes: memory ? memory.wasmBytes / triangles : NaN };
  } finally {
    await page.close();
  }
}

const server = spawn(process.execPath, [join(root, 'node_modules', 'vite', 'bin', 'vite.js'), 'preview', '--port', String(PORT), '--strictPort', '--bypass-lock', ...DIST], { cwd: root, stdio: 'ignore' });
try {
  await new Promise((r) => setTimeout(r, 1500));
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
  console.log(`load average ${loadavg().map((x) => x.toFixed(1)).join(' ')}; best of ${ROUNDS} per step`);
  const rows = [];
  for (const n of SIZES) {
    const { text, triangles } = torus(n);
    const file = join(tmpdir(), `torus-${triangles}-${process.pid}.obj`);
    writeFileSync(file, text);
    const best = { plain: {}, threads: {} };
    const threadCount = {};
    try {
      for (let r = 0; r < ROUNDS; r++) {
        for (const core of r % 2 ? ['plain', 'threads'] : ['threads', 'plain']) {
          const x = await loadOnce(browser, core === 'threads', file, triangles);
          threadCount[core] = x.threads;
          for (const k of [...STEPS, 'drawn', 'bytes']) best[core][k] = Math.min(best[core][k] ?? Infinity, x[k]);
        }
      }
    } finally {
      rmSync(file);
    }
    if (threadCount.plain !== 1) throw new Error(`the plain page ran ${threadCount.plain} threads`);
    for (const core of ['plain', 'threads']) rows.push({ triangles, mb: text.length / 1e6, core: `${core} (${threadCount[core]})`, ...best[core] });
  }
  console.log('\nwhere the time goes (ms, each step the best of its rounds, so the steps need not add up to the best sum):');
  console.log('read = File read (autosave reads it again after the card); in = to the worker, into WASM memory, text check and face count;');
  console.log('parse = parse and weld (one pass); mesh = the Mesh built; stats = topology and stats; out = draw buffers and the transfer back;');
  console.log('page = three.js geometry and the card; sum = pick → card in the page; before / after = the driver (file chooser, its poll)');
  console.log('triangles     MB  core            read     in  parse   mesh  stats    out   page    sum | before  after driver  drawn  B/tri');
  for (const r of rows) {
    const cells = STEPS.slice(0, 8).map((k) => r[k].toFixed(0).padStart(6));
    const drv = ['before', 'after', 'driver', 'drawn'].map((k) => r[k].toFixed(0).padStart(6));
    console.log(`${String(r.triangles).padStart(9)} ${r.mb.toFixed(1).padStart(6)}  ${r.core.padEnd(12)} ${cells.join(' ')} | ${drv.join(' ')} ${r.bytes.toFixed(0).padStart(6)}`);
  }
  console.log(`load average ${loadavg().map((x) => x.toFixed(1)).join(' ')}`);
  await browser.close();
} finally {
  server.kill();
}
