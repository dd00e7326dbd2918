// Contacts you can see: a box barely dipped into another (the shallow overlap, where the
// highlighted triangles lie inside the other box and smooth shading shows almost nothing of
// them) draws the intersection lines on screen, highlights both boxes, and "see through" shows
// the part of the curve behind the top box. Generated boxes, so no shared models are needed.

import type { Page } from '@playwright/test';
import { PNG } from 'pngjs';
import { canvasShot, card, expect, openApp, test } from './fixtures';

/** A closed box [-0.5, 0.5]³ with every face an n × n grid of quads (fine triangles, as a scan
 * has them), as OBJ text. */
function gridBox(n: number): string {
  const v: string[] = [];
  const f: string[] = [];
  // Each face: a corner and two edge directions, outward by the right-hand rule.
  const faces: [number[], number[], number[]][] = [
    [[-0.5, -0.5, 0.5], [1, 0, 0], [0, 1, 0]],
    [[0.5, -0.5, -0.5], [-1, 0, 0], [0, 1, 0]],
    [[0.5, -0.5, 0.5], [0, 0, -1], [0, 1, 0]],
    [[-0.5, -0.5, -0.5], [0, 0, 1], [0, 1, 0]],
    [[-0.5, 0.5, 0.5], [1, 0, 0], [0, 0, -1]],
    [[-0.5, -0.5, -0.5], [1, 0, 0], [0, 0, 1]],
  ];
  let base = 1;
  for (const [o, u, w] of faces) {
    for (let i = 0; i <= n; i++) {
      for (let j = 0; j <= n; j++) {
        const p = [0, 1, 2].map((k) => o[k]! + (u[k]! * i) / n + (w[k]! * j) / n);
        v.push(`v ${p.map((x) => x.toFixed(6)).join(' ')}`);
      }
    }
    const at = (i: number, j: number) => base + i * (n + 1) + j;
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) f.push(`f ${at(i, j)} ${at(i + 1, j)} ${at(i + 1, j + 1)}`, `f ${at(i, j)} ${at(i + 1, j + 1)} ${at(i, j + 1)}`);
    }
    base += (n + 1) * (n + 1);
  }
  return [...v, ...f].join('\n') + '\n';
}

/** Pixels of the canvas in the contact-line colour (#ffd000) and in the two highlight colours. */
async function pixels(page: Page): Promise<{ lines: number; focus: number; other: number }> {
  const img = PNG.sync.read(await canvasShot(page));
  const d = img.data;
  const out = { lines: 0, focus: 0, other: 0 };
  for (let i = 0; i < d.length; i += 4) {
    const [r, g, b] = [d[i]!, d[i + 1]!, d[i + 2]!];
    if (r > 235 && g > 190 && g < 230 && b < 50) out.lines++;
    if (r > 230 && g < 40 && b > 230) out.focus++;
    if (r < 40 && g > 230 && b > 100 && b < 160) out.other++;
  }
  return out;
}

const status = (page: Page) => page.locator('#panel-collide [data-collide="status"]');

test('a shallow overlap: the intersection lines are on screen in smooth shading, both boxes highlighted; see through shows more', async ({ page }) => {
  test.setTimeout(120_000);
  await openApp(page, '?scene=empty');
  const viewSize = () => page.locator('#canvas').evaluate((c) => `${c.clientWidth}x${c.clientHeight}`);
  const emptySize = await viewSize();
  const box = Buffer.from(gridBox(24));
  await page.locator('#file-input').setInputFiles({ name: 'box.obj', mimeType: 'model/obj', buffer: box });
  await expect(card(page, 'box.obj')).toHaveCount(1);
  await page.locator('#file-input').setInputFiles({ name: 'box.obj', mimeType: 'model/obj', buffer: box });
  await expect(card(page, 'box.obj (2)')).toHaveCount(1);
  // The small box stands on the big one, sunk 1.2% of the big box's side into it.
  await card(page, 'box.obj (2)').locator('dl').click();
  await page.evaluate(async () => {
    const { app } = window.meshscope!;
    const [a, b] = app.scene.models;
    await app.preview(a!.id, { position: [0, 0, 0], rotation: [0, 0, 0], scale: 1 });
    await app.preview(b!.id, { position: [0.07, 0.5 + 0.25 - 0.012, 0.05], rotation: [0, 0.3, 0], scale: 0.5 });
  });
  await expect(status(page)).toHaveAttribute('data-pairs', /^[1-9]\d*$/);
  await expect.poll(() => page.evaluate(() => window.meshscopeCollide!.idle())).toBe(true);
  const state = await page.evaluate(() => {
    const { app } = window.meshscope!;
    const c = window.meshscopeCollide!;
    const [a, b] = app.scene.models;
    const hit = c.last()!.hits[0]!;
    return { pairs: c.last()!.total, segments: hit.segments.length / 6, lines: c.lines.count(), big: c.highlights.count(a!.id), small: c.highlights.count(b!.id) };
  });
  // Both boxes are highlighted (the selected one and the other), and every crossing pair has
  // its segment drawn (nothing here only touches: no vertex lies on the other box).
  expect(state.big).toBeGreaterThan(0);
  expect(state.small).toBeGreaterThan(0);
  expect(state.segments).toBe(state.pairs);
  expect(state.lines).toBe(state.segments);
  // The footer's long collision status stays on one line: the view keeps its size (it lost 17
  // pixels of height here when the status wrapped, and a resize clears the canvas).
  expect(await viewSize()).toBe(emptySize);

  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press('1'); // smooth shading
  await page.keyboard.press('f');
  const on = await pixels(page);
  test.info().annotations.push({ type: 'pixels', description: `lines ${on.lines}, highlights ${on.focus} + ${on.other}` });
  // The curve around the small box's foot is on screen in the line colour. (The message says
  // what the page held if not: the one CI failure of this check read 0 line pixels.)
  const seen = () => page.evaluate(() => ({ lines: window.meshscopeCollide!.lines.count(), idle: window.meshscopeCollide!.idle(), selected: window.meshscope!.app.scene.selected?.name ?? null }));
  expect(on.lines, `pixels ${JSON.stringify(on)}, page ${JSON.stringify(await seen())}`).toBeGreaterThan(100);

  // Off: the colour was the lines' own.
  await page.getByRole('tab', { name: 'Collide' }).click();
  await page.locator('#panel-collide [data-control="contact-lines"]').uncheck();
  expect((await pixels(page)).lines).toBe(0);
  await page.locator('#panel-collide [data-control="contact-lines"]').check();

  // See through: the back of the curve, hidden by the small box, shows too.
  await page.locator('#panel-collide [data-control="see-through"]').check();
  const through = await pixels(page);
  test.info().annotations.push({ type: 'pixels', description: `see through: lines ${through.lines}` });
  expect(through.lines).toBeGreaterThan(on.lines * 1.2);
});

test('live updates reuse the highlight buffers: a small move uploads part of each list, nothing is rebuilt', async ({ page }) => {
  test.setTimeout(120_000);
  await openApp(page, '?scene=empty');
  const box = Buffer.from(gridBox(24));
  await page.locator('#file-input').setInputFiles({ name: 'box.obj', mimeType: 'model/obj', buffer: box });
  await expect(card(page, 'box.obj')).toHaveCount(1);
  await page.locator('#file-input').setInputFiles({ name: 'box.obj', mimeType: 'model/obj', buffer: box });
  await expect(card(page, 'box.obj (2)')).toHaveCount(1);
  await card(page, 'box.obj (2)').locator('dl').click();
  const steps = await page.evaluate(async () => {
    const { app } = window.meshscope!;
    const c = window.meshscopeCollide!;
    const [a, b] = app.scene.models;
    await app.preview(a!.id, { position: [0, 0, 0], rotation: [0, 0, 0], scale: 1 });
    const out: { uploads: { uploaded: number; allocated: boolean; full: number }[]; lineFloats: number; segments: number; pairs: number }[] = [];
    const settled = async () => {
      while (!c.idle()) await new Promise((r) => setTimeout(r, 5));
    };
    await settled();
    for (let k = 0; k < 6; k++) {
      c.highlights.takeUploads();
      await app.preview(b!.id, { position: [0.07 + k * 0.003, 0.738, 0.05], rotation: [0, 0.3, 0], scale: 0.5 });
      await settled();
      const hit = c.last()!.hits[0]!;
      // Upload order: the other box, then the selected one.
      const full = [c.highlights.count(a!.id) * 3, c.highlights.count(b!.id) * 3];
      const uploads = c.highlights.takeUploads().map((u, i) => ({ ...u, full: full[i] ?? 0 }));
      out.push({ uploads, lineFloats: c.lines.lastUpload(), segments: hit.segments.length / 6, pairs: c.last()!.total });
    }
    return out;
  });
  // From the second step on the buffers are reused (allocated only when they grow), and a
  // small move leaves part of each triangle list as it was. (The lines move with the model: a
  // move rewrites all of them.)
  const later = steps.slice(1);
  expect(later.every((s) => s.pairs > 0)).toBe(true);
  const allocations = later.flatMap((s) => s.uploads).filter((u) => u.allocated).length;
  expect(allocations).toBeLessThanOrEqual(1);
  const partial = later.flatMap((s) => s.uploads).filter((u) => !u.allocated && u.uploaded < u.full);
  expect(partial.length).toBeGreaterThan(0);
  test.info().annotations.push({ type: 'uploads', description: JSON.stringify(later.map((s) => ({ ...s, uploads: s.uploads.map((u) => u.uploaded) }))) });
});
