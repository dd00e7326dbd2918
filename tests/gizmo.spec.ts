// The gizmo on a scan far from its file origin: the pivot sits in the model's box, a quarter
// turn keeps the model in view, scale has one uniform handle that scales with the drag, and
// Shift snaps (15°, the grid step, ×0.1).

import { type Page } from '@playwright/test';
import { card, expect, openApp as open, test } from './fixtures';
import { torusObj } from './generate';

/** A torus whose file coordinates sit far from the origin, like a scan in its scanner's frame. */
function offsetObj(offset: [number, number, number]): string {
  return torusObj(24, 12)
    .split('\n')
    .map((l) => (l.startsWith('v ') ? `v ${l.slice(2).split(' ').map((x, k) => (Number(x) + offset[k]!).toFixed(6)).join(' ')}` : l))
    .join('\n');
}

async function openOffset(page: Page): Promise<void> {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles({ name: 'far-scan.obj', mimeType: 'model/obj', buffer: Buffer.from(offsetObj([40, 25, -60])) });
  await expect(card(page, 'far-scan.obj')).toHaveClass(/selected/);
}

type Box = { min: number[]; max: number[] };

/** The selected model's placed box, the gizmo's pivot and whether the model is in view. */
async function state(page: Page): Promise<{ box: Box; pivot: number[] | null; inView: boolean; rotation: number[]; scale: number; position: number[] }> {
  return page.evaluate(async () => {
    const { app, gizmo, inView } = window.meshscope!;
    const m = app.scene.selected!;
    const box = await app.core.call('placedBox', { id: m.id });
    const seen = new Map(inView()).get(m.id) ?? false;
    return { box, pivot: gizmo.pivotWorld(), inView: seen, rotation: m.placement.rotation, scale: m.placement.scale, position: m.placement.position };
  });
}

const inside = (p: number[], b: Box) => p.every((v, k) => v >= b.min[k]! - 1e-9 && v <= b.max[k]! + 1e-9);
const centre = (b: Box) => [0, 1, 2].map((k) => (b.min[k]! + b.max[k]!) / 2);

/** Page coordinates of a gizmo handle of the current mode. */
async function handle(page: Page, axis: 'X' | 'Y' | 'Z' | 'XYZ'): Promise<{ x: number; y: number } | null> {
  const p = await page.evaluate((a) => window.meshscope!.gizmo.handlePoint(a), axis);
  if (!p) return null;
  const c = (await page.locator('#canvas').boundingBox())!;
  return { x: c.x + p.x, y: c.y + p.y };
}

async function drag(page: Page, from: { x: number; y: number }, dx: number, dy: number, shift = false): Promise<void> {
  await page.mouse.move(from.x, from.y);
  if (shift) await page.keyboard.down('Shift');
  await page.mouse.down();
  for (let i = 1; i <= 8; i++) await page.mouse.move(from.x + (dx * i) / 8, from.y + (dy * i) / 8);
  await page.mouse.up();
  if (shift) await page.keyboard.up('Shift');
}

test('the pivot is inside the box of a scan far from its origin, on screen too; the file origin is an option that moves nothing', async ({ page }) => {
  await openOffset(page);
  const s = await state(page);
  expect(s.pivot).not.toBeNull();
  expect(inside(s.pivot!, s.box)).toBe(true);
  centre(s.box).forEach((v, k) => expect(s.pivot![k]).toBeCloseTo(v, 6));
  // On the canvas: the translate gizmo's centre lies within the model's projected box.
  const g = (await page.evaluate(() => window.meshscope!.gizmo.handlePoint('XYZ')))!;
  const m = await page.evaluate(() => window.meshscope!.app.viewer.projectModelCentre(window.meshscope!.app.scene.selected!.id));
  expect(Math.hypot(g.x - m.x, g.y - m.y)).toBeLessThan(3);

  // The file origin: far outside the box; the model did not move.
  await page.locator('#panel-transform select[aria-label="Pivot"]').selectOption('origin');
  const o = await state(page);
  expect(inside(o.pivot!, o.box)).toBe(false);
  expect(o.position).toEqual(s.position);
  await page.locator('#panel-transform select[aria-label="Pivot"]').selectOption('centre');
});

test('a quarter turn (typed, or dragged on the ring with Shift) turns about the box centre and keeps the model in view', async ({ page }) => {
  await openOffset(page);
  const before = await state(page);
  expect(before.inView).toBe(true);
  const rx = page.locator('#panel-transform [data-field="rotation-x"]');
  await rx.fill('90');
  await rx.press('Enter');
  await expect.poll(async () => (await state(page)).rotation[0]).toBeCloseTo(Math.PI / 2, 9);
  const turned = await state(page);
  expect(turned.inView).toBe(true);
  centre(turned.box).forEach((v, k) => expect(v).toBeCloseTo(centre(before.box)[k]!, 4));

  // The same turn about the file origin swings it far away: the check above can fail.
  await page.keyboard.press('Control+z');
  await expect.poll(async () => (await state(page)).rotation[0]).toBeCloseTo(0, 9);
  await page.locator('#panel-transform select[aria-label="Pivot"]').selectOption('origin');
  await rx.fill('90');
  await rx.press('Enter');
  await expect.poll(async () => (await state(page)).rotation[0]).toBeCloseTo(Math.PI / 2, 9);
  expect((await state(page)).inView).toBe(false);
  await page.keyboard.press('Control+z');
  await page.locator('#panel-transform select[aria-label="Pivot"]').selectOption('centre');
  await expect.poll(async () => (await state(page)).inView).toBe(true);

  // A drag on the z ring with Shift: the angle snaps to 15°, the centre stays.
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press('e');
  expect(await page.evaluate(() => window.meshscope!.gizmo.mode)).toBe('rotate');
  const ring = (await handle(page, 'Z'))!;
  expect(ring).not.toBeNull();
  await drag(page, ring, 120, 60, true);
  await expect.poll(async () => (await state(page)).rotation[2]).not.toBe(0);
  const dragged = await state(page);
  const deg = (dragged.rotation[2]! * 180) / Math.PI;
  expect(Math.abs(deg)).toBeGreaterThan(1);
  expect(Math.abs(deg / 15 - Math.round(deg / 15))).toBeLessThan(1e-6);
  // Turned in place: its centre is still on the canvas (an odd angle makes the box of the box
  // poke out of the tight framing, so the whole-box test is for the quarter turn above).
  const c = await page.evaluate(() => window.meshscope!.app.viewer.projectModelCentre(window.meshscope!.app.scene.selected!.id));
  const canvas = (await page.locator('#canvas').boundingBox())!;
  expect(c.x > 0 && c.y > 0 && c.x < canvas.width && c.y < canvas.height).toBe(true);
  centre(dragged.box).forEach((v, k) => expect(v).toBeCloseTo(centre(before.box)[k]!, 4));
});

test('scale mode: one uniform handle; a 64 px drag scales by about 1.3, not 30; Shift snaps to ×0.1 steps', async ({ page }) => {
  await openOffset(page);
  await page.keyboard.press('r');
  expect(await handle(page, 'X')).toBeNull();
  expect(await handle(page, 'Y')).toBeNull();
  const centreHandle = (await handle(page, 'XYZ'))!;
  expect(centreHandle).not.toBeNull();
  const s0 = (await state(page)).scale;
  const c0 = centre((await state(page)).box);
  await drag(page, centreHandle, 64, 0);
  await expect.poll(async () => (await state(page)).scale).not.toBe(s0);
  const s1 = await state(page);
  const factor = s1.scale / s0;
  expect(factor).toBeGreaterThan(1.2);
  expect(factor).toBeLessThan(1.5);
  // Scaled about the box centre: the centre stays where it was.
  centre(s1.box).forEach((v, k) => expect(v).toBeCloseTo(c0[k]!, 4));
  // Shift: the factor from the drag's start is a multiple of 0.1.
  const h2 = (await handle(page, 'XYZ'))!;
  await drag(page, h2, 50, -13, true);
  await expect.poll(async () => (await state(page)).scale).not.toBe(s1.scale);
  const f2 = (await state(page)).scale / s1.scale;
  expect(Math.abs(f2 * 10 - Math.round(f2 * 10))).toBeLessThan(1e-6);
  expect(f2).toBeGreaterThan(1.05);
});

test('Shift while moving snaps the pivot to the grid step; one undo step per drag', async ({ page }) => {
  await openOffset(page);
  await page.keyboard.press('w');
  const p = (await handle(page, 'XYZ'))!;
  await drag(page, p, 70, -30, true);
  const s = await state(page);
  const step = await page.evaluate(() => window.meshscope!.app.viewer.gridStep());
  expect(step).toBeGreaterThan(0);
  for (const v of s.pivot!) expect(Math.abs(v / step - Math.round(v / step))).toBeLessThan(1e-6);
  await page.keyboard.press('Control+z');
  await expect.poll(async () => (await state(page)).position).not.toEqual(s.position);
});
