// The Node CLI over the same WASM build as the browser.

import { expect, test } from '@playwright/test';
import { readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { cli, tempFile, skipWithoutModels, modelPath, modelsDir, provenance } from './shared';

const KEYS = ['file', 'vertices', 'triangles', 'parts', 'bbox', 'area', 'volume', 'closed', 'boundaryEdges', 'nonManifoldEdges', 'degenerateTriangles'];

test('--help lists the commands', () => {
  const r = cli('--help');
  expect(r.code).toBe(0);
  expect(r.stdout).toContain('meshscope stats FILE [--json]');
  expect(r.stdout).toContain('--help');
});

test('stats --json prints exactly one object with the documented keys', () => {
  const file = tempFile('cube.obj', 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n' +
    'f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n');
  const r = cli('stats', file, '--json');
  expect(r.code).toBe(0);
  expect(r.stdout.trim().split('\n')).toHaveLength(1);
  const s = JSON.parse(r.stdout);
  expect(Object.keys(s)).toEqual(KEYS);
  expect(s).toMatchObject({ file, vertices: 8, triangles: 12, parts: 1, closed: true, boundaryEdges: 0, nonManifoldEdges: 0, degenerateTriangles: 0 });
  expect(s.bbox).toEqual({ min: [0, 0, 0], max: [1, 1, 1] });
  expect(s.area).toBeCloseTo(6, 12);
  expect(s.volume).toBeCloseTo(1, 12);
});

test('an open surface has volume null', () => {
  const r = cli('stats', tempFile('tri.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n'), '--json');
  expect(r.code).toBe(0);
  const s = JSON.parse(r.stdout);
  expect(s.volume).toBeNull();
  expect(s.closed).toBe(false);
  expect(s.boundaryEdges).toBe(3);
});

test('human output names the reason a volume is missing', () => {
  const r = cli('stats', tempFile('tri.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n'));
  expect(r.code).toBe(0);
  expect(r.stdout).toMatch(/volume\s+none \(open surface: 3 boundary edges\)/);
});

for (const [args, pattern] of [
  [['stats', '/no/such/file.obj'], /^meshscope: cannot read '\/no\/such\/file\.obj': no such file\n$/],
  [['stats', tmpdir()], /is a directory\n$/],
  [['stats'], /stats takes one FILE/],
  [['stats', 'a.obj', '--frobnicate'], /unknown option '--frobnicate'/],
  [['explode'], /unknown command 'explode'/],
  [[], /no command given/],
] as const) {
  test(`usage error: meshscope ${args.join(' ')}`, () => {
    const r = cli(...args);
    expect(r.code).toBe(1);
    expect(r.stderr).toMatch(pattern);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stdout).toBe('');
  });
}

for (const [name, content, pattern] of [
  ['nan.obj', 'v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n', /^meshscope: nan\.obj: line 3: vertex y coordinate 'nan' is not finite\n$/],
  ['range.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n', /line 4: face refers to vertex 7/],
  ['empty.obj', '', /no faces/],
  ['junk.obj', Buffer.from([0x7f, 0x45, 0x4c, 0x46, 0x02, 0x01, 0x01, 0x00, 0xff, 0xfe]), /not a text OBJ file/],
] as const) {
  test(`bad input is one line and exit 1: ${name}`, () => {
    const r = cli('stats', tempFile(name, content), '--json');
    expect(r.code).toBe(1);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(pattern);
    expect(r.stderr).not.toMatch(/\n\s+at |RuntimeError|unreachable/);
  });
}

test('every shared model: triangles and vertices as PROVENANCE.md counts them', () => {
  test.skip(...skipWithoutModels());
  const rows = provenance();
  const files = readdirSync(modelsDir).filter((f) => f.endsWith('.obj'));
  expect(rows.size).toBe(files.length);
  for (const f of files) {
    const r = cli('stats', modelPath(f), '--json');
    expect(r.code, `${f}: ${r.stderr}`).toBe(0);
    const s = JSON.parse(r.stdout);
    const row = rows.get(f)!;
    expect(s.triangles, f).toBe(row.triangles);
    // Merging identical points may only lower the count below the file's `v` lines.
    expect(s.vertices, f).toBeLessThanOrEqual(row.vertices);
    if (row.closed) expect(s.volume, f).not.toBeNull();
  }
  const car = JSON.parse(cli('stats', modelPath('car-infiniti-q50.obj'), '--json').stdout);
  expect(car).toMatchObject({ vertices: 1728, boundaryEdges: 818, nonManifoldEdges: 54, closed: false, volume: null });
  const spot = JSON.parse(cli('stats', modelPath('spot.obj'), '--json').stdout);
  expect(spot.bbox).toEqual({ min: [-0.471552, -0.736784, -0.668909], max: [0.471552, 0.953646, 1.049] });
  expect(spot.volume / 0.718259).toBeCloseTo(1, 5);
});
