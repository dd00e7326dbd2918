// Live collision during a drag, as a user sees it: the built app (vite preview, Debian's Chromium
// on SwiftShader), armadillo-100k and the bunny scaled ×400 (the 2,548-pair scene of the collide
// bench; generated meshes of the same sizes when ../shared/models is absent), the bunny moved in
// 20 steps the way the gizmo moves it (`app.preview`, one placement per step). A step is timed
// from the move to the end of the frame that shows it (`gl.finish()` after the render, so the
// software rasteriser's work is inside): with live collision off, the move and its frame; with it
// on, the move, the collision reply, the highlight and line updates and their frame. Each step is
// timed on and off back to back (the order alternating), so both see the same load; the medians,
// the frames drawn and the shader programs linked per step, and where a live step's time went
// (the collide panel's spans: page and worker, `performance.now()`) are printed.
//
// `node bench/live-collide.bench.mjs` after `npm run build`. Numbers only, no thresholds.
// MESHSCOPE_PW_PORT: the preview server's port (it stops if the port is taken); BENCH_ROUNDS:
// rounds of 20 steps (2); BENCH_ROOT: serve another checkout's dist/ (a build to compare with).

import { chromium } from '@playwright/test';
import { spawn } from 'node:child_process';
import { existsSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
// The app to serve (its dist/): this checkout, or another build to compare against.
const serve = process.env.BENCH_ROOT ?? root;
const PORT = Number(process.env.MESHSCOPE_PW_PORT ?? 4181);
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');
const STEPS = 20;
const ROUNDS = Number(process.env.BENCH_ROUNDS ?? 2);

/** A closed ball of about `triangles` triangles (UV grid), radius r, as OBJ text. */
function ball(triangles, r) {
  const nv = Math.max(3, Math.round(Math.sqrt(triangles / 4)));
  const nu = Math.max(3, Math.round(triangles / (2 * nv)));
  const out = ['v 0 ' + r + ' 0'];
  for (let i = 1; i < nv; i++) {
    const th = (Math.PI * i) / nv;
    for (let j = 0; j < nu; j++) {
      const ph = (2 * Math.PI * j) / nu;
      out.push(`v ${(r * Math.sin(th) * Math.cos(ph)).toFixed(6)} ${(r * Math.cos(th)).toFixed(6)} ${(r * Math.sin(th) * Math.sin(ph)).toFixed(6)}`);
    }
  }
  out.push('v 0 ' + -r + ' 0');
  const ring = (i, j) => 2 + (i - 1) * nu + (j % nu);
  for (let j = 0; j < nu; j++) out.push(`f 1 ${ring(1, j + 1)} ${ring(1, j)}`);
  for (let i = 1; i < nv - 1; i++) {
    for (let j = 0; j < nu; j++) out.push(`f ${ring(i, j)} ${ring(i, j + 1)} ${ring(i + 1, j + 1)}`, `f ${ring(i, j)} ${ring(i + 1, j + 1)} ${ring(i + 1, j)}`);
  }
  const s = 2 + (nv - 1) * nu;
  for (let j = 0; j < nu; j++) out.push(`f ${s} ${ring(nv - 1, j)} ${ring(nv - 1, j + 1)}`);
  return out.join('\n') + '\n';
}

/** The two files and where B starts: the shared models' scene, or generated balls. */
function scene() {
  if (existsSync(join(models, 'armadillo-100k.obj')) && existsSync(join(models, 'stanford-bunny.obj'))) {
    return {
      what: 'armadillo-100k × stanford-bunny (×400, from (0, 20, 0))',
      files: [join(models, 'armadillo-100k.obj'), join(models, 'stanford-bunny.obj')],
      b: { position: [0, 20, 0], rotation: [0, 0, 0], scale: 400 },
      step: [0.4, 0, 0],
      cleanup: () => {},
    };
  }
  const a = join(tmpdir(), 'live-a-100k.obj');
  const b = join(tmpdir(), 'live-b-20k.obj');
  writeFileSync(a, ball(100_000, 1));
  writeFileSync(b, ball(20_000, 0.5));
  return {
    what: 'generated balls, 100k × 20k triangles (../shared/models absent)',
    files: [a, b],
    b: { position: [1.2, 0.1, 0.05], rotation: [0, 0, 0], scale: 1 },
    step: [0.005, 0, 0],
    cleanup: () => (rmSync(a), rmSync(b)),
  };
}

const server = spawn(process.execPath, [join(root, 'node_modules', 'vite', 'bin', 'vite.js'), 'preview', '--port', String(PORT), '--strictPort', '--bypass-lock'], { cwd: serve, stdio: 'ignore' });
const s = scene();
try {
  await new Promise((r) => setTimeout(r, 1500));
  // A port already taken would time someone else's server.
  if (server.exitCode !== null) throw new Error(`vite preview could not serve on port ${PORT} (set MESHSCOPE_PW_PORT)`);
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(`http://localhost:${PORT}/?scene=empty`);
  await page.waitForSelector('body[data-ready="true"]');
  for (const [k, f] of s.files.entries()) {
    await page.locator('#file-input').setInputFiles(f);
    await page.waitForFunction((n) => window.meshscope.app.scene.models.length === n, k + 1, { timeout: 120_000 });
  }
  await page.evaluate(async (b) => {
    const { app } = window.meshscope;
    const [ma, mb] = app.scene.models;
    await app.preview(ma.id, { position: [0, 0, 0], rotation: [0, 0, 0], scale: 1 });
    await app.preview(mb.id, b);
    app.scene.select(mb.id);
    app.viewer.frameAll();
  }, s.b);
  await page.getByRole('tab', { name: 'Collide' }).click();
  // Trees built before timing (the first query builds them).
  await page.waitForFunction(() => window.meshscopeCollide.last() !== null, null, { timeout: 120_000 });

  /** One round of STEPS moves, each step made twice in a row (live on, then off, or the other
   * way round, alternating), so both see the same load: per step ms from the move to the end
   * of its frame, and the frames drawn for it. */
  const round = (first) =>
    page.evaluate(
      async ({ first, b, step, steps }) => {
        const { app } = window.meshscope;
        const c = window.meshscopeCollide;
        const gl = app.viewer.renderer.getContext();
        const info = app.viewer.renderer.info.render;
        const id = app.scene.models[1].id;
        const live = /** @type {HTMLInputElement} */ (document.querySelector('#panel-collide [data-control="live"]'));
        const pause = () => new Promise((r) => setTimeout(r, 0));
        // The end of the next frame: rAF callbacks run in order, the viewer's render first.
        const frame = () => new Promise((r) => requestAnimationFrame(() => (gl.finish(), r())));
        const settle = async () => {
          while (!(c.idle?.() ?? true)) await pause();
          await frame();
        };
        const setLive = async (on) => {
          if (live.checked !== on) {
            live.checked = on;
            live.dispatchEvent(new Event('change'));
          }
          await settle();
        };
        // (`spans` is absent in builds before it: the bench also times those, `BENCH_ROOT`.)
        const spans = c.spans ?? [];
        // Shader programs linked (a material disposed and made again each step relinks one).
        if (!gl.__links) {
          gl.__links = 0;
          const link = gl.linkProgram.bind(gl);
          gl.linkProgram = (p) => (gl.__links++, link(p));
        }
        const out = { on: [], off: [], framesOn: [], framesOff: [], linksOn: [], linksOff: [], spans: [] };
        for (let k = 1; k <= steps; k++) {
          const p = { ...b, position: b.position.map((x, i) => x + step[i] * k) };
          const order = (k + first) % 2 ? [true, false] : [false, true];
          for (const on of order) {
            await setLive(on);
            // From the step before, so the move is a move.
            await app.preview(id, { ...b, position: b.position.map((x, i) => x + step[i] * (k - 1)) });
            await settle();
            spans.length = 0;
            const shown = c.last();
            const frames = info.frame;
            const links = gl.__links;
            const t0 = performance.now();
            await app.preview(id, p);
            if (on) while (c.last() === shown || !(c.idle?.() ?? true)) await pause();
            app.viewer.requestRender();
            await frame();
            const ms = performance.now() - t0;
            (on ? out.on : out.off).push(ms);
            (on ? out.framesOn : out.framesOff).push(info.frame - frames);
            (on ? out.linksOn : out.linksOff).push(gl.__links - links);
            if (on && spans[0]) out.spans.push({ ...spans[spans.length - 1] });
          }
        }
        return out;
      },
      { first, b: s.b, step: s.step, steps: STEPS },
    );

  const all = { on: [], off: [], framesOn: [], framesOff: [], linksOn: [], linksOff: [], spans: [] };
  for (let r = 0; r < ROUNDS; r++) {
    const res = await round(r);
    for (const k of Object.keys(all)) all[k].push(...res[k]);
  }
  await browser.close();

  const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)] ?? NaN;
  const sum = (xs) => xs.reduce((a, x) => a + x, 0);
  const f = (x) => x.toFixed(1);
  const n = all.on.length;
  const diffs = all.on.map((x, i) => x - all.off[i]);
  console.log(`scene: ${s.what}; ${STEPS} steps × ${ROUNDS} rounds, each step timed with live collision on and off back to back (machine shared: compare within the run)`);
  if (all.spans.length) console.log(`pairs during the drag: ${Math.min(...all.spans.map((x) => x.pairs))}–${Math.max(...all.spans.map((x) => x.pairs))}`);
  console.log(`live off: median ${f(median(all.off))} ms a step (all ${n}: ${f(sum(all.off))} ms), ${f(sum(all.framesOff) / n)} frames and ${f(sum(all.linksOff) / n)} shader links a step`);
  console.log(`live on:  median ${f(median(all.on))} ms a step (all ${n}: ${f(sum(all.on))} ms), ${f(sum(all.framesOn) / n)} frames and ${f(sum(all.linksOn) / n)} shader links a step`);
  const pct = (a, b) => `${a >= b ? '+' : ''}${f(((a - b) / b) * 100)}%`;
  console.log(`live collision adds ${pct(median(all.on), median(all.off))} to a drag step (medians), ${pct(sum(all.on), sum(all.off))} (sums); median paired difference ${f(median(diffs))} ms`);
  if (all.spans.length) {
    console.log('where a live step went (median ms):');
    for (const k of ['roundTrip', 'worker', 'query', 'segments', 'highlight', 'lines']) console.log(`  ${k.padEnd(10)} ${f(median(all.spans.map((x) => x[k])))}`);
  }
} finally {
  server.kill();
  s.cleanup();
}
