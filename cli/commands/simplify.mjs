// meshscope simplify IN -o OUT.obj|.stl|.ply|.glb [--ratio R | --triangles N | --max-error E | --max-error-abs E]
//                    [--method qem|classic] [--quality fast|best] [--passes K] [--lock-border] [--json]
//                    [--permissive] [--no-prune] [--uv-weight W] [--normal-weight W] [--repeat N]
//
// Options the flags leave out are the core's defaults (`core.defaults().simplify`). With
// `--repeat N` the simplification runs N times in this process: `ms` is the fastest, `firstMs`
// the first (the error and OUT are the last run's, the same mesh each time).

import { basename } from 'node:path';
import { coreDefaults, fmt, formatOf, guard, loadCore, loadModel, parseArgs, repeated, repeatOption, UsageError, writeExport } from '../core.mjs';

export const usage = [
  '  meshscope simplify IN -o OUT [--ratio R | --triangles N | --max-error E] [--method qem|classic] [--passes K] [--lock-border] [--json]',
  '            [--max-error-abs E] [--permissive] [--no-prune] [--uv-weight W] [--normal-weight W] [--repeat N]',
  '            [--quality fast|best]',
  '                                  edge-collapse simplification to OUT (.obj, .stl, .ply, .glb by extension): qem (default) or the 2012 classic passes;',
  '                                  --ratio of the input triangles (0..1), --max-error relative to the bbox diagonal (qem),',
  '                                  --max-error-abs in model units (qem); --permissive collapses across UV seams and',
  '                                  material borders, --no-prune keeps small disconnected parts, --uv-weight and',
  '                                  --normal-weight weigh attribute error (qem); --repeat N: N runs in one process,',
  '                                  ms the fastest, firstMs the first; combined targets stop at the first reached;',
  '                                  --quality: the qem engine, best (the guarded heap) or fast (meshoptimizer-style',
  '                                  passes; a max-error target runs best); --passes K: exactly K classic passes',
  '                                  (classic without it runs passes until the target); --lock-border freezes borders (qem);',
  '                                  the error printed is the two-sided surface distance to IN',
].join('\n');

export const SPEC = {
  o: 'string',
  ratio: 'number',
  triangles: 'int',
  'max-error': 'number',
  'max-error-abs': 'number',
  permissive: 'flag',
  'no-prune': 'flag',
  'uv-weight': 'number',
  'normal-weight': 'number',
  repeat: 'int',
  method: ['qem', 'classic'],
  quality: ['fast', 'best'],
  passes: 'int',
  'lock-border': 'flag',
  json: 'flag',
};

/** Only what the flags say; the core fills in its defaults. (`batch simplify` takes the same.) */
export function optionsFrom(o, d) {
  const method = o.method ?? d.simplify.method;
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
  if (o['max-error-abs'] !== undefined) {
    if (method === 'classic') throw new UsageError('simplify: --max-error-abs applies to --method qem only (classic stops by count or --passes)');
    if (!(o['max-error-abs'] >= 0)) throw new UsageError(`simplify: --max-error-abs must be ≥ 0, got '${o['max-error-abs']}'`);
    target.maxErrorAbsolute = o['max-error-abs'];
  }
  const qemOnly = ['permissive', 'no-prune', 'uv-weight', 'normal-weight', 'quality'].filter((k) => o[k] !== undefined);
  if (method === 'classic' && qemOnly.length > 0) throw new UsageError(`simplify: --${qemOnly[0]} applies to --method qem only`);
  for (const k of ['uv-weight', 'normal-weight']) {
    if (o[k] !== undefined && !(o[k] >= 0)) throw new UsageError(`simplify: --${k} must be ≥ 0, got '${o[k]}'`);
  }
  if (o.passes !== undefined) {
    if (method !== 'classic') throw new UsageError('simplify: --passes needs --method classic');
    if (o.passes < 1) throw new UsageError(`simplify: --passes must be at least 1, got '${o.passes}'`);
  }
  if (o['lock-border'] && method === 'classic') throw new UsageError('simplify: --lock-border applies to --method qem only (the 2012 passes have no guards)');
  if (Object.keys(target).length === 0 && o.passes === undefined) {
    throw new UsageError(`simplify: give a target: --ratio, --triangles${method === 'qem' ? ', --max-error' : ' or --passes'} (see meshscope --help)`);
  }
  const options = { method, target };
  if (o['lock-border']) options.lockBorder = true;
  if (o.passes !== undefined) options.passes = o.passes;
  if (o.quality !== undefined) options.quality = o.quality;
  if (o.permissive) options.permissive = true;
  if (o['no-prune']) options.prune = false;
  const w = d.simplify.attributeWeights;
  if (o['uv-weight'] !== undefined || o['normal-weight'] !== undefined) {
    options.attributeWeights = { uv: o['uv-weight'] ?? w.uv, normal: o['normal-weight'] ?? w.normal };
  }
  return options;
}

const percent = (x) => `${Number((x * 100).toPrecision(3))}%`;

function printHuman(input, output, r) {
  const lines = [
    `${input} → ${output}`,
    `  ${'method'.padEnd(12)}${r.method}`,
    `  ${'triangles'.padEnd(12)}${fmt(r.trianglesIn)} → ${fmt(r.trianglesOut)} (${((100 * r.trianglesOut) / Math.max(1, r.trianglesIn)).toFixed(1)}%)`,
    `  ${'error'.padEnd(12)}max ${percent(r.error.max)} / mean ${percent(r.error.mean)} of the bbox diagonal`,
    `  ${'time'.padEnd(12)}${r.ms.toFixed(1)} ms (simplification only${r.runs > 1 ? `; fastest of ${r.runs}, first ${r.firstMs.toFixed(1)} ms` : ''})`,
    `  ${'stopped'.padEnd(12)}${r.stopNote}`,
  ];
  if (r.pruned?.parts > 0) lines.push(`  ${'pruned'.padEnd(12)}${fmt(r.pruned.parts)} small disconnected parts (${fmt(r.pruned.triangles)} triangles)`);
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
  const format = formatOf(output, 'simplify');
  const options = optionsFrom(o, await coreDefaults());
  const n = repeatOption(o.repeat, 'simplify');
  const core = await loadCore();
  const ws = new core.Workspace();
  const id = loadModel(core, ws, input);
  const runs = repeated(
    n,
    (previous) => {
      if (previous) ws.purge(previous.id);
      return guard(core, `simplify ${basename(input)}`, () => ws.simplify(id, options));
    },
    (run) => run.ms,
  );
  const r = { ...runs.last, ms: runs.ms, firstMs: runs.firstMs, runs: n };
  const files = guard(core, 'export', () => ws.exportFiles(r.id, { format, placed: false }));
  writeExport(output, files);
  const done = r.stop === 'target-reached' || r.stop === 'passes-done' || r.stop === 'max-error-reached';
  if (!done) process.stderr.write(`meshscope: note: ${basename(input)}: stopped at ${fmt(r.trianglesOut)} triangles: ${r.stopNote}\n`);
  if (o.json) {
    const out = { trianglesIn: r.trianglesIn, trianglesOut: r.trianglesOut, error: { max: r.error.max, mean: r.error.mean }, ms: r.ms };
    if (r.pruned?.parts > 0) out.pruned = r.pruned;
    if (o.repeat !== undefined) out.firstMs = runs.firstMs;
    if (r.method === 'classic') {
      out.stages = r.stages.map((s) => ({ pass: s.pass, triangles: s.triangles, error: { max: s.error.max, mean: s.error.mean }, folds: s.folds }));
    }
    process.stdout.write(JSON.stringify(out) + '\n');
  } else printHuman(input, output, r);
}
