// `meshscope check`: the JSON shape, the counts PROVENANCE.md gives, the --pairs list on files
// with known intersections, --repeat, and one-line errors with exit code 1.

import { expect, test } from '@playwright/test';
import { join } from 'node:path';
import { cli, tempFile, modelPath, skipWithoutModels } from './shared';

const KEYS = ['selfIntersections', 'boundaryLoops', 'nonManifoldEdges', 'nonManifoldVertices', 'inconsistentEdges', 'degenerate', 'ms'];

/** A closed octahedron of radius 1 about the origin (8 triangles, none intersecting). */
const OCTA = 'v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n' +
  'f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n';

test.describe('shared models', () => {
  test.skip(...skipWithoutModels());

  test('car-infiniti-q50: the non-manifold counts PROVENANCE.md gives (54 edges, 48 pinched vertices)', () => {
    const r = cli('check', modelPath('car-infiniti-q50.obj'), '--json');
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    expect(r.stdout.trim().split('\n')).toHaveLength(1);
    const j = JSON.parse(r.stdout);
    expect(Object.keys(j)).toEqual(KEYS);
    expect(j.nonManifoldEdges).toBe(54);
    expect(j.nonManifoldVertices).toBe(48);
    expect(j.selfIntersections).toBe(1051);
    expect(j.ms).toBeGreaterThan(0);
  });

  test('closed scans have no defects; the bunny has its holes', () => {
    for (const [file, loops] of [['spot.obj', 0], ['fandisk.obj', 0], ['stanford-bunny.obj', 5]] as const) {
      const j = JSON.parse(cli('check', modelPath(file), '--json').stdout);
      expect({ file, ...j, ms: 0 }).toEqual({ file, selfIntersections: 0, boundaryLoops: loops, nonManifoldEdges: 0, nonManifoldVertices: 0, inconsistentEdges: 0, degenerate: 0, ms: 0 });
    }
  });

  test('human output names every count and why there is no volume', () => {
    const r = cli('check', modelPath('car-infiniti-q50.obj'));
    expect(r.code).toBe(0);
    expect(r.stdout).toMatch(/self-intersecting pairs\s+1,051\n/);
    expect(r.stdout).toMatch(/non-manifold vertices\s+48\n/);
    expect(r.stdout).toMatch(/volume\s+none: open surface: 818 boundary edges\n/);
  });
});

/** The octahedron twice in one file, the second moved by (1, 0.25, 0.1): they cross. */
function twoOctahedra(): string {
  const moved = OCTA.split('\n')
    .filter((l) => l.startsWith('v '))
    .map((l) => {
      const [x, y, z] = l.slice(2).split(' ').map(Number);
      return `v ${x! + 1} ${y! + 0.25} ${z! + 0.1}`;
    });
  const faces = OCTA.split('\n')
    .filter((l) => l.startsWith('f '))
    .map((l) => 'f ' + l.slice(2).split(' ').map((i) => Number(i) + 6).join(' '));
  return OCTA + moved.join('\n') + '\n' + faces.join('\n') + '\n';
}

test('--pairs lists [a, b] with a < b, sorted; two crossing octahedra in one file meet only across', () => {
  const clean = JSON.parse(cli('check', tempFile('octa.obj', OCTA), '--json', '--pairs').stdout);
  expect(clean.selfIntersections).toBe(0);
  expect(clean.selfIntersectionPairs).toEqual([]);
  const both = tempFile('two.obj', twoOctahedra());
  const j = JSON.parse(cli('check', both, '--json', '--pairs').stdout);
  expect(Object.keys(j)).toEqual([...KEYS, 'selfIntersectionPairs']);
  expect(j.selfIntersections).toBeGreaterThan(0);
  expect(j.selfIntersectionPairs).toHaveLength(j.selfIntersections);
  const keys = j.selfIntersectionPairs.map(([a, b]: number[]) => {
    expect(Number.isInteger(a) && Number.isInteger(b) && a! >= 0 && a! < b! && b! < 16).toBe(true);
    return a! * 16 + b!;
  });
  expect([...keys].sort((x, y) => x - y)).toEqual(keys);
  // As in collide's spec: the first's +x side (triangles 0, 3, 4, 7) against the second's -x
  // side (its triangles 1, 2, 5, 6, ids 9, 10, 13, 14); never two of one octahedron.
  for (const [a, b] of j.selfIntersectionPairs) {
    expect([0, 3, 4, 7]).toContain(a);
    expect([9, 10, 13, 14]).toContain(b);
  }
  // The same count as collide finds between two copies.
  const octa = tempFile('o.obj', OCTA);
  expect(JSON.parse(cli('collide', octa, octa, '--translate-b', '1,0.25,0.1', '--json').stdout).pairs).toBe(j.selfIntersections);
  // Without --json, one line per pair.
  const human = cli('check', both, '--pairs');
  expect(human.stdout.trim().split('\n').filter((l) => /^\s+\d+\s+\d+$/.test(l))).toHaveLength(j.selfIntersections);
});

test('two triangles crossing: one pair; touching at a shared vertex only: none; a duplicate face: one', () => {
  const crossing = 'v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0.5 0.5 -1\nv 0.5 0.5 1\nv 1.5 -1 0.2\nf 1 2 3\nf 4 5 6\n';
  expect(JSON.parse(cli('check', tempFile('x.obj', crossing), '--json').stdout).selfIntersections).toBe(1);
  const fan = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 1\nv 0 -1 1\nf 1 2 3\nf 1 4 5\n';
  expect(JSON.parse(cli('check', tempFile('fan.obj', fan), '--json').stdout).selfIntersections).toBe(0);
  const dup = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n';
  const j = JSON.parse(cli('check', tempFile('dup.obj', dup), '--json', '--pairs').stdout);
  expect(j.selfIntersectionPairs).toEqual([[0, 1]]);
  expect(j.boundaryLoops).toBe(0);
  expect(j.inconsistentEdges).toBe(0);
});

test('--repeat N reports the best of N query times', () => {
  const r = cli('check', tempFile('octa.obj', OCTA), '--json', '--repeat', '5');
  expect(r.code).toBe(0);
  const j = JSON.parse(r.stdout);
  expect(j.ms).toBeGreaterThanOrEqual(0);
  expect(j.selfIntersections).toBe(0);
});

for (const [args, pattern] of [
  [['check'], /^meshscope: check takes one file \(see meshscope --help\)\n$/],
  [['check', 'a.obj', 'b.obj'], /^meshscope: check takes one file \(see meshscope --help\)\n$/],
  [['check', 'a.obj', '--repeat', '0'], /^meshscope: check: --repeat must be at least 1, got '0'\n$/],
  [['check', 'a.obj', '--repeat', 'x'], /^meshscope: check: --repeat needs a whole number, got 'x'\n$/],
  [['check', '/no/such/a.obj'], /^meshscope: cannot read '\/no\/such\/a\.obj': no such file\n$/],
  [['check', 'a.obj', '--bogus'], /^meshscope: unknown option '--bogus' \(see meshscope --help\)\n$/],
] as const) {
  test(`bad arguments: ${args.slice(1).join(' ') || '(none)'} → one line, exit 1`, () => {
    const r = cli(...args);
    expect(r.code).toBe(1);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(pattern);
  });
}

test('a bad file: the line, exit 1', () => {
  const r = cli('check', tempFile('bad.obj', 'v 0 0 0\nv 1 0 nan\nf 1 2 1\n'));
  expect(r.code).toBe(1);
  expect(r.stdout).toBe('');
  expect(r.stderr).toMatch(/^meshscope: bad\.obj: line 2: .*\n$/);
});

test('--help shows the check usage', () => {
  const r = cli('--help');
  expect(r.code).toBe(0);
  expect(r.stdout).toContain('meshscope check FILE [--json] [--pairs] [--repeat N]');
});
