// Every format through the app: files made by other tools open with their counts; each format
// the card writes re-opens with the same counts; a textured OBJ (+ MTL + PNG made here) and a
// GLB are drawn textured (the texture's colours are on screen, which the palette colours are
// not); a missing image is a warning on the card; a simplified level of a textured model is
// drawn textured and survives download → re-open.

import { type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { card, cards, expect, openApp as open, test } from './fixtures';
import { repoRoot, skipWithoutModels, triangles } from './shared';

const data = (f: string) => join(repoRoot, 'crate', 'tests', 'data', 'formats', f);

/** A UV sphere (`u` × `v` quads, a seam at u = 0/1) with its MTL naming `skin.png`. */
function texturedSphere(u = 32, v = 16): { obj: string; mtl: string } {
  const lines = ['mtllib ball.mtl'];
  for (let j = 0; j <= v; j++) {
    const phi = (j / v) * Math.PI;
    for (let i = 0; i <= u; i++) {
      const theta = (i / u) * 2 * Math.PI;
      lines.push(`v ${(Math.sin(phi) * Math.cos(theta)).toFixed(6)} ${Math.cos(phi).toFixed(6)} ${(Math.sin(phi) * Math.sin(theta)).toFixed(6)}`);
      lines.push(`vt ${(i / u).toFixed(6)} ${(1 - j / v).toFixed(6)}`);
    }
  }
  lines.push('usemtl skin');
  const at = (i: number, j: number) => j * (u + 1) + i + 1;
  for (let j = 0; j < v; j++) {
    for (let i = 0; i < u; i++) {
      const [a, b, c, d] = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
      lines.push(`f ${a}/${a} ${d}/${d} ${c}/${c} ${b}/${b}`);
    }
  }
  return { obj: lines.join('\n') + '\n', mtl: 'newmtl skin\nKd 1 1 1\nmap_Kd skin.png\n' };
}

/** 64×64: the left half magenta, the right half green (neither is near a palette colour). */
function skinPng(): Buffer {
  const png = new PNG({ width: 64, height: 64 });
  for (let y = 0; y < 64; y++) {
    for (let x = 0; x < 64; x++) {
      const k = (y * 64 + x) * 4;
      const left = x < 32;
      png.data[k] = left ? 230 : 20;
      png.data[k + 1] = left ? 20 : 220;
      png.data[k + 2] = left ? 230 : 20;
      png.data[k + 3] = 255;
    }
  }
  return PNG.sync.write(png);
}

/** Pixels of the canvas that are clearly magenta and clearly green. */
async function textureColours(page: Page): Promise<{ magenta: number; green: number }> {
  const img = PNG.sync.read(await page.locator('#canvas').screenshot());
  let magenta = 0;
  let green = 0;
  const d = img.data;
  for (let i = 0; i < d.length; i += 4) {
    const [r, g, b] = [d[i]!, d[i + 1]!, d[i + 2]!];
    if (r > 60 && b > 60 && g < 0.4 * Math.min(r, b)) magenta++;
    if (g > 60 && r < 0.4 * g && b < 0.4 * g) green++;
  }
  return { magenta, green };
}

async function expectTextured(page: Page): Promise<void> {
  await expect.poll(async () => {
    const c = await textureColours(page);
    return Math.min(c.magenta, c.green);
  }, { timeout: 15_000 }).toBeGreaterThan(200);
}

const ball = texturedSphere();
const ballFiles = (png = true) => [
  { name: 'ball.obj', mimeType: 'model/obj', buffer: Buffer.from(ball.obj) },
  { name: 'ball.mtl', mimeType: 'model/mtl', buffer: Buffer.from(ball.mtl) },
  ...(png ? [{ name: 'skin.png', mimeType: 'image/png', buffer: skinPng() }] : []),
];

/** Downloads a card's model in `format` (file coordinates); every file the download gives. */
async function downloadAs(page: Page, name: string, format: string, count = 1): Promise<{ name: string; buffer: Buffer }[]> {
  const c = card(page, name);
  await c.locator('select.export-format').selectOption(format);
  const label = `Download ${name} as ${format.toUpperCase()} in file coordinates`;
  const downloads: Promise<import('@playwright/test').Download>[] = [];
  const all = new Promise<void>((resolve) => {
    page.on('download', function on(d) {
      downloads.push(Promise.resolve(d));
      if (downloads.length === count) {
        page.off('download', on);
        resolve();
      }
    });
  });
  await c.getByRole('button', { name: label, exact: true }).click();
  await all;
  return Promise.all(
    downloads.map(async (p) => {
      const d = await p;
      return { name: d.suggestedFilename(), buffer: readFileSync((await d.path())!) };
    }),
  );
}

test('files from other tools open with the counts of the OBJs they were made from: STL, PLY, glTF + .bin, GLB, 3MF', async ({ page }) => {
  test.skip(...skipWithoutModels());
  await open(page, '?scene=empty');
  const input = page.locator('#file-input');
  await expect(input).toHaveAttribute('accept', /\.stl.*\.ply.*\.gltf.*\.glb.*\.3mf.*\.png/);
  // [files, source OBJ, copies of it in the file] (crate/tests/data/formats/README.md).
  const files: [string[], string, number][] = [
    [['suzanne-meshlab.stl'], 'suzanne.obj', 1],
    [['cornell_box-meshlab-ascii.stl'], 'cornell_box.obj', 1],
    [['spider-meshlab.ply'], 'spider.obj', 1],
    [['reference-meshlab-ascii.ply'], 'reference.obj', 1],
    [['suzanne-plyfile-be.ply'], 'suzanne.obj', 1],
    [['spot-trimesh.glb'], 'spot.obj', 2],
    [['groups-trimesh.gltf', 'groups-trimesh-gltf_buffer_0.bin', 'groups-trimesh-gltf_buffer_1.bin', 'groups-trimesh-gltf_buffer_2.bin'], 'groups.obj', 1],
    [['car-trimesh.3mf'], 'car.obj', 1],
  ];
  for (const [names, source, copies] of files) {
    const n = await cards(page).count();
    await input.setInputFiles(names.map(data));
    await expect(cards(page)).toHaveCount(n + 1, { timeout: 30_000 });
    await expect(card(page, names[0]!), names[0]).toHaveAttribute('data-triangles', String(copies * triangles(source)));
  }
  await expect(page.locator('#messages .card.error')).toHaveCount(0);
});

test('each format the card writes re-opens with the same counts', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(ballFiles());
  const c = card(page, 'ball.obj');
  await expect(c).toHaveAttribute('data-triangles', String(32 * 16 * 2));
  const [triangles, vertices] = [await c.getAttribute('data-triangles'), await c.getAttribute('data-vertices')];
  for (const [format, count] of [['obj', 3], ['stl', 1], ['ply', 1], ['glb', 1]] as const) {
    const files = await downloadAs(page, 'ball.obj', format, count);
    expect(files[0]!.name).toBe(`ball.${format}`);
    if (format === 'obj') expect(files.map((f) => f.name).sort()).toEqual(['ball.mtl', 'ball.obj', 'skin.png']);
    const back = `back-${format}.${format}`;
    await page.locator('#file-input').setInputFiles([{ name: back, mimeType: 'application/octet-stream', buffer: files[0]!.buffer }, ...files.slice(1).map((f) => ({ name: f.name, mimeType: 'application/octet-stream', buffer: f.buffer }))]);
    await expect(card(page, back)).toHaveAttribute('data-triangles', triangles!);
    await expect(card(page, back)).toHaveAttribute('data-vertices', vertices!);
  }
});

test('an OBJ opened with its MTL and PNG is drawn textured; without the PNG it is a warning, not an error', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(ballFiles(false));
  await expect(card(page, 'ball.obj')).toBeVisible();
  await expect(card(page, 'ball.obj').locator('.warnings')).toContainText('1 warning');
  await expect(card(page, 'ball.obj').locator('.warnings li')).toContainText("'skin.png'");
  await expect(page.locator('#messages .card.error')).toHaveCount(0);
  const plain = await textureColours(page);
  expect(Math.min(plain.magenta, plain.green)).toBeLessThan(50);

  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(ballFiles());
  await expect(card(page, 'ball.obj')).toBeVisible();
  await expect(card(page, 'ball.obj').locator('.warnings')).toHaveCount(0);
  await expectTextured(page);
});

test('a simplified level of a textured model is drawn textured, downloads as GLB and re-opens textured', async ({ page }) => {
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles(ballFiles());
  await expect(card(page, 'ball.obj')).toBeVisible();
  const simplify = page.locator('#panel-simplify');
  await page.locator('[role="tab"]', { hasText: 'Simplify' }).first().click().catch(() => {});
  await simplify.locator('[data-field="ratio"]').fill('50');
  await simplify.getByRole('button', { name: 'Apply' }).click();
  await expect(simplify.locator('[data-simplify="status"]')).toHaveAttribute('data-state', 'done', { timeout: 30_000 });
  await expect(cards(page)).toHaveCount(2);
  const level = await page.evaluate(() => window.meshscope!.app.scene.selected!.name);
  const t = Number(await card(page, level).getAttribute('data-triangles'));
  expect(t).toBeLessThan(32 * 16 * 2);
  await expectTextured(page);

  const [glb] = await downloadAs(page, level, 'glb');
  await open(page, '?scene=empty');
  await page.locator('#file-input').setInputFiles({ name: 'level.glb', mimeType: 'model/gltf-binary', buffer: glb!.buffer });
  await expect(card(page, 'level.glb')).toHaveAttribute('data-triangles', String(t));
  await expectTextured(page);
});
