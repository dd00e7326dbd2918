// The worker protocol and the app's handling of files, as a user (or a racing UI) drives them:
// cancel, latest-wins, double removal, recovery with copies and transforms, names, errors.

import { type Page } from '@playwright/test';
import { canvasShot, cards, expect, openApp as open, test } from './fixtures';
import { PNG } from 'pngjs';
import { cancelWhileRunning } from './cancel';
import { torusObj } from './generate';

const TETRA = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n';
const file = (name: string, text = TETRA) => ({ name, mimeType: 'model/obj', buffer: Buffer.from(text) });

test('the page is cross-origin isolated, so long calls can be cancelled', async ({ page }) => {
  await open(page, '?scene=empty');
  expect(await page.evaluate(() => crossOriginIsolated)).toBe(true);
  expect(await page.evaluate(() => window.meshscope!.app.core.canCancel)).toBe(true);
});

test('a running core call stops when cancelled, and the core takes new work', { tag: '@serial' }, async ({ page }) => {
  await open(page, '?scene=empty');
  const outcome = await page.evaluate(async () => {
    const core = window.meshscope!.app.core;
    const abort = new AbortController();
    const t0 = performance.now();
    let progressed = 0;
    // Cancelled at its first progress: the call is running in the core when the flag is raised
    // (a fixed delay could fire before the worker started it, or never on a slow machine).
    const onProgress = () => {
      progressed++;
      abort.abort();
    };
    const busy = core.call('debugBusy', { ms: 30_000 }, { signal: abort.signal, onProgress });
    const err = await busy.then(
      () => null,
      (e: { code?: string; message?: string }) => e,
    );
    const ms = performance.now() - t0;
    await core.call('debugBusy', { ms: 10 });
    return { code: err?.code, message: err?.message, ms, progressed };
  });
  // `cancelled` comes only from the core's own progress check inside the spin (the client
  // rejects on the worker's answer, not on the abort): a spin that missed the flag runs to its
  // end and resolves. So no clock is asserted; how long it took is only reported.
  expect(outcome.code).toBe('cancelled');
  expect(outcome.progressed).toBeGreaterThan(0);
  test.info().annotations.push({ type: 'cancel', description: `cancelled after ${Math.round(outcome.ms)} ms of a 30 s spin` });
});

test('latest wins: a burst on one channel runs the first and the last, drops the rest unsent', async ({ page }) => {
  await open(page, '?scene=empty');
  const results = await page.evaluate(async () => {
    const core = window.meshscope!.app.core;
    const calls = Array.from({ length: 20 }, () => core.latest('drag', 'debugBusy', { ms: 40 }));
    return (await Promise.all(calls)).map((r) => (r.dropped ? 'dropped' : 'ran'));
  });
  expect(results[0]).toBe('ran');
  expect(results[19]).toBe('ran');
  expect(results.filter((r) => r === 'dropped')).toHaveLength(18);
});

test('cancelling a big upload leaves no model and no error; the page keeps taking input', { tag: '@serial' }, async ({ page }) => {
  await open(page, '?scene=empty');
  const card = '.card.pending[data-pending-for="torus.obj"]';
  const cancelled = cancelWhileRunning(page, `${card} progress`, `${card} button.cancel`);
  await page.locator('#file-input').setInputFiles({ name: 'torus.obj', mimeType: 'model/obj', buffer: Buffer.from(torusObj(600, 400)) });
  expect(await cancelled).toBeGreaterThan(0);
  const pending = page.locator(card);
  await expect(pending).toHaveCount(0);
  await expect(cards(page)).toHaveCount(0);
  await expect(page.locator('.card.error')).toHaveCount(0);
  // The core is free again.
  await page.locator('#file-input').setInputFiles(file('after.obj'));
  await expect(cards(page)).toHaveCount(1);
});

test('the same file opened twice gets two numbered cards', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(file('tetra.obj'));
  await expect(cards(page)).toHaveCount(1);
  await page.locator('#file-input').setInputFiles(file('tetra.obj'));
  await expect(cards(page)).toHaveCount(2);
  await expect(cards(page).locator('h3')).toHaveText(['tetra.obj', 'tetra.obj (2)']);
});

test('a double click on × removes the model once, with no error', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles([file('a.obj'), file('b.obj')]);
  await expect(cards(page)).toHaveCount(2);
  await cards(page).first().getByRole('button', { name: /remove/i }).dblclick();
  await expect(cards(page)).toHaveCount(1);
  // A removal the worker sees twice (a race) is answered, not an error.
  const again = await page.evaluate(async () => {
    const core = window.meshscope!.app.core;
    const id = window.meshscope!.app.scene.models[0]!.id;
    const first = await core.call('purge', { id });
    const second = await core.call('purge', { id });
    return [first.removed, second.removed];
  });
  expect(again).toEqual([true, false]);
  await expect(page.locator('.card.error')).toHaveCount(0);
});

test('a batch of bad files keeps the error list compact, and "Dismiss all" clears it', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(file('good.obj'));
  await expect(cards(page)).toHaveCount(1);
  const bad = Array.from({ length: 12 }, (_, i) => file(`bad${i}.obj`, `v 0 0 0\nv 1 0 0\nv 0 ${i === 0 ? 'nan' : 'x'} 0\nf 1 2 3\n`));
  await page.locator('#file-input').setInputFiles(bad);
  await expect(page.locator('.card.error')).toHaveCount(12);
  await expect(page.locator('.card.error[data-error-for="bad0.obj"]')).toContainText("line 3: vertex y coordinate 'nan' is not finite");
  const errorsBox = await page.locator('#messages').boundingBox();
  const viewport = page.viewportSize()!;
  expect(errorsBox!.height).toBeLessThan(viewport.height * 0.4);
  // The model card is still on screen, not pushed below the fold.
  const model = await cards(page).first().boundingBox();
  expect(model!.y + 20).toBeLessThan(viewport.height);
  await page.getByRole('button', { name: 'Dismiss all' }).click();
  await expect(page.locator('.card.error')).toHaveCount(0);
  await expect(cards(page)).toHaveCount(1);
});

test('after a core panic the core replays its recipe: every model, copy, level, placement and tombstone, under the same ids', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(file('ball.obj', torusObj(24, 12)));
  await expect(cards(page)).toHaveCount(1);
  const before = await page.evaluate(async () => {
    const core = window.meshscope!.app.core;
    const id = window.meshscope!.app.scene.models[0]!.id;
    const copy = (await core.call('copy', { id, color: 0x00ff00 })).info.id;
    await core.call('update', { id: copy, patch: { name: 'moved copy', placement: { position: [5, 0, 1], rotation: [0.1, 0.2, 0.3], scale: 2 }, visible: false } });
    const level = (await core.call('simplify', { id: copy, options: { method: 'classic', passes: 1 } })).report.id;
    const qem = (await core.call('simplify', { id: level, options: { target: { ratio: 0.5 } } })).report.id;
    const gone = (await core.call('copy', { id })).info.id;
    await core.call('delete', { id: gone });
    const purged = (await core.call('copy', { id })).info.id;
    await core.call('purge', { id: purged });
    // The level's source copy goes, but the levels made from it stay.
    await core.call('delete', { id: copy });
    await core.call('purge', { id: copy });
    const scene = (await core.call('scene', {})).models;
    const deleted = (await core.call('restore', { id: gone })).info;
    await core.call('delete', { id: gone });
    return { scene, deleted, ids: { id, copy, level, qem, gone, purged } };
  });
  await page.evaluate(() => window.meshscope!.app.debugPanic('boom'));
  await expect(page.locator('.card.error[data-error-for="core"]')).toContainText('restarted');
  const after = await page.evaluate(async ({ ids }) => {
    const core = window.meshscope!.app.core;
    const scene = (await core.call('scene', {})).models;
    const deleted = (await core.call('restore', { id: ids.gone })).info;
    const purged = await core.call('restore', { id: ids.purged }).then(
      () => 'restored',
      (e: { code?: string }) => e.code,
    );
    const next = (await core.call('copy', { id: ids.qem })).info.id;
    return { scene, deleted, purged, next };
  }, before);
  expect(after.scene).toEqual(before.scene);
  expect(after.scene.map((m) => m.id)).toEqual([before.ids.id, before.ids.level, before.ids.qem]);
  expect(after.deleted).toEqual(before.deleted);
  expect(after.purged, 'a purged model stays purged').toBe('unknown-model');
  expect(after.next, 'ids go on where they were').toBe(before.ids.purged + 1);
  const level = after.scene[1]!;
  expect(level.level).toMatchObject({ method: 'classic', passes: 1, originalTriangles: 24 * 12 * 2 });
  expect(after.scene[2]!.placement).toEqual({ position: [5, 0, 1], rotation: [0.1, 0.2, 0.3], scale: 2 });
});

test('failures carry a code (and a line), never a message to parse', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(file('a.obj'));
  await expect(cards(page)).toHaveCount(1);
  const codes = await page.evaluate(async () => {
    const { app } = window.meshscope!;
    const id = app.scene.models[0]!.id;
    const code = (p: Promise<unknown>) => p.then(
      () => 'accepted',
      (e: { code?: string; line?: number; message?: string }) => ({ code: e.code, line: e.line ?? null, message: e.message }),
    );
    const bytes = new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n').buffer;
    return {
      badFile: await code(app.core.call('load', { name: 'bad.obj', bytes, materials: [] })),
      badPlacement: await code(app.core.call('update', { id, patch: { placement: { position: [0, 0, 0], rotation: [0, 0, 0], scale: 0 } } })),
      unknown: await code(app.core.call('update', { id: 999, patch: { visible: true } })),
      badOptions: await code(app.core.call('simplify', { id, options: { method: 'fast' as never } })),
    };
  });
  expect(codes.badFile).toMatchObject({ code: 'bad-input', line: 3 });
  expect(codes.badPlacement).toMatchObject({ code: 'invalid-argument' });
  expect((codes.badPlacement as { message: string }).message).toContain('scale');
  expect(codes.unknown).toMatchObject({ code: 'unknown-model' });
  expect(codes.badOptions).toMatchObject({ code: 'invalid-argument' });
});

test('the core answers `defaults` with one table, which sets the calls\' timeout', async ({ page }) => {
  await open(page, '?scene=empty');
  const d = await page.evaluate(async () => {
    const core = window.meshscope!.app.core;
    const defaults = await core.defaults();
    return { defaults, timeout: core.timeoutMs };
  });
  expect(d.defaults.limits.maxLevels).toBe(12);
  expect(d.defaults.collide.classicLevels).toBe(8);
  expect(d.defaults.bounds.levels).toBe(3);
  expect(d.defaults.cli.boundsLevels).toBe(12);
  expect(d.timeout).toBe(d.defaults.callTimeoutMs);
});

test('an empty scene shows the grid in perspective, not as flat lines', async ({ page }) => {
  await open(page, '?scene=empty');
  const shot = PNG.sync.read(await canvasShot(page));
  // Lines that recede into the view cross every row below the horizon; a level camera
  // shows only horizontal lines, which no row crosses.
  const crossings = (y: number) => {
    let n = 0;
    let prev = false;
    const d = shot.data;
    const red = (x: number) => d[(y * shot.width + x) * 4] ?? 0;
    // The background is the row's most common shade.
    const counts = new Map<number, number>();
    for (let x = 0; x < shot.width; x++) counts.set(red(x), (counts.get(red(x)) ?? 0) + 1);
    const bg = [...counts].sort((a, b) => b[1] - a[1])[0]![0];
    for (let x = 0; x < shot.width; x++) {
      const on = Math.abs(red(x) - bg) > 4;
      if (on && !prev) n++;
      prev = on;
    }
    return n;
  };
  const rows = [0.62, 0.7, 0.78].map((f) => crossings(Math.floor(shot.height * f)));
  for (const n of rows) expect(n).toBeGreaterThan(8);
});
