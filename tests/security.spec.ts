// What a file from the internet cannot do to the page. The built app (vite preview, as the
// suite serves it) carries a Content-Security-Policy in its index.html and as a header (the one
// public/_headers gives a static host); using every tool raises no violation, in the page or
// in its workers (whose violations only their own global hears), while an inline
// script is refused (so the listener and the policy are both live). Names and comments from a
// file are text, never HTML.

import { type Page, type Worker } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { card, cards, expect, openApp as open, test } from './fixtures';
import { repoRoot } from './shared';

const HTML = '<img src=x onerror=alert(1)>';

/** Records every CSP violation of the page (and of its worker, reported to the page's console). */
async function watchViolations(page: Page): Promise<string[]> {
  const seen: string[] = [];
  await page.exposeFunction('__cspViolation', (v: string) => seen.push(v));
  await page.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => {
      (window as unknown as { __cspViolation: (v: string) => void }).__cspViolation(`${e.violatedDirective} ${e.blockedURI}`);
    });
  });
  page.on('console', (m) => {
    if (/Content Security Policy/i.test(m.text())) seen.push(m.text());
  });
  return seen;
}

/** Records the CSP violations of the page's workers: a worker's violation is an event on the
 * worker's own global, which neither the document's listener nor the page's console sees. Each
 * worker gets its listener as soon as it starts; the record is read from each worker that
 * answers. A thread of the core's pool waits for work in `Atomics.wait` and runs no task of
 * its event loop, neither an evaluate nor a violation event, so it has nothing to report and
 * never answers: each read waits a moment, and `answered` says how many did. */
function watchWorkerViolations(page: Page): { workers: Worker[]; seen: () => Promise<{ violations: string[]; answered: number }> } {
  const workers: Worker[] = [];
  page.on('worker', (w) => {
    workers.push(w);
    w.evaluate(() => {
      const g = self as unknown as { __csp: string[] };
      g.__csp = [];
      self.addEventListener('securitypolicyviolation', (e) => g.__csp.push(`${e.violatedDirective} ${e.blockedURI}`));
    }).catch(() => null);
  });
  const read = (w: Worker) =>
    Promise.race([
      w.evaluate(() => (self as unknown as { __csp?: string[] }).__csp ?? null).catch(() => null),
      new Promise<null>((resolve) => setTimeout(() => resolve(null), 2000)),
    ]);
  const seen = async () => {
    const records = await Promise.all(workers.map(read));
    return { violations: records.flatMap((r) => r ?? []), answered: records.filter((r) => r !== null).length };
  };
  return { workers, seen };
}

const directives = (policy: string) => new Map(policy.split(';').map((d) => d.trim().split(/\s+/)).filter((d) => d[0]).map((d) => [d[0]!, d.slice(1).join(' ')]));

test('the built index.html and the served headers carry the policy, the same as public/_headers', async ({ page }) => {
  const built = readFileSync(join(repoRoot, 'dist', 'index.html'), 'utf8');
  const meta = /<meta http-equiv="Content-Security-Policy" content="([^"]+)"/.exec(built)?.[1];
  expect(meta, 'a CSP meta tag in dist/index.html').toBeTruthy();
  expect(built, 'no inline script in the built page').not.toMatch(/<script(?![^>]*\bsrc=)[^>]*>/);
  const headers = readFileSync(join(repoRoot, 'public', '_headers'), 'utf8');
  const header = /Content-Security-Policy: (.+)/.exec(headers)?.[1];
  expect(header).toBeTruthy();
  const m = directives(meta!.replaceAll('&#39;', "'"));
  const h = directives(header!);
  expect(h.get('frame-ancestors')).toBe("'none'");
  h.delete('frame-ancestors');
  expect(m).toEqual(h);
  expect(m.get('script-src')).toBe("'self' 'wasm-unsafe-eval'");
  expect(m.get('connect-src')).toBe("'self'");
  for (const v of m.values()) expect(v).not.toMatch(/unsafe-inline|'unsafe-eval'|\*/);

  const res = await page.goto('/?scene=empty');
  expect(res!.headers()['content-security-policy']).toBe(header);
});

test('every tool on the built app raises no CSP violation, in the page or its workers; an inline script is refused', async ({ page }) => {
  const seen = await watchViolations(page);
  const inWorkers = watchWorkerViolations(page);
  await open(page);
  await expect(cards(page)).toHaveCount(2);
  // Every tool tab, whatever main.ts lists.
  const tabs = await page.locator('#tools [role="tab"]').evaluateAll((ts) => ts.map((t) => (t as HTMLElement).dataset.tab!));
  expect(tabs.length).toBeGreaterThanOrEqual(3);
  for (const tab of tabs) {
    await page.locator(`#tools [role="tab"][data-tab="${tab}"]`).click();
    await expect(page.locator(`#panel-${tab}`)).toBeVisible();
  }
  await page.getByRole('tab', { name: 'Simplify' }).click();
  await page.locator('#panel-simplify').getByRole('button', { name: 'Apply' }).click();
  await expect(page.locator('#panel-simplify [data-simplify="status"]')).toHaveAttribute('data-state', 'done', { timeout: 60_000 });
  const [png] = await Promise.all([page.waitForEvent('download'), page.locator('#snapshot').click()]);
  expect(png.suggestedFilename()).toMatch(/\.png$/);
  await page.keyboard.press('Shift+?');
  await page.keyboard.press('Escape');
  expect(seen, 'violations while using the app').toEqual([]);
  expect(inWorkers.workers.length, 'the core\'s worker is watched').toBeGreaterThan(0);
  const watched = await inWorkers.seen();
  expect(watched.answered, "the core's worker answers, its listener in place").toBeGreaterThan(0);
  expect(watched.violations, 'violations in the workers while using the app').toEqual([]);

  // The policy is live: an injected inline script does not run and is reported.
  const ran = await page.evaluate(() => {
    const s = document.createElement('script');
    s.textContent = 'window.__inlineRan = true';
    document.body.append(s);
    return (window as unknown as { __inlineRan?: boolean }).__inlineRan === true;
  });
  expect(ran).toBe(false);
  await expect.poll(() => seen.length).toBeGreaterThan(0);
  expect(seen.join('\n')).toMatch(/script-src/);
  // And a request to another origin is refused before it is made (the origin guard sees none).
  const fetched = await page.evaluate(() => fetch('http://127.0.0.2:9/csp-probe', { mode: 'no-cors' }).then(() => 'sent', () => 'refused'));
  expect(fetched).toBe('refused');
  await expect.poll(() => seen.join('\n')).toMatch(/connect-src/);
  // The same holds in the core's worker, and its listener is live too.
  const fromWorker = await inWorkers.workers[0]!.evaluate(() => fetch('http://127.0.0.2:9/csp-worker-probe', { mode: 'no-cors' }).then(() => 'sent', () => 'refused'));
  expect(fromWorker).toBe('refused');
  await expect.poll(() => inWorkers.seen().then((v) => v.violations.join('\n'))).toMatch(/connect-src http:\/\/127\.0\.0\.2:9/);
});

test('file, part, group and material names and OBJ comments show as text, never as HTML', async ({ page }) => {
  const dialogs: string[] = [];
  page.on('dialog', (d) => {
    dialogs.push(d.message());
    void d.dismiss();
  });
  const seen = await watchViolations(page);
  await open(page, '?scene=empty');
  const images = () => page.evaluate(() => document.querySelectorAll('img, [onerror]').length);
  expect(await images()).toBe(0);
  const obj = [
    `# ${HTML}`,
    `mtllib ${HTML}.mtl`,
    `o ${HTML}`,
    `g ${HTML}`,
    `usemtl ${HTML}`,
    'v 0 0 0',
    'v 1 0 0',
    'v 0 1 0',
    'v 0 0 1',
    `frobnicate ${HTML}`,
    'f 1 2 3',
    'f 1 2 4',
    `f 1 2 # ${HTML}`,
  ].join('\n');
  const mtl = `newmtl ${HTML}\nKd 1 0 0\n`;
  await page.locator('#file-input').setInputFiles([
    { name: `${HTML}.obj`, mimeType: 'model/obj', buffer: Buffer.from(obj) },
    { name: `${HTML}.mtl`, mimeType: 'text/plain', buffer: Buffer.from(mtl) },
  ]);
  await expect(cards(page)).toHaveCount(1);
  const c = card(page, HTML);
  await expect(c.locator('h3')).toHaveText(`${HTML}.obj`);
  // The warnings quote the file's lines: as text.
  await expect(c).toContainText('frobnicate');
  // A failing file named with HTML: its error card, as text.
  await page.locator('#file-input').setInputFiles({ name: `${HTML}bad.obj`, mimeType: 'model/obj', buffer: Buffer.from(`v 0 0 0\nv nan 0 0\nf 1 2 3 # ${HTML}\n`) });
  await expect(page.locator('.card.error')).toContainText(`${HTML}bad.obj`);
  // Rename to HTML, and every tab with the model selected (names in the panels).
  await c.locator('h3').dblclick();
  await page.getByLabel('New name').fill(`${HTML} renamed`);
  await page.getByLabel('New name').press('Enter');
  await expect(c.locator('h3')).toHaveText(`${HTML} renamed`);
  for (const tab of await page.locator('#tools [role="tab"]').evaluateAll((ts) => ts.map((t) => (t as HTMLElement).dataset.tab!))) {
    await page.locator(`#tools [role="tab"][data-tab="${tab}"]`).click();
    await expect(page.locator(`#panel-${tab}`)).toBeVisible();
  }
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  expect(await images(), 'no element made from a name').toBe(0);
  expect(dialogs, 'no script ran').toEqual([]);
  expect(seen).toEqual([]);
  // The text really is on the page (so the checks above looked at it).
  expect(await page.evaluate(() => document.body.textContent ?? '')).toContain(HTML);
});
