// What the two-build A/B benches (build-ab, query-ab) share: their command line (two glue
// directories, rounds, one of scenes.mjs), this thread's CPU clock, and the summary of a sample.

import { readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { SCENES } from './scenes.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = process.env.MESHSCOPE_MODELS ?? join(root, '..', 'shared', 'models');

/** `node bench/NAME DIR_A DIR_B [ROUNDS] [SCENE] …`: both glue directories, the rounds and the
 * scene with its files' bytes; prints the usage and exits when a directory or the scene is missing. */
export function abArgs(name, defaultRounds, extraUsage = '') {
  const [dirA, dirB] = process.argv.slice(2, 4).map((d) => resolve(d ?? ''));
  const scene = SCENES[Number(process.argv[5] ?? 0)];
  if (!process.argv[3] || !scene) {
    console.log(`usage: node bench/${name} DIR_A DIR_B [ROUNDS] [SCENE 0|1]${extraUsage}`);
    process.exit(1);
  }
  const bytes = [scene.a, scene.b].map((f) => readFileSync(join(models, f)));
  return { dirA, dirB, rounds: Number(process.argv[4] ?? defaultRounds), scene, bytes };
}

/** A fresh workspace holding the scene, B placed: `{ ws, a, b }` (entry ids). */
export function openScene(core, { scene, bytes }) {
  const ws = new core.Workspace();
  const a = ws.loadObj(scene.a, bytes[0]).id;
  const b = ws.loadObj(scene.b, bytes[1]).id;
  ws.update(b, { placement: { position: scene.move, rotation: [0, 0, 0], scale: scene.scale } });
  return { ws, a, b };
}

/** This thread's CPU time, ms (it moves in scheduler ticks: only means over many runs mean anything). */
export const threadMs = () => Number(readFileSync('/proc/thread-self/schedstat', 'utf8').split(' ')[0]) / 1e6;

/** FNV-1a of a pair list, to see two builds find the same set. */
export function pairHash(pairs) {
  let hash = 2166136261;
  for (const v of pairs) hash = Math.imul(hash ^ v, 16777619) >>> 0;
  return hash;
}

export function summary(v) {
  const x = [...v].sort((p, q) => p - q);
  return { min: x[0], p10: x[Math.floor(x.length / 10)], median: x[x.length >> 1], mean: v.reduce((p, q) => p + q, 0) / v.length };
}
