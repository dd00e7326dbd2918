// meshscope bounds FILE [--levels L] [--split varying|fixed] [--fit shrunk|half] [--step H] [--json] [--proxies OUT]
//
// Defaults are the core's (`core.defaults()`: every level, the bounds panel's split and fits).
// `--proxies OUT` writes the collider proxies (every level's boxes and spheres) in the one JSON
// format the bounds panel downloads.

import { writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { coreDefaults, fmt, guard, levelsOption, loadCore, loadModel, parseArgs, UsageError } from '../core.mjs';

export const usage =
  '  meshscope bounds FILE [--levels L] [--split varying|fixed] [--fit shrunk|half] [--step H] [--json]\n' +
  '                                  box and sphere hierarchies per level (coverage), Ritter and exact\n' +
  '                                  bounding spheres, exact and sampled volume (step H, model units;\n' +
  '                                  default: longest side / 128); L = 0…12, default 12; --proxies OUT writes every\n' +
  '                                  level\'s boxes and spheres as collider proxies (the app\'s bounds JSON)';

const SPEC = { json: 'flag', levels: 'int', split: ['varying', 'fixed'], fit: ['shrunk', 'half'], step: 'number', proxies: 'string' };

const sphere = (s) => ({ center: s.center, radius: s.radius });

function printHuman(file, r) {
  const o = r.options;
  const v = r.volume;
  const sp = r.spheres;
  const cov = (c) => (c === null ? 'n/a' : c.toFixed(4));
  const lines = [
    file,
    `  split ${o.split}, fit ${o.fit}, node spheres ${o.sphereFit}, sphere grid ${r.sphereGrid}`,
    `  ${r.coverageNote}`,
    '',
    '  level     boxes   coverage    spheres   sphere coverage',
    ...r.levels.map(
      (l) =>
        `  ${String(l.level).padStart(5)} ${fmt(l.boxes).padStart(9)} ${cov(l.coverage).padStart(10)} ${fmt(l.spheres).padStart(10)} ${cov(l.sphereCoverage).padStart(17)}`,
    ),
    '',
    `  exact sphere    radius ${fmt(sp.exact.radius)}  centre ${sp.exact.center.map(fmt).join('  ')}`,
    `  Ritter sphere   radius ${fmt(sp.ritter.radius)}  centre ${sp.ritter.center.map(fmt).join('  ')}  (+${sp.ritterExcessPercent.toFixed(2)}%)`,
    `  exact volume    ${v.exact === null ? `none (${v.exactReason})` : fmt(v.exact)}`,
    `  sampled volume  ${fmt(v.sampled.volume)} at step ${fmt(v.sampled.step)} (${fmt(v.sampled.rows)} rows, ${fmt(v.sampled.points)} points)` +
      (v.exact ? `, ${((v.sampled.volume / Math.abs(v.exact) - 1) * 100).toFixed(3)}% vs exact` : ''),
  ];
  process.stdout.write(lines.join('\n') + '\n');
}

export async function run(args) {
  const { options, positional } = parseArgs(args, SPEC, 'bounds');
  if (positional.length !== 1) throw new UsageError('bounds takes one FILE (see meshscope --help)');
  const d = await coreDefaults();
  const levels = levelsOption(options.levels, d.cli.boundsLevels, d.limits, 'bounds');
  if (options.step !== undefined && !(options.step > 0)) throw new UsageError(`bounds: --step needs a positive number, got '${options.step}'`);
  const file = positional[0];
  const core = await loadCore();
  const ws = new core.Workspace();
  const id = loadModel(core, ws, file);
  const request = { ...d.bounds, levels, split: options.split ?? d.bounds.split, fit: options.fit ?? d.bounds.fit, step: options.step ?? null };
  const r = guard(core, basename(file), () => ws.boundsReport(id, request));
  if (options.proxies !== undefined) {
    const proxies = guard(core, basename(file), () => ws.colliderProxies(id, request));
    try {
      writeFileSync(options.proxies, JSON.stringify(proxies) + '\n');
    } catch (e) {
      throw new UsageError(`cannot write '${options.proxies}': ${e.code === 'ENOENT' ? 'no such directory' : e.message}`);
    }
  }
  const warning = r.volume.sampled.warning;
  if (warning) process.stderr.write(`meshscope: warning: ${basename(file)}: ${warning}\n`);
  if (options.json) {
    const out = {
      levels: r.levels.map((l) => ({ level: l.level, boxes: l.boxes, coverage: l.coverage, sphereCoverage: l.sphereCoverage })),
      sphere: { ritter: sphere(r.spheres.ritter), exact: sphere(r.spheres.exact) },
      volume: { exact: r.volume.exact, sampled: r.volume.sampled.volume, step: r.volume.sampled.step },
    };
    process.stdout.write(JSON.stringify(out) + '\n');
  } else printHuman(file, r);
}
