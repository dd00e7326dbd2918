// Load speed as a user sees it: a generated closed torus chosen in the file picker of the built
// app (vite preview, Debian's Chromium on SwiftShader), timed from choosing the file to its card
// on screen, plus the worker's WASM memory per triangle. `npm run bench:browser` (after
// `npm run build`). Numbers only, no thresholds.

import { chromium } from '@playwright/test';
import { spawn } from 'node:child_process';
import { rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const PORT = Number(process.env.MESHSCOPE_PW_PORT ?? 4179);
const SIZES = (process.env.BENCH_TRIANGLES ?? '250000,1000000,4000000').split(',').map(Number);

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

const server = spawn(process.execPath, [join(root, 'node_modules', 'vite', 'bin', 'vite.js'), 'preview', '--port', String(PORT), '--strictPort', '--bypass-lock'], { cwd: root, stdio: 'ignore' });
try {
  await new Promise((r) => setTimeout(r, 1500));
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
  console.log('triangles     MB   ms pick → card   MB/s   ms → drawn   WASM bytes/triangle');
  const breakdown = [];
  for (const n of SIZES) {
    // A fresh page per size: WASM memory only grows, so each figure is one model's.
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(`http://localhost:${PORT}/?scene=empty`);
    await page.waitForSelector('body[data-ready="true"]');
    const { text, triangles } = torus(n);
    // From a file, as a user picks it: a buffer would go through the driver's protocol as
    // base64 and time that instead.
    const file = join(tmpdir(), `torus-${triangles}.obj`);
    writeFileSync(file, text);
    const t0 = Date.now();
    await page.locator('#file-input').setInputFiles(file);
    await page.locator(`.card.model[data-triangles="${triangles}"]`).waitFor({ timeout: 120_000 });
    const ms = Date.now() - t0;
    // Two frames: the model is drawn, not only listed (SwiftShader rasterises on the CPU).
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const drawn = Date.now() - t0;
    const memory = await page.evaluate(() => window.meshscope.app.core.call('memory', {}).catch(() => null));
    const perTri = memory ? (memory.wasmBytes / triangles).toFixed(0) : 'n/a';
    // Where the time goes: the same file again, step by step in the page (after the card's
    // figures are taken, so they are one model's): reading the File, the worker's load call
    // (bytes transferred in, parse + weld + topology + stats, draw arrays transferred back),
    // and of that, the draw arrays alone (a second `buffers` call). The rest of pick → card is
    // the page's: staging the bytes for autosave, the three.js geometry upload, the card.
    const steps = await page.evaluate(async () => {
      const input = document.querySelector('#file-input');
      const core = window.meshscope.app.core;
      let t = performance.now();
      const bytes = await input.files[0].arrayBuffer();
      const read = performance.now() - t;
      t = performance.now();
      const { info } = await core.call('load', { name: 'again.obj', bytes, materials: [] }, { transfer: [bytes] });
      const worker = performance.now() - t;
      t = performance.now();
      await core.call('buffers', { id: info.id });
      const buffers = performance.now() - t;
      return { read, worker, buffers };
    });
    breakdown.push({ triangles, ms, ...steps });
    console.log(
      `${String(triangles).padStart(9)} ${(text.length / 1e6).toFixed(1).padStart(6)} ${String(ms).padStart(16)} ${((text.length / 1e6) / (ms / 1000)).toFixed(1).padStart(6)} ${String(drawn).padStart(12)} ${String(perTri).padStart(21)}`,
    );
    await page.close();
    rmSync(file);
  }
  console.log('\nbreakdown (ms): read File · worker load call (transfer in, parse, weld, topology, stats, buffers out) · of which draw buffers · page (autosave staging, three.js upload, card)');
  for (const r of breakdown) {
    const page = r.ms - r.read - r.worker;
    console.log(`${String(r.triangles).padStart(9)} ${r.read.toFixed(0).padStart(6)} ${r.worker.toFixed(0).padStart(7)} ${r.buffers.toFixed(0).padStart(7)} ${page.toFixed(0).padStart(7)}`);
  }
  await browser.close();
} finally {
  server.kill();
}
