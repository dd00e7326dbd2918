// The `test` every browser spec uses: the page may load nothing from outside its own origin
// (files never leave the tab, and nothing is fetched from elsewhere either). Each request is
// recorded and checked when the test ends, so a stray CDN font or analytics call fails it. The
// record is the fixture's value (`sameOrigin`): the guard's self-test reads it.

import { test as base, expect, type Page } from '@playwright/test';

export const test = base.extend<{ sameOrigin: string[] }>({
  sameOrigin: [
    async ({ page, baseURL }, use) => {
      const origin = new URL(baseURL ?? 'http://localhost:4173/').origin;
      const foreign: string[] = [];
      page.on('request', (r) => {
        const url = new URL(r.url());
        if (url.protocol === 'data:' || url.protocol === 'blob:') return;
        if (url.origin !== origin) foreign.push(r.url());
      });
      await use(foreign);
      expect(foreign, 'requests that left the page origin').toEqual([]);
    },
    { auto: true },
  ],
});

export { expect };

/** Opens the app (`query`: e.g. '?scene=empty'), waits for its scene, and fails on any page
 * error during start-up. */
export async function openApp(page: Page, query = ''): Promise<void> {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`/${query}`);
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  expect(errors).toEqual([]);
}

export const cards = (page: Page) => page.locator('#models .card.model');
export const card = (page: Page, name: string) => cards(page).filter({ has: page.locator('h3', { hasText: name }) });

/** Waits until the canvas shows the scene as it is now: the queued scene steps done, then a
 * frame drawn by the viewer (a frame held for a running collide query waits for it, and a
 * resize clears the canvas until the next draw), then one browser frame to present it. Two
 * animation frames alone proved too little on a loaded machine: a collide check's canvas was
 * read with no line on it once in CI. */
export async function drawn(page: Page): Promise<void> {
  await page.evaluate(async () => {
    const m = window.meshscope!;
    await m.app.history.idle();
    await m.nextFrame();
    await new Promise((r) => requestAnimationFrame(r));
  });
}

/** The canvas as a PNG, once `drawn`. */
export async function canvasShot(page: Page): Promise<Buffer> {
  await drawn(page);
  return page.locator('#canvas').screenshot();
}
