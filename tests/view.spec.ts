// Views and framing: standard views on numpad keys and buttons, the axis indicator, frame
// selected (F, numpad .), new files framed and their cards scrolled into view, and a PNG
// without the gizmo and the selection box.

import { type Download, type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { canvasShot, card, cards, expect, openApp as open, test } from './fixtures';
import { torusObj } from './generate';
import { difference } from './image';
import { cliJson, repoRoot } from './shared';

const direction = (page: Page) => page.evaluate(() => window.meshscope!.app.viewer.viewDirection());

async function expectDirection(page: Page, want: [number, number, number]): Promise<void> {
  const n = Math.hypot(...want);
  await expect.poll(async () => (await direction(page)).map((v, k) => Math.abs(v - want[k]! / n) < 1e-3).every(Boolean)).toBe(true);
}

/** Pixels in the canvas's bottom-left square (where the axis indicator is) close to a colour. */
function countNear(png: Buffer, rgb: [number, number, number], square: number): number {
  const img = PNG.sync.read(png);
  let n = 0;
  for (let y = img.height - square; y < img.height; y++) {
    for (let x = 0; x < square; x++) {
      const i = (y * img.width + x) * 4;
      if (rgb.every((c, k) => Math.abs((img.data[i + k] ?? 0) - c) < 40)) n++;
    }
  }
  return n;
}

test('numpad 1 / 3 / 7 / 5 and the toolbar buttons give front, side, top and iso; Ctrl gives the opposite side', async ({ page }) => {
  await open(page);
  const canvas = page.locator('#canvas');
  await page.keyboard.press('Numpad7');
  await expectDirection(page, [0, 1, 0]);
  const top = await canvas.screenshot();
  await page.keyboard.press('Numpad1');
  await expectDirection(page, [0, 0, 1]);
  const front = await canvas.screenshot();
  expect(difference(top, front)).toBeGreaterThan(0.02);
  await page.keyboard.press('Numpad3');
  await expectDirection(page, [1, 0, 0]);
  await page.keyboard.press('Control+Numpad1');
  await expectDirection(page, [0, 0, -1]);
  await page.keyboard.press('Numpad5');
  await expectDirection(page, [1, 1, 1]);
  // The top-row digits still switch shading, not the view.
  await page.keyboard.press('3');
  await expect(page.locator('input[name="shading"][value="wireframe"]')).toBeChecked();
  await expectDirection(page, [1, 1, 1]);
  await page.keyboard.press('1');
  for (const [name, want] of [['Top', [0, 1, 0]], ['Side', [1, 0, 0]], ['Front', [0, 0, 1]], ['Iso', [1, 1, 1]]] as const) {
    await page.locator('#toolbar .views').getByRole('button', { name, exact: true }).click();
    await expectDirection(page, [...want]);
  }
  // The help lists the view keys.
  await page.keyboard.press('Shift+?');
  await expect(page.locator('#help')).toContainText('Numpad 7');
  await expect(page.locator('#help')).toContainText('top view');
});

test('an axis indicator in the corner turns with the view: red x, green y, blue z', async ({ page }) => {
  await open(page);
  const canvas = page.locator('#canvas');
  const square = 84;
  await page.keyboard.press('Numpad1');
  await expectDirection(page, [0, 0, 1]);
  const front = await canvas.screenshot();
  // From the front, x points right and y up: red and green show, blue is seen end on.
  expect(countNear(front, [0xe5, 0x53, 0x4b], square)).toBeGreaterThan(20);
  expect(countNear(front, [0x57, 0xab, 0x5a], square)).toBeGreaterThan(20);
  await page.keyboard.press('Numpad3');
  await expectDirection(page, [1, 0, 0]);
  const side = await canvas.screenshot();
  expect(countNear(side, [0x53, 0x9b, 0xf5], square)).toBeGreaterThan(20);
  const crop = (png: Buffer) => {
    const img = PNG.sync.read(png);
    const out = new PNG({ width: square, height: square });
    PNG.bitblt(img, out, 0, img.height - square, square, square, 0, 0);
    return PNG.sync.write(out);
  };
  expect(difference(crop(front), crop(side))).toBeGreaterThan(0.03);
});

test('F and numpad . frame the selected model; Home and the button frame all', async ({ page }) => {
  await open(page);
  const target = () => page.evaluate(() => window.meshscope!.app.viewer.orbit.target.toArray());
  const centreOf = (name: string) =>
    page.evaluate(async (n) => {
      const { app } = window.meshscope!;
      const m = app.scene.models.find((x) => x.name === n)!;
      const b = await app.core.call('placedBox', { id: m.id });
      return [0, 1, 2].map((k) => (b.min[k]! + b.max[k]!) / 2);
    }, name);
  const all = await target();
  await card(page, 'car.obj').locator('dl').click();
  await page.keyboard.press('f');
  const car = await centreOf('car.obj');
  await expect.poll(async () => (await target()).every((v, k) => Math.abs(v - car[k]!) < 1e-6)).toBe(true);
  const inView = async () => new Map(await page.evaluate(() => window.meshscope!.inView()));
  const carId = await page.evaluate(() => window.meshscope!.app.scene.selected!.id);
  expect((await inView()).get(carId)).toBe(true);
  await page.keyboard.press('Home');
  await expect.poll(async () => (await target()).every((v, k) => Math.abs(v - all[k]!) < 1e-6)).toBe(true);
  await card(page, 'armadillo.obj').locator('dl').click();
  await page.keyboard.press('NumpadDecimal');
  const arm = await centreOf('armadillo.obj');
  await expect.poll(async () => (await target()).every((v, k) => Math.abs(v - arm[k]!) < 1e-6)).toBe(true);
  await page.locator('#frame').click();
  await expect.poll(async () => (await target()).every((v, k) => Math.abs(v - all[k]!) < 1e-6)).toBe(true);
});

test('newly opened files are framed and the last card is scrolled into view', async ({ page }) => {
  await open(page);
  const files = Array.from({ length: 7 }, (_, i) => ({ name: `ring-${i}.obj`, mimeType: 'model/obj', buffer: Buffer.from(torusObj(16, 8)) }));
  await page.locator('#file-input').setInputFiles(files);
  await expect(cards(page)).toHaveCount(9);
  const last = card(page, 'ring-6.obj');
  await expect(last).toBeInViewport();
  // The side list really scrolls (the test would pass trivially if everything fitted).
  const side = await page.locator('#side').evaluate((el) => ({ scroll: el.scrollTop, overflow: el.scrollHeight > el.clientHeight }));
  expect(side.overflow).toBe(true);
  expect(side.scroll).toBeGreaterThan(0);
  const seen = new Map(await page.evaluate(() => window.meshscope!.inView()));
  expect([...seen.values()].every(Boolean)).toBe(true);
});

async function png(page: Page, shift = false): Promise<Buffer> {
  const wait = page.waitForEvent('download');
  await page.locator('#snapshot').click({ modifiers: shift ? ['Shift'] : [] });
  const d: Download = await wait;
  expect(d.suggestedFilename()).toBe('meshscope-view.png');
  return readFileSync((await d.path())!);
}

test('the PNG leaves out the gizmo, the selection box and the axis indicator; Shift-click keeps them', async ({ page }) => {
  await open(page);
  await page.keyboard.press('Escape');
  await expect(cards(page).and(page.locator('.selected'))).toHaveCount(0);
  const plain = await png(page);
  await card(page, 'car.obj').locator('dl').click();
  await expect.poll(() => page.evaluate(() => window.meshscope!.gizmo.pivotWorld() !== null)).toBe(true);
  const selected = await png(page);
  const withChrome = await png(page, true);
  // Same picture with and without a selection; the chrome is really there when asked for.
  expect(difference(plain, selected)).toBeLessThan(0.001);
  expect(difference(plain, withChrome)).toBeGreaterThan(0.002);
  const s = PNG.sync.read(plain);
  expect(s.width).toBeGreaterThan(100);
});

// ---- the bounds overlay

const bounds = (page: Page) => page.locator('#panel-bounds');

async function boundsSettled(page: Page): Promise<void> {
  await expect(bounds(page).locator('[data-stat="status"]')).toHaveAttribute('data-state', 'done', { timeout: 60_000 });
  await expect(bounds(page)).toHaveAttribute('data-busy', 'false');
}

test('the toolbar Bounds toggle owns the overlay: on with the tab, kept on other tabs only while on', async ({ page }) => {
  await open(page);
  await card(page, 'armadillo.obj').locator('dl').click();
  const toggle = page.locator('#bounds-overlay');
  await expect(toggle).toHaveAttribute('aria-pressed', 'false');
  const none = await canvasShot(page);
  await page.getByRole('tab', { name: 'Bounds' }).click();
  await boundsSettled(page);
  await expect(toggle).toHaveAttribute('aria-pressed', 'true');
  const drawn = bounds(page).locator('[data-stat="drawn"]');
  await expect(drawn).not.toHaveAttribute('data-segments', '0');
  const on = await canvasShot(page);
  expect(difference(none, on)).toBeGreaterThan(0.002);
  // Another tab: still drawn, because the toggle is on (and says so).
  await page.getByRole('tab', { name: 'Simplify' }).click();
  expect(difference(on, await canvasShot(page))).toBeLessThan(0.001);
  // Off: gone from the picture, on this tab too.
  await toggle.click();
  await expect(toggle).toHaveAttribute('aria-pressed', 'false');
  await expect(drawn).toHaveAttribute('data-segments', '0');
  expect(difference(none, await canvasShot(page))).toBeLessThan(0.001);
  // A new selection on another tab with the toggle off computes and draws nothing.
  await card(page, 'car.obj').locator('dl').click();
  await expect(drawn).toHaveAttribute('data-segments', '0');
  // On again from the toolbar, without opening the tab: the car's boxes are drawn.
  await toggle.click();
  await expect(drawn).not.toHaveAttribute('data-segments', '0', { timeout: 60_000 });
  await expect(bounds(page)).toBeHidden();
});

test('all levels of a deep tree say they are heavy; one level is light; "1 box" at level 0', async ({ page }) => {
  test.setTimeout(120_000);
  await open(page);
  await card(page, 'armadillo.obj').locator('dl').click();
  await page.getByRole('tab', { name: 'Bounds' }).click();
  const p = bounds(page);
  await p.locator('[data-control="level"]').fill('0');
  await boundsSettled(page);
  await expect(p.locator('[data-stat="boxes"]')).toHaveText('1 box');
  await expect(p.locator('[data-stat="spheres"]')).toHaveText('1 sphere');
  const drawn = p.locator('[data-stat="drawn"]');
  await expect(drawn).toContainText('1 box (12 edges)');
  // The coverage chart's level axis ticks on whole levels only (no 2.5 or 7.5).
  await p.locator('[data-control="level"]').fill('10');
  await boundsSettled(page);
  const ticks = await p.locator('[data-chart="coverage"]').evaluate((el) => (el as HTMLElement & { chart?: { xTicks(): number[] } }).chart?.xTicks() ?? []);
  expect(ticks.length).toBeGreaterThan(2);
  expect(ticks.every((t) => Number.isInteger(t))).toBe(true);
  await p.locator('[data-control="level"]').fill('9');
  await p.locator('[data-control="spheres"]').check();
  await boundsSettled(page);
  await expect(drawn).toHaveAttribute('data-heavy', 'false');
  await p.locator('[data-control="level"]').fill('12');
  await p.locator('[data-control="show"]').selectOption('all');
  await boundsSettled(page);
  await expect(drawn).toHaveAttribute('data-heavy', 'true');
  await expect(drawn).toContainText('heavy');
  const total = Number(await drawn.getAttribute('data-boxes')) + Number(await drawn.getAttribute('data-spheres'));
  expect(total).toBeGreaterThan(3000);
});

test('the volume line, its chart and the CLI give one number at the default step; no "-0.00%"', async ({ page }) => {
  test.setTimeout(120_000);
  await open(page);
  await card(page, 'armadillo.obj').locator('dl').click();
  await page.getByRole('tab', { name: 'Bounds' }).click();
  await boundsSettled(page);
  const p = bounds(page);
  const line = p.locator('[data-stat="sampled-error"]');
  await expect(p.locator('[data-stat="convergence"]')).toHaveText(/from the exact one/, { timeout: 60_000 });
  const step = Number(await line.getAttribute('data-step'));
  const cliStep = cliJson<{ volume: { step: number; sampled: number } }>('bounds', join(repoRoot, 'public', 'models', 'armadillo.obj'), '--levels', '3');
  expect(step).toBe(cliStep.volume.step);
  const sampled = Number(await p.locator('[data-stat="sampled-volume"]').getAttribute('data-value'));
  expect(sampled).toBe(cliStep.volume.sampled);
  // The text's percentage is the chart's side/128 point.
  const text = (await line.textContent()) ?? '';
  const pct = Number(/([-+]?\d+\.\d+)% vs exact/.exec(text)?.[1]);
  const cp = JSON.parse((await p.locator('[data-chart="convergence"]').getAttribute('data-points')) ?? '[]') as { series: number; x: number; y: number }[];
  const at128 = cp.filter((q) => q.series === 0 && Math.abs(2 ** q.x - 128) < 1e-3);
  expect(at128).toHaveLength(1);
  expect(pct).toBeCloseTo(at128[0]!.y, 2);
  // Typing the shown step back gives the same computation.
  const field = p.locator('[data-control="step"]');
  await expect(field).toHaveValue(String(step));
  await field.fill(String(step));
  await field.press('Enter');
  await boundsSettled(page);
  expect(Number(await p.locator('[data-stat="sampled-volume"]').getAttribute('data-value'))).toBe(sampled);
  for (const t of [text, (await p.locator('[data-stat="convergence"]').textContent()) ?? '']) expect(t).not.toContain('-0.00%');
});

test('a window resized while frames are held (a collide query running) shows the scene, never an empty view', async ({ page }) => {
  await open(page);
  await page.setViewportSize({ width: 1200, height: 760 });
  await expect(cards(page)).toHaveCount(2);
  const before = await canvasShot(page);
  // Frames held until released, as for a live query that has not answered.
  await page.evaluate(() => {
    const w = window as unknown as { release?: () => void };
    window.meshscope!.app.viewer.hold(new Promise<void>((r) => (w.release = r)), 60_000);
  });
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const held = await page.locator('#canvas').screenshot();
  await page.evaluate(() => (window as unknown as { release: () => void }).release());
  const after = await canvasShot(page);
  // The held frame is the scene at the new size (a cleared canvas differs from it almost
  // everywhere: background, grid and models gone).
  expect(difference(held, after)).toBeLessThan(0.01);
  expect(PNG.sync.read(before).width).not.toBe(PNG.sync.read(after).width);
});
