// meshscope check FILE [--json] [--pairs] [--repeat N]
//
// Self-intersections (exact; pairs sharing a vertex or an edge count only when they meet beyond
// it) and the defects of one model. `ms` is the self-intersection query alone (the tree is built
// first and not counted), the minimum over --repeat runs.

import { basename } from 'node:path';
import { fmt, guard, loadCore, loadModel, parseArgs, UsageError } from '../core.mjs';

export const usage =
  '  meshscope check FILE [--json] [--pairs] [--repeat N]\n' +
  '                                  self-intersecting triangle pairs (exact) and the defects by kind;\n' +
  '                                  --json prints {"selfIntersections","boundaryLoops","nonManifoldEdges",\n' +
  '                                  "nonManifoldVertices","inconsistentEdges","degenerate","ms"\n' +
  '                                  [,"selfIntersectionPairs"]} (ms: the query alone, best of --repeat)';

const SPEC = { json: 'flag', pairs: 'flag', repeat: 'int' };

const LABELS = [
  ['selfIntersections', 'self-intersecting pairs'],
  ['boundaryLoops', 'boundary loops'],
  ['nonManifoldEdges', 'non-manifold edges'],
  ['nonManifoldVertices', 'non-manifold vertices'],
  ['inconsistentEdges', 'inconsistent edges'],
  ['degenerate', 'degenerate triangles'],
];

export async function run(args) {
  const { options, positional } = parseArgs(args, SPEC, 'check');
  if (positional.length !== 1) throw new UsageError('check takes one file (see meshscope --help)');
  const repeat = options.repeat ?? 1;
  if (repeat < 1) throw new UsageError(`check: --repeat must be at least 1, got '${repeat}'`);
  const [file] = positional;
  const core = await loadCore();
  const ws = new core.Workspace();
  const id = loadModel(core, ws, file);
  const report = guard(core, 'check', () => ws.check(id));
  let ms = report.ms;
  for (let i = 1; i < repeat; i++) ms = Math.min(ms, guard(core, 'check', () => ws.selfIntersections(id)).ms);
  const group = report.defects.groups.find((g) => g.kind === 'selfIntersection');
  const list = options.pairs ? group.items.map((d) => d.triangles) : [];

  if (options.json) {
    const out = {};
    for (const [key] of LABELS) out[key] = report.counts[key];
    out.ms = ms;
    if (options.pairs) out.selfIntersectionPairs = list;
    process.stdout.write(JSON.stringify(out) + '\n');
    return;
  }
  const lines = [basename(file)];
  for (const [key, label] of LABELS) lines.push(`  ${label.padEnd(26)}${fmt(report.counts[key])}`);
  const v = report.defects.volume;
  lines.push(`  ${'volume'.padEnd(26)}${v.volume !== null ? fmt(v.volume) : `none: ${v.reason}`}`);
  lines.push(`  ${'query'.padEnd(26)}${ms.toFixed(2)} ms${repeat > 1 ? ` (best of ${repeat})` : ''}`);
  lines.push(`  ${'tree build'.padEnd(26)}${report.buildMs.toFixed(1)} ms`);
  if (options.pairs) {
    lines.push('  triangle a  triangle b');
    for (const [a, b] of list) lines.push(`  ${String(a).padStart(10)}  ${String(b).padStart(10)}`);
  }
  process.stdout.write(lines.join('\n') + '\n');
}
