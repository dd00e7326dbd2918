// `meshscope bounds`: the box and sphere hierarchies per level, the two spheres and the volumes,
// checked against closed forms (a cube) and PROVENANCE.md's independent volumes.

import { expect, test } from '@playwright/test';
import { join } from 'node:path';
import { cli, tempFile, modelPath, skipWithoutModels } from './shared';

interface Level {
  level: number;
  boxes: number;
  coverage: number | null;
  sphereCoverage: number | null;
}
interface Bounds {
  levels: Level[];
  sphere: { ritter: { center: number[]; radius: number }; exact: { center: number[]; radius: number } };
  volume: { exact: number | null; sampled: number; step: number };
}

function bounds(...args: string[]): Bounds {
  const r = cli('bounds', ...args, '--json');
  expect(r.stderr, 'no error').not.toMatch(/meshscope: (?!warning)/);
  expect(r.code).toBe(0);
  const lines = r.stdout.trim().split('\n');
  expect(lines, 'exactly one JSON line').toHaveLength(1);
  return JSON.parse(lines[0]!) as Bounds;
}

// Side 2, closed, outward quads.
const CUBE =
  'v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 2\n' +
  'f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n';

test('--help lists bounds', () => {
  const r = cli('--help');
  expect(r.code).toBe(0);
  expect(r.stdout).toContain('meshscope bounds FILE [--levels L] [--split varying|fixed]');
});

test('a cube: documented keys, one entry per level, closed-form numbers', () => {
  const b = bounds(tempFile('cube.obj', CUBE), '--levels', '3', '--step', '0.25');
  expect(Object.keys(b)).toEqual(['levels', 'sphere', 'volume']);
  expect(Object.keys(b.sphere)).toEqual(['ritter', 'exact']);
  expect(Object.keys(b.sphere.exact)).toEqual(['center', 'radius']);
  expect(Object.keys(b.volume)).toEqual(['exact', 'sampled', 'step']);
  expect(b.levels.map((l) => l.level)).toEqual([0, 1, 2, 3]);
  for (const l of b.levels) {
    expect(Object.keys(l)).toEqual(['level', 'boxes', 'coverage', 'sphereCoverage']);
    // The cells of a cube cut in halves x, y, z: all non-empty, tiling it exactly.
    expect(l.boxes).toBe(2 ** l.level);
    expect(l.coverage).toBeCloseTo(1, 12);
  }
  // Half the diagonal, at the centre.
  expect(b.sphere.exact.radius).toBeCloseTo(Math.sqrt(3), 9);
  expect(b.sphere.ritter.radius).toBeCloseTo(Math.sqrt(3), 9);
  b.sphere.exact.center.forEach((c) => expect(c).toBeCloseTo(1, 9));
  // The level-0 sphere's union volume is that ball: 4/3 π √3³ over the cube's 8, within the grid's error.
  const ball = ((4 / 3) * Math.PI * Math.sqrt(3) ** 3) / 8;
  expect(Math.abs(b.levels[0]!.sphereCoverage! / ball - 1)).toBeLessThan(0.02);
  expect(b.volume).toEqual({ exact: 8, sampled: 8, step: 0.25 });
});

test('an open surface: exact volume null, a parity warning, coverage from the sampled volume', () => {
  const open = CUBE.replace('f 5 6 7 8\n', '');
  const r = cli('bounds', tempFile('open.obj', open), '--levels', '2', '--json');
  expect(r.code).toBe(0);
  expect(r.stderr).toMatch(/warning: open\.obj: open surface .*parity/);
  const b = JSON.parse(r.stdout) as Bounds;
  expect(b.volume.exact).toBeNull();
  expect(typeof b.volume.sampled).toBe('number');
  expect(b.levels).toHaveLength(3);
  const human = cli('bounds', tempFile('open.obj', open), '--levels', '2');
  expect(human.stdout).toMatch(/exact volume\s+none \(open surface/);
  expect(human.stdout).toMatch(/coverage is relative to the sampled volume/);
});

test.describe('shared models', () => {
  test.skip(...skipWithoutModels());

  test('armadillo: exact volume as PROVENANCE.md, sampled within 1% at a fine step, 13 levels by default', () => {
    const side = 0.639108 + 0.862502; // PROVENANCE bbox: the longest side is y
    const fine = bounds(modelPath('armadillo.obj'), '--step', String(side / 256));
    expect(fine.levels).toHaveLength(13);
    expect(fine.levels.map((l) => l.level)).toEqual([...Array(13).keys()]);
    expect(Math.abs(fine.volume.exact! - 0.232378)).toBeLessThan(5e-7);
    expect(Math.abs(fine.volume.sampled / 0.232378 - 1)).toBeLessThan(0.01);
    expect(fine.volume.step).toBeCloseTo(side / 256, 9);
    // A coarse grid is further off than the fine one (the chart's point).
    const coarse = bounds(modelPath('armadillo.obj'), '--levels', '0', '--step', String(side / 12));
    expect(Math.abs(coarse.volume.sampled / 0.232378 - 1)).toBeGreaterThan(Math.abs(fine.volume.sampled / 0.232378 - 1));
    expect(coarse.levels).toHaveLength(1);
    // Levels: at most 2^k non-empty boxes, one box at the root, shrunk boxes covering less and less.
    expect(fine.levels[0]!.boxes).toBe(1);
    for (const l of fine.levels) {
      expect(l.boxes).toBeGreaterThan(0);
      expect(l.boxes).toBeLessThanOrEqual(2 ** l.level);
      expect(l.coverage).toBeGreaterThan(0);
      expect(l.sphereCoverage).toBeGreaterThan(0);
    }
    for (let k = 1; k < fine.levels.length; k++) expect(fine.levels[k]!.coverage!).toBeLessThanOrEqual(fine.levels[k - 1]!.coverage!);
    // The root box over the exact volume: the bbox's volume / 0.232378.
    const bbox = (0.606716 + 0.654228) * (0.639108 + 0.862502) * (0.580639 + 0.565997);
    expect(fine.levels[0]!.coverage!).toBeCloseTo(bbox / 0.232378, 3);
    // The exact sphere is never larger than Ritter's.
    expect(fine.sphere.exact.radius).toBeLessThanOrEqual(fine.sphere.ritter.radius);
    expect(fine.sphere.exact.radius).toBeGreaterThan(side / 2 - 1e-6);
  });

  test('car: eight closed parts, exact volume 25200.9, --split changes the boxes', () => {
    const v = bounds(modelPath('car.obj'), '--levels', '6');
    expect(v.levels).toHaveLength(7);
    expect(Math.abs(v.volume.exact! / 25200.9 - 1)).toBeLessThan(5e-6);
    const f = bounds(modelPath('car.obj'), '--levels', '6', '--split', 'fixed');
    // Level 1 is cut at the middle of x either way (x is the car's longest side); deeper levels differ.
    expect(f.levels[1]).toEqual(v.levels[1]);
    expect(f.levels.slice(2).map((l) => l.coverage)).not.toEqual(v.levels.slice(2).map((l) => l.coverage));
    // The sphere hierarchy does not depend on the box split rule.
    expect(f.levels.map((l) => l.sphereCoverage)).toEqual(v.levels.map((l) => l.sphereCoverage));
  });
});

for (const [args, pattern] of [
  [['bounds'], /bounds takes one FILE/],
  [['bounds', '/no/such/file.obj'], /cannot read '\/no\/such\/file\.obj': no such file/],
  [['bounds', 'x.obj', '--levels', '13'], /--levels must be 0 to 12/],
  [['bounds', 'x.obj', '--levels', 'many'], /--levels needs a whole number, got 'many'/],
  [['bounds', 'x.obj', '--split', 'diagonal'], /--split must be one of varying\|fixed, got 'diagonal'/],
  [['bounds', 'x.obj', '--step', '0'], /--step needs a positive number/],
  [['bounds', 'x.obj', '--step', '-1'], /--step needs a positive number/],
  [['bounds', 'x.obj', '--step'], /--step needs a value/],
  [['bounds', 'x.obj', '--frobnicate'], /unknown option '--frobnicate'/],
] as const) {
  test(`usage error: meshscope ${args.join(' ')}`, () => {
    const r = cli(...args);
    expect(r.code).toBe(1);
    expect(r.stderr).toMatch(pattern);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stdout).toBe('');
  });
}

test('a step too fine for the grid is one line from the core, exit 1', () => {
  const r = cli('bounds', tempFile('cube.obj', CUBE), '--levels', '0', '--step', '1e-5');
  expect(r.code).toBe(1);
  expect(r.stderr).toMatch(/^meshscope: cube\.obj: sampling step 0\.00001 .*\n$/);
  expect(r.stdout).toBe('');
});
