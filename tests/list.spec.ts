// The list and its neighbours: levels grouped under their model's card (collapsible), download
// names from lineage, the placement panel naming its model, the scale field shown whole, the
// renderer string as a tooltip.

import { type Page } from '@playwright/test';
import { card, cards, expect, openApp as open, test } from './fixtures';
import { torusObj } from './generate';

async function openGenerated(page: Page, name: string): Promise<void> {
  await page.locator('#file-input').setInputFiles({ name, mimeType: 'model/obj', buffer: Buffer.from(torusObj(40, 20)) });
  await expect(card(page, name).first()).toBeVisible();
}

const simplify = (page: Page) => page.locator('#panel-simplify');

async function done(page: Page): Promise<void> {
  await expect(simplify(page).locator('[data-simplify="status"]')).toHaveAttribute('data-state', 'done');
}

async function downloadName(page: Page, click: () => Promise<void>): Promise<string> {
  const wait = page.waitForEvent('download');
  await click();
  return (await wait).suggestedFilename();
}

test('three classic passes on rocker-arm.obj: grouped under its card, foldable, downloaded as rocker-arm-classic-3.obj', async ({ page }) => {
  test.setTimeout(120_000);
  await open(page, '?scene=empty');
  await openGenerated(page, 'spot.obj');
  await openGenerated(page, 'rocker-arm.obj');
  await page.getByRole('tab', { name: 'Simplify' }).click();
  await simplify(page).locator('[data-field="method"]').selectOption('classic');
  for (let k = 0; k < 3; k++) {
    await simplify(page).getByRole('button', { name: 'One pass' }).click();
    await done(page);
    await expect(cards(page)).toHaveCount(3 + k);
  }
  // Order: spot, rocker-arm, then its three levels right under it (not after spot at the bottom).
  const ids = await cards(page).evaluateAll((els) => els.map((e) => ({ name: e.querySelector('h3')?.textContent ?? '', level: e.classList.contains('level'), of: e.dataset.levelOf ?? null })));
  expect(ids.map((c) => c.name.split(' · ')[0])).toEqual(['spot.obj', 'rocker-arm.obj', 'rocker-arm.obj', 'rocker-arm.obj', 'rocker-arm.obj']);
  expect(ids.map((c) => c.level)).toEqual([false, false, true, true, true]);
  const rockerId = await page.evaluate(() => String(window.meshscope!.app.scene.models.find((m) => m.name === 'rocker-arm.obj')!.id));
  expect(ids.slice(2).every((c) => c.of === rockerId)).toBe(true);
  // The levels are indented under it, and fold away with its button.
  const root = cards(page).nth(1);
  const level = cards(page).nth(2);
  const [rb, lb] = [(await root.boundingBox())!, (await level.boundingBox())!];
  expect(lb.x).toBeGreaterThan(rb.x + 8);
  const toggle = root.locator('button.levels-toggle');
  await expect(toggle).toHaveText('▾ 3 levels');
  await toggle.click();
  await expect(toggle).toHaveAttribute('aria-expanded', 'false');
  await expect(cards(page).filter({ visible: true })).toHaveCount(2);
  await toggle.click();
  await expect(cards(page).filter({ visible: true })).toHaveCount(5);

  // The third pass (selected) downloads by lineage, from the panel and from its card.
  const third = cards(page).nth(4);
  await expect(third).toHaveClass(/selected/);
  expect(await downloadName(page, () => simplify(page).getByRole('button', { name: 'Download OBJ' }).click())).toBe('rocker-arm-classic-3.obj');
  expect(await downloadName(page, () => third.getByRole('button', { name: /as OBJ$/ }).click())).toBe('rocker-arm-classic-3-placed.obj');
  // Renaming the original changes no download name (never parsed from a label).
  await root.locator('h3').dblclick();
  await root.locator('input.rename').fill('Bob.v2.obj');
  await root.locator('input.rename').press('Enter');
  await expect(root.locator('h3')).toHaveText('Bob.v2.obj');
  await third.locator('dl').click();
  expect(await downloadName(page, () => simplify(page).getByRole('button', { name: 'Download OBJ' }).click())).toBe('rocker-arm-classic-3.obj');

  // Deleting the original leaves its levels in the list, no longer indented.
  await root.locator('dl').click();
  await page.keyboard.press('Delete');
  await expect(cards(page)).toHaveCount(4);
  await expect(cards(page).and(page.locator('.level'))).toHaveCount(0);
  await page.keyboard.press('Control+z');
  await expect(cards(page).and(page.locator('.level'))).toHaveCount(3);
});

test('a qem level of cow.obj downloads as cow-qem-10pct.obj', async ({ page }) => {
  await open(page, '?scene=empty');
  await openGenerated(page, 'cow.obj');
  await page.getByRole('tab', { name: 'Simplify' }).click();
  await simplify(page).locator('[data-field="method"]').selectOption('qem');
  await simplify(page).locator('[data-field="ratio"]').fill('10');
  await simplify(page).getByRole('button', { name: 'Apply' }).click();
  await done(page);
  await expect(cards(page)).toHaveCount(2);
  const name = await downloadName(page, () => simplify(page).getByRole('button', { name: 'Download OBJ' }).click());
  expect(name).toBe('cow-qem-10pct.obj');
  await expect(cards(page).nth(1)).toHaveClass(/level/);
});

test('the placement panel names its model; the scale field shows its value whole; the renderer string is a tooltip', async ({ page }) => {
  await open(page);
  await card(page, 'car.obj').locator('dl').click();
  await expect(page.locator('#panel-transform [data-stat="placement-of"]')).toHaveText('Placement — car.obj');
  await card(page, 'armadillo.obj').locator('dl').click();
  await expect(page.locator('#panel-transform [data-stat="placement-of"]')).toHaveText('Placement — armadillo.obj');
  // The car is shown at a small scale (≈0.0154): every digit of the field fits in its box.
  await card(page, 'car.obj').locator('dl').click();
  const scale = page.locator('#panel-transform [data-field="scale"]');
  await scale.fill('0.000626047');
  await scale.press('Enter');
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.selected!.placement.scale)).toBeCloseTo(0.000626047, 12);
  await expect(scale).toHaveValue('0.000626047');
  const fits = await scale.evaluate((el: HTMLInputElement) => {
    const s = getComputedStyle(el);
    const g = document.createElement('canvas').getContext('2d')!;
    g.font = `${s.fontSize} ${s.fontFamily}`;
    const text = g.measureText(el.value).width;
    // The spin buttons take about 16 px of the content box.
    const room = el.clientWidth - parseFloat(s.paddingLeft) - parseFloat(s.paddingRight) - 16;
    return { text, room };
  });
  expect(fits.text).toBeLessThan(fits.room);
  // The footer holds a short label; the full string is its tooltip.
  const r = page.locator('#renderer');
  await expect(r).toHaveText('WebGL');
  await expect(r).toHaveAttribute('title', /SwiftShader/);
  expect((await r.boundingBox())!.width).toBeLessThan(80);
});
