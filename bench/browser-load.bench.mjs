// Load speed as a user sees it: a generated closed torus picked through the built app's file
// input (Debian's Chromium, headless, SwiftShader), timed from the pick to its card on screen,
// plus the worker's WASM memory per triangle. Each size on both cores, alternating, in the same
// run: the isolated page (threaded core, a pool of navigator.hardwareConcurrency) and the same
// page served without COOP/COEP (plain core, one thread); the best of BENCH_ROUNDS (default 3)
// fresh browsers per step. `npm run bench:browser` (after `npm run build`). Numbers only.
//
// No driver is attached to the browser by default, so the run is what a user's browser runs:
// this serves dist/ itself, adds bench/browser-load.page.js to the page (it picks the file and
// posts its marks back here) and starts Chromium with a URL and no debugging port.
// `BENCH_DRIVER=playwright` runs the same page under Playwright instead, to compare (it does
// not change V8's tiers: README, "Tiers"). Other knobs: BENCH_LOADS (loads of the torus in one
// page, default 1; a row per load), BENCH_COLLIDE=1 (three collide queries after the loads;
// needs BENCH_LOADS ≥ 2), BENCH_JS_FLAGS (V8 flags, e.g. `--liftoff-only`), BENCH_DIST
// (another build's dist to serve, e.g. main's copied aside), BENCH_CORES (default
// `threads,plain`), BENCH_STDERR (a file for Chromium's log, e.g. with
// `--trace-wasm-compilation-times`; not with Playwright), BENCH_RAW=1 (CPU ms of every thread).

import { chromium } from '@playwright/test';
import { spawn } from 'node:child_process';
import { createServer } from 'node:http';
import { mkdtempSync, openSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { dirname, extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const PORT = Number(process.env.MESHSCOPE_PW_PORT ?? 4179);
const SIZES = (process.env.BENCH_TRIANGLES ?? '250000,1000000,4000000').split(',').map(Number);
const ROUNDS = Number(process.env.BENCH_ROUNDS ?? 3);
const LOADS = Number(process.env.BENCH_LOADS ?? 1);
const COLLIDE = process.env.BENCH_COLLIDE === '1';
const DRIVER = process.env.BENCH_DRIVER ?? 'none';
const JS_FLAGS = process.env.BENCH_JS_FLAGS ?? '';
const CORES = (process.env.BENCH_CORES ?? 'threads,plain').split(',');
const DIST = process.env.BENCH_DIST ?? join(root, 'dist');
const CHROMIUM = '/usr/bin/chromium';
const BROWSER_ARGS = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', ...(JS_FLAGS ? [`--js-flags=${JS_FLAGS}`] : [])];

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

/** What a static host sends for every path: dist/_headers' `/*` block (public/_headers). */
function hostHeaders() {
  const headers = {};
  for (const line of readFileSync(join(DIST, '_headers'), 'utf8').split('\n')) {
    const m = /^\s+([A-Za-z-]+):\s*(.*)$/.exec(line);
    if (m) headers[m[1].toLowerCase()] = m[2];
  }
  return headers;
}

const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm', '.json': 'application/json', '.obj': 'model/obj', '.png': 'image/png', '.jpg': 'image/jpeg', '.mtl': 'text/plain', '.bin': 'application/octet-stream' };
const PAGE_SCRIPT = '<script type="module" src="./bench-page.js"></script>';

const TICK_MS = 10; // USER_HZ: /proc's CPU times are in 1/100 s

/** CPU ms of every thread of `pid` and its descendants, summed by thread name (from /proc):
 * on a loaded machine a load's wall time mostly waits for a core, its threads' CPU time does
 * not. Names: `DedicatedWorker` (the core's worker and pool), `ThreadPoolForeg` (V8's
 * background compiles among others), `chromium` (each process's main thread). */
function cpuByThread(pid) {
  const parents = new Map();
  for (const p of readdirSync('/proc')) {
    if (!/^\d+$/.test(p)) continue;
    try {
      const stat = readFileSync(`/proc/${p}/stat`, 'utf8');
      parents.set(Number(p), Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]));
    } catch {
      // Gone since the listing.
    }
  }
  const tree = new Set([pid]);
  for (let grew = true; grew; ) {
    grew = false;
    for (const [p, parent] of parents) if (!tree.has(p) && tree.has(parent)) grew = tree.add(p) !== null;
  }
  const out = {};
  for (const p of tree) {
    let tasks = [];
    try {
      tasks = readdirSync(`/proc/${p}/task`);
    } catch {
      continue;
    }
    for (const t of tasks) {
      try {
        const stat = readFileSync(`/proc/${p}/task/${t}/stat`, 'utf8');
        const name = stat.slice(stat.indexOf('(') + 1, stat.lastIndexOf(')')).replace(/[\d/]+$/, '').trim();
        const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
        out[name] = (out[name] ?? 0) + (Number(f[11]) + Number(f[12])) * TICK_MS;
      } catch {
        // Gone since the listing.
      }
    }
  }
  return out;
}

/** dist/ under `/iso/` (as a host serves it) and `/plain/` (without COOP/COEP: the plain core),
 * the page script beside it, the torus, and where the page posts its result. */
function serve(toruses, browserPid) {
  const headers = hostHeaders();
  const plainHeaders = { ...headers };
  delete plainHeaders['cross-origin-opener-policy'];
  delete plainHeaders['cross-origin-embedder-policy'];
  let waiting = null;
  const server = createServer((req, res) => {
    const url = new URL(req.url, 'http://localhost');
    const [, prefix, ...rest] = url.pathname.split('/');
    const base = prefix === 'plain' ? plainHeaders : headers;
    const send = (status, body, type) => {
      res.writeHead(status, { ...base, 'content-type': type, 'cache-control': 'no-store' });
      res.end(body);
    };
    const path = rest.join('/') || 'index.html';
    if (req.method === 'POST' && path === 'bench-result') {
      const chunks = [];
      req.on('data', (c) => chunks.push(c));
      req.on('end', () => {
        send(204, '', 'text/plain');
        waiting?.(JSON.parse(Buffer.concat(chunks).toString()));
        waiting = null;
      });
      return;
    }
    // The page's marks of a load's start and end: the browser's CPU time per thread then.
    if (path === 'bench-cpu') return send(200, JSON.stringify(browserPid() ? cpuByThread(browserPid()) : {}), TYPES['.json']);
    if (path === 'bench-page.js') return send(200, readFileSync(join(root, 'bench', 'browser-load.page.js')), TYPES['.js']);
    if (path === 'bench-torus.obj') return send(200, toruses.get(Number(url.searchParams.get('n'))).text, TYPES['.obj']);
    const file = normalize(join(DIST, path));
    if (!file.startsWith(DIST) || (prefix !== 'iso' && prefix !== 'plain')) return send(404, 'not found', 'text/plain');
    let body;
    try {
      body = readFileSync(file);
    } catch {
      return send(404, 'not found', 'text/plain');
    }
    if (path === 'index.html') body = body.toString().replace('</head>', `${PAGE_SCRIPT}</head>`);
    send(200, body, TYPES[extname(file)] ?? 'application/octet-stream');
  });
  return {
    server,
    /** The next result the page posts (a page that never posts one fails the run). */
    result: () =>
      new Promise((resolve, reject) => {
        const timer = setTimeout(() => reject(new Error('no result from the page in 180 s')), 180_000);
        waiting = (x) => {
          clearTimeout(timer);
          resolve(x);
        };
      }),
  };
}

/** Chromium on `url` with no debugging port or pipe (a fresh profile); closes when done. */
async function plainBrowser(url, result) {
  const profile = mkdtempSync(join(tmpdir(), 'meshscope-bench-'));
  const logging = process.env.BENCH_STDERR ? ['--enable-logging=stderr'] : [];
  const args = ['--headless=new', ...BROWSER_ARGS, ...logging, `--user-data-dir=${profile}`, '--no-first-run', '--no-default-browser-check', '--window-size=1280,800', url];
  const stderr = process.env.BENCH_STDERR ? openSync(process.env.BENCH_STDERR, 'a') : 'ignore';
  const child = spawn(CHROMIUM, args, { stdio: ['ignore', stderr, stderr], detached: true });
  running = child.pid;
  try {
    return await result;
  } finally {
    process.kill(-child.pid, 'SIGTERM');
    await new Promise((r) => child.once('exit', r));
    running = 0;
    rmSync(profile, { recursive: true, force: true });
  }
}

/** The same page under Playwright (its DevTools protocol session on the page and the worker). */
async function playwrightBrowser(url, result) {
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: BROWSER_ARGS });
  running = -1;
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(url);
    return await result;
  } finally {
    await browser.close();
  }
}

/** Playwright's Chromium: the child of this process. */
function playwrightPid() {
  for (const p of readdirSync('/proc')) {
    try {
      const stat = readFileSync(`/proc/${p}/stat`, 'utf8');
      if (stat.includes('(chromium)') && Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]) === process.pid) return Number(p);
    } catch {
      // Not a process, or gone.
    }
  }
  return 0;
}

/** The browser under test: its pid for the CPU times, or -1 for Playwright's (found as our child). */
let running = 0;
const STEPS = ['read', 'in', 'parse', 'mesh', 'stats', 'out', 'page', 'sum', 'drawn', 'cpuWorker', 'cpuV8', 'cpuAll'];
const open = DRIVER === 'playwright' ? playwrightBrowser : plainBrowser;

const toruses = new Map(SIZES.map((n) => [n, torus(n)]));
const { server, result } = serve(new Map([...toruses.values()].map((t) => [t.triangles, t])), () => (running === -1 ? playwrightPid() : running));
await new Promise((r) => server.listen(PORT, 'localhost', () => r(undefined)));
try {
  console.log(`driver ${DRIVER}${JS_FLAGS ? `, --js-flags=${JS_FLAGS}` : ''}; load average ${loadavg().map((x) => x.toFixed(1)).join(' ')}; best of ${ROUNDS} per step`);
  const rows = [];
  const collides = [];
  for (const { text, triangles } of toruses.values()) {
    const best = Object.fromEntries(CORES.map((c) => [c, Array.from({ length: LOADS }, () => /** @type {any} */ ({}))]));
    const threadCount = {};
    for (let r = 0; r < ROUNDS; r++) {
      for (const core of r % 2 ? [...CORES].reverse() : CORES) {
        const query = `?scene=empty&bench-n=${triangles}&bench-loads=${LOADS}${COLLIDE ? '&bench-collide' : ''}`;
        const x = await open(`http://localhost:${PORT}/${core === 'threads' ? 'iso' : 'plain'}/${query}`, result());
        if (x.error) throw new Error(`the page failed: ${x.error}`);
        if (process.env.BENCH_RAW) console.log(JSON.stringify(x.loads.map((l) => l.raw)));
        threadCount[core] = x.threads;
        x.loads.forEach((load, k) => {
          for (const key of STEPS) best[core][k][key] = Math.min(best[core][k][key] ?? Infinity, load[key]);
          best[core][k].bytes = Math.min(best[core][k].bytes ?? Infinity, x.bytes);
        });
        if (x.collide) collides.push({ triangles, core, calls: x.collide });
      }
    }
    if (threadCount.plain !== undefined && threadCount.plain !== 1) throw new Error(`the plain page ran ${threadCount.plain} threads`);
    for (const core of CORES) best[core].forEach((b, k) => rows.push({ triangles, mb: text.length / 1e6, core: `${core} (${threadCount[core]})`, load: k + 1, ...b }));
  }
  console.log('\nwhere the time goes (ms, each step the best of its rounds, so the steps need not add up to the best sum):');
  console.log('read = File read (autosave reads it again after the card); in = to the worker, into WASM memory, text check and face count;');
  console.log('parse = parse and weld (one pass); mesh = the Mesh built; stats = topology and stats; out = draw buffers and the transfer back;');
  console.log('page = three.js geometry and the card; sum = pick → card; drawn = pick → two frames after the card; B/tri = WASM memory');
  console.log('CPU = the browser\'s CPU ms from the pick to drawn (/proc, 10 ms ticks): worker = the core\'s worker and pool threads,');
  console.log('V8 = its background threads (TurboFan compiles among them), all = every thread of the browser (SwiftShader\'s too)');
  console.log(`triangles     MB  core        ${LOADS > 1 ? 'load ' : ''}   read     in  parse   mesh  stats    out   page    sum  drawn | CPU worker     V8    all  B/tri`);
  for (const r of rows) {
    const cells = STEPS.map((k) => r[k].toFixed(0).padStart(6));
    cells.splice(9, 0, '|');
    console.log(`${String(r.triangles).padStart(9)} ${r.mb.toFixed(1).padStart(6)}  ${r.core.padEnd(12)}${LOADS > 1 ? String(r.load).padStart(4) + ' ' : ''}${cells.join(' ')} ${r.bytes.toFixed(0).padStart(6)}`);
  }
  if (collides.length > 0) {
    console.log('\ncollide (bvtt, the second copy moved into the first): per call, worker call ms / query ms / trees built ms, pairs');
    for (const c of collides) console.log(`${String(c.triangles).padStart(9)} ${c.core.padEnd(8)} ${c.calls.map((x) => `${x.call.toFixed(0)} / ${x.query.toFixed(1)} / ${x.build.toFixed(0)}`).join('   ')}   ${c.calls[0].pairs} pairs`);
  }
  console.log(`load average ${loadavg().map((x) => x.toFixed(1)).join(' ')}`);
} finally {
  server.closeAllConnections();
  server.close();
}
