// `meshscope collide`: the reference scenes' pair counts, the --pairs list, the JSON shape, and
// one-line errors with exit code 1.

import { expect, test } from '@playwright/test';
import { join } from 'node:path';
import { cli, tempFile, modelPath, skipWithoutModels } from './shared';

/** A closed octahedron of radius 1 about the origin. */
const OCTA = 'v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n' +
  'f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n';

test.describe('reference scenes', () => {
  test.skip(...skipWithoutModels());

  test('armadillo × car (car ×0.02, moved 0,-0.3,0): 1,220 pairs, by bvtt and by classic', () => {
    const base = [modelPath('armadillo.obj'), modelPath('car.obj'), '--scale-b', '0.02', '--translate-b', '0,-0.3,0', '--json'];
    const r = cli('collide', ...base);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    expect(r.stdout.trim().split('\n')).toHaveLength(1);
    const j = JSON.parse(r.stdout);
    expect(Object.keys(j)).toEqual(['pairs', 'ms', 'buildMs']);
    expect(j.pairs).toBe(1220);
    expect(j.ms).toBeGreaterThan(0);
    expect(j.buildMs).toBeGreaterThan(0);
    for (const split of ['fixed', 'varying']) {
      const c = cli('collide', ...base, '--method', 'classic', '--levels', '7', '--split', split);
      expect(c.code).toBe(0);
      expect(JSON.parse(c.stdout).pairs).toBe(1220);
    }
  });

  test('armadillo-100k × bunny (bunny ×400, moved 0,20,0): 2,548 pairs', () => {
    const r = cli('collide', modelPath('armadillo-100k.obj'), modelPath('stanford-bunny.obj'), '--scale-b', '400', '--translate-b', '0,20,0', '--json');
    expect(r.code).toBe(0);
    expect(JSON.parse(r.stdout).pairs).toBe(2548);
  });

  test('the car moved away: 0 pairs; human output names the count', () => {
    const r = cli('collide', modelPath('armadillo.obj'), modelPath('car.obj'), '--scale-b', '0.02', '--translate-b', '5,-0.3,0');
    expect(r.code).toBe(0);
    expect(r.stdout).toMatch(/pairs\s+0\n/);
  });
});

test('--pairs lists [a, b] triangle ids, sorted, and the count matches', () => {
  const a = tempFile('a.obj', OCTA);
  const r = cli('collide', a, a, '--translate-b', '1,0.25,0.1', '--json', '--pairs');
  expect(r.code).toBe(0);
  const j = JSON.parse(r.stdout);
  expect(Object.keys(j)).toEqual(['pairs', 'ms', 'buildMs', 'pairList']);
  expect(j.pairs).toBeGreaterThan(0);
  expect(j.pairList).toHaveLength(j.pairs);
  for (const p of j.pairList) {
    expect(p).toHaveLength(2);
    expect(Number.isInteger(p[0]) && p[0] >= 0 && p[0] < 8).toBe(true);
    expect(Number.isInteger(p[1]) && p[1] >= 0 && p[1] < 8).toBe(true);
  }
  const keys = j.pairList.map((p: number[]) => p[0]! * 8 + p[1]!);
  expect([...keys].sort((x, y) => x - y)).toEqual(keys);
  expect(new Set(keys).size).toBe(keys.length);
  // B shifted by +1 in x only meets A on A's +x side (vertex 1 = (1,0,0): triangles 0, 3, 4, 7)
  // and only with B's -x side (vertex 2: triangles 1, 2, 5, 6).
  for (const p of j.pairList) {
    expect([0, 3, 4, 7]).toContain(p[0]);
    expect([1, 2, 5, 6]).toContain(p[1]);
  }
  // Without --json, --pairs prints one line per pair.
  const human = cli('collide', a, a, '--translate-b', '1,0.25,0.1', '--pairs');
  expect(human.stdout.trim().split('\n').filter((l) => /^\s+\d+\s+\d+$/.test(l))).toHaveLength(j.pairs);
  // Far apart: none; rotated by 45° about z and scaled, still a defined answer.
  expect(JSON.parse(cli('collide', a, a, '--translate-b', '3,0,0', '--json').stdout).pairs).toBe(0);
  const rot = cli('collide', a, a, '--rotate-b', '0,0,45', '--scale-b', '0.5', '--json');
  expect(rot.code).toBe(0);
  expect(JSON.parse(rot.stdout).pairs).toBe(0);
});

test('--rotate-b is R = Rz·Ry·Rx in degrees: a thin slab turned upright meets a thin post', () => {
  // A: a 2×2 square in the xz plane (y = 0). B: the same square rotated 90° about x stands in
  // the xy plane and crosses A along the x axis; rotated 90° about y it stays flat (coplanar).
  const sq = tempFile('sq.obj', 'v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 2 3\nf 1 3 4\n');
  const up = JSON.parse(cli('collide', sq, sq, '--rotate-b', '90,0,0', '--translate-b', '0,0.5,0', '--json').stdout);
  expect(up.pairs).toBeGreaterThan(0);
  const flat = JSON.parse(cli('collide', sq, sq, '--rotate-b', '0,90,0', '--translate-b', '0,0.5,0', '--json').stdout);
  expect(flat.pairs).toBe(0);
});

test('the rotation order: rx first, then ry about the fixed y (R = Rz·Ry·Rx)', () => {
  // B: a needle along +x. Rx(90°) leaves it on x, then Ry(90°) turns x onto -z, so it pierces a
  // small square at z = -1.5; the other order (Rx·Ry) would point it along +y and miss.
  const needle = tempFile('needle.obj', 'v 0 0 0\nv 2 0 0\nv 2 0.001 0\nf 1 2 3\n');
  const target = tempFile('target.obj', 'v -0.1 -0.1 -1.5\nv 0.1 -0.1 -1.5\nv 0.1 0.1 -1.5\nv -0.1 0.1 -1.5\nf 1 2 3\nf 1 3 4\n');
  const hit = JSON.parse(cli('collide', target, needle, '--rotate-b', '90,90,0', '--json').stdout);
  expect(hit.pairs).toBeGreaterThan(0);
  const none = JSON.parse(cli('collide', target, needle, '--rotate-b', '0,0,90', '--json').stdout);
  expect(none.pairs).toBe(0);
});

for (const [args, pattern] of [
  [['collide', 'x.obj'], /^meshscope: collide takes two files, A and B \(see meshscope --help\)\n$/],
  [['collide', 'A.obj', 'B.obj', '--method', 'fast'], /^meshscope: collide: --method must be one of bvtt\|classic, got 'fast'\n$/],
  [['collide', 'A.obj', 'B.obj', '--translate-b', '1,2'], /^meshscope: collide: --translate-b needs x,y,z, got '1,2'\n$/],
  [['collide', 'A.obj', 'B.obj', '--scale-b', '-2'], /^meshscope: collide: --scale-b must be above 0, got '-2'\n$/],
  [['collide', 'A.obj', 'B.obj', '--method', 'classic', '--levels', '13'], /^meshscope: collide: --levels must be 0 to 12, got '13'\n$/],
  [['collide', 'A.obj', 'B.obj', '--levels', '3'], /^meshscope: collide: --levels and --split go with --method classic\n$/],
  [['collide', '/no/such/a.obj', '/no/such/b.obj'], /^meshscope: cannot read '\/no\/such\/a\.obj': no such file\n$/],
  [['collide', 'A.obj', 'B.obj', '--bogus'], /^meshscope: unknown option '--bogus' \(see meshscope --help\)\n$/],
] as const) {
  test(`bad arguments: ${args.slice(1).join(' ')} → one line, exit 1`, () => {
    const r = cli(...args);
    expect(r.code).toBe(1);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(pattern);
  });
}

test('--help shows the collide usage', () => {
  const r = cli('--help');
  expect(r.code).toBe(0);
  expect(r.stdout).toContain('meshscope collide A B [--translate-b x,y,z] [--rotate-b rx,ry,rz] [--scale-b s]');
  expect(r.stdout).toContain('[--method bvtt|classic] [--levels L] [--split varying|fixed] [--json] [--pairs]');
});
