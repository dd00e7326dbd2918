// meshscope collide A B [--translate-b x,y,z] [--rotate-b rx,ry,rz] [--scale-b s]
//                       [--method bvtt|classic] [--levels L] [--split varying|fixed] [--json] [--pairs]
//
// B is scaled about its own origin, then rotated (degrees: rx about x, then ry about the fixed y,
// then rz about the fixed z: R = Rz·Ry·Rx, three.js Euler order 'ZYX'), then translated; A stays
// where its file puts it. `ms` is the query alone, `buildMs` both trees.

import { basename } from 'node:path';
import { fmt, guard, loadCore, loadModel, parseArgs, UsageError } from '../core.mjs';

export const usage =
  '  meshscope collide A B [--translate-b x,y,z] [--rotate-b rx,ry,rz] [--scale-b s]\n' +
  '            [--method bvtt|classic] [--levels L] [--split varying|fixed] [--json] [--pairs]\n' +
  '                                  every intersecting triangle pair of A and B (B scaled, rotated in\n' +
  '                                  degrees R = Rz·Ry·Rx, then moved); --json prints\n' +
  '                                  {"pairs","ms","buildMs"[,"pairList"]} (ms: query only)';

const SPEC = {
  'translate-b': 'vec3',
  'rotate-b': 'vec3',
  'scale-b': 'number',
  method: ['bvtt', 'classic'],
  levels: 'int',
  split: ['varying', 'fixed'],
  json: 'flag',
  pairs: 'flag',
};

export async function run(args) {
  const { options, positional } = parseArgs(args, SPEC, 'collide');
  if (positional.length !== 2) throw new UsageError('collide takes two files, A and B (see meshscope --help)');
  const scale = options['scale-b'] ?? 1;
  if (!(scale > 0)) throw new UsageError(`collide: --scale-b must be above 0, got '${scale}'`);
  const methodName = options.method ?? 'bvtt';
  if (methodName !== 'classic' && (options.levels !== undefined || options.split !== undefined)) {
    throw new UsageError('collide: --levels and --split go with --method classic');
  }
  const levels = options.levels ?? 8;
  if (levels > 12) throw new UsageError(`collide: --levels must be 0 to 12, got '${levels}'`);
  const method = methodName === 'classic' ? { kind: 'classic', levels, split: options.split ?? 'varying' } : { kind: 'bvtt' };

  const [fileA, fileB] = positional;
  const core = await loadCore();
  const ws = new core.Workspace();
  const a = loadModel(core, ws, fileA);
  const b = loadModel(core, ws, fileB);
  // The core's placement: scale, then R = Rz·Ry·Rx (radians), then translation.
  const rotation = (options['rotate-b'] ?? [0, 0, 0]).map((d) => (d * Math.PI) / 180);
  const placement = { position: options['translate-b'] ?? [0, 0, 0], rotation, scale };
  guard(core, basename(fileB), () => ws.update(b, { placement }));
  const r = guard(core, 'collide', () => ws.collide(a, b, method));

  if (options.json) {
    const out = { pairs: r.count, ms: r.ms, buildMs: r.buildMs };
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
    `  ${'query'.padEnd(12)}${r.ms.toFixed(2)} ms`,
    `  ${'build'.padEnd(12)}${r.buildMs.toFixed(1)} ms (both trees)`,
  ];
  if (options.pairs) {
    lines.push('  triangle of A  triangle of B');
    for (let i = 0; i < r.pairs.length; i += 2) lines.push(`  ${String(r.pairs[i]).padStart(13)}  ${String(r.pairs[i + 1]).padStart(13)}`);
  }
  process.stdout.write(lines.join('\n') + '\n');
}
