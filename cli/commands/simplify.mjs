// meshscope simplify IN -o OUT [--ratio R | --triangles N | --max-error E] [--method qem|classic]
//                    [--passes K] [--lock-border] [--json]

import { writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { fmt, guard, loadCore, loadModel, parseArgs, UsageError } from '../core.mjs';

export const usage = [
  '  meshscope simplify IN -o OUT [--ratio R | --triangles N | --max-error E] [--method qem|classic] [--passes K] [--lock-border] [--json]',
  '                                  edge-collapse simplification to a new OBJ: qem (default) or the 2012 classic passes;',
  '                                  --ratio of the input triangles (0..1), --max-error relative to the bbox diagonal (qem),',
  '                                  combined targets stop at the first reached; --passes K: exactly K classic passes',
  '                                  (classic without it runs passes until the target); --lock-border freezes borders (qem);',
  '                                  the error printed is the two-sided surface distance to IN',
].join('\n');

const SPEC = {
  o: 'string',
  ratio: 'number',
  triangles: 'int',
  'max-error': 'number',
  method: ['qem', 'classic'],
  passes: 'int',
  'lock-border': 'flag',
  json: 'flag',
};

function optionsFrom(o) {
  const method = o.method ?? 'qem';
  const target = {};
  if (o.ratio !== undefined) {
    if (!(o.ratio >= 0 && o.ratio <= 1)) throw new UsageError(`simplify: --ratio must be between 0 and 1, got '${o.ratio}'`);
    target.ratio = o.ratio;
  }
  if (o.triangles !== undefined) target.triangles = o.triangles;
  if (o['max-error'] !== undefined) {
    if (method === 'classic') throw new UsageError('simplify: --max-error applies to --method qem only (classic stops by count or --passes)');
    if (!(o['max-error'] >= 0)) throw new UsageError(`simplify: --max-error must be ≥ 0, got '${o['max-error']}'`);
    target.maxError = o['max-error'];
  }
  if (o.passes !== undefined) {
    if (method !== 'classic') throw new UsageError('simplify: --passes needs --method classic');
    if (o.passes < 1) throw new UsageError(`simplify: --passes must be at least 1, got '${o.passes}'`);
  }
  if (o['lock-border'] && method === 'classic') throw new UsageError('simplify: --lock-border applies to --method qem only (the 2012 passes have no guards)');
  if (Object.keys(target).length === 0 && o.passes === undefined) {
    throw new UsageError(`simplify: give a target: --ratio, --triangles${method === 'qem' ? ', --max-error' : ' or --passes'} (see meshscope --help)`);
  }
  const options = { method, target, lockBorder: !!o['lock-border'] };
  if (o.passes !== undefined) options.passes = o.passes;
  return options;
}

const percent = (x) => `${Number((x * 100).toPrecision(3))}%`;

function printHuman(input, output, r) {
  const lines = [
    `${input} → ${output}`,
    `  ${'method'.padEnd(12)}${r.method}`,
    `  ${'triangles'.padEnd(12)}${fmt(r.trianglesIn)} → ${fmt(r.trianglesOut)} (${((100 * r.trianglesOut) / Math.max(1, r.trianglesIn)).toFixed(1)}%)`,
    `  ${'error'.padEnd(12)}max ${percent(r.error.max)} / mean ${percent(r.error.mean)} of the bbox diagonal`,
    `  ${'time'.padEnd(12)}${r.ms.toFixed(1)} ms (simplification only)`,
    `  ${'stopped'.padEnd(12)}${r.stopNote}`,
  ];
  if (r.method === 'classic' && r.stages.length > 0) {
    lines.push('  pass  triangles  % of input  error max / mean   folds  non-manifold edges made');
    for (const s of r.stages) {
      lines.push(
        `  ${String(s.pass).padStart(4)}  ${fmt(s.triangles).padStart(9)}  ${((100 * s.triangles) / Math.max(1, r.trianglesIn)).toFixed(1).padStart(9)}%  ${`${percent(s.error.max)} / ${percent(s.error.mean)}`.padEnd(17)}  ${fmt(s.folds).padStart(5)}  ${fmt(s.nonManifoldCreated).padStart(5)}`,
      );
    }
  }
  process.stdout.write(lines.join('\n') + '\n');
}

export async function run(args) {
  const { options: o, positional } = parseArgs(args, SPEC, 'simplify');
  if (positional.length !== 1) throw new UsageError('simplify takes one input FILE (see meshscope --help)');
  if (o.o === undefined) throw new UsageError('simplify: -o OUT is required');
  const input = positional[0];
  const output = o.o;
  const options = optionsFrom(o);
  const core = await loadCore();
  const ws = new core.Workspace();
  const id = loadModel(core, ws, input);
  const r = guard(core, `simplify ${basename(input)}`, () => ws.simplify(id, options));
  const bytes = guard(core, 'export', () => ws.exportObj(r.id, false));
  try {
    writeFileSync(output, bytes);
  } catch (e) {
    const why = { ENOENT: 'no such directory', EISDIR: 'is a directory', EACCES: 'permission denied' }[e.code] ?? e.message;
    throw new UsageError(`cannot write '${output}': ${why}`);
  }
  const done = r.stop === 'target-reached' || r.stop === 'passes-done' || r.stop === 'max-error-reached';
  if (!done) process.stderr.write(`meshscope: note: ${basename(input)}: stopped at ${fmt(r.trianglesOut)} triangles: ${r.stopNote}\n`);
  if (o.json) {
    const out = { trianglesIn: r.trianglesIn, trianglesOut: r.trianglesOut, error: { max: r.error.max, mean: r.error.mean }, ms: r.ms };
    if (r.method === 'classic') {
      out.stages = r.stages.map((s) => ({ pass: s.pass, triangles: s.triangles, error: { max: s.error.max, mean: s.error.mean }, folds: s.folds }));
    }
    process.stdout.write(JSON.stringify(out) + '\n');
  } else printHuman(input, output, r);
}
