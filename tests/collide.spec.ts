// Collision in the app: the 2012 scene placed through the numeric fields shows 1,220 pairs and
// highlight-coloured pixels on both models; moving the car away brings it to 0; a gizmo drag
// updates the count while it runs, without freezing the page; the levels experiment and the
// model-pair list.

import { type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import { canvasShot, card, expect, openApp as open, test } from './fixtures';
import { skipWithoutModels } from './shared';

const status = (page: Page) => page.locator('#panel-collide [data-collide="status"]');
const footer = (page: Page) => page.locator('#status #collide-status');

/** Selects the model by its card and types its placement into the Placement fields. */
async function place(page: Page, name: string, position: [number, number, number], scale: number): Promise<void> {
  await card(page, name).locator('dl').click();
  await expect(card(page, name)).toHaveClass(/selected/);
  const field = (key: string) => page.locator(`#panel-transform [data-field="${key}"]`);
  const values: [string, number][] = [
    ['scale', scale],
    ['rotation-x', 0],
    ['rotation-y', 0],
    ['rotation-z', 0],
    ['position-x', position[0]],
    ['position-y', position[1]],
    ['position-z', position[2]],
  ];
  for (const [key, v] of values) {
    await field(key).fill(String(v));
    await field(key).press('Tab');
  }
  // The model really stands there (the scene's transform, not only the field).
  await expect.poll(() => page.evaluate((n) => window.meshscope!.app.scene.models.find((m) => m.name === n)!.placement, name)).toEqual({
    position,
    rotation: [0, 0, 0],
    scale,
  });
}

/** Pixels of the canvas close to a highlight colour: [selected side, other side]. */
async function highlightPixels(page: Page): Promise<[number, number]> {
  const img = PNG.sync.read(await canvasShot(page));
  let focus = 0;
  let other = 0;
  const d = img.data;
  for (let i = 0; i < d.length; i += 4) {
    const [r, g, b] = [d[i]!, d[i + 1]!, d[i + 2]!];
    if (r > 230 && g < 40 && b > 230) focus++; // #ff00ff
    if (r < 40 && g > 230 && b > 100 && b < 160) other++; // #00ff80
  }
  return [focus, other];
}

/** A shortcut key, with nothing typed-into focused (the keys ignore text fields). */
async function press(page: Page, key: string): Promise<void> {
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press(key);
}

async function placeScene1(page: Page): Promise<void> {
  await place(page, 'armadillo.obj', [0, 0, 0], 1);
  await place(page, 'car.obj', [0, -0.3, 0], 0.02);
}

test.describe('collision in the app', () => {
  test.skip(...skipWithoutModels());

  test('the 2012 scene placed by the numeric fields: 1,220 pairs, highlighted on both models; moved away: 0', async ({ page }) => {
    await open(page);
    // The default scene stands side by side: no pairs, no highlight.
    await expect(status(page)).toHaveAttribute('data-pairs', '0');
    expect(await highlightPixels(page)).toEqual([0, 0]);

    await placeScene1(page);
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');
    await expect(status(page)).toContainText('1,220 triangle pairs');
    await expect(status(page)).toContainText(/query \d+(\.\d+)? ms/);
    // Visible on every tab: the footer says the same while the Collide tab is closed.
    await expect(page.locator('#panel-collide')).toBeHidden();
    await expect(footer(page)).toBeVisible();
    await expect(footer(page)).toHaveAttribute('data-pairs', '1220');
    await expect(footer(page)).toContainText('1,220 triangle pairs');
    await expect(footer(page)).toHaveAttribute('title', /^Collide: 1,220 triangle pairs · query /);

    // Both sides are highlighted, each in its colour (the car is selected: the magenta side).
    const hl = await page.evaluate(() => {
      const { app } = window.meshscope!;
      const ids = Object.fromEntries(app.scene.models.map((m) => [m.name, m.id]));
      const h = window.meshscopeCollide!.highlights;
      return { car: h.count(ids['car.obj']!), armadillo: h.count(ids['armadillo.obj']!) };
    });
    expect(hl.car).toBeGreaterThan(100);
    expect(hl.armadillo).toBeGreaterThan(100);
    await press(page, 'f');
    const [focus, other] = await highlightPixels(page);
    expect(focus).toBeGreaterThan(20);
    expect(other).toBeGreaterThan(20);

    // The car moved away: 0 pairs and no highlight left.
    await page.locator('#panel-transform [data-field="position-x"]').fill('3');
    await page.locator('#panel-transform [data-field="position-x"]').press('Tab');
    await expect(status(page)).toHaveAttribute('data-pairs', '0');
    await expect(footer(page)).toHaveAttribute('data-pairs', '0');
    expect(await highlightPixels(page)).toEqual([0, 0]);
    // And back (undo): 1,220 again.
    await press(page, 'Control+z');
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');
  });

  test('dragging the gizmo updates the count during the drag, without freezing the page; one undo step', { tag: '@serial' }, async ({ page }) => {
    test.setTimeout(150_000);
    await open(page);
    await placeScene1(page);
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');
    await press(page, 'f');
    await press(page, 'w');
    const canvas = await page.locator('#canvas').boundingBox();
    const handle = await page.evaluate(() => window.meshscope!.gizmo.handlePoint('X'));
    expect(handle, 'the gizmo is on the selected car').not.toBeNull();
    const camera = () => page.evaluate(() => window.meshscope!.app.viewer.threeCamera.position.toArray());
    const cameraBefore = await camera();
    const x0 = canvas!.x + handle!.x;
    const y0 = canvas!.y + handle!.y;
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    const seen = new Set<string>();
    let slowest = 0;
    for (let step = 1; step <= 12; step++) {
      await page.mouse.move(x0 + step * 15, y0, { steps: 2 });
      // The main thread answers at once while the worker queries (no freeze).
      const t0 = Date.now();
      seen.add((await status(page).getAttribute('data-pairs')) ?? '');
      slowest = Math.max(slowest, Date.now() - t0);
    }
    expect(await page.evaluate(() => window.meshscope!.gizmo.dragging)).toBe(true);
    // While still dragging, the count has moved off 1,220.
    await expect.poll(() => status(page).getAttribute('data-pairs')).not.toBe('1220');
    await page.mouse.up();
    // No freeze, counted rather than timed: several counts reached the page while the pointer
    // was still down, and the gizmo took the moves in between. The round trip is reported only
    // (SwiftShader frames alone take up to ~0.8 s on a loaded 2-core machine).
    expect(seen.size, `counts seen during the drag: ${[...seen].join(', ')}`).toBeGreaterThan(1);
    test.info().annotations.push({ type: 'drag', description: `slowest page round trip during the drag ${slowest} ms` });
    expect(await page.evaluate(() => window.meshscope!.gizmo.moves)).toBeGreaterThan(5);
    // The orbit stayed still while the handle was dragged, and the car really moved in +x.
    expect(await camera()).toEqual(cameraBefore);
    const x = await page.evaluate(() => window.meshscope!.app.scene.models.find((m) => m.name === 'car.obj')!.placement.position[0]);
    expect(x).toBeGreaterThan(0.05);
    // The selection stays on the car (the click that ended the drag selected nothing).
    await expect(card(page, 'car.obj')).toHaveClass(/selected/);
    // The final count is what the core says for where the car now stands.
    const final = await page.evaluate(async () => {
      const { app } = window.meshscope!;
      const ids = Object.fromEntries(app.scene.models.map((m) => [m.name, m.id]));
      const r = await app.core.call('collide', { a: ids['car.obj']!, b: ids['armadillo.obj']!, method: { kind: 'bvtt' } });
      return r.report.count;
    });
    await expect(status(page)).toHaveAttribute('data-pairs', String(final));
    // The drag is one undo step back to 1,220.
    await press(page, 'Control+z');
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');
  });

  test('scale by the gizmo stays uniform', async ({ page }) => {
    test.setTimeout(120_000);
    await open(page);
    await placeScene1(page);
    await press(page, 'f');
    await press(page, 'r');
    const canvas = await page.locator('#canvas').boundingBox();
    // Scale mode has only the uniform (centre) handle.
    const handle = await page.evaluate(() => window.meshscope!.gizmo.handlePoint('XYZ'));
    expect(handle).not.toBeNull();
    await page.mouse.move(canvas!.x + handle!.x, canvas!.y + handle!.y);
    await page.mouse.down();
    await page.mouse.move(canvas!.x + handle!.x + 60, canvas!.y + handle!.y, { steps: 8 });
    await page.mouse.up();
    const s = await page.evaluate(() => {
      const { app } = window.meshscope!;
      const m = app.scene.models.find((mm) => mm.name === 'car.obj')!;
      return { t: m.placement.scale, o: app.viewer.object(m.id)!.scale.toArray() };
    });
    expect(s.t).not.toBeCloseTo(0.02, 4);
    expect(s.o[0]).toBeCloseTo(s.t, 9);
    expect(s.o[1]).toBeCloseTo(s.t, 9);
    expect(s.o[2]).toBeCloseTo(s.t, 9);
  });

  test('more than two models: the list of colliding model pairs; the levels experiment charts classic and bvtt', { tag: '@serial' }, async ({ page }) => {
    test.setTimeout(240_000);
    await open(page);
    await placeScene1(page);
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');
    await page.getByRole('tab', { name: 'Collide' }).click();
    // A copy of the car beside itself, then moved onto the armadillo too: two colliding pairs.
    await card(page, 'car.obj').locator('dl').click();
    await press(page, 'Control+d');
    await expect(page.locator('#models .card.model')).toHaveCount(3);
    const items = page.locator('#panel-collide [data-collide="models"] li');
    await expect(items.first()).toBeVisible();
    // (A new card misses the selection mark until another model is selected: go through one.)
    await card(page, 'armadillo.obj').locator('dl').click();
    await place(page, 'car.obj (2)', [0, -0.3, 0], 0.02);
    await expect(items).toHaveCount(3);
    const pairs = await items.evaluateAll((els) => els.map((e) => Number((e as HTMLElement).dataset.pairs)));
    // Armadillo × each car: 1,220; the two cars exactly on each other touch everywhere.
    expect(pairs.filter((p) => p === 1220)).toHaveLength(2);
    await expect(status(page)).toHaveAttribute('data-pairs', /^\d+$/);
    expect(Number(await status(page).getAttribute('data-pairs'))).toBeGreaterThan(1220);

    // Levels experiment on armadillo × car.
    await card(page, 'car.obj (2)').locator('dl').click();
    await press(page, 'Delete');
    await expect(page.locator('#models .card.model')).toHaveCount(2);
    await card(page, 'car.obj').locator('dl').click();
    await page.locator('#panel-collide [data-action="levels"]').click();
    await expect(page.locator('#panel-collide [data-collide="levels-note"]')).toHaveAttribute('data-state', 'done', { timeout: 120_000 });
    const points = JSON.parse((await page.locator('#panel-collide [data-collide="levels-chart"] .chart').getAttribute('data-points')) ?? '[]') as { series: number; x: number; y: number }[];
    const bySeries = (s: number) => points.filter((p) => p.series === s);
    // bvtt does not depend on the levels: the panel draws its one measured time at every level,
    // so what can be checked is that the flat line is that measurement (the note's figure),
    // drawn at each level of the table, and that the classic series are not flat.
    const bvtt = bySeries(2);
    expect(bvtt.length).toBeGreaterThan(5);
    const note = (await page.locator('#panel-collide [data-collide="levels-note"]').textContent()) ?? '';
    const shown = /bvtt ([\d.]+) ms/.exec(note)?.[1];
    const fmt = (x: number) => (x < 10 ? x.toFixed(2) : x < 100 ? x.toFixed(1) : x.toFixed(0));
    expect(bvtt.map((p) => fmt(p.y))).toEqual(bvtt.map(() => shown));
    const rowLevels = await page.locator('#panel-collide [data-collide="levels-table"] tr[data-level]').evaluateAll((rs) => rs.map((r) => Number((r as HTMLElement).dataset.level)));
    expect(bvtt.map((p) => p.x)).toEqual(rowLevels);
    expect(new Set(bySeries(1).map((p) => p.y)).size, 'classic varying changes with the levels').toBeGreaterThan(1);
    expect(bySeries(0).length).toBeGreaterThan(5);
    expect(bySeries(1).length).toBeGreaterThan(5);
    await expect(page.locator('#panel-collide [data-collide="levels-table"] tr[data-level="12"]')).toContainText('1,220');
    // Skipped levels (0–2: too many exact tests) show a dash, not "0" pairs; ticks fall on whole levels.
    await expect(page.locator('#panel-collide [data-collide="levels-table"] tr[data-level="0"] [data-stat="pairs"]')).toHaveText('—');
    const ticks = await page.locator('#panel-collide [data-collide="levels-chart"] .chart').evaluate((el) => (el as HTMLElement & { chart?: { xTicks(): number[] } }).chart?.xTicks() ?? []);
    expect(ticks.length).toBeGreaterThan(1);
    expect(ticks.every((t) => Number.isInteger(t))).toBe(true);
  });

  test('a slow live classic query shows its progress and Cancel stops it: nothing is left in the worker, the next query answers', { tag: '@serial' }, async ({ page }) => {
    test.setTimeout(180_000);
    await open(page);
    await placeScene1(page);
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');
    await page.getByRole('tab', { name: 'Collide' }).click();
    const panel = page.locator('#panel-collide');
    const row = panel.locator('[data-collide="live-progress"]');
    const shownAfter = async (n: number) =>
      expect.poll(() => page.evaluate((k) => window.meshscopeCollide!.shown() > k && window.meshscopeCollide!.idle(), n), { timeout: 60_000 }).toBe(true);
    const setLevels = async (n: string) => {
      await panel.locator('[data-control="levels"]').fill(n);
      await panel.locator('[data-control="levels"]').press('Tab');
    };
    const core = () =>
      page.evaluate(async () => {
        const c = window.meshscope!.app.core;
        const { cache } = await c.call('memory', {});
        const { models } = await c.call('scene', {});
        return { trees: cache.trees, bytes: cache.bytes, models: models.map((m) => [m.id, m.name]) };
      });
    // Classic at its default depth first: both level trees are built and cached, and it finds
    // bvtt's 1,220 pairs. A level-0 query reads the same trees, so it builds nothing.
    const shown = await page.evaluate(() => window.meshscopeCollide!.shown());
    await panel.locator('[data-control="method"]').selectOption('classic');
    await shownAfter(shown);
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');
    await expect(row).toBeHidden();
    const before = await core();
    expect(before.trees).toBeGreaterThanOrEqual(2);

    // Level 0 is one leaf pair: every car triangle against every armadillo triangle (~2e8
    // exact tests). Cancel is clicked at its first progress from inside that loop, so the
    // query is running when it is cancelled.
    const clicked = slowQuery(page, true);
    await setLevels('0');
    const seen = await clicked;
    expect(seen.stage).toBe('colliding…');
    expect(seen.fraction).toBeGreaterThan(0);
    expect(seen.fraction).toBeLessThan(1);
    // The worker answered `cancelled` (the core stopped the loop): the panel says so, keeps no
    // count, and hides the progress.
    await expect(status(page)).toHaveAttribute('data-state', 'cancelled');
    await expect(status(page)).not.toHaveAttribute('data-pairs', /./);
    await expect(row).toBeHidden();
    await expect.poll(() => page.evaluate(() => window.meshscopeCollide!.idle())).toBe(true);
    // Nothing was left in the worker: the same models, the same cached trees.
    expect(await core()).toEqual(before);
    // The next query runs at once (no call still grinding ahead of it) and answers.
    const next = await page.evaluate(() => window.meshscopeCollide!.shown());
    await setLevels('6');
    await shownAfter(next);
    await expect(status(page)).toHaveAttribute('data-state', 'done');
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');

    // A newer request stops a slow one still running: level 0 again, and while it reports
    // progress, level 6. Only level 6's answer is shown (level 0's, had it run to its end,
    // would have been shown first).
    const running = slowQuery(page, false);
    await setLevels('0');
    await running;
    const before6 = await page.evaluate(() => window.meshscopeCollide!.shown());
    await setLevels('6');
    await shownAfter(before6);
    expect(await page.evaluate(() => window.meshscopeCollide!.shown())).toBe(before6 + 1);
    await expect(status(page)).toHaveAttribute('data-state', 'done');
    await expect(status(page)).toHaveAttribute('data-pairs', '1220');
    expect(await core()).toEqual(before);
  });
});

/** Resolves once the live query reports progress from inside its loop (stage "colliding",
 * between 0 and 1), clicking Cancel right then with `cancel`: what it saw. */
function slowQuery(page: Page, cancel: boolean): Promise<{ stage: string; fraction: number }> {
  return page.evaluate(
    (click) =>
      new Promise<{ stage: string; fraction: number }>((resolve) => {
        const el = document.querySelector<HTMLElement>('#panel-collide [data-collide="live-progress"]')!;
        const bar = el.querySelector('progress')!;
        const button = el.querySelector<HTMLButtonElement>('[data-action="cancel-collide"]')!;
        new MutationObserver((_, obs) => {
          if (!el.hidden && !button.hidden && el.textContent?.startsWith('colliding')) {
            obs.disconnect();
            const seen = { stage: el.querySelector('span')!.textContent ?? '', fraction: bar.value };
            if (click) button.click();
            resolve(seen);
          }
        }).observe(el, { attributes: true, childList: true, characterData: true, subtree: true });
      }),
    cancel,
  );
}

test('the colliding pairs download as CSV and JSON that parse, with the counted pairs', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await open(page);
  await placeScene1(page);
  await expect(status(page)).toHaveAttribute('data-pairs', '1220');
  await page.getByRole('tab', { name: 'Collide' }).click();
  const [csv] = await Promise.all([page.waitForEvent('download'), page.locator('#panel-collide [data-action="pairs-csv"]').click()]);
  const lines = readFileSync((await csv.path())!, 'utf8').trim().split('\n');
  expect(lines[0]).toBe('model_a,model_b,triangle_a,triangle_b');
  expect(lines).toHaveLength(1221);
  expect(lines[1]).toMatch(/^"car\.obj","armadillo\.obj",\d+,\d+$/);
  const [json] = await Promise.all([page.waitForEvent('download'), page.locator('#panel-collide [data-action="pairs-json"]').click()]);
  const body = JSON.parse(readFileSync((await json.path())!, 'utf8')) as { collisions: { a: string; b: string; pairs: [number, number][] }[] };
  expect(body.collisions).toHaveLength(1);
  expect(body.collisions[0]!.pairs).toHaveLength(1220);
  const car = 8294;
  const armadillo = 25000;
  for (const [a, b] of body.collisions[0]!.pairs) {
    expect(a).toBeLessThan(car);
    expect(b).toBeLessThan(armadillo);
  }
});

test('live collision queries the scene a step leaves, never the halfway one: a simplify, its undo and redo never query a level beside its visible source', async ({ page }) => {
  await open(page);
  await expect(status(page)).toHaveAttribute('data-state', 'done');
  const ids = await page.evaluate(() => Object.fromEntries(window.meshscope!.app.scene.models.map((m) => [m.name, m.id])));
  const source = ids['armadillo.obj']!;
  // The model sets of the live queries the page sends from here on.
  await page.evaluate(() => {
    const core = window.meshscope!.app.core as unknown as { send: (method: string, args: { ids?: number[] }, ...rest: unknown[]) => unknown };
    const queried: number[][] = [];
    (window as unknown as { queried: number[][] }).queried = queried;
    const send = core.send.bind(core);
    core.send = (method, args, ...rest) => {
      if (method === 'collideScene') queried.push([...(args.ids ?? [])]);
      return send(method, args, ...rest);
    };
  });
  const queried = () => page.evaluate(() => (window as unknown as { queried: number[][] }).queried.slice());
  const settled = async () => {
    await expect.poll(() => page.evaluate(() => window.meshscopeCollide!.idle())).toBe(true);
    await expect(status(page)).toHaveAttribute('data-state', 'done');
  };
  await card(page, 'armadillo.obj').locator('dl').click();
  await page.getByRole('tab', { name: 'Simplify', exact: true }).click();
  await page.locator('#panel-simplify [data-field="ratio"]').fill('25');
  await page.locator('#panel-simplify').getByRole('button', { name: 'Apply' }).click();
  await expect(page.locator('#panel-simplify [data-simplify="status"]')).toHaveAttribute('data-state', 'done', { timeout: 60_000 });
  await expect(page.locator('#models .card.model')).toHaveCount(3);
  await settled();
  const level = await page.evaluate((known) => window.meshscope!.app.scene.models.find((m) => !known.includes(m.id))!.id, Object.values(ids));
  await press(page, 'Control+z');
  await expect(page.locator('#models .card.model')).toHaveCount(2);
  await settled();
  await press(page, 'Control+Shift+z');
  await expect(page.locator('#models .card.model')).toHaveCount(3);
  await settled();
  const sent = await queried();
  // Made, undone, redone: each step ends in one scene to query.
  expect(sent.length).toBeGreaterThanOrEqual(3);
  for (const q of sent) expect(q.includes(source) && q.includes(level), `a query of [${q.join(', ')}]`).toBe(false);
  expect(sent.at(-1)!.sort()).toEqual([ids['car.obj']!, level].sort());
});
