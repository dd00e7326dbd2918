// What the CLI takes from the core: its defaults, `--repeat N` (warm and cold in one process),
// the new simplify options, collider proxies in the app's one format, and the 2012
// experiments run by the core.

import { expect, test } from '@playwright/test';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { torusObj } from './generate';
import { cli, cliJson, modelPath, skipWithoutModels } from './shared';

const dir = () => mkdtempSync(join(tmpdir(), 'meshscope-core-'));
const file = (name: string, text: string) => {
  const path = join(dir(), name);
  writeFileSync(path, text);
  return path;
};
const torus = () => file('torus.obj', torusObj(40, 24));

test('simplify --repeat N: ms is the fastest of N runs, firstMs the first; the same result', () => {
  const t = torus();
  const once = cliJson<{ ms: number; trianglesOut: number; error: unknown }>('simplify', t, '-o', join(dir(), 'a.obj'), '--ratio', '0.2');
  const r = cliJson<{ ms: number; firstMs: number; trianglesOut: number; error: unknown }>('simplify', t, '-o', join(dir(), 'b.obj'), '--ratio', '0.2', '--repeat', '3');
  expect(Object.keys(r)).toEqual(['trianglesIn', 'trianglesOut', 'error', 'ms', 'firstMs']);
  expect(r.ms).toBeLessThanOrEqual(r.firstMs);
  expect([r.trianglesOut, r.error]).toEqual([once.trianglesOut, once.error]);
  expect(cli('simplify', t, '-o', join(dir(), 'c.obj'), '--ratio', '0.2', '--repeat', '0').stderr).toBe("meshscope: simplify: --repeat must be at least 1, got '0'\n");
});

test('simplify takes --max-error-abs, --permissive, --no-prune and the attribute weights (qem only)', () => {
  const t = torus();
  const abs = cliJson<{ trianglesOut: number }>('simplify', t, '-o', join(dir(), 'a.obj'), '--max-error-abs', '0.01');
  expect(abs.trianglesOut).toBeLessThan(1920);
  const loose = cliJson<{ trianglesOut: number }>('simplify', t, '-o', join(dir(), 'b.obj'), '--max-error-abs', '0.05');
  expect(loose.trianglesOut, 'a looser bound removes more').toBeLessThanOrEqual(abs.trianglesOut);
  const all = ['--ratio', '0.3', '--permissive', '--no-prune', '--uv-weight', '20', '--normal-weight', '2'];
  expect(cliJson<{ trianglesOut: number }>('simplify', t, '-o', join(dir(), 'c.obj'), ...all).trianglesOut).toBe(Math.round(0.3 * 1920));
  const classic = cli('simplify', t, '-o', join(dir(), 'd.obj'), '--method', 'classic', '--ratio', '0.3', '--permissive');
  expect([classic.code, classic.stderr]).toEqual([1, 'meshscope: simplify: --permissive applies to --method qem only\n']);
  expect(cli('simplify', t, '-o', join(dir(), 'e.obj'), '--ratio', '0.3', '--uv-weight', '-1').stderr).toBe("meshscope: simplify: --uv-weight must be ≥ 0, got '-1'\n");
});

test('bounds --proxies writes the collider proxies: every level, the same counts as --json', () => {
  const out = join(dir(), 'proxies.json');
  const b = cliJson<{ levels: { level: number; boxes: number }[] }>('bounds', torus(), '--levels', '3', '--proxies', out);
  const p = JSON.parse(readFileSync(out, 'utf8'));
  expect(Object.keys(p)).toEqual(['model', 'coordinates', 'transform', 'split', 'fit', 'sphereFit', 'levels']);
  expect([p.model, p.split, p.fit, p.sphereFit]).toEqual(['torus.obj', 'varying', 'shrunk', 'exact']);
  expect(p.transform).toEqual([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
  expect(p.levels.map((l: { boxes: unknown[] }) => l.boxes.length)).toEqual(b.levels.map((l) => l.boxes));
  expect(Object.keys(p.levels[0].spheres[0])).toEqual(['center', 'radius']);
});

test('collide --repeat N keeps buildMs and adds firstMs', () => {
  const octa = 'v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\nf 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n';
  const [a, b] = [file('a.obj', octa), file('b.obj', octa)];
  const r = cliJson<{ pairs: number; ms: number; firstMs: number; buildMs: number }>('collide', a, b, '--translate-b', '0.5,0,0', '--repeat', '4');
  expect(Object.keys(r)).toEqual(['pairs', 'ms', 'firstMs', 'buildMs']);
  expect(r.pairs).toBeGreaterThan(0);
  expect(r.ms).toBeLessThanOrEqual(r.firstMs);
});

test.describe('the 2012 experiments', () => {
  test.skip(...skipWithoutModels());

  test('experiments: the levels table and LoD × N, run by the core', () => {
    interface Row { levels: number | null; split: string | null; count: number | null; skipped: boolean }
    interface Lod { lod: number; ratio: number; trianglesA: number; trianglesB: number; cells: { copies: number; pairs: number; ms: number }[] }
    const r = cliJson<{ levels: Row[]; lod: Lod[] }>('experiments', modelPath('armadillo.obj'), modelPath('car.obj'), '--scale-b', '0.02', '--translate-b', '0,-0.3,0', '--max-levels', '8');
    expect(r.levels).toHaveLength(1 + 2 * 9);
    expect(r.levels[0]!.count).toBe(1220);
    for (const row of r.levels) if (!row.skipped) expect(row.count).toBe(1220);
    expect(r.lod.map((l) => [l.lod, l.ratio, l.cells.map((c) => c.copies)])).toEqual([
      [0, 1, [1, 5, 10]],
      [1, 0.5, [1, 5, 10]],
      [2, 0.1, [1, 5, 10]],
    ]);
    expect(r.lod[0]!.cells.map((c) => c.pairs)).toEqual([1220, 6100, 12200]);
    expect([r.lod[0]!.trianglesA, r.lod[0]!.trianglesB]).toEqual([25000, 8294]);
    for (const [k, n] of [[25000, 'trianglesA'], [8294, 'trianglesB']] as const) expect(Math.abs(r.lod[1]![n] - 0.5 * k)).toBeLessThanOrEqual(0.01 * k);
    for (const l of r.lod) expect(l.cells[2]!.pairs).toBe(10 * l.cells[0]!.pairs);
  });
});

test('a model reads only the companions it names: its mtllib libraries and their images, a glTF its buffers', () => {
  const d = dir();
  const put = (name: string, text: string) => writeFileSync(join(d, name), text);
  put('a.obj', 'mtllib A.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n');
  put('A.mtl', 'newmtl red\nKd 1 0 0\nmap_Kd wood.png\n');
  put('other.mtl', 'newmtl blue\nKd 0 0 1\nmap_Kd other.png\n');
  put('wood.png', 'w');
  put('other.png', 'o');
  put('stray.bin', 'b');
  put('s.gltf', JSON.stringify({ asset: { version: '2.0' }, buffers: [{ uri: 'mesh.bin', byteLength: 1 }] }));
  put('mesh.bin', 'm');
  const script = `import { siblingLibraries } from ${JSON.stringify(join(process.cwd(), 'cli', 'core.mjs'))};
import { readFileSync } from 'node:fs';
const names = (f) => siblingLibraries(f, readFileSync(f)).map((l) => l.name).sort();
console.log(JSON.stringify([names(${JSON.stringify(join(d, 'a.obj'))}), names(${JSON.stringify(join(d, 's.gltf'))})]));`;
  const r = spawnSync(process.execPath, ['--input-type=module', '-e', script], { encoding: 'utf8' });
  expect(r.stderr).toBe('');
  expect(JSON.parse(r.stdout)).toEqual([['A.mtl', 'wood.png'], ['mesh.bin']]);
  // And the colour still arrives through the CLI.
  expect(cli('stats', join(d, 'a.obj')).stderr).not.toContain('was not given');
});
