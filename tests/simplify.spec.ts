// The Simplify panel, as a user works it, against the production build: a level is a new model,
// its count and error shown; the download re-opens; classic passes fill the stage table; Cancel
// leaves everything as it was; undo takes a level away; before/after and reset flip the view.

import { type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { cards, expect, openApp as open, test } from './fixtures';
import { cancelWhileRunning } from './cancel';
import { torusObj } from './generate';
import { modelPath, skipWithoutModels, triangles } from './shared';

const panel = (page: Page) => page.locator('#panel-simplify');
const status = (page: Page) => panel(page).locator('[data-simplify="status"]');
const rows = (page: Page) => panel(page).locator('[data-simplify="stages"] tbody tr');

async function openModel(page: Page, file: string): Promise<void> {
  const n = await cards(page).count();
  await page.locator('#file-input').setInputFiles(modelPath(file));
  await expect(cards(page)).toHaveCount(n + 1, { timeout: 60_000 });
}

/** What the scene holds: id, name, triangles, visible, and which one is selected. */
async function scene(page: Page) {
  return page.evaluate(() => {
    const s = window.meshscope!.app.scene;
    return { selected: s.selected?.id ?? null, models: s.models.map((m) => ({ id: m.id, name: m.name, triangles: m.stats.triangles, visible: m.visible })) };
  });
}

async function setRatio(page: Page, percent: number): Promise<void> {
  await panel(page).locator('[data-field="ratio"]').fill(String(percent));
  await expect(panel(page).locator('[data-field="ratio-value"]')).toHaveText(`${percent}%`);
}

test('spot.obj to 10%: a new level within 1% of the target, its error shown; the download re-opens with that count', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await open(page, '?scene=empty');
  await openModel(page, 'spot.obj');
  const n = triangles('spot.obj');
  await expect(panel(page).locator('[data-simplify="subject"]')).toHaveAttribute('data-triangles', String(n));
  await panel(page).locator('[data-field="method"]').selectOption('qem');
  await setRatio(page, 10);
  await panel(page).getByRole('button', { name: 'Apply' }).click();
  await expect(status(page)).toHaveAttribute('data-state', 'done');

  const shown = Number(await status(page).getAttribute('data-triangles'));
  expect(Math.abs(shown - 0.1 * n)).toBeLessThanOrEqual(0.01 * 0.1 * n);
  await expect(status(page)).toContainText(`${shown.toLocaleString('en-US')} triangles`);
  await expect(status(page)).toContainText(/error max [\d.]+% \/ mean [\d.]+% of the diagonal/);
  // The level is a new model, selected, its card showing the same count; the original is kept
  // (hidden) with its own count.
  const s = await scene(page);
  expect(s.models).toHaveLength(2);
  const [orig, level] = s.models;
  expect(orig).toMatchObject({ name: 'spot.obj', triangles: n, visible: false });
  expect(level).toMatchObject({ triangles: shown, visible: true });
  expect(s.selected).toBe(level!.id);
  const levelCard = cards(page).filter({ has: page.locator('h3', { hasText: level!.name }) });
  await expect(levelCard).toHaveAttribute('data-triangles', String(shown));
  await expect(levelCard.locator('[data-stat="triangles"]')).toHaveText(shown.toLocaleString('en-US'));
  // One row in the table, one measured point in the chart (series 0; series 2 is the run's
  // estimated curve, tested in list.spec.ts).
  await expect(rows(page)).toHaveCount(1);
  await expect(rows(page).first()).toHaveAttribute('data-triangles', String(shown));
  const all = JSON.parse((await panel(page).locator('.chart').getAttribute('data-points')) ?? '[]') as { series: number; x: number; y: number }[];
  const points = all.filter((q) => q.series === 0);
  expect(points).toHaveLength(1);
  expect(points[0]!.x).toBe(shown);
  expect(points[0]!.y).toBeGreaterThan(0);

  const [dl] = await Promise.all([page.waitForEvent('download'), panel(page).getByRole('button', { name: 'Download OBJ' }).click()]);
  expect(dl.suggestedFilename()).toMatch(/\.obj$/);
  const bytes = readFileSync((await dl.path())!);
  await page.locator('#file-input').setInputFiles({ name: 'spot-level.obj', mimeType: 'model/obj', buffer: bytes });
  const reopened = cards(page).filter({ has: page.locator('h3', { hasText: 'spot-level.obj' }) });
  await expect(reopened).toHaveAttribute('data-triangles', String(shown));
});

test('five classic passes fill five rows with falling counts; undo takes the last level away', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await open(page, '?scene=empty');
  await openModel(page, 'spot.obj');
  const n = triangles('spot.obj');
  await panel(page).locator('[data-field="method"]').selectOption('classic');
  const pass = panel(page).getByRole('button', { name: 'One pass' });
  for (let k = 1; k <= 5; k++) {
    await pass.click();
    await expect(rows(page)).toHaveCount(k);
    await expect(status(page)).toHaveAttribute('data-state', 'done');
    await expect(pass).toBeEnabled();
  }
  const table = await rows(page).evaluateAll((trs) => trs.map((tr) => ({ pass: tr.children[0]!.textContent, triangles: Number((tr as HTMLElement).dataset.triangles), level: Number((tr as HTMLElement).dataset.levelId), folds: tr.children[4]!.textContent })));
  expect(table.map((r) => r.pass)).toEqual(['1', '2', '3', '4', '5']);
  let last = n;
  for (const r of table) {
    expect(r.triangles).toBeLessThan(last);
    expect(r.folds).toMatch(/^\d[\d,]*$/);
    last = r.triangles;
  }
  // The first pass of the 2012 method keeps roughly two thirds (66% on its armadillo).
  expect(table[0]!.triangles / n).toBeGreaterThan(0.5);
  expect(table[0]!.triangles / n).toBeLessThan(0.8);
  // Each level is a model with its row's count; only the last one shows.
  const s = await scene(page);
  expect(s.models).toHaveLength(6);
  for (const r of table) expect(s.models.find((m) => m.id === r.level)?.triangles).toBe(r.triangles);
  expect(s.models.filter((m) => m.visible).map((m) => m.id)).toEqual([table[4]!.level]);
  const points = JSON.parse((await panel(page).locator('.chart').getAttribute('data-points')) ?? '[]') as unknown[];
  expect(points).toHaveLength(5);

  await page.locator('#undo').click();
  await expect(rows(page)).toHaveCount(4);
  const after = await scene(page);
  expect(after.models.map((m) => m.id)).not.toContain(table[4]!.level);
  expect(after.selected).toBe(table[3]!.level);
  expect(after.models.find((m) => m.id === table[3]!.level)?.visible).toBe(true);
  await page.locator('#redo').click();
  await expect(rows(page)).toHaveCount(5);
});

test('before/after flips what is drawn between the level and the original (the scene keeps the level); reset goes back to the original in one step', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await open(page, '?scene=empty');
  await openModel(page, 'spot.obj');
  await setRatio(page, 20);
  await panel(page).getByRole('button', { name: 'Apply' }).click();
  await expect(status(page)).toHaveAttribute('data-state', 'done');
  const [orig, level] = (await scene(page)).models;
  const drawn = () => page.evaluate(() => window.meshscope!.app.scene.models.map((m) => window.meshscope!.app.viewer.object(m.id)!.visible));
  const compare = panel(page).locator('[data-action="compare"]');
  await compare.click();
  await expect(compare).toHaveAttribute('aria-pressed', 'true');
  expect(await drawn()).toEqual([true, false]);
  // A view of the original, not a change of the scene: the cards and the history say so.
  let s = await scene(page);
  expect(s.models.map((m) => m.visible)).toEqual([false, true]);
  expect(s.selected).toBe(level!.id);
  expect(await page.evaluate(() => window.meshscope!.app.history.nextUndo)).toMatch(/^simplify/);
  await compare.click();
  await expect(compare).toHaveAttribute('aria-pressed', 'false');
  expect(await drawn()).toEqual([false, true]);
  await panel(page).getByRole('button', { name: 'Reset' }).click();
  await expect(panel(page).locator('[data-simplify="subject"]')).toContainText('(original)');
  s = await scene(page);
  expect(s.selected).toBe(orig!.id);
  expect(s.models.map((m) => m.visible)).toEqual([true, false]);
  expect(await drawn()).toEqual([true, false]);
  // The level stays in the table and can be selected again from it.
  await expect(rows(page)).toHaveCount(1);
  await rows(page).first().click();
  await expect.poll(async () => (await scene(page)).selected).toBe(level!.id);
  s = await scene(page);
  expect(s.models.map((m) => m.visible)).toEqual([false, true]);
  // Each of those was one step: undo goes back to the original, then to the level.
  await page.locator('#undo').click();
  await expect.poll(async () => (await scene(page)).models.map((m) => m.visible)).toEqual([true, false]);
  await page.locator('#undo').click();
  await expect.poll(async () => (await scene(page)).models.map((m) => m.visible)).toEqual([false, true]);
});

test('Cancel stops a running simplification and leaves the scene as it was', { tag: '@serial' }, async ({ page }) => {
  // Two 480k-triangle runs (the cancelled one and the full one after it): at load 20 on 2 cores the
  // pair took over 120 s in a fresh-clone CI, with every check passing up to the timeout.
  test.setTimeout(240_000);
  await open(page, '?scene=empty');
  expect(await page.evaluate(() => window.meshscope!.app.core.canCancel)).toBe(true);
  // A generated closed torus of 480k triangles: long enough to cancel on any machine.
  await page.locator('#file-input').setInputFiles({ name: 'torus.obj', mimeType: 'model/obj', buffer: Buffer.from(torusObj(600, 400)) });
  await expect(cards(page)).toHaveCount(1, { timeout: 60_000 });
  const before = await scene(page);
  expect(before.models[0]!.triangles).toBe(480_000);
  await setRatio(page, 1);
  // While it runs: progress shown, Apply disabled; Cancel clicked at its first progress.
  const busy = page.evaluate(
    () =>
      new Promise<boolean>((resolve) => {
        const apply = [...document.querySelectorAll<HTMLButtonElement>('#panel-simplify button')].find((b) => b.textContent === 'Apply')!;
        const obs = new MutationObserver(() => {
          if (!apply.disabled) return;
          obs.disconnect();
          resolve(!document.querySelector<HTMLElement>('#panel-simplify [data-simplify="progress"]')!.hidden);
        });
        obs.observe(apply, { attributes: true });
      }),
  );
  const cancelled = cancelWhileRunning(page, '#panel-simplify [data-simplify="progress"] progress', '#panel-simplify [data-action="cancel"]');
  await panel(page).getByRole('button', { name: 'Apply' }).click();
  const cancel = panel(page).getByRole('button', { name: 'Cancel' });
  expect(await cancelled).toBeGreaterThan(0);
  expect(await busy, 'the progress is shown while Apply is disabled').toBe(true);
  await expect(status(page)).toHaveAttribute('data-state', 'cancelled');
  await expect(status(page)).toHaveText('Cancelled: nothing changed.');
  await expect(cancel).toBeHidden();
  await expect(panel(page).locator('[data-simplify="progress"]')).toBeHidden();
  expect(await scene(page)).toEqual(before);
  await expect(rows(page)).toHaveCount(0);
  await expect(page.locator('#messages .error')).toHaveCount(0);
  expect(await page.evaluate(() => window.meshscope!.app.history.canUndo)).toBe(false);
  // The core is fine afterwards: the same model simplifies to completion.
  await setRatio(page, 50);
  await panel(page).getByRole('button', { name: 'Apply' }).click();
  await expect(status(page)).toHaveAttribute('data-state', 'done', { timeout: 90_000 });
  await expect(rows(page)).toHaveCount(1);
});

test('armadillo-100k.obj: the page answers while the worker simplifies', { tag: '@serial' }, async ({ page }) => {
  test.skip(...skipWithoutModels());
  test.setTimeout(120_000);
  await open(page, '?scene=empty');
  await openModel(page, 'armadillo-100k.obj');
  await setRatio(page, 10);
  await panel(page).getByRole('button', { name: 'Apply' }).click();
  await expect(panel(page).locator('[data-simplify="progress"]')).toBeVisible();
  // While the worker is busy, the main thread keeps running: timer ticks see the progress bar
  // still up (a call blocking the main thread would let none through until it ended).
  const ticks = await page.evaluate(
    () =>
      new Promise<number>((resolve) => {
        const bar = document.querySelector<HTMLElement>('[data-simplify="progress"]')!;
        let n = 0;
        const tick = () => {
          if (bar.hidden || n >= 5) return resolve(n);
          n++;
          setTimeout(tick, 10);
        };
        tick();
      }),
  );
  expect(ticks).toBe(5);
  await panel(page).locator('[data-field="target-kind"]').selectOption('triangles');
  await panel(page).locator('[data-field="triangles"]').fill('1234');
  await expect(panel(page).locator('[data-field="triangles"]')).toHaveValue('1234');
  await expect(status(page)).toHaveAttribute('data-state', 'done', { timeout: 90_000 });
  const shown = Number(await status(page).getAttribute('data-triangles'));
  const n = triangles('armadillo-100k.obj');
  expect(Math.abs(shown - 0.1 * n)).toBeLessThanOrEqual(0.01 * 0.1 * n);
});
