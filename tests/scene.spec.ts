// The scene as a user works it: select by clicking, align and size, undo, hide, copy, up axis,
// exports that parse, a shareable URL, help, theme.

import { type Page } from '@playwright/test';
import { readFileSync, writeFileSync } from 'node:fs';
import { card, cards, expect, openApp as open, test } from './fixtures';
import { cancelWhileRunning } from './cancel';
import { torusObj } from './generate';

/** Canvas-relative pixel where a model's box centre projects. */
async function screenPoint(page: Page, name: string): Promise<{ x: number; y: number }> {
  return page.evaluate((n) => {
    const { app } = window.meshscope!;
    const m = app.scene.models.find((mm) => mm.name === n)!;
    return app.viewer.projectModelCentre(m.id);
  }, name);
}

test('clicking a model in the view selects it (through the core BVH); empty space and Escape deselect', async ({ page }) => {
  await open(page);
  await expect(cards(page)).toHaveCount(2);
  const canvas = page.locator('#canvas');
  for (const name of ['armadillo.obj', 'car.obj']) {
    const p = await screenPoint(page, name);
    await canvas.click({ position: p });
    await expect(card(page, name)).toHaveClass(/selected/);
  }
  await expect(card(page, 'armadillo.obj')).not.toHaveClass(/selected/);
  // Empty space deselects (as in the three.js editor); Escape does too.
  await canvas.click({ position: { x: 5, y: 5 } });
  await expect(cards(page).and(page.locator('.selected'))).toHaveCount(0);
  await canvas.click({ position: await screenPoint(page, 'car.obj') });
  await expect(card(page, 'car.obj')).toHaveClass(/selected/);
  await page.keyboard.press('Escape');
  await expect(cards(page).and(page.locator('.selected'))).toHaveCount(0);
});

test('align + set size on the car: the shown diagonal is the typed value; undo restores the size', async ({ page }) => {
  await open(page);
  await card(page, 'car.obj').locator('dl').click();
  const placed = page.locator('#panel-transform [data-stat="placed-size"]');
  await expect(placed).toContainText('As placed');
  const before = Number(await placed.getAttribute('data-diagonal'));
  const placement = () => page.evaluate(() => window.meshscope!.app.scene.selected!.placement);
  const original = await placement();
  await page.getByRole('button', { name: 'Align to local axes' }).click();
  await expect(page.locator('#undo')).toBeEnabled();
  await page.evaluate(() => window.meshscope!.app.history.run(() => null));
  const aligned = await placement();
  const size = page.locator('#panel-transform [data-field="size"]');
  await size.fill('2.5');
  await page.getByRole('button', { name: 'Set size' }).click();
  await expect(placed).toContainText('diagonal 2.5)');
  expect(Number(await placed.getAttribute('data-diagonal'))).toBeCloseTo(2.5, 6);
  // The car stands on the ground after both operations.
  const box = await page.evaluate(async () => {
    const { app } = window.meshscope!;
    return app.core.call('placedBox', { id: app.scene.selected!.id });
  });
  expect(box.min[1]).toBeCloseTo(0, 6);
  await page.keyboard.press('Control+z');
  await expect.poll(placement, 'undo of set size: the aligned placement exactly').toEqual(aligned);
  await page.keyboard.press('Control+z');
  await expect.poll(placement, 'undo of align: the original placement exactly').toEqual(original);
  await expect.poll(async () => Number(await placed.getAttribute('data-diagonal'))).toBeCloseTo(before, 6);
  await page.keyboard.press('Control+Shift+z');
  await page.keyboard.press('Control+Shift+z');
  await expect.poll(async () => Number(await placed.getAttribute('data-diagonal'))).toBeCloseTo(2.5, 6);
});

test('same size for all gives every model the selected one\'s diagonal', async ({ page }) => {
  await open(page);
  await card(page, 'car.obj').locator('dl').click();
  await page.locator('#panel-transform [data-field="size"]').fill('3');
  await page.getByRole('button', { name: 'Set size' }).click();
  await expect(page.locator('#panel-transform [data-stat="placed-size"]')).toContainText('diagonal 3)');
  await page.getByRole('button', { name: 'Same size for all' }).click();
  const diagonals = await page.evaluate(async () => {
    const { app } = window.meshscope!;
    // Once every step queued so far has run (a step built after them is built last).
    await app.history.run(() => null);
    const out: number[] = [];
    for (const m of app.scene.models) {
      const b = await app.core.call('placedBox', { id: m.id });
      out.push(Math.hypot(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]));
    }
    return out;
  });
  for (const d of diagonals) expect(d).toBeCloseTo(3, 5);
});

test('delete removes the selected model and undo brings it back; hide and show', async ({ page }) => {
  await open(page);
  await card(page, 'armadillo.obj').locator('dl').click();
  await page.keyboard.press('Delete');
  await expect(cards(page)).toHaveCount(1);
  await page.keyboard.press('Control+z');
  await expect(cards(page)).toHaveCount(2);
  await expect(card(page, 'armadillo.obj')).toHaveAttribute('data-triangles', '25000');
  await card(page, 'armadillo.obj').getByRole('button', { name: 'Hide armadillo.obj' }).click();
  await expect(card(page, 'armadillo.obj')).toHaveClass(/hidden-model/);
  const visible = () =>
    page.evaluate(() => {
      const { app } = window.meshscope!;
      return app.viewer.object(app.scene.models.find((m) => m.name === 'armadillo.obj')!.id)!.visible;
    });
  expect(await visible()).toBe(false);
  await card(page, 'armadillo.obj').getByRole('button', { name: 'Show armadillo.obj' }).click();
  await expect(card(page, 'armadillo.obj')).not.toHaveClass(/hidden-model/);
  expect(await visible()).toBe(true);
});

test('a copy is its own model: moving it leaves the original where it was', async ({ page }) => {
  await open(page);
  await card(page, 'car.obj').getByRole('button', { name: 'Copy car.obj' }).click();
  await expect(cards(page)).toHaveCount(3);
  await expect(card(page, 'car.obj (2)')).toHaveAttribute('data-triangles', '8294');
  const positions = await page.evaluate(() => window.meshscope!.app.scene.models.map((m) => m.placement.position[0]));
  expect(positions[2]).toBeGreaterThan(positions[1]!);
  const x = page.locator('#panel-transform [data-field="position-x"]');
  await x.fill('9');
  await x.press('Enter');
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.selected!.placement.position[0])).toBe(9);
  const original = await page.evaluate(() => window.meshscope!.app.scene.models[1]!.placement.position[0]);
  expect(original).toBe(positions[1]);
});

test('Z-up turns a model a quarter about x and keeps it on the ground', async ({ page }) => {
  await open(page);
  await card(page, 'armadillo.obj').locator('dl').click();
  const before = await page.evaluate(() => window.meshscope!.app.core.call('placedBox', { id: window.meshscope!.app.scene.selected!.id }));
  await page.getByLabel('Z up').check();
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.selected!.up)).toBe('z');
  const after = await page.evaluate(() => window.meshscope!.app.core.call('placedBox', { id: window.meshscope!.app.scene.selected!.id }));
  // The file's z extent is now the height.
  expect(after.max[1] - after.min[1]).toBeCloseTo(before.max[2] - before.min[2], 4);
  expect(after.min[1]).toBeCloseTo(0, 6);
});

test('Z-up after an align turns the aligned model (the alignment stays); Y-up turns it back', async ({ page }) => {
  await open(page);
  await card(page, 'armadillo.obj').locator('dl').click();
  const box = () => page.evaluate(() => window.meshscope!.app.core.call('placedBox', { id: window.meshscope!.app.scene.selected!.id }));
  const rotation = () => page.evaluate(() => window.meshscope!.app.scene.selected!.placement.rotation);
  await page.getByRole('button', { name: 'Align to local axes' }).click();
  await expect.poll(async () => (await rotation()).some((r) => Math.abs(r) > 1e-3)).toBe(true);
  const aligned = { box: await box(), rotation: await rotation() };
  await page.getByLabel('Z up').check();
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.selected!.up)).toBe('z');
  const turned = await box();
  // The aligned z extent is now the height, and the model stands on the ground.
  expect(turned.max[1] - turned.min[1]).toBeCloseTo(aligned.box.max[2] - aligned.box.min[2], 4);
  expect(turned.min[1]).toBeCloseTo(0, 6);
  await page.getByLabel('Y up').check();
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.selected!.up)).toBe('y');
  const back = await rotation();
  for (let k = 0; k < 3; k++) expect(back[k]).toBeCloseTo(aligned.rotation[k]!, 9);
  expect((await box()).min[1]).toBeCloseTo(0, 6);
  // Each turn was one step: two undos go back to the aligned model.
  await page.locator('#undo').click();
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.selected!.up)).toBe('z');
  await page.locator('#undo').click();
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.selected!.up)).toBe('y');
  for (let k = 0; k < 3; k++) expect((await rotation())[k]).toBe(aligned.rotation[k]);
});

test('downloads parse: OBJ re-opens with the same counts, PNG has its signature', async ({ page }) => {
  await open(page);
  const [obj] = await Promise.all([page.waitForEvent('download'), card(page, 'car.obj').getByRole('button', { name: 'Download car.obj as OBJ', exact: true }).click()]);
  const path = await obj.path();
  const text = readFileSync(path, 'utf8');
  await page.locator('#file-input').setInputFiles({ name: 'car-back.obj', mimeType: 'model/obj', buffer: Buffer.from(text) });
  await expect(card(page, 'car-back.obj')).toHaveAttribute('data-triangles', '8294');
  await expect(card(page, 'car-back.obj')).toHaveAttribute('data-vertices', '4163');
  await expect(card(page, 'car-back.obj').locator('[data-stat="parts"]')).toHaveText('8');
  // The OBJ's .mtl follows it 150 ms later as a second download; with a fast reload it can land
  // after the PNG click, so the PNG is the download named as one.
  const [png] = await Promise.all([
    page.waitForEvent('download', (d) => d.suggestedFilename().endsWith('.png')),
    page.getByRole('button', { name: 'PNG' }).click(),
  ]);
  expect(png.suggestedFilename()).toBe('meshscope-view.png');
  const bytes = readFileSync(await png.path());
  expect([...bytes.subarray(0, 8)]).toEqual([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  expect(bytes.length).toBeGreaterThan(10_000);
});

test('the URL hash restores transforms, selection and the tab after a reload', async ({ page }) => {
  await open(page);
  await card(page, 'car.obj').locator('dl').click();
  // The turn first: a typed turn keeps the box centre (the pivot) in place and so moves the origin.
  const r = page.locator('#panel-transform [data-field="rotation-y"]');
  await r.fill('30');
  await r.press('Enter');
  await expect.poll(() => page.evaluate(() => window.meshscope!.app.scene.selected!.placement.rotation[1])).toBeCloseTo(Math.PI / 6, 9);
  const x = page.locator('#panel-transform [data-field="position-x"]');
  await x.fill('3.25');
  await x.press('Enter');
  await page.getByRole('tab', { name: 'Collide' }).click();
  await expect.poll(() => page.evaluate(() => decodeURIComponent(location.hash))).toContain('"tab":"collide"');
  expect(await page.evaluate(() => decodeURIComponent(location.hash))).toContain('3.25');
  const url = page.url();
  await page.goto('about:blank');
  await open(page, url.slice(url.indexOf('/', 8) + 1));
  await expect(cards(page)).toHaveCount(2);
  const car = await page.evaluate(() => {
    const m = window.meshscope!.app.scene.models.find((mm) => mm.name === 'car.obj')!;
    return { t: m.placement, selected: window.meshscope!.app.scene.selected?.name, tab: window.meshscope!.tabs.current() };
  });
  expect(car.t.position[0]).toBeCloseTo(3.25, 9);
  expect(car.t.rotation[1]).toBeCloseTo(Math.PI / 6, 9);
  expect(car.selected).toBe('car.obj');
  expect(car.tab).toBe('collide');
});

test('a big upload shows progress, the page keeps taking input, cancel leaves nothing', { tag: '@serial' }, async ({ page }) => {
  await open(page, '?scene=empty');
  await page.evaluate(() => document.body.append(Object.assign(document.createElement('input'), { id: 'probe', type: 'text' })));
  // Four million triangles: long enough on two cores to type and cancel while the worker parses
  // (the threaded parse reports each batch of pieces it joins, about 8 MiB of text; a million
  // triangles' parse could end before typing did, and since the quick line reader two million
  // could too: the watcher below then waited for a progress that never came).
  const big = test.info().outputPath('big.obj');
  writeFileSync(big, torusObj(4000, 500));
  await page.locator('#file-input').setInputFiles(big);
  const pending = page.locator('.card.pending[data-pending-for="big.obj"]');
  await expect(pending).toBeVisible();
  await expect.poll(() => pending.locator('progress').evaluate((p: HTMLProgressElement) => p.value), { timeout: 10_000, intervals: [50] }).toBeGreaterThan(0);
  // Cancelled from inside the page at its next progress: it is still parsing when clicked. The
  // watcher starts before the typing, so the typing's length cannot outlast the parse.
  const card = '.card.pending[data-pending-for="big.obj"]';
  const cancelled = cancelWhileRunning(page, `${card} progress`, `${card} button.cancel`);
  // The main thread is free while the worker parses: typing lands at once.
  await page.locator('#probe').pressSequentially('typing works');
  await expect(page.locator('#probe')).toHaveValue('typing works');
  expect(await cancelled).toBeGreaterThan(0);
  await expect(pending).toHaveCount(0);
  await expect(cards(page)).toHaveCount(0);
  await expect(page.locator('.card.error')).toHaveCount(0);
  // Nothing left in the worker either: the next load gets the id the cancelled one would have
  // had, and the core's scene is empty but for it.
  await page.locator('#file-input').setInputFiles({ name: 'small.obj', mimeType: 'model/obj', buffer: Buffer.from(torusObj(8, 4)) });
  await expect(cards(page)).toHaveCount(1);
  const after = await page.evaluate(async () => (await window.meshscope!.app.core.call('scene', {})).models.map((m) => m.id));
  expect(after).toEqual([1]);
  expect(await page.evaluate(() => window.meshscope!.app.core.recipe?.nextId)).toBe(2);
});

test('help lists every shortcut; the theme toggles and is remembered', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.keyboard.press('Shift+?');
  const help = page.locator('#help');
  await expect(help).toBeVisible();
  for (const k of ['Ctrl+Z', 'Ctrl+Shift+Z', 'Delete', 'F', '1', 'O', 'H', 'T']) await expect(help.locator('kbd', { hasText: new RegExp(`^${k.replaceAll('+', '\\+')}$`) }).first()).toBeVisible();
  await page.keyboard.press('Escape');
  await expect(help).toBeHidden();
  const before = await page.evaluate(() => document.documentElement.dataset.theme);
  await page.keyboard.press('t');
  const after = await page.evaluate(() => document.documentElement.dataset.theme);
  expect(after).not.toBe(before);
  const bg = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  expect(await page.evaluate(() => document.documentElement.dataset.theme)).toBe(after);
  expect(await page.evaluate(() => getComputedStyle(document.body).backgroundColor)).toBe(bg);
});

test('the origin guard records a request that leaves the origin, from the page and from a worker', async ({ page, sameOrigin }) => {
  // The app's CSP refuses such requests outright (security.spec.ts), so the probes run on a
  // blank page without one: what is checked here is the guard's own record.
  await page.setContent('<p>probe</p>');
  // Loopback addresses with nothing listening: each request is made and refused at once.
  await page.evaluate(() => {
    void fetch('http://127.0.0.2:9/page-probe', { mode: 'no-cors' }).catch(() => null);
    const src = "fetch('http://127.0.0.2:9/worker-probe', { mode: 'no-cors' }).catch(() => null)";
    new Worker(URL.createObjectURL(new Blob([src], { type: 'text/javascript' })));
  });
  await expect.poll(() => [...sameOrigin].sort()).toEqual(['http://127.0.0.2:9/page-probe', 'http://127.0.0.2:9/worker-probe']);
  // Recorded, so the fixture would fail this test: empty it so the test can pass.
  sameOrigin.length = 0;
});

test('copy then simplify the copy: the original keeps its count and its own mesh', async ({ page }) => {
  await open(page);
  await card(page, 'car.obj').getByRole('button', { name: 'Copy car.obj' }).click();
  await expect(card(page, 'car.obj (2)')).toHaveClass(/selected/);
  const simplify = page.locator('#panel-simplify');
  await simplify.locator('[data-field="method"]').selectOption('qem');
  await simplify.locator('[data-field="ratio"]').fill('20');
  await simplify.getByRole('button', { name: 'Apply' }).click();
  await expect(simplify.locator('[data-simplify="status"]')).toHaveAttribute('data-state', 'done');
  const level = Number(await simplify.locator('[data-simplify="status"]').getAttribute('data-triangles'));
  expect(level).toBeLessThan(0.21 * 8294);
  await expect(card(page, 'car.obj').first()).toHaveAttribute('data-triangles', '8294');
  const core = await page.evaluate(async () => {
    const { app } = window.meshscope!;
    const original = app.scene.models.find((m) => m.name === 'car.obj')!;
    const buffers = await app.core.call('exportObj', { id: original.id, placed: false });
    return new TextDecoder().decode(buffers).split('\n').filter((l) => l.startsWith('f ')).length;
  });
  expect(core).toBe(8294);
});
