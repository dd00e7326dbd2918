// One file of a batch run, start to finish, in whichever thread calls it: load (with its
// companions), the operation, the outputs written under temporary names and renamed into place
// (the main file last, so an output that exists is complete), and the figures for its line.
// A bad file throws; the caller turns that into a failed line.

import { mkdirSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { basename, join } from 'node:path';
import { guard, loadModel, renamedExport } from '../core.mjs';

/** Writes `files` ([{ name, bytes }], the main one first) into `dir` atomically per file, the
 * main file renamed last; returns the main file's path. */
function writeAll(dir, files) {
  mkdirSync(dir, { recursive: true });
  const tmp = (name) => join(dir, `.${name}.${process.pid}.tmp`);
  const ordered = [...files.slice(1), files[0]];
  try {
    for (const f of ordered) writeFileSync(tmp(f.name), f.bytes);
    for (const f of ordered) renameSync(tmp(f.name), join(dir, f.name));
  } catch (e) {
    for (const f of ordered) rmSync(tmp(f.name), { force: true });
    throw e;
  }
  return join(dir, files[0].name);
}

const json = (value) => Buffer.from(JSON.stringify(value) + '\n');

/** Runs `job` ({ op, input, outDir, stem, options, format }) through `core`. Returns { output,
 * figures, warnings }. */
export function runJob(core, job) {
  const ws = new core.Workspace();
  const warnings = [];
  try {
    const id = loadModel(core, ws, job.input, (w) => warnings.push(w));
    const info = ws.info(id);
    const s = info.stats;
    const name = basename(job.input);
    switch (job.op) {
      case 'stats': {
        const output = writeAll(job.outDir, [{ name: `${job.stem}.json`, bytes: json({ file: name, stats: s, warnings: info.warnings }) }]);
        return { output, figures: { triangles: s.triangles, vertices: s.vertices, parts: s.parts, closed: s.closed, volume: s.volume }, warnings };
      }
      case 'simplify': {
        const r = guard(core, `simplify ${name}`, () => ws.simplify(id, job.options));
        // Outputs are named after their input (not the level's download name), so a rerun finds them.
        const files = guard(core, 'export', () => ws.exportFiles(r.id, { format: job.format, placed: false }));
        const out = renamedExport(files, job.stem);
        const output = writeAll(job.outDir, out);
        return {
          output,
          figures: { trianglesIn: r.trianglesIn, trianglesOut: r.trianglesOut, errorMax: r.error.max, errorMean: r.error.mean, stop: r.stop, ms: r.ms },
          warnings,
        };
      }
      case 'bounds': {
        const r = guard(core, name, () => ws.boundsReport(id, job.options));
        const output = writeAll(job.outDir, [{ name: `${job.stem}.json`, bytes: json({ file: name, ...r }) }]);
        const last = r.levels[r.levels.length - 1];
        return { output, figures: { levels: r.levels.length, boxes: last?.boxes ?? 0, coverage: last?.coverage ?? null, volume: r.volume.exact }, warnings };
      }
      case 'check': {
        const r = guard(core, name, () => ws.check(id));
        const output = writeAll(job.outDir, [{ name: `${job.stem}.json`, bytes: json({ file: name, counts: r.counts, defects: r.defects }) }]);
        return { output, figures: { ...r.counts, ms: r.ms }, warnings };
      }
      default:
        throw new Error(`unknown batch operation '${job.op}'`);
    }
  } finally {
    ws.free();
  }
}

/** The main output a job writes (what "already done" is checked against). */
export function mainOutput(job) {
  return join(job.outDir, `${job.stem}.${job.op === 'simplify' ? job.format : 'json'}`);
}
