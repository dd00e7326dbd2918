// Nothing is lost when the worker dies mid-operation: a panic inside the core (the worker starts
// a fresh instance and replays the scene recipe; the threaded core's worker is replaced with its
// pool), a panic on a pool worker of the threaded core (posted to the page by the panic hook:
// the page replaces the worker at once, not after the call's timeout) and the worker itself
// ended from the test, idle or busy (the page starts a fresh worker and replays the recipe from
// the bytes saved in this browser). Each runs on the isolated page (threaded core) and on the
// plain one, and checks what a user made through the page's own commands: the copy's placement
// read back exactly, a simplified level rebuilt with its triangles, a removed model still
// removed (and restorable by undo), the operation in flight failing with a code, undo/redo
// still working, and exactly one error card for the crash, though the failed call's caller
// reports its failure too (as every panel does).

import { type Page } from '@playwright/test';
import { card, cards, expect, openApp as open, test } from './fixtures';
import { torusObj } from './generate';
import { withoutIsolation } from './isolation';

const TORUS = torusObj(24, 12);

/** What the core holds (not the page's mirror): id, name, placement, visibility, level, triangles. */
async function coreScene(page: Page) {
  return page.evaluate(async () => {
    const { models } = await window.meshscope!.app.core.call('scene', {});
    return models.map((m) => ({ id: m.id, name: m.name, placement: m.placement, visible: m.visible, level: m.level, triangles: m.stats.triangles, origin: m.origin }));
  });
}

async function placementOf(page: Page, id: number) {
  return page.evaluate((i) => window.meshscope!.app.scene.get(i)?.placement ?? null, id);
}

/** Loads a torus and a second file, copies the torus and moves the copy by the placement
 * panel, makes a classic level of the copy, deletes the second file by its card: every kind
 * of entry and state, each made by a command on the undo stack. */
async function buildScene(page: Page, isolated: boolean) {
  if (!isolated) await withoutIsolation(page);
  await open(page, '?scene=empty');
  expect(await page.evaluate(() => globalThis.crossOriginIsolated), 'the page as asked').toBe(isolated);
  await page.locator('#file-input').setInputFiles([
    { name: 'torus.obj', mimeType: 'model/obj', buffer: Buffer.from(TORUS) },
    { name: 'doomed.obj', mimeType: 'model/obj', buffer: Buffer.from(TORUS) },
  ]);
  await expect(cards(page)).toHaveCount(2);
  await card(page, 'torus.obj').first().getByRole('button', { name: /^copy /i }).click();
  await expect(cards(page)).toHaveCount(3);
  const copyId = await page.evaluate(() => window.meshscope!.app.scene.selected!.id);
  const unmoved = (await placementOf(page, copyId))!;
  const x = page.locator('#panel-transform [data-field="position-x"]');
  await x.fill('4.25');
  await x.dispatchEvent('change');
  await expect.poll(async () => (await placementOf(page, copyId))?.position[0]).toBe(4.25);
  const moved = (await placementOf(page, copyId))!;

  await page.locator('#tools [role="tab"]', { hasText: 'Simplify' }).click();
  const panel = page.locator('#panel-simplify');
  await panel.locator('[data-field="method"]').selectOption('classic');
  await panel.getByRole('button', { name: 'One pass' }).click();
  await expect(panel.locator('[data-simplify="status"]')).toHaveAttribute('data-state', 'done');
  const level = await page.evaluate(() => window.meshscope!.app.scene.selected!);
  expect(level.level, 'a classic level of the copy').toMatchObject({ method: 'classic' });

  const doomed = await page.evaluate(() => window.meshscope!.app.scene.models.find((m) => m.name === 'doomed.obj')!.id);
  await card(page, 'doomed.obj').getByRole('button', { name: /remove/i }).click();
  await expect(card(page, 'doomed.obj')).toHaveCount(0);
  return { copyId, unmoved, moved, levelId: level.id, levelTriangles: level.stats.triangles, doomed, before: await coreScene(page) };
}

/** After the crash: the same entries under the same ids, the copy exactly where it was moved,
 * the level with its triangles, the removed model still removed but its tombstone kept (undo
 * brings it back), undo of the move gives the exact earlier placement and redo the later. */
async function expectEverythingBack(page: Page, s: Awaited<ReturnType<typeof buildScene>>) {
  const after = await coreScene(page);
  expect(after).toEqual(s.before);
  expect(after.find((m) => m.id === s.copyId)!.placement).toEqual(s.moved);
  expect(after.find((m) => m.id === s.levelId)!.triangles).toBe(s.levelTriangles);
  expect(after.map((m) => m.id)).not.toContain(s.doomed);

  // The worker carries on: calls that must find the entries do (an unknown id is an error,
  // and a purge of one answers removed: false, so these cannot pass on an empty core).
  const probes = await page.evaluate(async (ids) => {
    const core = window.meshscope!.app.core;
    const info = await core.call('update', { id: ids.copyId, patch: { visible: true } });
    const box = await core.call('placedBox', { id: ids.levelId });
    const unknown = await core.call('update', { id: 9999, patch: { visible: true } }).then(
      () => 'accepted',
      (e: { code?: string }) => e.code,
    );
    return { copy: info.info.id, boxFinite: box.min.every(Number.isFinite), unknown };
  }, s);
  expect(probes).toEqual({ copy: s.copyId, boxFinite: true, unknown: 'unknown-model' });

  // Undo: the delete (the tombstone came back too), then the level, then the move.
  await page.evaluate(() => window.meshscope!.app.undo());
  await expect(card(page, 'doomed.obj')).toHaveCount(1);
  await page.evaluate(() => window.meshscope!.app.undo());
  await expect.poll(() => page.evaluate((id) => !!window.meshscope!.app.scene.get(id), s.levelId)).toBe(false);
  await page.evaluate(() => window.meshscope!.app.undo());
  await expect.poll(async () => (await coreScene(page)).find((m) => m.id === s.copyId)?.placement, 'the exact placement before the move').toEqual(s.unmoved);
  await page.evaluate(() => window.meshscope!.app.redo());
  await expect.poll(async () => (await coreScene(page)).find((m) => m.id === s.copyId)?.placement).toEqual(s.moved);
}

const errorCards = (page: Page) => page.locator('.card.error');

/** Exactly one error card, the restart's (read once everything settled: it cannot be a
 * count caught on its way to two). */
async function expectOneCard(page: Page, text: RegExp) {
  await expect(errorCards(page)).toHaveCount(1);
  await expect(page.locator('.card.error[data-error-for="core"]')).toContainText(text);
}

for (const isolated of [true, false]) {
  const where = isolated ? 'isolated page (threaded core)' : 'plain page';

  test(`${where}: a panic in the core mid-call: everything comes back under its ids, the call fails, one card, undo works`, async ({ page }) => {
    const s = await buildScene(page, isolated);
    const failed = await page.evaluate(() => {
      const { app } = window.meshscope!;
      return app.core.call('debugPanic', { message: 'boom' }).then(
        () => null,
        (e: { code?: string; lost?: number[]; message?: string }) => {
          app.fail('core', e);
          return { code: e.code, lost: e.lost, boom: /debugPanic: boom/.test(e.message ?? '') };
        },
      );
    });
    expect(failed).toEqual({ code: 'crashed', lost: [], boom: true });
    await expectOneCard(page, /debugPanic: boom.*restarted/);
    await expectEverythingBack(page, s);
    expect(await errorCards(page).count()).toBe(1);
  });

  test(`${where}: the worker ended while busy: a fresh worker replays the saved scene, the call in flight fails, one card`, async ({ page }) => {
    const s = await buildScene(page, isolated);
    await page.evaluate(() => window.meshscope!.store.idle());
    const outcome = await page.evaluate(async () => {
      const { app } = window.meshscope!;
      let started: () => void = () => {};
      const running = new Promise<void>((r) => (started = r));
      const busy = app.core.call('debugBusy', { ms: 20_000, silentMs: 0 }, { onProgress: () => started() }).then(
        () => 'finished',
        (e: { code?: string }) => {
          app.fail('busy', e);
          return e.code;
        },
      );
      // Ended while the core is busy with it: its first progress says it runs (without
      // isolation progress still comes, only cancel does not).
      await running;
      const lost = await app.core.restart('ended by the test');
      return { inFlight: await busy, lost };
    });
    expect(outcome).toEqual({ inFlight: 'crashed', lost: [] });
    await expectOneCard(page, /ended by the test/);
    await expectEverythingBack(page, s);
    expect(await errorCards(page).count()).toBe(1);
  });

  test(`${where}: the worker ended while idle: the scene comes back, one card`, async ({ page }) => {
    const s = await buildScene(page, isolated);
    await page.evaluate(() => window.meshscope!.store.idle());
    const lost = await page.evaluate(() => window.meshscope!.app.core.restart('ended by the test'));
    expect(lost).toEqual([]);
    await expectOneCard(page, /ended by the test/);
    await expectEverythingBack(page, s);
    expect(await errorCards(page).count()).toBe(1);
  });
}

test('isolated page: a panic on a pool worker fails the call with the panic, not the timeout; everything back, one card', async ({ page }) => {
  const s = await buildScene(page, true);
  const threads = await page.evaluate(() => window.meshscope!.app.core.call('memory', {}).then((m) => m.threads));
  expect(threads, 'a pool to panic in').toBeGreaterThan(1);
  await page.evaluate(() => window.meshscope!.store.idle());
  const failed = await page.evaluate(() => {
    const { app } = window.meshscope!;
    return app.core.call('debugPanic', { message: 'boom', parallel: true }).then(
      () => null,
      (e: { code?: string; message?: string }) => {
        app.fail('core', e);
        return { code: e.code, boom: /debugPanic: boom/.test(e.message ?? '') };
      },
    );
  });
  expect(failed).toEqual({ code: 'crashed', boom: true });
  await expectOneCard(page, /debugPanic: boom.*restarted/);
  await expectEverythingBack(page, s);
  expect(await errorCards(page).count()).toBe(1);
  // The fresh worker has its pool again.
  expect(await page.evaluate(() => window.meshscope!.app.core.call('memory', {}).then((m) => m.threads))).toBe(threads);
});
