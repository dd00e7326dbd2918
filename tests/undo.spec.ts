// Undo and redo, one round trip per scene operation done through the page (copy, move, up axis,
// hide, rename, colour): undo gives back the core's exact earlier scene (every field of every
// model, not "something other than the new value"), redo the exact later one.

import { type Page } from '@playwright/test';
import { card, cards, expect, openApp as open, test } from './fixtures';
import { torusObj } from './generate';

/** The core's scene, every field of every live model. */
const coreScene = (page: Page) => page.evaluate(async () => (await window.meshscope!.app.core.call('scene', {})).models);

/** Once every step queued so far has run. */
const settled = (page: Page) => page.evaluate(() => window.meshscope!.app.history.run(() => null));

async function roundTrip(page: Page, what: string, act: () => Promise<void>): Promise<void> {
  await settled(page);
  const before = await coreScene(page);
  await act();
  await settled(page);
  const after = await coreScene(page);
  expect(after, `${what} changed the scene`).not.toEqual(before);
  await page.evaluate(() => window.meshscope!.app.undo());
  await settled(page);
  expect(await coreScene(page), `undo of ${what}: the exact earlier scene`).toEqual(before);
  await page.evaluate(() => window.meshscope!.app.redo());
  await settled(page);
  expect(await coreScene(page), `redo of ${what}: the exact later scene`).toEqual(after);
}

test('every operation undoes to the exact earlier scene and redoes to the exact later one', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles({ name: 'ring.obj', mimeType: 'model/obj', buffer: Buffer.from(torusObj(16, 8)) });
  await expect(cards(page)).toHaveCount(1);
  const ring = card(page, 'ring.obj');
  const transform = page.locator('#panel-transform');

  await roundTrip(page, 'copy', async () => {
    await ring.first().getByRole('button', { name: /^copy /i }).click();
    await expect(cards(page)).toHaveCount(2);
  });
  await ring.first().locator('dl').click();
  await roundTrip(page, 'move', async () => {
    const x = transform.locator('[data-field="position-x"]');
    await x.fill('1.75');
    await x.dispatchEvent('change');
  });
  await roundTrip(page, 'rotate', async () => {
    const r = transform.locator('[data-field="rotation-y"]');
    await r.fill('40');
    await r.dispatchEvent('change');
  });
  await roundTrip(page, 'up axis', async () => {
    await transform.getByLabel('Z up').check();
  });
  await roundTrip(page, 'hide', async () => {
    await ring.first().getByRole('button', { name: /^hide /i }).click();
  });
  await roundTrip(page, 'rename', async () => {
    await ring.first().locator('h3').dblclick();
    await page.getByLabel('New name').fill('donut');
    await page.getByLabel('New name').press('Enter');
    await expect(card(page, 'donut')).toHaveCount(1);
  });
  await roundTrip(page, 'colour', async () => {
    await ring.first().locator('input.swatch').fill('#12ab34');
  });
  await roundTrip(page, 'delete', async () => {
    await ring.first().getByRole('button', { name: /^remove /i }).click();
    await expect(cards(page)).toHaveCount(1);
  });
});
