// The Check tab: a shared model's defect counts against PROVENANCE.md's (an independent
// script's), every group drawn on the model, Next framing one defect (the camera's target inside
// its box), and a card's volume line leading to the groups that prevent a volume.

import type { Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { canvasShot, card, expect, openApp, test } from './fixtures';
import { openLevel } from './inspect';
import { modelPath, modelsDir, skipWithoutModels } from './shared';

const panel = (page: Page) => page.locator('#panel-check');
const row = (page: Page, kind: string) => panel(page).locator(`tr[data-kind="${kind}"]`);

/** The counts PROVENANCE.md's "Messy features" cell gives for one file (absent: 0). */
function provenanceDefects(file: string): { nonManifoldEdges: number; pinched: number; inconsistent: number } {
  const line = readFileSync(join(modelsDir, 'PROVENANCE.md'), 'utf8').split('\n').find((l) => l.startsWith(`| \`${file}\``));
  if (!line) throw new Error(`${file} missing from PROVENANCE.md`);
  const n = (re: RegExp) => Number(re.exec(line)?.[1] ?? 0);
  return {
    nonManifoldEdges: n(/non-manifold edges: (\d+)/),
    pinched: n(/non-manifold \(pinched\) vertices: (\d+)/),
    inconsistent: n(/inconsistently oriented edges: (\d+)/),
  };
}

async function openChecked(page: Page, file: string): Promise<void> {
  await openApp(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(modelPath(file));
  await expect(card(page, file)).toHaveClass(/selected/, { timeout: 30_000 });
  await page.locator('[role="tab"][data-tab="check"]').click();
  await expect(panel(page).locator('[data-check="status"]')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
}

/** Canvas pixels within 30 of `rgb` on every channel. */
async function pixels(page: Page, rgb: [number, number, number]): Promise<number> {
  const img = PNG.sync.read(await canvasShot(page));
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    if ([0, 1, 2].every((k) => Math.abs(img.data[i + k]! - rgb[k]!) <= 30)) n++;
  }
  return n;
}

const count = async (page: Page, kind: string) => Number(await row(page, kind).getAttribute('data-count'));

test.describe('with the shared models', () => {
  test.skip(...skipWithoutModels());

  test('car-infiniti-q50: the counts PROVENANCE.md gives, every group drawn', async ({ page }) => {
    await openChecked(page, 'car-infiniti-q50.obj');
    const want = provenanceDefects('car-infiniti-q50.obj');
    expect(want).toMatchObject({ nonManifoldEdges: 54, pinched: 48 });
    expect(await count(page, 'nonManifoldEdge')).toBe(want.nonManifoldEdges);
    expect(await count(page, 'nonManifoldVertex')).toBe(want.pinched);
    // Inconsistent edges: PROVENANCE says 5, by a rule it does not state. Counted from the
    // file's indices as written, 8 edges have two triangles walking them the same way and 46
    // edges with two or more uses are not walked equally each way (38 of them non-manifold):
    // the core counts the 46 (the volume's condition) and the panel says how many are the 8.
    expect(Number(await row(page, 'inconsistentEdge').getAttribute('data-two'))).toBe(8);
    expect(await count(page, 'inconsistentEdge')).toBe(46);
    await expect(row(page, 'inconsistentEdge')).toContainText('46 (8 two-triangle)');
    // The rest agree with the model's card (its edge line counts 818 boundary edges).
    await expect(card(page, 'car-infiniti-q50.obj').locator('[data-stat="edges"]')).toContainText('818 boundary');
    expect(await count(page, 'boundaryLoop')).toBeGreaterThan(0);
    expect(await count(page, 'selfIntersection')).toBeGreaterThan(0);
    // Each non-empty group has triangles drawn on the model, in its colour.
    const drawn = await page.evaluate(() => {
      const m = window.meshscope!.app.scene.selected!;
      const v = window.meshscopeCheck!.view;
      return ['boundaryLoop', 'nonManifoldEdge', 'nonManifoldVertex', 'inconsistentEdge', 'selfIntersection'].map((k) => v.drawn(m.id, k));
    });
    for (const d of drawn) expect(d).toBeGreaterThan(0);
    // The model's own materials may hold a few orange-ish pixels: the rims are what the boundary
    // group adds over the picture with only that group off.
    const orange = () => pixels(page, [0xff, 0x8a, 0x00]);
    const withRims = await orange();
    // A group turned off is not drawn, and still counted.
    await row(page, 'boundaryLoop').locator('[data-control="show"]').uncheck();
    await expect(row(page, 'boundaryLoop').locator('[data-stat="drawn"]')).toHaveText('0');
    const without = await orange();
    expect(withRims).toBeGreaterThan(without + 200); // boundary rims, orange
    expect(await count(page, 'boundaryLoop')).toBeGreaterThan(0);
    // On again: the same picture as before.
    await row(page, 'boundaryLoop').locator('[data-control="show"]').check();
    expect(await orange()).toBe(withRims);
    // Drawn only while the tab is open: another tab clears them, coming back draws them again.
    const nonManifold = () => page.evaluate(() => window.meshscopeCheck!.view.drawn(window.meshscope!.app.scene.selected!.id, 'nonManifoldEdge'));
    await page.locator('[role="tab"][data-tab="collide"]').click();
    await expect.poll(nonManifold).toBe(0);
    await page.locator('[role="tab"][data-tab="check"]').click();
    await expect.poll(nonManifold).toBeGreaterThan(0);
  });

  test('Next frames a non-manifold edge: the camera target inside its box; Previous goes back', async ({ page }) => {
    await openChecked(page, 'car-infiniti-q50.obj');
    await row(page, 'nonManifoldEdge').click();
    const where = panel(page).locator('[data-check="focused"]');
    await expect(where).toHaveAttribute('data-index', '0');
    await panel(page).locator('[data-action="next"]').click();
    await expect(where).toHaveAttribute('data-index', '1');
    await expect(where).toContainText('non-manifold edges 2 of 54');
    const inside = () =>
      page.evaluate(() => {
        const f = window.meshscopeCheck!.focused()!;
        const t = window.meshscope!.app.viewer.orbit.target.toArray();
        const eps = 1e-6;
        return { kind: f.kind, index: f.index, inside: t.every((x, k) => x >= f.box.min[k]! - eps && x <= f.box.max[k]! + eps) };
      });
    expect(await inside()).toEqual({ kind: 'nonManifoldEdge', index: 1, inside: true });
    // The focused defect is white on screen, its box drawn through the surface.
    expect(await pixels(page, [0xff, 0xff, 0xff])).toBeGreaterThan(0);
    await panel(page).locator('[data-action="previous"]').click();
    await panel(page).locator('[data-action="previous"]').click();
    await expect(where).toHaveAttribute('data-index', '53');
    expect(await inside()).toEqual({ kind: 'nonManifoldEdge', index: 53, inside: true });
  });

  test("a card's volume line leads to what prevents the volume", async ({ page }) => {
    await openApp(page, '?scene=empty');
    await page.locator('#file-input').setInputFiles(modelPath('car-infiniti-q50.obj'));
    const link = card(page, 'car-infiniti-q50.obj').locator('[data-action="volume-blockers"]');
    await link.click();
    await expect(panel(page)).toBeVisible();
    await expect(panel(page).locator('[data-check="volume"]')).toHaveAttribute('data-blocked-by', 'boundaryLoop inconsistentEdge');
    await expect(panel(page).locator('[data-check="focused"]')).toHaveAttribute('data-kind', 'boundaryLoop');
    await expect(panel(page).locator('[data-check="focused"]')).toHaveAttribute('data-index', '0');
    // A closed model has a volume and no such link.
    await page.locator('#file-input').setInputFiles(modelPath('spot.obj'));
    await expect(card(page, 'spot.obj').locator('[data-action="volume-blockers"]')).toHaveCount(0);
    await expect(panel(page).locator('[data-check="status"]')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
    await expect(panel(page).locator('[data-check="volume"]')).toContainText('Volume 0.718');
    expect(await count(page, 'selfIntersection')).toBe(0);
  });
});

test.describe('after a simplify', () => {
  test.skip(...skipWithoutModels());

  test("every new level is checked: the stage table's column holds its self-intersections beyond the original's", async ({ page }) => {
    await openLevel(page, 'spot.obj', 'classic', 5);
    const simplify = page.locator('#panel-simplify');
    const cell = simplify.locator('[data-simplify="stages"] tbody tr').last().locator('[data-stat="new-self"]');
    await expect(cell).toHaveAttribute('data-value', /^-?\d+$/);
    // The same numbers the core gives for the level and the original, asked afresh.
    const want = await page.evaluate(async () => {
      const { app } = window.meshscope!;
      const [orig, level] = app.scene.models;
      const count = async (id: number) => (await app.core.call('selfIntersections', { id })).report.count;
      return (await count(level!.id)) - (await count(orig!.id));
    });
    await expect(cell).toHaveAttribute('data-value', String(want));
    // And the triangles turned over against the original's surface, asked afresh too.
    const flipped = await page.evaluate(async () => {
      const { app } = window.meshscope!;
      const [orig, level] = app.scene.models;
      return (await app.core.call('flippedFaces', { a: level!.id, b: orig!.id })).count;
    });
    await expect(cell).toHaveAttribute('data-flipped', String(flipped));
    await expect(cell).toHaveText(`${want.toLocaleString('en-US')} / ${flipped.toLocaleString('en-US')}`);
  });
});
