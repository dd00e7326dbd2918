// The size limits (`LIMITS`: file bytes, triangles), through the same WASM core the worker runs,
// in Node: a generated 2M-triangle mesh (well inside them) loads, simplifies and collides with
// a moved copy of itself, and the time and WASM bytes per triangle are printed; past a limit the
// answer is an error with code `limit`, and the workspace stays usable.

import { expect, test } from '@playwright/test';
import { initGlue, wasmDir } from '../cli/glue.mjs';
import { torusObj } from './generate';

test('a generated 2M-triangle mesh loads, simplifies and collides within the limits', async () => {
  test.setTimeout(900_000);
  const { glue, exports: { memory } } = await initGlue(wasmDir);
  const limits = glue.defaults().limits;
  const text = torusObj(1000, 1000);
  const bytes = new TextEncoder().encode(text);
  const triangles = 2 * 1000 * 1000;
  expect(bytes.length).toBeLessThan(limits.maxFileBytes);
  expect(triangles).toBeLessThan(limits.maxTriangles);

  const ws = new glue.Workspace();
  const go = () => true;
  const t0 = performance.now();
  const info = ws.loadObj('big.obj', bytes, { placement: null, color: null, arrange: false }, go);
  const tLoad = performance.now();
  const afterLoad = memory.buffer.byteLength;
  expect(info.stats.triangles).toBe(triangles);

  const level = ws.simplify(info.id, { target: { ratio: 0.1 } }, go);
  const tSimplify = performance.now();
  expect(Math.abs(level.trianglesOut - triangles / 10)).toBeLessThan(triangles / 100);

  // A copy turned a quarter about x: the two tori cross, so collide has pairs to find.
  const copy = ws.copy(info.id, { placement: { position: [0.5, 0, 0], rotation: [Math.PI / 2, 0, 0], scale: 1 }, color: null });
  const hit = ws.collide(info.id, copy.id, { kind: 'bvtt' }, go);
  const tCollide = performance.now();
  expect(hit.pairs.length / 2).toBeGreaterThan(0);
  const peak = memory.buffer.byteLength;
  const usage = glue.cacheUsage();
  console.log(
    `2M triangles (${(bytes.length / 2 ** 20).toFixed(0)} MiB OBJ): load ${((tLoad - t0) / 1000).toFixed(1)} s, ` +
      `simplify to 10% ${((tSimplify - tLoad) / 1000).toFixed(1)} s, collide with a copy ${((tCollide - tSimplify) / 1000).toFixed(1)} s ` +
      `(${hit.pairs.length / 2} pairs); WASM memory ${(afterLoad / 2 ** 20).toFixed(0)} MiB after load ` +
      `(${(afterLoad / triangles).toFixed(0)} B/triangle), ${(peak / 2 ** 20).toFixed(0)} MiB at the end ` +
      `(${(peak / triangles).toFixed(0)} B/triangle); caches ${(usage.bytes / 2 ** 20).toFixed(0)} MiB of ${(usage.budget / 2 ** 20).toFixed(0)} MiB`,
  );
  expect(peak).toBeLessThan(4 * 2 ** 30);
  expect(usage.bytes).toBeLessThanOrEqual(usage.budget);
  ws.free();
});

test('past a limit: code limit (or invalid-argument), never a trap, and the workspace goes on', async () => {
  const { glue } = await initGlue(wasmDir);
  const limits = glue.defaults().limits;
  const ws = new glue.Workspace();
  const tri = new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n');
  const id = ws.loadObj('a.obj', tri, null, null).id;
  const code = (f: () => unknown) => {
    try {
      f();
      return 'accepted';
    } catch (e) {
      return (e as { code?: string }).code;
    }
  };
  // A face list past the triangle limit in a small file: one face with more vertices than the
  // core takes (fan triangulation would give that many triangles).
  const fan = `v 0 0 0\nv 1 0 0\nv 0 1 0\nf ${Array.from({ length: 70_000 }, (_, i) => (i % 3) + 1).join(' ')}\n`;
  expect(code(() => ws.loadObj('fan.obj', new TextEncoder().encode(fan), null, null))).toBe('bad-input');
  expect(code(() => ws.boundsReport(id, { levels: limits.maxLevels + 1 }, null))).toBe('invalid-argument');
  expect(ws.scene().models.map((m) => m.id)).toEqual([id]);
  ws.free();
});

test('an OBJ over the triangle limit is refused before the parse: code limit, and WASM memory grows by the file copy only', async () => {
  const { glue, exports: { memory } } = await initGlue(wasmDir);
  const limits = glue.defaults().limits;
  // maxTriangles + 1 faces of one real triangle: 64 MB, well inside the byte limit. Parsed, the
  // faces alone would take 12 bytes each (a doubling Vec up to 192 MB), plus parts and weld.
  const faces = limits.maxTriangles + 1;
  const bytes = new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 1 0\n' + 'f 1 2 3\n'.repeat(faces));
  expect(bytes.length).toBeLessThan(limits.maxFileBytes);
  const ws = new glue.Workspace();
  const before = memory.buffer.byteLength;
  let error: { code?: string; message?: string } = {};
  try {
    ws.loadObj('many.obj', bytes, null, null);
  } catch (e) {
    error = e as typeof error;
  }
  const grown = memory.buffer.byteLength - before;
  console.log(`over-limit OBJ (${(bytes.length / 2 ** 20).toFixed(0)} MiB, ${faces} faces): WASM memory +${(grown / 2 ** 20).toFixed(0)} MiB`);
  expect(error.code).toBe('limit');
  expect(error.message).toContain(`at least ${faces} triangles`);
  // The bytes are copied into WASM memory once; nothing of a mesh is built.
  expect(grown).toBeLessThan(1.5 * bytes.length);
  // The workspace goes on.
  expect(ws.loadObj('a.obj', new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n'), null, null).stats.triangles).toBe(1);
  ws.free();
});
