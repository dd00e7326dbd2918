// The page without cross-origin isolation: every response served without its COOP/COEP headers,
// so the page has no SharedArrayBuffer and the worker runs the plain core on one thread. One copy
// for the specs (through isolation.ts) and the benches (bench/threads.bench.mjs, bench/browser-load.bench.mjs),
// plain JavaScript so Node runs it as it is; no-isolation.d.mts types it for the specs.

/** Serves every response `page` gets without the isolation headers. Call before `goto`. */
export async function withoutIsolation(page) {
  await page.route('**/*', async (route) => {
    try {
      const response = await route.fetch();
      const headers = { ...response.headers() };
      delete headers['cross-origin-opener-policy'];
      delete headers['cross-origin-embedder-policy'];
      await route.fulfill({ response, headers });
    } catch (e) {
      // A request still in flight when the test closes its page: its fetched response is
      // disposed with the context (seen once in CI). Nothing is waiting for it any more.
      if (page.isClosed() || /disposed|closed/i.test(String(e))) return;
      throw e;
    }
  });
}
