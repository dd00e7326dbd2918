// What a user sees: the app in Debian's Chromium on SwiftShader, against the production build.

import { type Page } from '@playwright/test';
import { canvasShot, card, cards, expect, openApp as open, test } from './fixtures';
import { readFileSync } from 'node:fs';
import { difference, summarize } from './image';
import { skipWithoutModels, modelPath, triangles } from './shared';

async function dropFile(page: Page, name: string, content: string): Promise<void> {
  const dataTransfer = await page.evaluateHandle(
    ([n, c]) => {
      const dt = new DataTransfer();
      dt.items.add(new File([c], n, { type: 'model/obj' }));
      return dt;
    },
    [name, content] as const,
  );
  await page.dispatchEvent('#viewport', 'drop', { dataTransfer });
}

async function expectTriangles(page: Page, name: string, count: number): Promise<void> {
  const c = card(page, name).last();
  await expect(c).toHaveAttribute('data-triangles', String(count));
  await expect(c.locator('[data-stat="triangles"]')).toHaveText(count.toLocaleString('en-US'));
}

test('WebGL is a real SwiftShader context', async ({ page }) => {
  await open(page, '?scene=empty');
  // The long renderer string is a tooltip, not the footer's width.
  await expect(page.locator('#renderer')).toHaveAttribute('title', /SwiftShader/);
  const info = await page.evaluate(() => window.meshscope?.rendererInfo() ?? '');
  expect(info).toContain('SwiftShader');
  expect(info).toContain('WebGL 2.0');
});

test('default scene: the armadillo and the car, side by side at comparable size, in view', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await open(page, '?scene=empty');
  const empty = await canvasShot(page);
  // The empty halves now, from the same page: the canvas stands where it will with the models.
  const box = await page.locator('#canvas').boundingBox();
  const half = (x: number) => page.screenshot({ clip: { x: box!.x + x, y: box!.y, width: box!.width / 2, height: box!.height } });
  const [emptyLeft, emptyRight] = [await half(0), await half(box!.width / 2)];
  await open(page);
  await expect(cards(page)).toHaveCount(2);
  await expectTriangles(page, 'armadillo.obj', triangles('armadillo.obj'));
  await expectTriangles(page, 'car.obj', triangles('car.obj'));
  await expect(card(page, 'car.obj').locator('[data-stat="parts"]')).toHaveText('8');

  const placed = await page.evaluate(() =>
    window.meshscope!.app.scene.models.map((m) => {
      const { min, max } = m.stats.bbox;
      const s = m.placement.scale;
      const x = m.placement.position[0];
      return { name: m.name, longest: Math.max(...[0, 1, 2].map((k) => (max[k]! - min[k]!) * s)), left: x + min[0]! * s, right: x + max[0]! * s };
    }),
  );
  expect(placed.map((p) => p.name)).toEqual(['armadillo.obj', 'car.obj']);
  for (const p of placed) expect(p.longest).toBeCloseTo(1, 5);
  expect(placed[0]!.right).toBeLessThan(placed[1]!.left);
  const inView = await page.evaluate(() => window.meshscope!.inView());
  expect(inView).toHaveLength(2);
  for (const [id, visible] of inView) expect(visible, `model ${id} inside the camera's view`).toBe(true);

  // Both halves of the view show something the empty scene does not.
  const full = await canvasShot(page);
  expect(await page.locator('#canvas').boundingBox()).toEqual(box);
  expect(difference(emptyLeft, await half(0))).toBeGreaterThan(0.03);
  expect(difference(emptyRight, await half(box!.width / 2))).toBeGreaterThan(0.03);
  expect(difference(empty, full)).toBeGreaterThan(0.05);
});

test('open by picker and by drop: counts as PROVENANCE.md, pixels on the canvas', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await open(page, '?scene=empty');
  const before = await canvasShot(page);
  await page.locator('#file-input').setInputFiles(modelPath('spot.obj'));
  await expectTriangles(page, 'spot.obj', triangles('spot.obj'));
  await expect(card(page, 'spot.obj').locator('[data-stat="vertices"]')).toHaveText('2,930');
  await expect(card(page, 'spot.obj').locator('[data-stat="volume"]')).toContainText('0.718259');

  await dropFile(page, 'car.obj', readFileSync(modelPath('car.obj'), 'latin1'));
  await expectTriangles(page, 'car.obj', triangles('car.obj'));
  await expect(cards(page)).toHaveCount(2);

  const after = await canvasShot(page);
  const s = summarize(after);
  expect(s.colours).toBeGreaterThan(200);
  expect(s.nonBackground).toBeGreaterThan(0.05);
  expect(difference(before, after)).toBeGreaterThan(0.05);
});

test('a picked file readies the core for its size before its bytes are sent', async ({ page }) => {
  await open(page, '?scene=empty');
  // Every worker call of the pick, in order, with what it answered.
  await page.evaluate(() => {
    const { core } = window.meshscope!.app;
    const call = core.call.bind(core);
    const seen: [string, unknown][] = [];
    (window as unknown as { seen: typeof seen }).seen = seen;
    core.call = ((method: string, args: unknown, options?: unknown) => {
      const reply = call(method as never, args as never, options as never);
      void reply.then((r: unknown) => seen.push([method, method === 'prepareLoad' ? r : null]));
      return reply;
    }) as typeof core.call;
  });
  const text = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n';
  await page.locator('#file-input').setInputFiles({ name: 'one.obj', mimeType: 'model/obj', buffer: Buffer.from(text) });
  await expectTriangles(page, 'one.obj', 1);
  const seen = await page.evaluate(() => (window as unknown as { seen: [string, unknown][] }).seen);
  expect(seen.slice(0, 2)).toEqual([
    ['prepareLoad', { ready: true }],
    ['load', null],
  ]);
});

test('several files at once, .mtl with its .obj; an open mesh says why it has no volume', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles([modelPath('car.mtl'), modelPath('car.obj'), modelPath('stanford-bunny.obj')]);
  await expectTriangles(page, 'car.obj', triangles('car.obj'));
  await expectTriangles(page, 'stanford-bunny.obj', triangles('stanford-bunny.obj'));
  await expect(card(page, 'stanford-bunny.obj').locator('[data-stat="volume"]')).toHaveText('none — open surface: 223 boundary edges');
  await expect(card(page, 'car.obj').locator('.warnings')).toHaveCount(0);
});

test('a bad file shows its error with the line, and every other model stays', async ({ page }) => {
  await open(page, '?scene=empty');
  const good = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n';
  await page.locator('#file-input').setInputFiles({ name: 'tetra.obj', mimeType: 'model/obj', buffer: Buffer.from(good) });
  await expectTriangles(page, 'tetra.obj', 4);
  const before = await canvasShot(page);

  await page.locator('#file-input').setInputFiles({ name: 'bad.obj', mimeType: 'model/obj', buffer: Buffer.from('v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n') });
  const error = page.locator('.card.error[data-error-for="bad.obj"]');
  await expect(error).toContainText("line 3: vertex y coordinate 'nan' is not finite");
  await page.locator('#file-input').setInputFiles({ name: 'empty.obj', mimeType: 'model/obj', buffer: Buffer.alloc(0) });
  await expect(page.locator('.card.error[data-error-for="empty.obj"]')).toContainText('no faces');
  await page.locator('#file-input').setInputFiles({ name: 'notes.txt', mimeType: 'text/plain', buffer: Buffer.from('hello') });
  await expect(page.locator('.card.error[data-error-for="notes.txt"]')).toContainText('not a model file');

  await expect(cards(page)).toHaveCount(1);
  await expectTriangles(page, 'tetra.obj', 4);
  expect(difference(before, await canvasShot(page))).toBeLessThan(0.01);

  await error.getByRole('button', { name: /dismiss/i }).click();
  await expect(error).toHaveCount(0);
});

test('a panic in the core is reported, and the worker carries on with every model', async ({ page }) => {
  await open(page, '?scene=empty');
  const tri = (n: string) => ({ name: n, mimeType: 'model/obj', buffer: Buffer.from('v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n') });
  await page.locator('#file-input').setInputFiles([tri('a.obj'), tri('b.obj')]);
  await expect(cards(page)).toHaveCount(2);

  await page.evaluate(() => window.meshscope!.app.debugPanic('boom'));
  const error = page.locator('.card.error[data-error-for="core"]');
  await expect(error).toContainText('debugPanic: boom');
  await expect(error).toContainText('restarted');
  await expect(cards(page)).toHaveCount(2);

  // The restarted core still holds both models by their ids, and takes new work.
  await card(page, 'a.obj').getByRole('button', { name: /remove/i }).click();
  await expect(cards(page)).toHaveCount(1);
  await expect(page.locator('.card.error')).toHaveCount(1);
  await page.locator('#file-input').setInputFiles(tri('c.obj'));
  await expectTriangles(page, 'c.obj', 2);
});

test('shading: smooth, flat and wireframe draw differently, by button and by key', async ({ page }) => {
  await open(page);
  await expect(cards(page)).toHaveCount(2);
  const smooth = await canvasShot(page);
  await page.getByRole('radio', { name: 'Wireframe' }).check();
  const wire = await canvasShot(page);
  expect(difference(smooth, wire)).toBeGreaterThan(0.02);
  await page.locator('body').press('2');
  await expect(page.getByLabel('Flat')).toBeChecked();
  const flat = await canvasShot(page);
  expect(difference(smooth, flat)).toBeGreaterThan(0.005);
  expect(difference(wire, flat)).toBeGreaterThan(0.02);
  await page.locator('body').press('1');
  await expect(page.getByLabel('Smooth')).toBeChecked();
  expect(difference(smooth, await canvasShot(page))).toBeLessThan(0.002);
});

test('removing a model takes it off the list and the screen', async ({ page }) => {
  await open(page);
  await expect(cards(page)).toHaveCount(2);
  const both = await canvasShot(page);
  await card(page, 'car.obj').getByRole('button', { name: /remove/i }).click();
  await expect(cards(page)).toHaveCount(1);
  await expect(card(page, 'armadillo.obj')).toHaveCount(1);
  expect(difference(both, await canvasShot(page))).toBeGreaterThan(0.02);
});
