// Work survives a reload: uploaded files and the scene recipe are kept in this browser's
// IndexedDB (never sent anywhere: the fixture fails any request off the page's origin), and a
// reload brings back the same models under the same ids, placements, levels and attributes,
// with a note saying so. "Clear saved scene" makes the next reload start with the default scene;
// "Default scene" replaces the scene in one undoable step; an empty scene shows a hint.

import { type Page } from '@playwright/test';
import { card, cards, expect, openApp as open, test } from './fixtures';
import { torusObj } from './generate';

async function scene(page: Page) {
  return page.evaluate(() =>
    window.meshscope!.app.scene.models.map((m) => ({
      id: m.id,
      name: m.name,
      placement: m.placement,
      visible: m.visible,
      color: m.color,
      level: m.level,
      triangles: m.stats.triangles,
      origin: m.origin,
    })),
  );
}

/** Reloads and waits for the app (the same URL: query and hash as the page left them). */
async function reload(page: Page): Promise<void> {
  await page.evaluate(() => window.meshscope!.store.idle());
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
}

test('upload, move, simplify, reload: the same models, placements and levels; a note says so', async ({ page }) => {
  await open(page, '?scene=empty');
  await expect(page.locator('#empty-hint')).toBeVisible();
  await page.locator('#file-input').setInputFiles({ name: 'ring.obj', mimeType: 'model/obj', buffer: Buffer.from(torusObj(32, 16)) });
  await expect(cards(page)).toHaveCount(1);
  await expect(page.locator('#empty-hint')).toBeHidden();
  const x = page.locator('#panel-transform [data-field="position-x"]');
  await x.fill('-2.5');
  await x.dispatchEvent('change');
  const z = page.locator('#panel-transform [data-field="rotation-z"]');
  await z.fill('30');
  await z.dispatchEvent('change');
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.models[0]!.placement.position[0])).toBe(-2.5);
  await page.locator('#tools [role="tab"]', { hasText: 'Simplify' }).click();
  const panel = page.locator('#panel-simplify');
  await panel.locator('[data-field="ratio"]').fill('25');
  await panel.getByRole('button', { name: 'Apply' }).click();
  await expect(panel.locator('[data-simplify="status"]')).toHaveAttribute('data-state', 'done');
  await expect(cards(page)).toHaveCount(2);
  const before = await scene(page);
  expect(before[1]!.level).toMatchObject({ method: 'qem' });
  expect(before[1]!.triangles).toBeLessThan(before[0]!.triangles);
  expect(before[1]!.placement).toEqual(before[0]!.placement);

  // The URL still says ?scene=empty: a reload of that asks for an empty page, so load the
  // page's own URL without it, as a user coming back would.
  await page.evaluate(() => window.meshscope!.store.idle());
  await page.goto(`/${await page.evaluate(() => location.hash)}`);
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  expect(await scene(page)).toEqual(before);
  await expect(page.locator('#saved-note')).toContainText('Restored the scene saved in this browser (2 models)');
  await expect(page.locator('#empty-hint')).toBeHidden();
  // Drawn, not only listed: each model has its object in the view.
  expect((await page.evaluate(() => window.meshscope!.inView())).map(([id]) => id).sort()).toEqual(before.map((m) => m.id));

  // It goes on from there: ids continue, and a second reload still has everything.
  await card(page, 'ring.obj').first().getByRole('button', { name: /^copy /i }).click();
  await expect(cards(page)).toHaveCount(3);
  const withCopy = await scene(page);
  expect(withCopy[2]!.id).toBe(before[1]!.id + 1);
  await reload(page);
  expect(await scene(page)).toEqual(withCopy);

  // Clear saved scene: the page stays as it is, the next reload starts with the default scene.
  await page.getByRole('button', { name: 'Clear saved scene' }).click();
  await expect(page.locator('#saved-note')).toContainText('cleared');
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(cards(page)).toHaveCount(2);
  expect((await scene(page)).map((m) => m.name)).toEqual(['armadillo.obj', 'car.obj']);
});

test('a removed model stays removed after a reload; an empty scene shows the hint; Default scene is one undoable step', async ({ page }) => {
  await open(page, '?scene=empty');
  const ring = (n: string) => ({ name: n, mimeType: 'model/obj', buffer: Buffer.from(torusObj(12, 6)) });
  await page.locator('#file-input').setInputFiles([ring('a.obj'), ring('b.obj')]);
  await expect(cards(page)).toHaveCount(2);
  await card(page, 'a.obj').getByRole('button', { name: /remove/i }).click();
  await expect(cards(page)).toHaveCount(1);
  await page.evaluate(() => window.meshscope!.store.idle());
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  expect((await scene(page)).map((m) => m.name)).toEqual(['b.obj']);

  await card(page, 'b.obj').getByRole('button', { name: /remove/i }).click();
  await expect(cards(page)).toHaveCount(0);
  await expect(page.locator('#empty-hint')).toBeVisible();
  await reload(page);
  await expect(cards(page)).toHaveCount(0);
  await expect(page.locator('#empty-hint')).toBeVisible();
  await expect(page.locator('#saved-note')).toContainText('(0 models)');

  await page.locator('#file-input').setInputFiles(ring('c.obj'));
  await expect(cards(page)).toHaveCount(1);
  await page.getByRole('button', { name: 'Default scene' }).click();
  await expect.poll(async () => (await scene(page)).map((m) => m.name)).toEqual(['armadillo.obj', 'car.obj']);
  await page.evaluate(() => window.meshscope!.app.undo());
  await expect(card(page, 'c.obj')).toHaveCount(1);
});

test('the URL hash alone (another browser, nothing saved) restores visibility, colour and panel settings', async ({ page, browser, baseURL }) => {
  await open(page);
  await expect(cards(page)).toHaveCount(2);
  await card(page, 'car.obj').getByRole('button', { name: /^hide /i }).click();
  await card(page, 'armadillo.obj').locator('input.swatch').fill('#12ab34');
  await page.getByRole('radio', { name: 'Wireframe' }).check();
  await page.getByRole('tab', { name: 'Bounds' }).click();
  await expect.poll(() => page.evaluate(() => decodeURIComponent(location.hash))).toContain('"shading":"wireframe"');
  await expect.poll(() => page.evaluate(() => decodeURIComponent(location.hash))).toContain('"tab":"bounds"');
  await expect.poll(() => page.evaluate(() => decodeURIComponent(location.hash))).toContain('"visible":false');
  const hash = await page.evaluate(() => location.hash);
  const want = await page.evaluate(() => window.meshscope!.app.scene.models.map((m) => ({ name: m.name, visible: m.visible, color: m.color, placement: m.placement })));
  expect(want.find((m) => m.name === 'armadillo.obj')!.color).toBe(0x12ab34);

  const other = await browser.newContext({ baseURL: baseURL! });
  const fresh = await other.newPage();
  await fresh.goto(`/${hash}`);
  await expect(fresh.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  await expect(fresh.locator('#saved-note')).not.toContainText('Restored');
  expect(await fresh.evaluate(() => window.meshscope!.app.scene.models.map((m) => ({ name: m.name, visible: m.visible, color: m.color, placement: m.placement })))).toEqual(want);
  await expect(fresh.getByRole('radio', { name: 'Wireframe' })).toBeChecked();
  expect(await fresh.evaluate(() => window.meshscope!.tabs.current())).toBe('bounds');
  await other.close();
});

// The core's first reply carries its recipe, empty before the replay. When the saved record
// was read first (here the WASM arrives late, as on a slow network or a loaded machine), that
// empty recipe once counted as "every saved model removed": the store forgot the files and
// deleted their bytes, and the reload came back empty. Twice, since the second boot is the
// one that found the bytes gone.
test('a reload whose core starts after the saved record is read still restores everything, twice', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles({ name: 'slow.obj', mimeType: 'model/obj', buffer: Buffer.from(torusObj(16, 8)) });
  await expect(cards(page)).toHaveCount(1);
  const before = await scene(page);
  await page.context().route('**/*.wasm', async (route) => {
    await new Promise((r) => setTimeout(r, 1500));
    await route.continue();
  });
  for (let round = 0; round < 2; round++) {
    await page.evaluate(() => window.meshscope!.store.idle());
    await page.goto('/');
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
    expect(await scene(page)).toEqual(before);
    await expect(page.locator('#saved-note')).toContainText('Restored the scene saved in this browser (1 model)');
    await expect(page.locator('#messages')).not.toContainText('could not be rebuilt');
  }
});
