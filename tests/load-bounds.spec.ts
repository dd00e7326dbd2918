// A loaded model's geometry carries the core's bounding box and sphere (`DrawArrays.bounds`,
// computed on the pool instead of by three.js's per-vertex accessors on the page's thread) and
// its material groups (`DrawArrays.groups`): the very numbers three.js computes from the same
// positions, so culling, framing and the selection box are unchanged. On the isolated page
// (threaded core) and the plain one.

import { type Page } from '@playwright/test';
import { expect, openApp, test } from './fixtures';
import { withoutIsolation } from './isolation';

/** Per drawn model: the bounds as loaded and as three.js recomputes them. */
function bounds(page: Page) {
  return page.evaluate(() => {
    const { app } = window.meshscope!;
    return app.scene.models.map((m) => {
      const mesh = app.viewer.object(m.id)!.children[0] as unknown as import('three').Mesh;
      const g = mesh.geometry;
      const read = () => [...g.boundingBox!.min.toArray(), ...g.boundingBox!.max.toArray(), ...g.boundingSphere!.center.toArray(), g.boundingSphere!.radius];
      const loaded = read();
      g.computeBoundingBox();
      g.computeBoundingSphere();
      const three = read();
      const indices = g.getIndex()!.count;
      const covered = g.groups.reduce((n, x) => n + x.count, 0);
      return { name: m.name, loaded, three, groups: g.groups.length, covered, indices, materials: m.stats.materials.length };
    });
  });
}

for (const isolated of [true, false]) {
  test(`${isolated ? 'isolated' : 'plain'} page: the core's bounds and groups are three.js's`, async ({ page }) => {
    if (!isolated) await withoutIsolation(page);
    await openApp(page);
    await expect(page.locator('#models .card.model')).toHaveCount(2);
    const models = await bounds(page);
    expect(models.length).toBe(2);
    for (const m of models) {
      expect(m.loaded, m.name).toEqual(m.three);
      expect(m.covered, `${m.name}: the groups cover every triangle`).toBe(m.indices);
      expect(m.groups, m.name).toBeGreaterThanOrEqual(Math.min(1, m.materials));
    }
  });
}
