// meshscope collide A B [--translate-b x,y,z] [--rotate-b rx,ry,rz] [--scale-b s]
//                       [--method bvtt|classic] [--levels L] [--split varying|fixed] [--json] [--pairs] [--repeat N]
//
// B is scaled about its own origin, then rotated (degrees: rx about x, then ry about the fixed y,
// then rz about the fixed z: R = Rz·Ry·Rx, three.js Euler order 'ZYX'), then translated; A stays
// where its file puts it. `ms` is the query alone, `buildMs` both trees; with `--repeat N` the
// query runs N times in this process: `ms` is the fastest, `firstMs` the first.

import { basename } from 'node:path';
import { coreDefaults, fmt, guard, levelsOption, loadPlacedPair, parseArgs, placementOfB, POSE_SPEC, repeated, repeatOption, UsageError } from '../core.mjs';

export const usage =
  '  meshscope collide A B [--translate-b x,y,z] [--rotate-b rx,ry,rz] [--scale-b s]\n' +
  '            [--method bvtt|classic] [--levels L] [--split varying|fixed] [--json] [--pairs] [--repeat N]\n' +
  '                                  every intersecting triangle pair of A and B (B scaled, rotated in\n' +
  '                                  degrees R = Rz·Ry·Rx, then moved); --json prints\n' +
  '                                  {"pairs","ms"[,"firstMs"],"buildMs"[,"pairList"]} (ms: query only;\n' +
  '                                  with --repeat N, the fastest of N queries, firstMs the first)';

const SPEC = { ...POSE_SPEC, method: ['bvtt', 'classic'], levels: 'int', split: ['varying', 'fixed'], repeat: 'int', json: 'flag', pairs: 'flag' };

/** The collision method the flags ask for, with the core's defaults. */
export function methodOf(options, d, command) {
  const kind = options.method ?? d.collide.method.kind;
  if (kind !== 'classic' && (options.levels !== undefined || options.split !== undefined)) {
    throw new UsageError(`${command}: --levels and --split go with --method classic`);
  }
  if (kind !== 'classic') return { kind: 'bvtt' };
  return { kind: 'classic', levels: levelsOption(options.levels, d.collide.classicLevels, d.limits, command), split: options.split ?? d.collide.split };
}

export async function run(args) {
  const { options, positional } = parseArgs(args, SPEC, 'collide');
  if (positional.length !== 2) throw new UsageError('collide takes two files, A and B (see meshscope --help)');
  const placement = placementOfB(options, 'collide');
  const d = await coreDefaults();
  const method = methodOf(options, d, 'collide');
  const n = repeatOption(options.repeat, 'collide');

  const [fileA, fileB] = positional;
  const { core, ws, a, b } = await loadPlacedPair(fileA, fileB, placement);
  const runs = repeated(n, () => guard(core, 'collide', () => ws.collide(a, b, method)), (r) => r.ms);
  const r = runs.first;

  if (options.json) {
    const out = { pairs: r.count, ms: runs.ms };
    if (options.repeat !== undefined) out.firstMs = runs.firstMs;
    out.buildMs = r.buildMs;
    if (options.pairs) {
      const list = [];
      for (let i = 0; i < r.pairs.length; i += 2) list.push([r.pairs[i], r.pairs[i + 1]]);
      out.pairList = list;
    }
    process.stdout.write(JSON.stringify(out) + '\n');
    return;
  }
  const how = method.kind === 'bvtt' ? 'bvtt' : `classic, ${method.levels} levels, ${method.split} split`;
  const lines = [
    `${basename(fileA)} × ${basename(fileB)} (${how})`,
    `  ${'pairs'.padEnd(12)}${fmt(r.count)}`,
    `  ${'query'.padEnd(12)}${runs.ms.toFixed(2)} ms${n > 1 ? ` (fastest of ${n}; first ${runs.firstMs.toFixed(2)} ms)` : ''}`,
    `  ${'build'.padEnd(12)}${r.buildMs.toFixed(1)} ms (both trees)`,
  ];
  if (options.pairs) {
    lines.push('  triangle of A  triangle of B');
    for (let i = 0; i < r.pairs.length; i += 2) lines.push(`  ${String(r.pairs[i]).padStart(13)}  ${String(r.pairs[i + 1]).padStart(13)}`);
  }
  process.stdout.write(lines.join('\n') + '\n');
}
