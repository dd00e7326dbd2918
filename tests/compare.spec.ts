// The Compare tab: a level of spot.obj coloured by each vertex's distance to the original
// (every vertex coloured, the legend's top the largest distance, never above the level's
// two-sided error, which measures every vertex too), the ramp on screen; moving A clears it.

import type { Page } from '@playwright/test';
import { PNG } from 'pngjs';
import { canvasShot, expect, test } from './fixtures';
import { openLevel } from './inspect';
import { skipWithoutModels } from './shared';

const panel = (page: Page) => page.locator('#panel-compare');

/** Canvas pixels of the ramp's two ends: [blue-ish, red-ish]. */
async function rampPixels(page: Page): Promise<[number, number]> {
  const img = PNG.sync.read(await canvasShot(page));
  let blue = 0;
  let red = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    const [r, g, b] = [img.data[i]!, img.data[i + 1]!, img.data[i + 2]!];
    if (b > 200 && r < 60 && g < 120) blue++;
    if (r > 200 && g < 80 && b < 60) red++;
  }
  return [blue, red];
}

/** Per canvas half: pixels of the ramp's cyan-to-green middle, and of the plain model colour. */
async function halves(page: Page): Promise<[{ ramp: number; model: number }, { ramp: number; model: number }]> {
  const img = PNG.sync.read(await canvasShot(page));
  const out: [{ ramp: number; model: number }, { ramp: number; model: number }] = [{ ramp: 0, model: 0 }, { ramp: 0, model: 0 }];
  for (let y = 0; y < img.height; y++) {
    for (let x = 0; x < img.width; x++) {
      const i = 4 * (y * img.width + x);
      const [r, g, b] = [img.data[i]!, img.data[i + 1]!, img.data[i + 2]!];
      const half = out[x < img.width / 2 ? 0 : 1];
      if (g > 180 && b > 150 && r < 100) half.ramp++;
      if (r > g && g > b && r - b > 40) half.model++;
    }
  }
  return out;
}

test.describe('with the shared models', () => {
  test.skip(...skipWithoutModels());

  test('a 5% level of spot.obj against its original: every vertex coloured, the legend up to the largest distance', async ({ page }) => {
    await openLevel(page, 'spot.obj', 'qem', 5);
    const simplify = page.locator('#panel-simplify');
    const before = await rampPixels(page);
    const middle = async () => (await halves(page)).reduce((n, h) => n + h.ramp, 0);
    const middleBefore = await middle();
    await page.locator('[role="tab"][data-tab="compare"]').click();
    await expect(panel(page).locator('[data-control="against"]')).toContainText('spot.obj (its original)');
    await panel(page).locator('[data-action="compare-ab"]').click();
    const status = panel(page).locator('[data-compare="status"]');
    await expect(status).toHaveAttribute('data-state', 'done');
    const r = await page.evaluate(() => {
      const { app } = window.meshscope!;
      const level = app.scene.selected!;
      return { vertices: level.stats.vertices, colored: window.meshscopeCompare!.view.colored(level.id), last: window.meshscopeCompare!.last()! };
    });
    expect(r.colored).toBe(r.vertices);
    expect(r.last.max).toBeGreaterThan(0);
    expect(Number(await status.getAttribute('data-max'))).toBe(r.last.max);
    // One-sided, per vertex: the line says so, beside the level's two-sided area mean.
    await expect(status).toContainText(`'s ${r.vertices} vertices to spot.obj's surface: max `);
    await expect(status).toContainText('mean over the vertices');
    expect(Number(await status.getAttribute('data-max-percent'))).toBeCloseTo((100 * r.last.max) / r.last.diagonal, 9);
    // The level's error (two-sided, every vertex among the samples, % of the original's
    // diagonal) bounds the largest vertex distance.
    const error = Number((await simplify.locator('[data-simplify="status"]').textContent())!.match(/error max ([\d.]+)%/)![1]);
    expect((100 * r.last.max) / r.last.diagonal).toBeLessThanOrEqual(error * 1.01 + 1e-9);
    await expect(panel(page).locator('[data-compare="legend"]')).toBeVisible();
    await expect(panel(page).locator('[data-compare="legend"] [data-tick="1"]')).toContainText('%');
    // The ramp is on screen: blue where the level lies on the original (the gizmo's own red
    // and blue are there before and after), and its cyan-to-green middle, which the textured
    // spot never shows by itself.
    const after = await rampPixels(page);
    expect(after[0]).toBeGreaterThan(before[0]);
    expect(await middle()).toBeGreaterThan(middleBefore + 500);
    await page.screenshot({ path: test.info().outputPath('compare.png') });
    // Split: A (coloured) alone on the left half, B (plain) alone on the right, one camera.
    await panel(page).locator('[data-control="split"]').check();
    await expect.poll(() => page.evaluate(() => window.meshscopeCompare!.view.splitFrames)).toBeGreaterThan(0);
    const [left, right] = await halves(page);
    expect(left.ramp).toBeGreaterThan(50);
    expect(right.ramp).toBe(0);
    expect(right.model).toBeGreaterThan(200);
    // A click picks through the half it is on, with that half's camera: the level at the
    // middle of the left half, the original at the middle of the right (through the whole
    // canvas's camera that point is beside both models).
    const pair = (await page.evaluate(() => window.meshscopeCompare!.view.splitPair))!;
    const canvas = (await page.locator('#canvas').boundingBox())!;
    const pickAt = (fx: number) => page.evaluate((x) => window.meshscope!.app.pickAt(x, 0), 2 * fx - 1);
    expect(await pickAt(0.25)).toBe(pair.a);
    expect(await pickAt(0.75)).toBe(pair.b);
    // The same point through the whole canvas's camera (split picking off) hits neither.
    const unsplit = await page.evaluate(async () => {
      const { app } = window.meshscope!;
      const pair = window.meshscopeCompare!.view.splitPair!;
      app.viewer.setSplitPicking(null);
      const id = await app.pickAt(0.5, 0);
      app.viewer.setSplitPicking({ left: pair.a, right: pair.b });
      return id;
    });
    expect(unsplit).toBeNull();
    // A real click on the left half selects the level (as it was: the comparison stays).
    await page.mouse.click(canvas.x + 0.25 * canvas.width, canvas.y + canvas.height / 2);
    expect(await page.evaluate(() => window.meshscope!.app.scene.selected?.id)).toBe(pair.a);
    await panel(page).locator('[data-control="split"]').uncheck();
    // Moving A ends the comparison.
    await page.locator('#panel-transform [data-field="position-x"]').fill('3');
    await page.locator('#panel-transform [data-field="position-x"]').press('Tab');
    await expect(status).toHaveAttribute('data-state', 'idle');
    expect(await page.evaluate(() => window.meshscopeCompare!.view.colored(window.meshscope!.app.scene.selected!.id))).toBe(0);
  });
});
