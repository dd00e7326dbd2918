// `meshscope simplify`: the --json object, OUT read back by `meshscope stats`, the classic stage
// table, and bad arguments as one-line errors with exit code 1.

import { expect, test } from '@playwright/test';
import { existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { torusObj } from './generate';
import { cli, modelPath, skipWithoutModels, triangles } from './shared';

const dir = () => mkdtempSync(join(tmpdir(), 'meshscope-simplify-'));

/** A closed torus of 2·40·24 = 1,920 triangles, written to a temp file. */
function torusFile(): string {
  const path = join(dir(), 'torus.obj');
  writeFileSync(path, torusObj(40, 24));
  return path;
}

interface Json {
  trianglesIn: number;
  trianglesOut: number;
  error: { max: number; mean: number };
  ms: number;
  stages?: { pass: number; triangles: number; error: { max: number; mean: number }; folds: number }[];
}

function simplifyJson(...args: string[]): Json {
  const r = cli('simplify', ...args, '--json');
  expect(r.stderr).toBe('');
  expect(r.code).toBe(0);
  const lines = r.stdout.trim().split('\n');
  expect(lines).toHaveLength(1);
  return JSON.parse(lines[0]!) as Json;
}

function stats(file: string): { triangles: number; closed: boolean } {
  const r = cli('stats', file, '--json');
  expect(r.code).toBe(0);
  return JSON.parse(r.stdout);
}

test('--help lists simplify with its options', () => {
  const r = cli('--help');
  expect(r.code).toBe(0);
  expect(r.stdout).toContain('meshscope simplify IN -o OUT [--ratio R | --triangles N | --max-error E] [--method qem|classic] [--passes K] [--lock-border] [--json]');
});

test('--json prints one object with the documented keys; OUT is an OBJ that stats reads back with the same count', () => {
  const input = torusFile();
  const out = join(dir(), 'out.obj');
  const j = simplifyJson(input, '-o', out, '--ratio', '0.25');
  expect(Object.keys(j)).toEqual(['trianglesIn', 'trianglesOut', 'error', 'ms']);
  expect(Object.keys(j.error)).toEqual(['max', 'mean']);
  expect(j.trianglesIn).toBe(1920);
  expect(Math.abs(j.trianglesOut - 480)).toBeLessThanOrEqual(5);
  expect(j.error.max).toBeGreaterThan(0);
  expect(j.error.max).toBeLessThan(0.05);
  expect(j.error.mean).toBeGreaterThan(0);
  expect(j.error.mean).toBeLessThan(j.error.max);
  expect(j.ms).toBeGreaterThanOrEqual(0);
  expect(existsSync(out)).toBe(true);
  const s = stats(out);
  expect(s.triangles).toBe(j.trianglesOut);
  expect(s.closed).toBe(true);
});

test('--triangles and --max-error targets; --lock-border; a target at the input changes nothing', () => {
  const input = torusFile();
  const out = join(dir(), 'out.obj');
  const byCount = simplifyJson(input, '-o', out, '--triangles', '300');
  expect(Math.abs(byCount.trianglesOut - 300)).toBeLessThanOrEqual(3);
  expect(stats(out).triangles).toBe(byCount.trianglesOut);
  const tight = simplifyJson(input, '-o', out, '--max-error', '0.0005');
  const loose = simplifyJson(input, '-o', out, '--max-error', '0.01');
  expect(loose.trianglesOut).toBeLessThan(tight.trianglesOut);
  expect(tight.trianglesOut).toBeLessThan(1920);
  const locked = simplifyJson(input, '-o', out, '--ratio', '0.5', '--lock-border');
  expect(Math.abs(locked.trianglesOut - 960)).toBeLessThanOrEqual(10);
  // A target at the input returns it unchanged and says why on stderr (stdout stays one object).
  const r = cli('simplify', input, '-o', out, '--ratio', '1', '--json');
  expect(r.code).toBe(0);
  expect(r.stderr).toBe('meshscope: note: torus.obj: stopped at 1,920 triangles: the target is at or above the input: nothing to do\n');
  const same = JSON.parse(r.stdout) as Json;
  expect(same.trianglesOut).toBe(1920);
  expect(same.error.max).toBeLessThan(1e-6);
});

test('classic --passes K: K stages with falling counts, each with its error and folds; OUT has the last count', () => {
  const input = torusFile();
  const out = join(dir(), 'classic.obj');
  const j = simplifyJson(input, '-o', out, '--method', 'classic', '--passes', '3');
  expect(Object.keys(j)).toEqual(['trianglesIn', 'trianglesOut', 'error', 'ms', 'stages']);
  expect(j.stages).toHaveLength(3);
  let last = j.trianglesIn;
  for (const [k, s] of j.stages!.entries()) {
    expect(Object.keys(s)).toEqual(['pass', 'triangles', 'error', 'folds']);
    expect(s.pass).toBe(k + 1);
    expect(s.triangles).toBeLessThan(last);
    expect(s.error.max).toBeGreaterThan(0);
    expect(Number.isInteger(s.folds) && s.folds >= 0).toBe(true);
    last = s.triangles;
  }
  expect(j.stages![2]!.triangles).toBe(j.trianglesOut);
  expect(j.stages![2]!.error).toEqual(j.error);
  expect(stats(out).triangles).toBe(j.trianglesOut);
  // Human output prints the same table.
  const human = cli('simplify', input, '-o', out, '--method', 'classic', '--passes', '3');
  expect(human.code).toBe(0);
  expect(human.stdout).toMatch(new RegExp(`^\\s+3\\s+${j.trianglesOut.toLocaleString('en-US')}\\s`, 'm'));
});

test('classic without --passes runs passes until the target', () => {
  const input = torusFile();
  const j = simplifyJson(input, '-o', join(dir(), 'c.obj'), '--method', 'classic', '--ratio', '0.2');
  const stages = j.stages!;
  expect(stages.length).toBeGreaterThanOrEqual(2);
  expect(j.trianglesOut).toBeLessThanOrEqual(0.2 * 1920);
  expect(stages.at(-2)!.triangles).toBeGreaterThan(0.2 * 1920);
});

test('armadillo.obj: classic passes as in the 2012 report; qem 10% within 1% of the target', () => {
  test.skip(...skipWithoutModels());
  const n = triangles('armadillo.obj');
  const out = join(dir(), 'a.obj');
  const c = simplifyJson(modelPath('armadillo.obj'), '-o', out, '--method', 'classic', '--passes', '5');
  const shares = c.stages!.map((s) => s.triangles / n);
  // 2012, on a 14,272-triangle armadillo: 66% → 43% → 29% → 19% → 13%.
  for (const [k, want] of [0.66, 0.43, 0.29, 0.19, 0.13].entries()) expect(Math.abs(shares[k]! - want)).toBeLessThan(0.05);
  const q = simplifyJson(modelPath('armadillo.obj'), '-o', out, '--ratio', '0.1');
  expect(Math.abs(q.trianglesOut - 0.1 * n)).toBeLessThanOrEqual(0.01 * 0.1 * n);
  expect(stats(out).triangles).toBe(q.trianglesOut);
  expect(q.error.max).toBeLessThan(c.error.max);
});

for (const [label, args, pattern] of [
  ['no -o', ['IN', '--ratio', '0.5'], /-o OUT is required/],
  ['-o without a name', ['IN', '--ratio', '0.5', '-o'], /-o needs a file name/],
  ['no target', ['IN', '-o', 'OUT'], /give a target/],
  ['ratio above 1', ['IN', '-o', 'OUT', '--ratio', '1.5'], /--ratio must be between 0 and 1, got '1.5'/],
  ['ratio not a number', ['IN', '-o', 'OUT', '--ratio', 'half'], /--ratio needs a number, got 'half'/],
  ['negative triangles', ['IN', '-o', 'OUT', '--triangles', '-3'], /--triangles needs a whole number, got '-3'/],
  ['unknown method', ['IN', '-o', 'OUT', '--ratio', '0.5', '--method', 'fast'], /--method must be one of qem\|classic, got 'fast'/],
  ['passes with qem', ['IN', '-o', 'OUT', '--passes', '2'], /--passes needs --method classic/],
  ['zero passes', ['IN', '-o', 'OUT', '--method', 'classic', '--passes', '0'], /--passes must be at least 1/],
  ['max error with classic', ['IN', '-o', 'OUT', '--method', 'classic', '--max-error', '0.01'], /--max-error applies to --method qem only/],
  ['unknown option', ['IN', '-o', 'OUT', '--ratio', '0.5', '--fast'], /unknown option '--fast'/],
  ['two inputs', ['IN', 'IN', '-o', 'OUT', '--ratio', '0.5'], /simplify takes one input FILE/],
  ['missing input', ['/no/such/file.obj', '-o', 'OUT', '--ratio', '0.5'], /cannot read '\/no\/such\/file\.obj': no such file/],
  ['unwritable output', ['IN', '-o', '/no/such/dir/out.obj', '--ratio', '0.5'], /cannot write '\/no\/such\/dir\/out\.obj'/],
] as const) {
  test(`bad arguments are one line and exit 1: ${label}`, () => {
    const input = torusFile();
    const out = join(dir(), 'out.obj');
    const r = cli('simplify', ...args.map((a) => (a === 'IN' ? input : a === 'OUT' ? out : a)));
    expect(r.code).toBe(1);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(/^meshscope: [^\n]+\n$/);
    expect(r.stderr).toMatch(pattern);
    expect(existsSync(out)).toBe(false);
  });
}

test('prune reaches the core: small far-away specks go by default and stay with --no-prune (issue 13)', () => {
  // The torus and eight tetrahedra 0.01 across, 5–10 units away: far below the error of a 25% run.
  let text = torusObj(40, 24);
  const base = text.split('\n').filter((l) => l.startsWith('v ')).length;
  for (let k = 0; k < 8; k++) {
    const [x, y, z] = [6 + k, 5, (k % 3) * 2];
    text += `\nv ${x} ${y} ${z}\nv ${x + 0.01} ${y} ${z}\nv ${x} ${y + 0.01} ${z}\nv ${x} ${y} ${z + 0.01}\n`;
    const v = base + 4 * k;
    text += `f ${v + 1} ${v + 3} ${v + 2}\nf ${v + 1} ${v + 2} ${v + 4}\nf ${v + 1} ${v + 4} ${v + 3}\nf ${v + 2} ${v + 3} ${v + 4}\n`;
  }
  const input = join(dir(), 'specks.obj');
  writeFileSync(input, text);
  const pruned = simplifyJson(input, '-o', join(dir(), 'a.obj'), '--ratio', '0.25') as Json & { pruned?: { parts: number; triangles: number } };
  expect(pruned.pruned).toEqual({ parts: 8, triangles: 32 });
  const kept = simplifyJson(input, '-o', join(dir(), 'b.obj'), '--ratio', '0.25', '--no-prune') as Json & { pruned?: unknown };
  expect(kept.pruned).toBeUndefined();
  expect(pruned.trianglesIn).toBe(1952);
  // The specks' triangles went to the torus: the same count either way. The report's error is
  // to the original, specks included: a removed speck is error as far as it is from the rest.
  expect(Math.abs(pruned.trianglesOut - kept.trianglesOut)).toBeLessThanOrEqual(5);
  expect(pruned.error.max).toBeGreaterThan(10 * kept.error.max);
  const human = cli('simplify', input, '-o', join(dir(), 'c.obj'), '--ratio', '0.25');
  expect(human.stdout).toContain('pruned      8 small disconnected parts (32 triangles)');
});
