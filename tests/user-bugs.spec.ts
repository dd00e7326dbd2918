// The bugs a new user hit (issue 12), each as they met it. Every one came from scene state kept
// in several places (the page, the panels, the history, the core); each test checks the outcome
// against the core, not only against what the page believes.

import { type Page } from '@playwright/test';
import { card, cards, expect, openApp as open, test } from './fixtures';

const TETRA = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n';
const file = (name: string) => ({ name, mimeType: 'model/obj', buffer: Buffer.from(TETRA) });

/** A shortcut key, with nothing typed-into focused (the keys ignore text fields). */
async function press(page: Page, key: string): Promise<void> {
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press(key);
}

/** The box of a model as the core places it (the truth, whatever the page shows). */
async function placedBox(page: Page, name: string): Promise<{ min: number[]; max: number[] }> {
  return page.evaluate(async (n) => {
    const { app } = window.meshscope!;
    const m = app.scene.models.find((mm) => mm.name === n);
    if (!m) throw new Error(`no model ${n}`);
    return app.core.call('placedBox', { id: m.id });
  }, name);
}

/** Whether the core holds a live model of that name. */
async function inCore(page: Page, name: string): Promise<boolean> {
  return page.evaluate(async (n) => {
    const { models } = await window.meshscope!.app.core.call('scene', {});
    return models.some((m) => m.name === n);
  }, name);
}

/** The gizmo's handle point and whether it is on the selected model's object. (Before issue 12
 * the collide panel made the gizmo and held its test hook.) */
async function gizmo(page: Page): Promise<{ onSelection: boolean; handle: { x: number; y: number } | null }> {
  return page.evaluate(() => {
    const { app } = window.meshscope!;
    type Hook = NonNullable<typeof window.meshscope>['gizmo'];
    const g = window.meshscope!.gizmo ?? (window as unknown as { meshscopeCollide: { gizmo: Hook } }).meshscopeCollide.gizmo;
    const id = app.scene.selected?.id;
    const object = g.target;
    return { onSelection: id !== undefined && object !== undefined && object === app.viewer.object(id), handle: g.handlePoint('X') };
  });
}

test('undo brings back a model deleted a second time (× on a card, Delete on an upload); redo deletes it again', async ({ page }) => {
  await open(page);
  const remove = () => card(page, 'armadillo.obj').getByRole('button', { name: 'Remove armadillo.obj' });
  for (let round = 1; round <= 2; round++) {
    // Clicked once the last undo has reached the core, not after a fixed pause (quick clicks,
    // which before issue 12 swallowed one, are the last test's).
    await expect.poll(() => inCore(page, 'armadillo.obj')).toBe(true);
    await remove().click();
    await expect(cards(page)).toHaveCount(1);
    await press(page, 'Control+z');
    await expect(card(page, 'armadillo.obj'), `undo of delete #${round}`).toHaveCount(1);
  }
  await expect(card(page, 'armadillo.obj')).toHaveAttribute('data-triangles', '25000');
  // It is back in the core too, not only on the page.
  expect((await placedBox(page, 'armadillo.obj')).max[1]).toBeGreaterThan(0);
  await page.locator('#redo').click();
  await expect(cards(page)).toHaveCount(1);
  await page.locator('#undo').click();
  await expect(cards(page)).toHaveCount(2);

  await page.locator('#file-input').setInputFiles(file('tetra.obj'));
  await expect(card(page, 'tetra.obj')).toHaveClass(/selected/);
  for (let round = 1; round <= 2; round++) {
    await press(page, 'Delete');
    await expect(card(page, 'tetra.obj')).toHaveCount(0);
    await press(page, 'Control+z');
    await expect(card(page, 'tetra.obj'), `undo of Delete #${round}`).toHaveCount(1);
    await card(page, 'tetra.obj').locator('dl').click();
  }
  expect((await placedBox(page, 'tetra.obj')).max[1]).toBeGreaterThan(0);
});

test('rename: Enter renames in one undo step without a page error; Escape keeps the old name; leaving the field renames', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await open(page);
  const rename = async (from: string, to: string, end: 'Enter' | 'Escape' | 'blur') => {
    await card(page, from).locator('h3.name').dblclick();
    const input = page.getByLabel('New name');
    await input.fill(to);
    if (end === 'blur') await page.locator('#side h2').click();
    else await input.press(end);
    await expect(page.getByLabel('New name')).toHaveCount(0);
  };
  await rename('car.obj', 'my car', 'Enter');
  await expect(card(page, 'my car')).toHaveCount(1);
  await press(page, 'Control+z');
  await expect(card(page, 'car.obj')).toHaveCount(1);
  // One rename, one step: nothing is left to undo on a fresh page.
  await expect(page.locator('#undo')).toBeDisabled();
  await press(page, 'Control+Shift+z');
  await expect(card(page, 'my car')).toHaveCount(1);
  const title = await page.locator('#undo').getAttribute('title');

  await rename('my car', 'typed, then abandoned', 'Escape');
  await expect(card(page, 'my car')).toHaveCount(1);
  await expect(card(page, 'typed, then abandoned')).toHaveCount(0);
  expect(await page.locator('#undo').getAttribute('title')).toBe(title);

  await rename('my car', 'left the field', 'blur');
  await expect(card(page, 'left the field')).toHaveCount(1);
  await press(page, 'Control+z');
  await expect(card(page, 'my car')).toHaveCount(1);
  expect(errors).toEqual([]);
});

test('the gizmo stays on the selected model after H twice, and after undoing a simplified level', async ({ page }) => {
  test.setTimeout(90_000);
  await open(page);
  await card(page, 'car.obj').locator('dl').click();
  await press(page, 'h');
  await expect(card(page, 'car.obj')).toHaveClass(/hidden-model/);
  await press(page, 'h');
  await expect(card(page, 'car.obj')).not.toHaveClass(/hidden-model/);
  await press(page, 'w');
  const { onSelection, handle } = await gizmo(page);
  expect(onSelection).toBe(true);
  expect(handle, 'a handle on screen').not.toBeNull();
  // And a drag on its x handle really moves the car.
  const before = await placedBox(page, 'car.obj');
  const canvas = (await page.locator('#canvas').boundingBox())!;
  await page.mouse.move(canvas.x + handle!.x, canvas.y + handle!.y);
  await page.mouse.down();
  await page.mouse.move(canvas.x + handle!.x + 80, canvas.y + handle!.y, { steps: 6 });
  await page.mouse.up();
  await expect.poll(async () => (await placedBox(page, 'car.obj')).min[0]).toBeGreaterThan(before.min[0]! + 0.05);

  const simplify = page.locator('#panel-simplify');
  await simplify.locator('[data-field="ratio"]').fill('50');
  await simplify.getByRole('button', { name: 'Apply' }).click();
  await expect(simplify.locator('[data-simplify="status"]')).toHaveAttribute('data-state', 'done');
  await press(page, 'Control+z');
  await expect(cards(page)).toHaveCount(2);
  await expect(card(page, 'car.obj')).toHaveClass(/selected/);
  await expect(card(page, 'car.obj')).not.toHaveClass(/hidden-model/);
  await press(page, 'e');
  const after = await gizmo(page);
  expect(after.onSelection).toBe(true);
  expect(after.handle).not.toBeNull();
});

test('the simplify result line belongs to its level: another selection hides it, undoing the level removes it', async ({ page }) => {
  await open(page);
  const simplify = page.locator('#panel-simplify');
  const status = simplify.locator('[data-simplify="status"]');
  await card(page, 'car.obj').locator('dl').click();
  await simplify.locator('[data-field="ratio"]').fill('50');
  await simplify.getByRole('button', { name: 'Apply' }).click();
  await expect(status).toHaveAttribute('data-state', 'done');
  const line = (await status.textContent()) ?? '';
  expect(line).toMatch(/triangles/);
  const level = await page.evaluate(() => window.meshscope!.app.scene.selected!.name);

  await card(page, 'armadillo.obj').locator('dl').click();
  await expect(simplify.locator('[data-simplify="subject"]')).toContainText('armadillo.obj');
  await expect(status).toHaveText('');
  await card(page, level).locator('dl').click();
  await expect(status).toHaveText(line);

  await press(page, 'Control+z');
  await expect(cards(page)).toHaveCount(2);
  await expect(simplify.locator('[data-simplify="subject"]')).toContainText('car.obj');
  await expect(status).toHaveText('');
});

test('shading and the bounds level reach the URL when they change: a reload restores them', async ({ page }) => {
  await open(page);
  const hash = () => page.evaluate(() => decodeURIComponent(location.hash));
  await page.getByRole('tab', { name: 'Bounds' }).click();
  await page.locator('#panel-bounds [data-control="level"]').fill('5');
  await expect.poll(hash).toContain('"level":5');
  await press(page, '2');
  await expect.poll(hash).toContain('"shading":"flat"');
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(page.getByLabel('Flat')).toBeChecked();
  await expect(page.locator('#panel-bounds [data-control="level"]')).toHaveValue('5');
  await expect(page.locator('#panel-bounds [data-stat="level"]')).toHaveText('5');
});

test('Ctrl+Z in a number field undoes the scene step, the field shows the model, and leaving it records nothing', async ({ page }) => {
  await open(page);
  await card(page, 'armadillo.obj').locator('dl').click();
  const at0 = await placedBox(page, 'armadillo.obj');
  const ry = page.locator('#panel-transform [data-field="rotation-y"]');
  await ry.fill('45');
  await ry.press('Enter');
  await expect.poll(async () => (await placedBox(page, 'armadillo.obj')).max[0]).not.toBeCloseTo(at0.max[0]!, 4);
  const at45 = await placedBox(page, 'armadillo.obj');

  await ry.press('Control+z');
  await expect.poll(async () => (await placedBox(page, 'armadillo.obj')).max[0]).toBeCloseTo(at0.max[0]!, 6);
  await expect(ry).toHaveValue('0');
  await expect(page.locator('#undo')).toBeDisabled();
  await ry.press('Control+Shift+z');
  await expect.poll(async () => (await placedBox(page, 'armadillo.obj')).max[0]).toBeCloseTo(at45.max[0]!, 6);
  await expect(ry).toHaveValue('45');
  await ry.press('Control+z');
  await expect(ry).toHaveValue('0');
  // Leaving the field is not an edit: the step stays undone, redo is still there.
  await ry.press('Tab');
  await expect(page.locator('#redo')).toBeEnabled();
  await expect(page.locator('#undo')).toBeDisabled();
  expect((await placedBox(page, 'armadillo.obj')).max[0]).toBeCloseTo(at0.max[0]!, 6);
});

test('two quick × on two cards remove both; undo brings both back', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles([file('a.obj'), file('b.obj'), file('c.obj')]);
  await expect(cards(page)).toHaveCount(3);
  const centre = async (name: string) => {
    const b = (await card(page, name).getByRole('button', { name: `Remove ${name}` }).boundingBox())!;
    return { x: b.x + b.width / 2, y: b.y + b.height / 2 };
  };
  // A new file's card is scrolled into view (the last one here): bring the first back, so both
  // buttons are on screen where the mouse clicks them.
  await card(page, 'a.obj').scrollIntoViewIfNeeded();
  // The last card first: nothing moves up under the second click.
  const c = await centre('c.obj');
  const a = await centre('a.obj');
  const viewport = page.viewportSize()!;
  for (const p of [a, c]) expect(p.y > 0 && p.y < viewport.height).toBe(true);
  await page.mouse.click(c.x, c.y);
  await page.mouse.click(a.x, a.y);
  await expect(cards(page)).toHaveCount(1);
  await expect(cards(page).locator('h3')).toHaveText(['b.obj']);
  await press(page, 'Control+z');
  await press(page, 'Control+z');
  await expect(cards(page)).toHaveCount(3);
});

test('a × held down while the removal before it lands still removes its model (the card is not moved under the press)', async ({ page }) => {
  // What the quick-× test meets on a busy machine (5 of 10 failed under two busy loops, a.obj
  // left every time), made certain: the second × is pressed, the first removal's answer
  // redraws the list, then the button is released. Two causes, each failing this alone: the
  // shorter list pulled the scrolled side panel back, moving a.obj's × 100 px down under the
  // pointer; and the redraw re-inserted every card (even where it stood), and Chromium drops a
  // click whose pressed element left the document in between.
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles([file('a.obj'), file('b.obj'), file('c.obj')]);
  await expect(cards(page)).toHaveCount(3);
  await card(page, 'a.obj').scrollIntoViewIfNeeded();
  const button = card(page, 'a.obj').getByRole('button', { name: 'Remove a.obj' });
  const before = (await button.boundingBox())!;
  await page.mouse.move(before.x + before.width / 2, before.y + before.height / 2);
  await page.mouse.down();
  // The first removal (Delete on the selected last card) is answered while the × is held.
  await expect(card(page, 'c.obj')).toHaveClass(/selected/);
  await press(page, 'Delete');
  await expect(card(page, 'c.obj')).toHaveCount(0);
  // Nothing moved under the pointer: the release is on the button it pressed.
  expect(await button.boundingBox()).toEqual(before);
  await page.mouse.up();
  await expect(cards(page).locator('h3')).toHaveText(['b.obj']);
  await press(page, 'Control+z');
  await press(page, 'Control+z');
  await expect(cards(page).locator('h3')).toHaveText(['a.obj', 'b.obj', 'c.obj']);
});
