// The Bounds tab: boxes and spheres of the selected model drawn level by level, coverage, the
// charts, and a level-12 build that can be cancelled without leaving the panel stuck.

import type { Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { canvasShot, expect, test } from './fixtures';
import { difference, summarize } from './image';
import { torusObj } from './generate';
import { skipWithoutModels } from './shared';

const panel = (page: Page) => page.locator('#panel-bounds');

async function openBounds(page: Page, model: string): Promise<void> {
  await page.goto('/');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 60_000 });
  await page.evaluate((name) => {
    const app = window.meshscope!.app;
    const m = app.scene.models.find((x) => x.name === name);
    if (!m) throw new Error(`${name} not in the scene`);
    app.scene.select(m.id);
  }, model);
  await page.locator('[role="tab"][data-tab="bounds"]').click();
  await expect(panel(page)).toBeVisible();
}

/** Waits until the panel's newest request has finished. */
async function settled(page: Page, state = 'done'): Promise<void> {
  await expect(panel(page).locator('[data-stat="status"]')).toHaveAttribute('data-state', state, { timeout: 60_000 });
  await expect(panel(page)).toHaveAttribute('data-busy', 'false');
}

async function setLevel(page: Page, level: number): Promise<void> {
  await panel(page).locator('[data-control="level"]').fill(String(level));
  await expect(panel(page).locator('[data-stat="level"]')).toHaveText(String(level));
}

test.describe('with the shared models', () => {
  test.skip(...skipWithoutModels());

  test('level 3 on the armadillo: the core counts 8 boxes, 8 are drawn (12 edges each), with a coverage', async ({ page }) => {
    await openBounds(page, 'armadillo.obj');
    await setLevel(page, 2);
    await settled(page);
    await setLevel(page, 3);
    await settled(page);
    const p = panel(page);
    await expect(p.locator('[data-stat="summary-level"]')).toHaveText('3');
    const boxes = Number(await p.locator('[data-stat="boxes"]').getAttribute('data-value'));
    // Every one of the 8 cells of level 3 holds part of the armadillo.
    expect(boxes).toBe(8);
    const drawn = p.locator('[data-stat="drawn"]');
    await expect(drawn).toHaveAttribute('data-segments', String(12 * boxes));
    await expect(drawn).toHaveAttribute('data-boxes', String(boxes));
    const coverage = Number(await p.locator('[data-stat="box-coverage"]').getAttribute('data-value'));
    expect(coverage).toBeGreaterThan(1);
    expect(coverage).toBeLessThan(9.4); // below the root box's (bbox volume / exact volume)
    await expect(p.locator('[data-stat="box-coverage"]')).toHaveText(/^\d+(\.\d+)?$/);
    await expect(p.locator('[data-stat="coverage-basis"]')).toHaveAttribute('data-basis', 'exact');
    // The table has one row per level 0…3, the last one the summary's numbers.
    await expect(p.locator('[data-table="levels"] tr')).toHaveCount(5);
    await expect(p.locator('[data-table="levels"] tr').last().locator('td').nth(1)).toHaveText('8');
    // The boxes are really on screen: turning them off changes the picture.
    const on = await canvasShot(page);
    await p.locator('[data-control="boxes"]').uncheck();
    await expect(drawn).toHaveAttribute('data-segments', '0');
    const off = await canvasShot(page);
    expect(difference(on, off)).toBeGreaterThan(0.002);
    // All levels: 1 + 2 + 4 + 8 boxes in the one geometry.
    await p.locator('[data-control="boxes"]').check();
    await p.locator('[data-control="show"]').selectOption('all');
    await settled(page);
    await expect(drawn).toHaveAttribute('data-boxes', '15');
    // The JSON download holds every level's boxes and spheres, as the report counts them.
    const [file] = await Promise.all([page.waitForEvent('download'), p.locator('[data-action="download"]').click()]);
    expect(file.suggestedFilename()).toBe('armadillo-bounds.json');
    const json = JSON.parse(readFileSync((await file.path())!, 'utf8')) as {
      transform: number[];
      levels: { level: number; boxes: { min: number[]; max: number[] }[]; spheres: { center: number[]; radius: number }[] }[];
    };
    expect(json.transform).toHaveLength(16);
    expect(json.levels.map((l) => l.level)).toEqual([0, 1, 2, 3]);
    expect(json.levels.map((l) => l.boxes.length)).toEqual([1, 2, 4, 8]);
    for (const l of json.levels) {
      for (const b of l.boxes) for (let k = 0; k < 3; k++) expect(b.min[k]!).toBeLessThanOrEqual(b.max[k]!);
      for (const q of l.spheres) expect(q.radius).toBeGreaterThan(0);
    }
    // The root box is the PROVENANCE.md bbox.
    expect(json.levels[0]!.boxes[0]!.min[0]).toBeCloseTo(-0.654228, 5);
    expect(json.levels[0]!.boxes[0]!.max[1]).toBeCloseTo(0.639108, 5);
    // The exact volume is PROVENANCE.md's.
    const exact = Number(await p.locator('[data-stat="exact-volume"]').getAttribute('data-value'));
    expect(Math.abs(exact - 0.232378)).toBeLessThan(5e-7);
  });

  test('the sphere toggle changes the picture; radii of both spheres are shown', async ({ page }) => {
    await openBounds(page, 'armadillo.obj');
    await setLevel(page, 3);
    await settled(page);
    const p = panel(page);
    await p.locator('[data-control="boxes"]').uncheck();
    const before = await canvasShot(page);
    await p.locator('[data-control="spheres"]').check();
    await expect(p.locator('[data-stat="drawn"]')).toHaveAttribute('data-spheres', await p.locator('[data-stat="spheres"]').getAttribute('data-value') ?? '-1');
    const after = await canvasShot(page);
    expect(difference(before, after)).toBeGreaterThan(0.005);
    const exact = Number(await p.locator('[data-stat="exact-radius"]').getAttribute('data-value'));
    const ritter = Number(await p.locator('[data-stat="ritter-radius"]').getAttribute('data-value'));
    expect(exact).toBeGreaterThan(0.75); // at least half the longest side (1.5016)
    expect(exact).toBeLessThanOrEqual(ritter);
    await expect(p.locator('[data-stat="ritter-excess"]')).toHaveText(/^\d+\.\d\d%$/);
    // Off again: back to the first picture.
    await p.locator('[data-control="spheres"]').uncheck();
    expect(difference(before, await canvasShot(page))).toBeLessThan(0.001);
  });

  test('the coverage and convergence charts render', async ({ page }) => {
    await openBounds(page, 'armadillo.obj');
    await setLevel(page, 5);
    await settled(page);
    const p = panel(page);
    const coverage = p.locator('[data-chart="coverage"]');
    await expect(coverage).toBeVisible();
    const points = JSON.parse((await coverage.getAttribute('data-points')) ?? '[]') as { series: number; x: number }[];
    expect(points.filter((q) => q.series === 0).map((q) => q.x)).toEqual([0, 1, 2, 3, 4, 5]);
    expect(points.filter((q) => q.series === 1)).toHaveLength(6);
    const cov = summarize(await coverage.locator('canvas').screenshot());
    expect(cov.nonBackground).toBeGreaterThan(0.01);
    expect(cov.colours).toBeGreaterThan(3);
    // Convergence: five steps (side/16 … side/256) plus the panel's own, as the error against
    // the exact volume in % (x = log2(side / h)), with the exact line at 0.
    await expect(p.locator('[data-stat="convergence"]')).toHaveText(/from the exact one/, { timeout: 60_000 });
    const conv = p.locator('[data-chart="convergence"]');
    await expect(conv).toHaveAttribute('data-mode', 'error');
    const cp = JSON.parse((await conv.getAttribute('data-points')) ?? '[]') as { series: number; x: number; y: number }[];
    const sampled = cp.filter((q) => q.series === 0).sort((a, b) => a.x - b.x);
    expect(sampled.map((q) => Math.round(2 ** q.x))).toEqual([16, 32, 64, 128, 256]);
    expect(Math.abs(sampled.at(-1)!.y)).toBeLessThan(1);
    expect(Math.abs(sampled[0]!.y)).toBeGreaterThan(Math.abs(sampled.at(-1)!.y));
    expect(cp.filter((q) => q.series === 1).every((q) => q.y === 0)).toBe(true);
    const img = summarize(await conv.locator('canvas').screenshot());
    expect(img.nonBackground).toBeGreaterThan(0.01);
    expect(img.colours).toBeGreaterThan(3);
  });
});

test('over another tab the overlay asks for the levels but not the hidden convergence chart, which opening the tab brings', async ({ page }) => {
  await openBounds(page, 'armadillo.obj');
  await settled(page);
  const p = panel(page);
  await expect(p.locator('[data-stat="convergence"]')).toHaveText(/from the exact one/, { timeout: 60_000 });
  // Every method the page sends to the worker from here on.
  await page.evaluate(() => {
    const core = window.meshscope!.app.core as unknown as { send: (method: string, ...rest: unknown[]) => unknown };
    const sent: string[] = [];
    (window as unknown as { sent: string[] }).sent = sent;
    const send = core.send.bind(core);
    core.send = (method, ...rest) => {
      sent.push(method);
      return send(method, ...rest);
    };
  });
  const sent = () => page.evaluate(() => (window as unknown as { sent: string[] }).sent.slice());
  await page.locator('[role="tab"][data-tab="simplify"]').click();
  await expect(p).toBeHidden();
  await expect(page.locator('#bounds-overlay')).toHaveAttribute('aria-pressed', 'true');
  await page.evaluate(() => {
    const app = window.meshscope!.app;
    app.scene.select(app.scene.models.find((x) => x.name === 'car.obj')!.id);
  });
  // The overlay draws the car's boxes: its levels are built; the chart is not asked for (it
  // would have been sent before the panel stopped being busy).
  await expect.poll(sent).toContain('bounds');
  await expect(p).toHaveAttribute('data-busy', 'false');
  await expect(p.locator('[data-stat="status"]')).toHaveAttribute('data-state', 'done');
  expect(await sent()).not.toContain('boundsConvergence');
  await page.locator('[role="tab"][data-tab="bounds"]').click();
  await expect(p.locator('[data-stat="convergence"]')).toHaveText(/from the exact one|parity sampling|No exact volume/, { timeout: 60_000 });
  expect(await sent()).toContain('boundsConvergence');
});

test('an open mesh says its parity volume is meaningless', async ({ page }) => {
  await page.goto('/?scene=empty');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 60_000 });
  await page.locator('[role="tab"][data-tab="bounds"]').click();
  const box = 'v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 2\nf 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n';
  await page.setInputFiles('#file-input', { name: 'open-box.obj', mimeType: 'text/plain', buffer: Buffer.from(box) });
  await settled(page);
  const p = panel(page);
  await expect(p.locator('[data-stat="parity-warning"]')).toBeVisible();
  await expect(p.locator('[data-stat="parity-warning"]')).toContainText('parity');
  await expect(p.locator('[data-stat="exact-volume"]')).toContainText('none (open surface');
  await expect(p.locator('[data-stat="coverage-basis"]')).toHaveAttribute('data-basis', 'sampled');
});

test('cancelling a level-12 build on a big mesh leaves the panel usable', { tag: '@serial' }, async ({ page }) => {
  test.setTimeout(180_000);
  await page.goto('/?scene=empty');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 60_000 });
  const isolated = await page.evaluate(() => window.meshscope!.app.core.canCancel);
  expect(isolated, 'the preview server is cross-origin isolated, so calls can be cancelled').toBe(true);
  await page.locator('[role="tab"][data-tab="bounds"]').click();
  const p = panel(page);
  // 480k triangles: a level-12 tree takes seconds even natively.
  await page.setInputFiles('#file-input', { name: 'torus.obj', mimeType: 'text/plain', buffer: Buffer.from(torusObj(600, 400)) });
  await settled(page);
  await expect(p.locator('[data-stat="convergence"]')).toHaveText(/from the exact one/, { timeout: 60_000 });
  const progress = p.locator('[data-bounds="progress"]');
  const stage = progress.locator('.stage');

  // 1. Cancel in the middle of the box tree. The build lasts about a second here, so the click
  //    is made in the page the moment the stage turns to "box levels" (a round trip per check
  //    from the test could miss it).
  const clicked = page.evaluate(
    () =>
      new Promise<string>((resolve) => {
        const root = document.querySelector('#panel-bounds')!;
        const stageEl = root.querySelector('[data-bounds="progress"] .stage')!;
        const button = root.querySelector<HTMLButtonElement>('[data-action="cancel"]')!;
        new MutationObserver((_, obs) => {
          if (stageEl.textContent === 'box levels' && !button.hidden && button.offsetParent !== null) {
            obs.disconnect();
            button.click();
            resolve(stageEl.textContent);
          }
        }).observe(stageEl, { childList: true, characterData: true, subtree: true });
      }),
  );
  await setLevel(page, 12);
  expect(await clicked).toBe('box levels');
  await settled(page, 'cancelled');
  await expect(progress).toBeHidden();
  await expect(p.locator('[data-stat="status"]')).toContainText('Cancelled');
  // The level-3 numbers are still the ones shown: nothing half-built replaced them.
  await expect(p.locator('[data-stat="summary-level"]')).toHaveText('3');

  // 2. While a level-12 build runs the panel answers: a checkbox toggles at once, and a new
  //    level supersedes the build instead of waiting for it.
  await p.locator('[data-control="split"]').selectOption('fixed');
  await expect(stage).toHaveText(/box levels|sphere levels/);
  await p.locator('[data-control="spheres"]').check();
  await expect(p.locator('[data-control="spheres"]')).toBeChecked();
  await setLevel(page, 2);
  await settled(page);
  await expect(p.locator('[data-stat="summary-level"]')).toHaveText('2');
  await expect(p.locator('[data-stat="boxes"]')).toHaveAttribute('data-value', /^[1-4]$/);
  const boxes = Number(await p.locator('[data-stat="boxes"]').getAttribute('data-value'));
  await expect(p.locator('[data-stat="drawn"]')).toHaveAttribute('data-segments', String(12 * boxes));
  await expect(p.locator('[data-stat="drawn"]')).toHaveAttribute('data-spheres', /^[1-4]$/);
});
