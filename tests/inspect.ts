// What the inspection specs (check, compare) share: a shared model opened alone and simplified
// through the Simplify panel.

import type { Page } from '@playwright/test';
import { card, expect, openApp } from './fixtures';
import { modelPath } from './shared';

/** Opens `file` in an empty scene and makes a level of it at `percent` by `method`. */
export async function openLevel(page: Page, file: string, method: 'qem' | 'classic', percent: number): Promise<void> {
  await openApp(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(modelPath(file));
  await expect(card(page, file)).toHaveClass(/selected/, { timeout: 30_000 });
  const simplify = page.locator('#panel-simplify');
  await simplify.locator('[data-field="method"]').selectOption(method);
  await simplify.locator('[data-field="ratio"]').fill(String(percent));
  await simplify.getByRole('button', { name: 'Apply' }).click();
  await expect(simplify.locator('[data-simplify="status"]')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
}
