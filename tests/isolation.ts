// The same app served without cross-origin isolation: no SharedArrayBuffer, so the plain
// (single-threaded) core, and no cancel.

import { type Page } from '@playwright/test';

/** Serves every response of the page without the isolation headers (so no SharedArrayBuffer). */
export async function withoutIsolation(page: Page): Promise<void> {
  await page.route('**/*', async (route) => {
    const response = await route.fetch();
    const headers = { ...response.headers() };
    delete headers['cross-origin-opener-policy'];
    delete headers['cross-origin-embedder-policy'];
    await route.fulfill({ response, headers });
  });
}
