// meshscope stats FILE [--json]

import { fmt, loadCore, loadModel, parseArgs, UsageError } from '../core.mjs';

export const usage = '  meshscope stats FILE [--json]   counts, bounding box, area, volume and topology of a model file';

/** The documented `--json` keys, in order; the values come straight from the core's stats. */
const KEYS = ['vertices', 'triangles', 'parts', 'bbox', 'area', 'volume', 'closed', 'boundaryEdges', 'nonManifoldEdges', 'degenerateTriangles'];

function printHuman(file, s) {
  const { min, max } = s.bbox;
  const rows = [
    ['vertices', fmt(s.vertices)],
    ['triangles', fmt(s.triangles)],
    ['parts', fmt(s.parts)],
    ['bbox min', min.map(fmt).join('  ')],
    ['bbox max', max.map(fmt).join('  ')],
    ['size', min.map((m, k) => fmt(max[k] - m)).join(' × ')],
    ['area', fmt(s.area)],
    ['volume', s.volume === null ? `none (${s.volumeReason})` : fmt(s.volume)],
    ['closed', s.closed ? 'yes' : 'no'],
    ['boundary edges', fmt(s.boundaryEdges)],
    ['non-manifold edges', fmt(s.nonManifoldEdges)],
    ['degenerate triangles', fmt(s.degenerateTriangles)],
  ];
  const lines = [file, ...rows.map(([k, v]) => `  ${k.padEnd(21)}${v}`)];
  process.stdout.write(lines.join('\n') + '\n');
}

export async function run(args) {
  const { options, positional } = parseArgs(args, { json: 'flag' }, 'stats');
  if (positional.length !== 1) throw new UsageError('stats takes one FILE (see meshscope --help)');
  const file = positional[0];
  const core = await loadCore();
  const ws = new core.Workspace();
  const s = ws.info(loadModel(core, ws, file)).stats;
  if (options.json) {
    const out = { file };
    for (const k of KEYS) out[k] = s[k] ?? null;
    process.stdout.write(JSON.stringify(out) + '\n');
  } else printHuman(file, s);
}
