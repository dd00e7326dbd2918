// The Placement fields while the model moves under them. A field the user has focused and
// selected to type over is not rewritten when an earlier edit lands (rewriting it drops the
// selection, and the typed digits were appended to the old value: collide.spec's place test,
// under load, typed "0" into "1.67796" and the car stayed at 1.67796); it shows the model's
// value when left untyped.

import { type Page } from '@playwright/test';
import { expect, openApp as open, test } from './fixtures';
import { torusObj } from './generate';

const field = (page: Page, key: string) => page.locator(`#panel-transform [data-field="${key}"]`);

/** Focuses a field and selects its text, as Playwright's fill does before it types. */
const focusAndSelect = (page: Page, key: string) =>
  field(page, key).evaluate((input: HTMLInputElement) => {
    input.focus();
    input.select();
  });

/** Moves the selected model as an edit that was already on its way would (past the fields). */
const moveUnder = (page: Page, position: [number, number, number]) =>
  page.evaluate(async (position) => {
    const { app } = window.meshscope!;
    const m = app.scene.selected!;
    await app.editor.update(m.id, { placement: { ...m.placement, position } });
  }, position);

const position = (page: Page) => page.evaluate(() => window.meshscope!.app.scene.selected!.placement.position);

test('a focused Placement field keeps its selection when the model moves under it; left untyped, it shows the model', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.evaluate(async (text) => {
    const { app } = window.meshscope!;
    const id = await app.load('t.obj', async () => new TextEncoder().encode(text).buffer, [], { position: [0, 0, 0], rotation: [0, 0, 0], scale: 1 });
    app.scene.select(id);
  }, torusObj(16, 8));
  await expect(field(page, 'position-x')).toHaveValue('0');

  // Selected to type over, then the model moves: what is typed replaces the selection.
  await focusAndSelect(page, 'position-x');
  await moveUnder(page, [1.25, 0, 0]);
  await page.keyboard.insertText('3');
  await page.keyboard.press('Tab');
  await expect.poll(() => position(page)).toEqual([3, 0, 0]);
  await expect(field(page, 'position-x')).toHaveValue('3');

  // Focused but left untyped: no edit, and the field shows where the model now stands.
  await focusAndSelect(page, 'position-y');
  await moveUnder(page, [3, 0.5, 0]);
  await expect(field(page, 'position-y')).toHaveValue('0');
  await page.keyboard.press('Tab');
  await expect(field(page, 'position-y')).toHaveValue('0.5');
  expect(await position(page)).toEqual([3, 0.5, 0]);
  // The fields not focused follow the model at once.
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await moveUnder(page, [3, 0.5, 2]);
  await expect(field(page, 'position-z')).toHaveValue('2');
});
