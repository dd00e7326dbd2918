// A picked file is read once, by the worker that loads it: the page's thread never reads it
// (it draws the pending card meanwhile), and what autosave keeps for a reload is the worker's
// copy of the same bytes, asked for after the card. On the isolated page (threaded core) and
// the plain one.

import { expect, openApp, cards, test } from './fixtures';
import { torusObj } from './generate';
import { withoutIsolation } from './isolation';

for (const isolated of [true, false]) {
  test(`${isolated ? 'isolated' : 'plain'} page: a picked file is read once, in the worker, and saved as read`, async ({ page }) => {
    if (!isolated) await withoutIsolation(page);
    await openApp(page, '?scene=empty');
    // Every way the page could read a Blob, counted.
    await page.evaluate(() => {
      const w = window as unknown as { pageReads: number };
      w.pageReads = 0;
      for (const [proto, name] of [
        [Blob.prototype, 'arrayBuffer'],
        [Blob.prototype, 'text'],
        [Blob.prototype, 'stream'],
        [FileReader.prototype, 'readAsArrayBuffer'],
        [FileReader.prototype, 'readAsText'],
      ] as const) {
        const original = (proto as unknown as Record<string, (...a: unknown[]) => unknown>)[name]!;
        (proto as unknown as Record<string, unknown>)[name] = function (this: unknown, ...args: unknown[]) {
          w.pageReads++;
          return original.apply(this, args);
        };
      }
    });
    const text = torusObj(40, 20);
    await page.locator('#file-input').setInputFiles({ name: 'ring.obj', mimeType: 'model/obj', buffer: Buffer.from(text) });
    await expect(cards(page)).toHaveCount(1);
    const saved = await page.evaluate(async () => {
      const { app, store } = window.meshscope!;
      await store.idle();
      const { files } = await store.bytes(app.core.recipe!);
      return { reads: (window as unknown as { pageReads: number }).pageReads, files: files.map((f) => ({ id: f.id, text: new TextDecoder().decode(f.bytes) })) };
    });
    expect(saved.reads, 'the page read the picked file').toBe(0);
    expect(saved.files.length).toBe(1);
    expect(saved.files[0]!.text === text, 'the saved bytes are the file').toBe(true);
  });
}
