// The threaded core: the isolated page (the preview's COOP/COEP headers) runs the threaded
// WASM build on a pool of navigator.hardwareConcurrency workers and says so in the footer; the
// same page served without isolation runs the plain build on one thread. Both give the same
// answers, bit for bit: the pair list of the default scene's files placed to overlap (armadillo
// × car, 1,220 pairs, both trees built by the query), its counters, the sampled volume and the
// bounds levels. A panic in the
// threaded core replaces the whole worker and its pool and the scene comes back.

import { type Page } from '@playwright/test';
import { expect, openApp as open, test } from './fixtures';
import { withoutIsolation } from './isolation';

/** What the footer says about threads, and what the page itself has. */
async function runtime(page: Page) {
  const line = page.locator('#memory');
  await expect(line).toHaveAttribute('data-threads', /\d+/);
  return {
    threads: Number(await line.getAttribute('data-threads')),
    text: (await line.textContent()) ?? '',
    isolated: await page.evaluate(() => globalThis.crossOriginIsolated === true),
    cores: await page.evaluate(() => navigator.hardwareConcurrency),
  };
}

/** Fresh loads of the default scene's files, placed to overlap, through the core: car ×
 * armadillo pairs and counters (the trees built by this query), the armadillo's sampled volume
 * at the convergence steps and its bounds levels. */
async function answers(page: Page) {
  return page.evaluate(async () => {
    const { app } = window.meshscope!;
    // The bench's pose (bench/collide.bench.mjs): the car at 0.02 in the armadillo's belly.
    const load = async (name: string, placement: { position: [number, number, number]; rotation: [number, number, number]; scale: number }) => {
      const bytes = await (await fetch(`models/${name}`)).arrayBuffer();
      return (await app.core.call('load', { name, bytes, materials: [], placement })).info.id;
    };
    const armadillo = await load('armadillo.obj', { position: [0, 0, 0], rotation: [0, 0, 0], scale: 1 });
    const car = await load('car.obj', { position: [0, -0.3, 0], rotation: [0, 0, 0], scale: 0.02 });
    const r = await app.core.call('collide', { a: car, b: armadillo, method: { kind: 'bvtt' } });
    const conv = await app.core.call('boundsConvergence', { id: armadillo, steps: null });
    const b = await app.core.call('bounds', { id: armadillo, options: { levels: 8 }, all: false });
    return {
      count: r.report.count,
      built: r.report.built,
      pairs: Array.from(r.pairs),
      stats: r.report.stats,
      volumes: conv.points.map((s) => [s.volume, s.unionVolume, s.rows, s.points]),
      levels: b.report.levels.map((l) => [l.boxVolume, l.sphereVolume, l.boxes, l.spheres, l.duplication]),
    };
  });
}

test('an isolated page runs the threaded core on every core, a plain page one thread: the same answers', async ({ page, browser }) => {
  await open(page);
  const threaded = await runtime(page);
  expect(threaded.isolated).toBe(true);
  expect(threaded.cores, 'this test needs a machine with two cores or more').toBeGreaterThan(1);
  expect(threaded.threads).toBe(threaded.cores);
  expect(threaded.text).toContain(`threads: ${threaded.cores}`);
  const a = await answers(page);
  expect(a.count).toBe(1220);
  expect(a.built, 'both trees built by the query (at once, with threads)').toBe(2);

  const plainPage = await browser.newPage();
  try {
    await withoutIsolation(plainPage);
    await open(plainPage);
    const plain = await runtime(plainPage);
    expect(plain.isolated).toBe(false);
    expect(plain.threads).toBe(1);
    expect(plain.text).toContain('single thread');
    const b = await answers(plainPage);
    expect(b.built).toBe(2);
    expect(b.pairs.length).toBe(2 * 1220);
    // Bit for bit: JSON keeps every digit of a double.
    expect(JSON.stringify(b)).toBe(JSON.stringify(a));
  } finally {
    await plainPage.close();
  }
});

test('a panic in the threaded core: a fresh worker and pool, the scene back, the same pairs', async ({ page }) => {
  await open(page);
  const before = await runtime(page);
  expect(before.threads).toBeGreaterThan(1);
  const pairs = (await answers(page)).pairs;
  const failed = await page.evaluate(() =>
    window.meshscope!.app.core.call('debugPanic', { message: 'boom' }).then(
      () => null,
      (e: { code?: string; lost?: number[]; message?: string }) => ({ code: e.code, lost: e.lost, boom: /boom/.test(e.message ?? '') }),
    ),
  );
  expect(failed).toEqual({ code: 'crashed', lost: [], boom: true });
  // The fresh worker runs threaded again (the footer reads it from the new core) and the
  // rebuilt models give the same pairs.
  await page.evaluate(() => window.meshscope!.app.core.call('memory', {}).then((m) => m.threads)).then((n) => expect(n).toBe(before.threads));
  const again = await answers(page);
  expect(again.pairs).toEqual(pairs);
});
