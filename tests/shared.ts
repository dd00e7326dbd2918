// The shared test models and the numbers PROVENANCE.md gives for them (from an independent
// script): tests compare what the app and CLI show against these, never against our own output.

import { expect } from '@playwright/test';
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism, tmpdir } from 'node:os';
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

type CliRun = { code: number | null; stdout: string; stderr: string };

/** Runs the CLI: exit code, stdout, stderr. */
export function cli(...args: string[]): CliRun {
  const r = spawnSync(process.execPath, [join(repoRoot, 'cli', 'meshscope.mjs'), ...args], { encoding: 'utf8' });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

/** `cli` without blocking: independent runs go side by side, one per core (each is mostly
 * Node's start and the WASM compile; more at once only queue on a loaded machine). */
export async function cliAsync(...args: string[]): Promise<CliRun> {
  while (running >= slots) await new Promise<void>((r) => waiting.push(r));
  running++;
  try {
    return await spawned(args);
  } finally {
    running--;
    waiting.shift()?.();
  }
}

const slots = Math.max(1, availableParallelism());
let running = 0;
const waiting: (() => void)[] = [];

function spawned(args: string[]): Promise<CliRun> {
  return new Promise((resolve, reject) => {
    const p = spawn(process.execPath, [join(repoRoot, 'cli', 'meshscope.mjs'), ...args]);
    let stdout = '';
    let stderr = '';
    p.stdout.on('data', (d: Buffer) => (stdout += d.toString()));
    p.stderr.on('data', (d: Buffer) => (stderr += d.toString()));
    p.on('error', reject);
    p.on('close', (code) => resolve({ code, stdout, stderr }));
  });
}

/** `content` in a file of that name, in a fresh temporary directory. */
export function tempFile(name: string, content: string | Buffer): string {
  const path = join(mkdtempSync(join(tmpdir(), 'meshscope-')), name);
  writeFileSync(path, content);
  return path;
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
