// The Measure tab on boxes made here: two clicks on a face give the distance between the
// points (scene and file units, against the points' own coordinates), two faces at right angles
// give 90°, and two boxes side by side give the clearance their placements imply, its closest
// points drawn.

import type { Page } from '@playwright/test';
import { card, drawn, expect, openApp, test } from './fixtures';

const panel = (page: Page) => page.locator('#panel-measure');
const result = (page: Page) => panel(page).locator('[data-measure="result"]');

/** The box [0, s]³, outward-facing, two triangles per side. */
function box(s: number): string {
  const v = [0, 1, 2, 3, 4, 5, 6, 7].map((k) => `v ${k & 1 ? s : 0} ${k & 2 ? s : 0} ${k & 4 ? s : 0}`);
  return v.join('\n') + '\nf 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n';
}

async function openBox(page: Page, name: string, s: number): Promise<void> {
  await page.locator('#file-input').setInputFiles({ name, mimeType: 'model/obj', buffer: Buffer.from(box(s)) });
  await expect(card(page, name)).toHaveClass(/selected/);
}

/** Clicks the canvas where the point `(u, v, w)` of model 0's file coordinates shows. */
async function clickAt(page: Page, local: [number, number, number]): Promise<[number, number, number]> {
  const { x, y, world } = await page.evaluate((p) => {
    const { app } = window.meshscope!;
    const object = app.viewer.object(app.scene.models[0]!.id)!;
    object.updateMatrixWorld(true);
    const w = object.localToWorld(new (object.position.constructor as new (a: number, b: number, c: number) => typeof object.position)(...p));
    const world = w.toArray();
    const ndc = w.project(app.viewer.threeCamera);
    const r = document.getElementById('canvas')!.getBoundingClientRect();
    return { x: r.left + ((ndc.x + 1) / 2) * r.width, y: r.top + ((1 - ndc.y) / 2) * r.height, world };
  }, local);
  await page.mouse.click(x, y);
  return world as [number, number, number];
}

test('distance between two clicked points and the angle between two faces of a box', async ({ page }) => {
  await openApp(page, '?scene=empty');
  await openBox(page, 'box.obj', 2);
  await page.locator('[role="tab"][data-tab="measure"]').click();
  // No gizmo under the clicks: nothing selected.
  await page.evaluate(() => window.meshscope!.app.scene.select(null));
  await drawn(page);
  // Two points on the front face (z = 2 in the file).
  const a = await clickAt(page, [0.4, 0.6, 2]);
  await expect(result(page)).toHaveAttribute('data-state', 'picking');
  const b = await clickAt(page, [1.6, 1.4, 2]);
  await expect(result(page)).toHaveAttribute('data-state', 'done');
  const picks = await page.evaluate(() => window.meshscopeMeasure!.picks().map((p) => p.point));
  // Each pick lies where it was clicked (to a pixel's width).
  const scale = await page.evaluate(() => window.meshscope!.app.scene.models[0]!.placement.scale);
  for (const [p, want] of [[picks[0]!, a], [picks[1]!, b]] as const) {
    expect(Math.hypot(p[0] - want[0], p[1] - want[1], p[2] - want[2])).toBeLessThan(0.01 * 2 * scale);
  }
  const shown = Number(await result(page).getAttribute('data-distance'));
  expect(shown).toBeCloseTo(Math.hypot(picks[1]![0] - picks[0]![0], picks[1]![1] - picks[0]![1], picks[1]![2] - picks[0]![2]), 9);
  // In the file's units: the scale taken out; the clicked points are 1.2 × 0.8 apart there.
  expect(Number(await result(page).getAttribute('data-file-distance'))).toBeCloseTo(Math.hypot(1.2, 0.8), 1);
  expect(shown / scale).toBeCloseTo(Number(await result(page).getAttribute('data-file-distance')), 9);
  expect(await page.evaluate(() => window.meshscopeMeasure!.view.counts())).toEqual({ points: 2, lines: 1 });

  // The front face (z = 2) and the top face (y = 2): 90°.
  await panel(page).locator('[data-control="mode"]').selectOption('angle');
  await clickAt(page, [1, 1, 2]);
  await expect(result(page)).toHaveAttribute('data-state', 'picking');
  await clickAt(page, [1, 2, 1]);
  await expect(result(page)).toHaveAttribute('data-state', 'done');
  expect(Number(await result(page).getAttribute('data-angle'))).toBeCloseTo(90, 6);
  // Two points on one face: 0°.
  await clickAt(page, [0.5, 0.5, 2]);
  await expect(result(page)).toHaveAttribute('data-state', 'picking');
  await clickAt(page, [1.5, 1.5, 2]);
  await expect(result(page)).toHaveAttribute('data-state', 'done');
  expect(Number(await result(page).getAttribute('data-angle'))).toBeCloseTo(0, 6);
});

test('clearance between two boxes side by side: the gap their placements leave, closest points drawn', async ({ page }) => {
  await openApp(page, '?scene=empty');
  await openBox(page, 'a.obj', 1);
  await openBox(page, 'b.obj', 1);
  await page.locator('[role="tab"][data-tab="measure"]').click();
  await panel(page).locator('[data-control="mode"]').selectOption('clearance');
  await card(page, 'a.obj').locator('dl').click();
  await panel(page).locator('[data-control="other"]').selectOption({ label: 'b.obj' });
  await panel(page).locator('[data-action="clearance"]').click();
  await expect(result(page)).toHaveAttribute('data-state', 'done');
  // The gap of two axis-aligned boxes [p, p + s]³, from their placements alone.
  const gap = await page.evaluate(() => {
    const [a, b] = window.meshscope!.app.scene.models.map((m) => m.placement);
    let sq = 0;
    for (let k = 0; k < 3; k++) {
      const d = Math.max(0, b!.position[k]! - (a!.position[k]! + a!.scale), a!.position[k]! - (b!.position[k]! + b!.scale));
      sq += d * d;
    }
    return Math.sqrt(sq);
  });
  expect(gap).toBeGreaterThan(0);
  expect(Number(await result(page).getAttribute('data-clearance'))).toBeCloseTo(gap, 6);
  expect(await page.evaluate(() => window.meshscopeMeasure!.view.counts())).toEqual({ points: 2, lines: 1 });
  const c = await page.evaluate(() => window.meshscopeMeasure!.clearance()!.clearance!);
  expect(Math.hypot(c.pointA[0] - c.pointB[0], c.pointA[1] - c.pointB[1], c.pointA[2] - c.pointB[2])).toBeCloseTo(gap, 6);
});
