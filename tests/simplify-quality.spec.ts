// The qem engine choice, `--quality fast|best` in the CLI and the Simplify panel's Quality
// field: both engines meet a count target, the fast one is another engine (another mesh), a
// max-error target runs best whatever the quality, and the flag is qem-only.

import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { cards, expect, openApp, test } from './fixtures';
import { torusObj } from './generate';
import { cli, cliJson, modelPath, skipWithoutModels, triangles } from './shared';

const dir = () => mkdtempSync(join(tmpdir(), 'meshscope-quality-'));

test('simplify --quality fast|best: both meet the target, as different engines; max error runs best; qem only', () => {
  const d = dir();
  const t = join(d, 'torus.obj');
  writeFileSync(t, torusObj(40, 24));
  const run = (name: string, ...args: string[]) => {
    const r = cliJson<{ trianglesOut: number; error: { max: number } }>('simplify', t, '-o', join(d, name), ...args);
    return { ...r, obj: readFileSync(join(d, name), 'utf8') };
  };
  const fast = run('fast.obj', '--ratio', '0.2', '--quality', 'fast');
  const best = run('best.obj', '--ratio', '0.2', '--quality', 'best');
  expect([fast.trianglesOut, best.trianglesOut]).toEqual([384, 384]);
  expect(fast.obj, 'another engine, another mesh').not.toEqual(best.obj);
  expect(fast.error.max).toBeGreaterThan(0);
  const boundFast = run('bf.obj', '--max-error', '0.01', '--quality', 'fast');
  const boundBest = run('bb.obj', '--max-error', '0.01', '--quality', 'best');
  expect(boundFast.obj, 'a max-error target runs the best engine').toEqual(boundBest.obj);
  const bad = cli('simplify', t, '-o', join(d, 'x.obj'), '--ratio', '0.2', '--quality', 'quick');
  expect(bad.code).toBe(1);
  const classic = cli('simplify', t, '-o', join(d, 'c.obj'), '--method', 'classic', '--ratio', '0.2', '--quality', 'fast');
  expect([classic.code, classic.stderr]).toEqual([1, 'meshscope: simplify: --quality applies to --method qem only\n']);
});

test('the Simplify panel\'s Quality: fast and best each make a level at the target, by different engines', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await openApp(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(modelPath('spot.obj'));
  await expect(cards(page)).toHaveCount(1, { timeout: 60_000 });
  const panel = page.locator('#panel-simplify');
  const status = panel.locator('[data-simplify="status"]');
  const n = triangles('spot.obj');
  await panel.locator('[data-field="ratio"]').fill('10');
  const level = async (quality: 'fast' | 'best') => {
    await panel.locator('[data-field="quality"]').selectOption(quality);
    await panel.getByRole('button', { name: 'Apply' }).click();
    await expect(status).toHaveAttribute('data-state', 'done');
    const shown = Number(await status.getAttribute('data-triangles'));
    expect(Math.abs(shown - 0.1 * n)).toBeLessThanOrEqual(0.01 * 0.1 * n);
    return (await status.textContent())!.match(/error max [\d.]+% \/ mean [\d.]+%/)![0];
  };
  await expect(panel.locator('[data-field="quality"]')).toHaveValue('best');
  const fast = await level('fast');
  const best = await level('best');
  expect(fast, 'the option reaches the core: another engine, another error').not.toEqual(best);
});
