// The shared test models and the numbers PROVENANCE.md gives for them (from an independent
// script): tests compare what the app and CLI show against these, never against our own output.

import { expect } from '@playwright/test';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const repoRoot = fileURLToPath(new URL('..', import.meta.url));
export const modelsDir = process.env.MESHSCOPE_MODELS ?? join(repoRoot, '..', 'shared', 'models');
export const haveModels = existsSync(join(modelsDir, 'PROVENANCE.md'));

/** Model tests skip without ../shared/models on a developer's machine, but under CI=true its
 * absence fails them: a CI run must never pass by skipping what it is there to check. */
export const skipWithoutModels = (): [boolean, string] => {
  if (!haveModels && process.env.CI) throw new Error(`CI=true but the shared models are missing (${modelsDir})`);
  return [!haveModels, '../shared/models not present'];
};
export const modelPath = (file: string) => join(modelsDir, file);

export interface ProvenanceRow {
  vertices: number;
  triangles: number;
  closed: boolean;
}

/** The "Files" table: first cell a back-quoted name (maybe with a remark after it). */
export function provenance(): Map<string, ProvenanceRow> {
  const rows = new Map<string, ProvenanceRow>();
  for (const line of readFileSync(join(modelsDir, 'PROVENANCE.md'), 'utf8').split('\n')) {
    if (!line.startsWith('| `')) continue;
    const cells = line.replace(/^\||\|$/g, '').split(' | ').map((c) => c.trim());
    const name = cells[0]?.split('`')[1];
    if (!name?.endsWith('.obj') || cells.length < 14) continue;
    rows.set(name, { vertices: Number(cells[7]), triangles: Number(cells[9]), closed: cells[11]?.startsWith('closed') ?? false });
  }
  return rows;
}

export function triangles(file: string): number {
  const row = provenance().get(file);
  if (!row || !Number.isInteger(row.triangles)) throw new Error(`${file} missing from PROVENANCE.md`);
  return row.triangles;
}

/** Runs the CLI: exit code, stdout, stderr. */
export function cli(...args: string[]): { code: number | null; stdout: string; stderr: string } {
  const r = spawnSync(process.execPath, [join(repoRoot, 'cli', 'meshscope.mjs'), ...args], { encoding: 'utf8' });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

/** One `--json` object from the CLI, which must succeed without an error line. */
export function cliJson<T>(...args: string[]): T {
  const r = cli(...args, '--json');
  expect(r.stderr, 'no error').not.toMatch(/meshscope: (?!warning|note)/);
  expect(r.code).toBe(0);
  const lines = r.stdout.trim().split('\n');
  expect(lines, 'exactly one JSON line').toHaveLength(1);
  return JSON.parse(lines[0]!) as T;
}
