// `meshscope batch` and `meshscope convert`: one JSON line per file (bad files are failed lines,
// not a crash), reruns skip complete outputs, shards split a folder with nothing left out or
// done twice, a per-file timeout, every written format read back with the same counts; and the
// Ray example (skipped, saying so, where `ray` is not installed).

import { expect, test } from '@playwright/test';
import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { torusObj } from './generate';
import { cli, cliAsync, repoRoot } from './shared';

interface Line {
  input: string;
  output: string | null;
  status: 'ok' | 'failed' | 'skipped';
  figures: Record<string, unknown> | null;
  error: string | null;
}

const lines = (stdout: string): Line[] => stdout.trim().split('\n').filter(Boolean).map((l) => JSON.parse(l) as Line);
const tmp = () => mkdtempSync(join(tmpdir(), 'meshscope-batch-'));
const formatFile = (f: string) => join(repoRoot, 'crate', 'tests', 'data', 'formats', f);

/** A folder of good models (OBJ, STL, PLY, GLB, one in a subfolder) and bad files. */
function folder(): { dir: string; good: number; bad: number } {
  const dir = tmp();
  writeFileSync(join(dir, 'torus.obj'), torusObj(24, 12));
  copyFileSync(formatFile('suzanne-meshlab.stl'), join(dir, 'suzanne.stl'));
  copyFileSync(formatFile('spider-meshlab.ply'), join(dir, 'spider.ply'));
  mkdirSync(join(dir, 'sub'));
  copyFileSync(formatFile('spot-trimesh.glb'), join(dir, 'sub', 'spot.glb'));
  writeFileSync(join(dir, 'bad.obj'), 'v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n');
  writeFileSync(join(dir, 'cut.stl'), Buffer.alloc(100, 7));
  writeFileSync(join(dir, 'notes.txt'), 'not a model');
  return { dir, good: 4, bad: 2 };
}

test('batch simplify over a folder with bad files: one line per file, bad ones failed, exit 0; a rerun skips every complete output', async () => {
  const { dir, good, bad } = folder();
  const out = join(tmp(), 'out');
  const r = cli('batch', 'simplify', dir, '-o', out, '--ratio', '0.5', '--jobs', '2');
  expect(r.code, r.stderr).toBe(0);
  const first = lines(r.stdout);
  expect(first).toHaveLength(good + bad);
  expect(first.filter((l) => l.status === 'ok')).toHaveLength(good);
  const failed = first.filter((l) => l.status === 'failed');
  expect(failed.map((l) => l.input.split('/').pop()).sort()).toEqual(['bad.obj', 'cut.stl']);
  expect(failed.find((l) => l.input.endsWith('bad.obj'))!.error).toMatch(/line 3/);
  for (const l of first.filter((x) => x.status === 'ok')) {
    expect(existsSync(l.output!)).toBe(true);
    expect(Number(l.figures!.trianglesOut)).toBeLessThan(Number(l.figures!.trianglesIn));
  }
  // Outputs mirror the folder and keep the input's format where the core writes it.
  expect(existsSync(join(out, 'sub', 'spot.glb'))).toBe(true);
  expect(existsSync(join(out, 'suzanne.stl'))).toBe(true);
  expect(readdirSync(out).some((n) => n.endsWith('.tmp'))).toBe(false);
  expect(r.stderr).toMatch(/4 ok, 2 failed, 0 skipped/);

  const again = lines(cli('batch', 'simplify', dir, '-o', out, '--ratio', '0.5', '--jobs', '2').stdout);
  expect(again.filter((l) => l.status === 'skipped')).toHaveLength(good);
  expect(again.filter((l) => l.status === 'failed')).toHaveLength(bad);
});

test('shards of a manifest split it: every file in exactly one shard', async () => {
  const { dir } = folder();
  const manifest = join(dir, 'list.txt');
  writeFileSync(manifest, '# the good ones\ntorus.obj\nsuzanne.stl\nspider.ply\nsub/spot.glb\nmissing.obj\n');
  const out = join(tmp(), 'out');
  const seen: string[] = [];
  for (let i = 0; i < 3; i++) {
    const r = cli('batch', 'stats', manifest, '-o', out, '--shard', `${i}/3`, '--jobs', '1');
    expect(r.code, r.stderr).toBe(0);
    seen.push(...lines(r.stdout).map((l) => l.input.split('/').pop()!));
  }
  expect(seen.sort()).toEqual(['missing.obj', 'spider.ply', 'spot.glb', 'suzanne.stl', 'torus.obj']);
  const json = JSON.stringify(['torus.obj', 'suzanne.stl']);
  writeFileSync(join(dir, 'list.json'), json);
  const r = cli('batch', 'bounds', join(dir, 'list.json'), '-o', join(tmp(), 'b'), '--levels', '2');
  expect(lines(r.stdout).map((l) => l.status)).toEqual(['ok', 'ok']);
  expect(cli('batch', 'stats', dir, '-o', out, '--shard', '3/3').code).toBe(1);
  expect(cli('batch', 'resize', dir, '-o', out).stderr).toMatch(/simplify\|check\|stats\|bounds/);
});

test('a file past --timeout is a failed line and the next file still runs', async () => {
  const dir = tmp();
  writeFileSync(join(dir, 'a-big.obj'), torusObj(300, 200));
  writeFileSync(join(dir, 'b-small.obj'), torusObj(8, 6));
  const r = cli('batch', 'stats', dir, '-o', join(tmp(), 'out'), '--timeout', '0.001', '--jobs', '1');
  expect(r.code, r.stderr).toBe(0);
  const l = lines(r.stdout);
  expect(l).toHaveLength(2);
  expect(l.find((x) => x.input.endsWith('a-big.obj'))).toMatchObject({ status: 'failed' });
  expect(l.find((x) => x.input.endsWith('a-big.obj'))!.error).toMatch(/timed out/);
});

test('batch check writes a defect report per file', async () => {
  const { dir } = folder();
  const r = cli('batch', 'check', dir, '-o', join(tmp(), 'out'));
  expect(r.code, r.stderr).toBe(0);
  const ok = lines(r.stdout).filter((l) => l.status === 'ok');
  expect(ok).toHaveLength(4);
  for (const l of ok) expect(l.figures).toHaveProperty('selfIntersections');
});

test('convert: every format read, every format written, read back with the same counts', async () => {
  // 40 CLI processes: about 0.5 s each on an idle machine, 2 s at load 15 (two at a time).
  test.setTimeout(120_000);
  const dir = tmp();
  const inputs = [formatFile('suzanne-meshlab.stl'), formatFile('spider-meshlab.ply'), formatFile('spot-trimesh.glb'), formatFile('car-trimesh.3mf')];
  type Counts = { triangles: number; vertices: number };
  const stats = async (file: string) => JSON.parse((await cliAsync('stats', file, '--json')).stdout) as Counts;
  // Every input's chain at once (the conversions of one input too), as many processes at a
  // time as there are cores: 36 of them one after another took most of this test's time.
  await Promise.all(
    inputs.map(async (input) => {
      const s = await stats(input);
      await Promise.all(
        ['obj', 'stl', 'ply', 'glb'].map(async (ext) => {
          const out = join(dir, `${input.split('/').pop()}.${ext}`);
          const r = await cliAsync('convert', input, '-o', out, '--json');
          expect(r.code, r.stderr).toBe(0);
          const back = await stats(out);
          expect(back.triangles, `${input} → ${ext}`).toBe(s.triangles);
          expect(back.vertices, `${input} → ${ext}`).toBe(s.vertices);
        }),
      );
    }),
  );
  const placed = join(dir, 'placed.stl');
  expect(cli('convert', formatFile('suzanne-meshlab.stl'), '-o', placed, '--placed', '--translate', '10,0,0').code).toBe(0);
  const b = JSON.parse(cli('stats', placed, '--json').stdout) as { bbox: { min: number[] } };
  expect(b.bbox.min[0]).toBeGreaterThan(5);
  expect(cli('convert', formatFile('suzanne-meshlab.stl'), '-o', join(dir, 'x.3mf')).stderr).toMatch(/-o must end in/);
});

test('the Ray example runs shards as Ray tasks (skipped when ray is not installed)', async () => {
  const python = process.env.MESHSCOPE_PYTHON ?? (existsSync('/work/venv/bin/python') ? '/work/venv/bin/python' : 'python3');
  const probe = spawnSync(python, ['-c', 'import ray'], { encoding: 'utf8' });
  test.skip(probe.status !== 0, `ray is not installed for ${python} (pip install ray; MESHSCOPE_PYTHON picks the interpreter)`);
  test.setTimeout(300_000);
  const { dir } = folder();
  const out = join(tmp(), 'out');
  const r = spawnSync(python, [join(repoRoot, 'examples', 'ray_batch.py'), 'stats', dir, out, '--shards', '3'], { encoding: 'utf8', timeout: 280_000 });
  expect(r.status, r.stderr).toBe(0);
  const l = lines(r.stdout);
  expect(l).toHaveLength(6);
  expect(l.filter((x) => x.status === 'ok')).toHaveLength(4);
});
