// meshscope experiments A B [--translate-b x,y,z] [--rotate-b rx,ry,rz] [--scale-b s]
//                           [--method bvtt|classic] [--levels L] [--split varying|fixed] [--max-levels L] [--json]
//
// The 2012 report's collision experiments, run by the core (the collide panel and
// bench/experiments.mjs call the same two functions): query time vs tree levels 0…L (classic
// fixed and varying beside bvtt), and the pair at levels of detail (qem 100/50/10%) × N copies
// side by side (1, 5, 10). B is placed as `meshscope collide` places it.

import { basename } from 'node:path';
import { coreDefaults, fmt, guard, levelsOption, loadPlacedPair, parseArgs, placementOfB, POSE_SPEC, UsageError } from '../core.mjs';
import { methodOf } from './collide.mjs';

export const usage =
  '  meshscope experiments A B [--translate-b x,y,z] [--rotate-b rx,ry,rz] [--scale-b s]\n' +
  '            [--method bvtt|classic] [--levels L] [--split varying|fixed] [--max-levels L] [--json]\n' +
  '                                  the 2012 collision experiments on A and B: query ms vs levels 0…L\n' +
  '                                  (classic fixed, varying, bvtt) and LoD 0/1/2 × N = 1, 5, 10 copies;\n' +
  '                                  --json prints {"levels","lod"} (the core\'s rows)';

const SPEC = { ...POSE_SPEC, method: ['bvtt', 'classic'], levels: 'int', split: ['varying', 'fixed'], 'max-levels': 'int', json: 'flag' };

const ms = (x) => (x === null ? 'skipped' : x < 10 ? x.toFixed(2) : x.toFixed(1));

export async function run(args) {
  const { options, positional } = parseArgs(args, SPEC, 'experiments');
  if (positional.length !== 2) throw new UsageError('experiments takes two files, A and B (see meshscope --help)');
  const placement = placementOfB(options, 'experiments');
  const d = await coreDefaults();
  const method = methodOf(options, d, 'experiments');
  const maxLevels = levelsOption(options['max-levels'], d.experiments.maxLevels, d.limits, 'experiments');

  const [fileA, fileB] = positional;
  const { core, ws, a, b } = await loadPlacedPair(fileA, fileB, placement);
  const levels = guard(core, 'experiments', () => ws.collideLevels(a, b, { maxLevels }));
  const lod = guard(core, 'experiments', () => ws.experiments(a, b, { method }));

  if (options.json) {
    process.stdout.write(JSON.stringify({ levels: levels.rows, lod: lod.rows }) + '\n');
    return;
  }
  const bvtt = levels.rows[0];
  const by = (split, l) => levels.rows.find((r) => r.split === split && r.levels === l);
  const lines = [`${basename(fileA)} × ${basename(fileB)}: query ms by levels (bvtt ${ms(bvtt.ms)} ms, ${fmt(bvtt.count)} pairs)`, '  level   fixed  varying'];
  for (let l = 0; l <= maxLevels; l++) lines.push(`  ${String(l).padStart(5)} ${ms(by('fixed', l).ms).padStart(7)} ${ms(by('varying', l).ms).padStart(8)}`);
  const how = method.kind === 'bvtt' ? 'bvtt' : `classic, ${method.levels} levels, ${method.split}`;
  lines.push('', `LoD × N (${how}; copies ${fmt(lod.step)} units apart): triangle pairs · query ms of all N pairs`);
  lines.push(`  LoD  triangles (A + B)  ${lod.rows[0].cells.map((c) => `${c.copies}N`.padStart(16)).join('')}`);
  for (const r of lod.rows) {
    const cells = r.cells.map((c) => `${fmt(c.pairs)} · ${ms(c.ms)}`.padStart(16)).join('');
    lines.push(`  ${String(r.lod).padStart(3)}  ${`${fmt(r.trianglesA)} + ${fmt(r.trianglesB)}`.padStart(17)}  ${cells}`);
  }
  process.stdout.write(lines.join('\n') + '\n');
}
