// The Section tab: a unit box made here cut by each axis plane gives an outline of length 4
// and an area of 1 (in the box's file units, whatever scale it was placed at), drawn as 8
// outline segments and a cap; the box's surfaces are clipped; and the default scene's two
// models are cut together (what the Collide tab shows in section).

import type { Page } from '@playwright/test';
import { PNG } from 'pngjs';
import { canvasShot, card, expect, openApp, test } from './fixtures';
import { skipWithoutModels } from './shared';

const panel = (page: Page) => page.locator('#panel-section');

/** The unit cube [0, 1]³, outward-facing, two triangles per side. */
const BOX =
  'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n' +
  'f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n';

async function openSection(page: Page): Promise<void> {
  await page.locator('[role="tab"][data-tab="section"]').click();
  await expect(panel(page)).toBeVisible();
}

async function capPixels(page: Page): Promise<number> {
  const img = PNG.sync.read(await canvasShot(page));
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    // #d9534f, unlit
    if (Math.abs(img.data[i]! - 0xd9) < 12 && Math.abs(img.data[i + 1]! - 0x53) < 12 && Math.abs(img.data[i + 2]! - 0x4f) < 12) n++;
  }
  return n;
}

test('a unit box cut by x, y and z planes: length 4, area 1, drawn as 8 segments and a cap', async ({ page }) => {
  await openApp(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles({ name: 'box.obj', mimeType: 'model/obj', buffer: Buffer.from(BOX) });
  await expect(card(page, 'box.obj')).toHaveClass(/selected/);
  await openSection(page);
  expect(await capPixels(page)).toBe(0);
  await panel(page).locator('[data-control="on"]').check();
  const item = panel(page).locator('[data-section="models"] li');
  for (const [axis, at] of [['y', '0.5'], ['x', '0.25'], ['z', '0.8']] as const) {
    await panel(page).locator('[data-control="axis"]').selectOption(axis);
    await panel(page).locator('[data-control="position"]').fill(at);
    await expect(panel(page).locator('[data-section="summary"]')).toHaveAttribute('data-state', 'done');
    await expect(item).toHaveCount(1);
    // The plane stands where the slider says across the box as placed.
    const plane = await page.evaluate(() => window.meshscopeSection!.plane()!);
    const box = await page.evaluate(() => {
      const { app } = window.meshscope!;
      return app.scene.models[0]!.placement;
    });
    const k = ({ x: 0, y: 1, z: 2 } as const)[axis];
    expect(plane.normal).toEqual([0, 1, 2].map((i) => (i === k ? 1 : 0)));
    expect(plane.offset).toBeCloseTo(box.position[k]! + Number(at) * box.scale, 5);
    await expect.poll(async () => Number(await item.getAttribute('data-file-length'))).toBeCloseTo(4, 9);
    expect(Number(await item.getAttribute('data-file-area'))).toBeCloseTo(1, 9);
    expect(Number(await item.getAttribute('data-length'))).toBeCloseTo(4 * box.scale, 9);
    // Two triangles per side, each cut once: 8 segments; the square's cap.
    await expect(item).toHaveAttribute('data-segments', '8');
    expect(Number(await item.getAttribute('data-cap-triangles'))).toBeGreaterThanOrEqual(2);
  }
  expect(await page.evaluate(() => window.meshscopeSection!.view.isClipped(window.meshscope!.app.scene.models[0]!.id))).toBe(true);
  // Looking at the cut side, the cap shows.
  await page.evaluate(() => window.meshscope!.app.viewer.frameAll());
  expect(await capPixels(page)).toBeGreaterThan(100);
  // Off: no clipping, nothing drawn.
  await panel(page).locator('[data-control="on"]').uncheck();
  await expect(item).toHaveCount(0);
  expect(await page.evaluate(() => window.meshscopeSection!.view.isClipped(window.meshscope!.app.scene.models[0]!.id))).toBe(false);
  expect(await capPixels(page)).toBe(0);
});

test('a plane above the box cuts nothing; the free plane faces the camera', async ({ page }) => {
  await openApp(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles({ name: 'box.obj', mimeType: 'model/obj', buffer: Buffer.from(BOX) });
  await expect(card(page, 'box.obj')).toHaveClass(/selected/);
  await openSection(page);
  await panel(page).locator('[data-control="on"]').check();
  const offset = panel(page).locator('[data-control="offset"]');
  await offset.fill('5');
  await offset.press('Enter');
  const item = panel(page).locator('[data-section="models"] li');
  await expect(item).toHaveAttribute('data-length', '0');
  await expect(item).toHaveAttribute('data-segments', '0');
  await panel(page).locator('[data-control="axis"]').selectOption('view');
  await panel(page).locator('[data-control="position"]').fill('0.5');
  await expect.poll(async () => Number(await item.getAttribute('data-length'))).toBeGreaterThan(0);
  const [n, d] = await page.evaluate(() => {
    const cam = window.meshscope!.app.viewer.threeCamera;
    const dir = cam.getWorldDirection(cam.position.clone());
    return [window.meshscopeSection!.plane()!.normal, dir.toArray()];
  });
  for (let k = 0; k < 3; k++) expect(n[k]!).toBeCloseTo(-d[k]!, 6);
});

test.describe('with the shared models', () => {
  test.skip(...skipWithoutModels());

  test('the default scene: both models cut by one plane, each with closed loops', async ({ page }) => {
    await openApp(page);
    await openSection(page);
    await panel(page).locator('[data-control="axis"]').selectOption('y');
    await panel(page).locator('[data-control="on"]').check();
    await panel(page).locator('[data-control="position"]').fill('0.4');
    const items = panel(page).locator('[data-section="models"] li');
    await expect(items).toHaveCount(2);
    await expect(panel(page).locator('[data-section="summary"]')).toHaveAttribute('data-state', 'done');
    for (const i of [0, 1]) {
      expect(Number(await items.nth(i).getAttribute('data-area'))).toBeGreaterThan(0);
      expect(Number(await items.nth(i).getAttribute('data-segments'))).toBeGreaterThan(8);
    }
    // The cut stays on the Collide tab.
    await page.locator('[role="tab"][data-tab="collide"]').click();
    const ids = await page.evaluate(() => window.meshscope!.app.scene.models.map((m) => window.meshscopeSection!.view.isClipped(m.id)));
    expect(ids).toEqual([true, true]);
  });
});

/** A square pyramid: base [0, 1]² at y = 0, apex (0.5, 1, 0.5), outward-facing. A y plane at
 * height y cuts a square of side 1 − y: outline 4 (1 − y). */
const PYRAMID = 'v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0.5 1 0.5\nf 1 2 3\nf 1 3 4\nf 1 5 2\nf 2 5 3\nf 3 5 4\nf 4 5 1\n';

test('dragging the plane handle moves the cut live: the slider, the offset and the outline follow', async ({ page }) => {
  await openApp(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles({ name: 'pyramid.obj', mimeType: 'model/obj', buffer: Buffer.from(PYRAMID) });
  await expect(card(page, 'pyramid.obj')).toHaveClass(/selected/);
  await openSection(page);
  await panel(page).locator('[data-control="on"]').check();
  await panel(page).locator('[data-control="axis"]').selectOption('y');
  await panel(page).locator('[data-control="position"]').fill('0.25');
  const item = panel(page).locator('[data-section="models"] li');
  const placement = await page.evaluate(() => window.meshscope!.app.scene.models[0]!.placement);
  /** The plane's height in the pyramid's file units. */
  const height = async () => ((await page.evaluate(() => window.meshscopeSection!.plane()!.offset)) - placement.position[1]!) / placement.scale;
  await expect.poll(async () => Number(await item.getAttribute('data-file-length'))).toBeCloseTo(3, 6);
  const handle = (await page.evaluate(() => window.meshscopeSection!.view.handleScreen()))!;
  expect(handle).not.toBeNull();
  const canvas = (await page.locator('#canvas').boundingBox())!;
  const cameraBefore = await page.evaluate(() => window.meshscope!.app.viewer.threeCamera.position.toArray());
  // Drag the handle up in steps (the cut follows each), then let go.
  await page.mouse.move(canvas.x + handle.x, canvas.y + handle.y);
  await page.mouse.down();
  await page.mouse.move(canvas.x + handle.x, canvas.y + handle.y - 30, { steps: 6 });
  // Live: the plane has moved up before the button is let go.
  await expect.poll(height).toBeGreaterThan(0.26);
  const midway = await height();
  await page.mouse.move(canvas.x + handle.x, canvas.y + handle.y - 60, { steps: 6 });
  await page.mouse.up();
  await expect(panel(page).locator('[data-section="summary"]')).toHaveAttribute('data-state', 'done');
  const y = await height();
  expect(y).toBeGreaterThan(midway + 0.01);
  expect(y).toBeLessThan(1);
  // The outline is the new square's: 4 (1 − y), from the core.
  await expect.poll(async () => Number(await item.getAttribute('data-file-length'))).toBeCloseTo(4 * (1 - y), 5);
  // The slider and the typed value follow; the camera did not orbit.
  expect(Number(await panel(page).locator('[data-control="position"]').inputValue())).toBeCloseTo(y, 2);
  const offset = Number(await panel(page).locator('[data-control="offset"]').inputValue());
  expect(offset).toBeCloseTo(placement.position[1]! + y * placement.scale, 4);
  expect(await page.evaluate(() => window.meshscope!.app.viewer.threeCamera.position.toArray())).toEqual(cameraBefore);
  // The handle moved up on screen with the plane.
  const after = (await page.evaluate(() => window.meshscopeSection!.view.handleScreen()))!;
  expect(after.y).toBeLessThan(handle.y - 10);
});
