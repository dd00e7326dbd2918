// Hours of use in one tab: 100 cycles of load → simplify → bounds → collide → remove through the
// page's own editor (so the views, cards, saved bytes and the core's caches are all exercised).
// After the first cycle the WASM memory (which never shrinks: the test is that it stops growing)
// does not grow at all, on the threaded core too; the page's JS objects (after a forced GC, from
// a heap snapshot) grow by no more than 10%; and the core's caches hold after each cycle exactly
// what they held before it (the kept model's trees).
//
// The JS heap is the snapshot's objects, strings, arrays and closures. V8's total heap
// (`Runtime.getHeapUsage`) also holds its compiled code: a snapshot diff by kind (1 → 34 → 67 →
// 100 cycles) put the total's growth in machine code and feedback as the JIT tiers up the hot
// paths (+620, +210, +83 KB per 33 cycles, falling: warm-up, not retention), while everything
// else grew by ~0.5 KB a cycle. So the total less the snapshot's code stays within 10% of cycle
// 1 and stops growing (the last 33 cycles add under 3% of cycle 1's), and the code's growth
// decays: the last 33 cycles add under a third of what the first 33 added. The total with its
// code is printed: ~+20% at cycle 100, above the 10% goal. (Until session 18 the flattening was
// judged on the total with its code; over 15 CI runs its last 33 cycles added 2.2–3.1% of cycle
// 1's, 80–121 KB of it code whose amount depends on when TurboFan's jobs land, and it failed one
// run at 3.06%. Apart, the two read: less its code 25–40 KB of an 86 KB bound; the code's last
// stretch 0.13–0.22 of its first.)
//
// Whose code: new code objects between snapshots, each walked up its retainers to its function
// (1 → 34 → 67 → 100: 714, 247, 86 KB), are machine code, deopt data and feedback
// (InstructionStream, TrustedByteArray, ProtectedFixedArray, FeedbackVector) of the bundle's
// functions: three.js's (updateMatrixWorld, computeBoundingSphere, applyMatrix4, render…) first,
// then ours called once a cycle (recipeChanged, markSelected, uPlot's layout…) as they reach the
// optimising tiers later; the function infos grow too, falling (+119, +83, +28: inner functions
// compiled lazily). Nothing of ours makes code per cycle: the scripts (2) stay the same, so no
// `new Function` or eval, and the closures stay at 7,730 ± 3, so no listener, chart or callback
// kept per cycle. Checked below, so that stays true: the growth above the goal is V8 tiering up
// the same functions, and the test keeps asserting the total less its code.

import { expect, openApp as open, test } from './fixtures';
import { torusObj } from './generate';

const CYCLES = Number(process.env.MESHSCOPE_CYCLES ?? 100);

test('100 cycles of load, simplify, bounds, collide, remove: WASM memory and JS heap stay within 10% of cycle 1', async ({ page }) => {
  test.setTimeout(600_000);
  await open(page, '?scene=empty');
  const cdp = await page.context().newCDPSession(page);
  const total = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    await cdp.send('HeapProfiler.collectGarbage');
    return (await cdp.send('Runtime.getHeapUsage')).usedSize;
  };
  /** Bytes of the page's JS objects (everything in a heap snapshot but code and native), and of
   * its compiled code. */
  const heap = async () => {
    await total();
    const chunks: string[] = [];
    const on = (e: { chunk: string }) => chunks.push(e.chunk);
    cdp.on('HeapProfiler.addHeapSnapshotChunk', on);
    await cdp.send('HeapProfiler.takeHeapSnapshot', { reportProgress: false });
    cdp.off('HeapProfiler.addHeapSnapshotChunk', on);
    const snapshot = JSON.parse(chunks.join('')) as { snapshot: { meta: { node_fields: string[]; node_types: [string[]] } }; nodes: number[]; strings: string[] };
    const fields = snapshot.snapshot.meta.node_fields;
    const types = snapshot.snapshot.meta.node_types[0];
    const [type, size] = [fields.indexOf('type'), fields.indexOf('self_size')];
    const name = fields.indexOf('name');
    const skip = new Set(['code', 'native', 'synthetic', 'hidden']);
    let bytes = 0;
    let code = 0;
    let closures = 0;
    let scripts = 0;
    for (let i = 0; i < snapshot.nodes.length; i += fields.length) {
      const t = types[snapshot.nodes[i + type]!]!;
      if (!skip.has(t)) bytes += snapshot.nodes[i + size]!;
      if (t === 'code') code += snapshot.nodes[i + size]!;
      if (t === 'closure') closures++;
      if (snapshot.strings[snapshot.nodes[i + name]!] === 'system / Script') scripts++;
    }
    return { bytes, code, closures, scripts };
  };
  const obj = torusObj(48, 24);
  await page.evaluate(async (text) => {
    const { app } = window.meshscope!;
    const id = await app.load('kept.obj', async () => new TextEncoder().encode(text).buffer);
    (window as unknown as { kept: number }).kept = id!;
  }, torusObj(32, 16, 1.2, 0.3));

  const cycle = (n: number) =>
    page.evaluate(
      async ({ text, n }) => {
        const { app } = window.meshscope!;
        const kept = (window as unknown as { kept: number }).kept;
        const d = await app.core.defaults();
        const out: { cache: number; pairs: number; wasm: number }[] = [];
        for (let i = 0; i < n; i++) {
          // Where the kept torus stands, so the two overlap and collide finds pairs.
          const at = app.scene.get(kept)!.placement;
          const id = await app.load('cycle.obj', async () => new TextEncoder().encode(text).buffer, [], at);
          if (id === null) throw new Error('load failed');
          const level = (await app.editor.simplify(id, { target: { ratio: 0.5 } }, {})).id;
          await app.core.call('bounds', { id: level, options: { ...d.bounds, levels: 6 }, all: false });
          const hit = await app.core.call('collide', { a: id, b: kept, method: { kind: 'bvtt' } });
          for (const x of [level, id]) {
            await app.editor.delete(x);
            await app.editor.purge(x);
          }
          const m = await app.core.call('memory', {});
          out.push({ cache: m.cache.bytes, pairs: hit.report.count, wasm: m.wasmBytes });
        }
        await app.store.idle();
        return out;
      },
      { text: obj, n },
    );

  const started = Date.now();
  const first = await cycle(1);
  const wasm1 = first[0]!.wasm;
  // A snapshot can catch closures that work still in flight holds for a moment (about 50 at
  // once, seen on a loaded machine: 7,723 → 7,782 → 7,728 → 7,828 in one CI run, and on the
  // code before it too); a closure kept per cycle is in every snapshot. So the closures counted
  // at each end are the fewer of two snapshots a second apart.
  const settledClosures = async (seen: number) => {
    await page.waitForTimeout(1000);
    return Math.min(seen, (await heap()).closures);
  };
  const snaps = [await heap()];
  const closures1 = await settledClosures(snaps[0]!.closures);
  const totals = [await total()];
  const rest: Awaited<ReturnType<typeof cycle>> = [];
  for (let done = 1; done < CYCLES; done += 33) {
    rest.push(...(await cycle(Math.min(33, CYCLES - done))));
    snaps.push(await heap());
    totals.push(await total());
  }
  const wasmN = rest.at(-1)!.wasm;
  const closuresN = await settledClosures(snaps.at(-1)!.closures);
  const [heap1, heapN] = [snaps[0]!.bytes, snaps.at(-1)!.bytes];
  const [total1, totalN] = [totals[0]!, totals.at(-1)!];
  // V8's heap less the snapshot's compiled code, at each snapshot.
  const rests = totals.map((t, i) => t - snaps[i]!.code);
  const [rest1, restN] = [rests[0]!, rests.at(-1)!];
  const pct = (a: number, b: number) => `${((b / a - 1) * 100).toFixed(1)}%`;
  console.log(
    `JS objects after cycles 1, 34, 67, 100: ${snaps.map((x) => x.bytes).join(', ')} bytes; compiled code ${snaps.map((x) => x.code).join(', ')}; ` +
      `closures ${snaps.map((x) => x.closures).join(', ')} (settled ${closures1} → ${closuresN}); scripts ${snaps.map((x) => x.scripts).join(', ')}; ` +
      `V8 heap in all ${totals.join(', ')} (${pct(total1, totalN)}); less its code ${rests.join(', ')} (${pct(rest1, restN)})`,
  );
  const seconds = (Date.now() - started) / 1000;
  console.log(
    `memory: ${CYCLES} cycles in ${seconds.toFixed(1)} s; WASM ${wasm1} → ${wasmN} bytes (${pct(wasm1, wasmN)}); ` +
      `JS objects ${heap1} → ${heapN} bytes (${pct(heap1, heapN)}); cache ${first[0]!.cache} bytes after each cycle`,
  );
  const grew = rest.flatMap((r, i) => (r.wasm > (rest[i - 1]?.wasm ?? wasm1) ? [`cycle ${i + 2}: ${r.wasm}`] : []));
  console.log(`WASM memory grew after cycle 1 at: ${grew.join(', ') || 'never'}`);
  // The collide really ran against something: the moved-in torus overlaps the kept one.
  expect(first[0]!.pairs).toBeGreaterThan(0);
  // Removing a model frees what it held: the caches after every cycle as after the first.
  expect(new Set(rest.map((r) => r.cache))).toEqual(new Set([first[0]!.cache]));
  expect(wasmN).toBeLessThanOrEqual(wasm1 * 1.1);
  // Tighter than the 10%, on the threaded core (the isolated page runs it): after cycle 1 no
  // cycle grows WASM memory at all. Its last +2 pages came from a doubled merge buffer in the
  // simplify passes, now reserved exactly (issue 16).
  expect(await page.evaluate(() => globalThis.crossOriginIsolated), 'the isolated page (threaded core)').toBe(true);
  expect(grew, 'WASM memory grew after cycle 1').toEqual([]);
  expect(heapN).toBeLessThanOrEqual(heap1 * 1.1);
  expect(restN).toBeLessThanOrEqual(rest1 * 1.1);
  if (totals.length > 2) {
    expect(restN - rests.at(-2)!, 'heap less code: the last 33 cycles').toBeLessThanOrEqual(rest1 * 0.03);
    const codeGrowth = snaps.slice(1).map((s, i) => s.code - snaps[i]!.code);
    expect(codeGrowth.at(-1)!, 'compiled code: the last 33 cycles against the first 33').toBeLessThan(codeGrowth[0]! / 3);
  }
  // The code that grows is V8's for the same functions: no script made (new Function, eval),
  // and fewer closures kept than one a cycle.
  expect(snaps.at(-1)!.scripts, 'scripts').toBe(snaps[0]!.scripts);
  expect(snaps[0]!.scripts, 'scripts found at all').toBeGreaterThan(0);
  expect(closuresN - closures1, 'closures kept over the cycles').toBeLessThan(CYCLES - 1);
  expect(await page.evaluate(() => window.meshscope!.app.scene.models.length)).toBe(1);
});

test('the footer\'s memory line shows the core\'s WASM memory and caches; a purged model\'s trees leave it', async ({ page }) => {
  await open(page, '?scene=empty');
  const line = page.locator('#memory');
  const memory = () => page.evaluate(() => window.meshscope!.app.core.call('memory', {}));
  const id = await page.evaluate(async (text) => {
    const { app } = window.meshscope!;
    const id = (await app.load('trees.obj', async () => new TextEncoder().encode(text).buffer))!;
    await app.core.call('bounds', { id, options: { ...(await app.core.defaults()).bounds, levels: 6 }, all: false });
    return id;
  }, torusObj(48, 24));
  const held = await memory();
  expect(held.cache.bytes, 'the bounds built trees').toBeGreaterThan(0);
  const mb = (b: number) => `${(b / 2 ** 20).toFixed(b < 10 * 2 ** 20 ? 1 : 0)} MB`;
  await expect(line).toHaveAttribute('data-cache-bytes', String(held.cache.bytes));
  await expect(line).toHaveAttribute('data-wasm-bytes', String(held.wasmBytes));
  await expect(line).toContainText(`memory: WASM ${mb(held.wasmBytes)} · caches ${mb(held.cache.bytes)} / ${mb(held.cache.budget)}`);
  await page.evaluate(async (i) => {
    const { app } = window.meshscope!;
    await app.editor.delete(i);
    await app.editor.purge(i);
  }, id);
  expect((await memory()).cache.bytes, 'purged: its trees are gone').toBe(0);
  await expect(line).toHaveAttribute('data-cache-bytes', '0');
  await expect(line).toContainText(`caches ${mb(0)} / `);
});
