// meshscope batch simplify|check|stats|bounds IN_DIR_OR_MANIFEST -o OUT_DIR [options]
//                 [--jobs N] [--shard i/n] [--timeout S] [--format obj|stl|ply|glb] [--force]
//
// Every model file of a folder (recursively) or of a manifest (a text file, one path a line,
// or a JSON list) through the same core as the other commands, on N worker threads. One JSON
// line per file on stdout as each ends (input, output, status ok|failed|skipped, figures,
// error), a progress line per file on stderr. Outputs are written under a temporary name and
// renamed, so one that exists is complete: a rerun skips it (idempotent; --force redoes it).
// `--shard i/n` takes every n-th file from the i-th (0-based) of the sorted list, so n
// independent runs (a Slurm array, a Kubernetes Indexed Job, Ray tasks) split one folder. A bad
// file is a failed line; the exit code is non-zero only when the run itself fails.

import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { basename, dirname, extname, isAbsolute, join, relative, resolve } from 'node:path';
import { coreDefaults, EXPORT_FORMATS, levelsOption, parseArgs, UsageError } from '../core.mjs';
import { optionsFrom, SPEC as SIMPLIFY_SPEC } from './simplify.mjs';
import { mainOutput } from '../batch/work.mjs';
import { runPool } from '../batch/pool.mjs';

export const usage = [
  '  meshscope batch simplify|check|stats|bounds IN_DIR_OR_MANIFEST -o OUT_DIR [--jobs N] [--shard i/n] [--timeout S]',
  '            [--format obj|stl|ply|glb] [--force] [simplify or bounds options]',
  '                                  every model of a folder or manifest on N threads: one JSON line per file',
  '                                  (input, output, status, figures, error); existing outputs are skipped;',
  '                                  --shard i/n takes files i, i+n, …; --timeout S fails a file after S seconds;',
  '                                  simplify writes --format (default: the input\'s own where written, else obj)',
].join('\n');

const OPERATIONS = ['simplify', 'check', 'stats', 'bounds'];
const MODEL_EXTENSIONS = new Set(['.obj', '.stl', '.ply', '.gltf', '.glb', '.3mf']);

const { o: _o, repeat: _r, json: _j, ...simplifyOptions } = SIMPLIFY_SPEC;
const SPEC = {
  o: 'string',
  jobs: 'int',
  shard: 'string',
  timeout: 'number',
  format: EXPORT_FORMATS,
  force: 'flag',
  levels: 'int',
  split: ['varying', 'fixed'],
  fit: ['shrunk', 'half'],
  step: 'number',
  ...simplifyOptions,
};
const SIMPLIFY_KEYS = Object.keys(simplifyOptions);
const BOUNDS_KEYS = ['levels', 'split', 'fit', 'step'];

/** Every model file under `dir`, as paths relative to it, sorted (hidden entries skipped). */
function walk(dir, prefix = '') {
  const out = [];
  for (const e of readdirSync(join(dir, prefix), { withFileTypes: true })) {
    if (e.name.startsWith('.')) continue;
    const rel = prefix ? join(prefix, e.name) : e.name;
    if (e.isDirectory()) out.push(...walk(dir, rel));
    else if (MODEL_EXTENSIONS.has(extname(e.name).toLowerCase())) out.push(rel);
  }
  return out;
}

/** A manifest: JSON (a list of paths, or `{ "files": [...] }`) or text (a path a line, `#`
 * comments); relative paths are relative to the manifest. */
function readManifest(path) {
  const text = readFileSync(path, 'utf8');
  let list;
  if (/^\s*[[{]/.test(text)) {
    let parsed;
    try {
      parsed = JSON.parse(text);
    } catch (e) {
      throw new UsageError(`batch: manifest '${path}' is not valid JSON: ${e.message}`);
    }
    list = Array.isArray(parsed) ? parsed : parsed?.files;
    if (!Array.isArray(list) || list.some((p) => typeof p !== 'string')) {
      throw new UsageError(`batch: manifest '${path}' must be a list of paths or { "files": [paths] }`);
    }
  } else {
    list = text.split(/\r?\n/).map((l) => l.trim()).filter((l) => l !== '' && !l.startsWith('#'));
  }
  return list;
}

/** The inputs: [{ input, rel }], sorted by `rel` (the path outputs mirror). */
function inputsOf(source) {
  let st;
  try {
    st = statSync(source);
  } catch {
    throw new UsageError(`batch: cannot read '${source}': no such file or directory`);
  }
  if (st.isDirectory()) return walk(source).sort().map((rel) => ({ input: join(source, rel), rel }));
  const base = dirname(resolve(source));
  return readManifest(source)
    .map((p) => {
      const input = isAbsolute(p) ? p : join(base, p);
      const rel = relative(base, resolve(input));
      return { input, rel: rel.startsWith('..') || isAbsolute(rel) ? basename(input) : rel };
    })
    .sort((a, b) => (a.rel < b.rel ? -1 : a.rel > b.rel ? 1 : 0));
}

function shardOption(value) {
  if (value === undefined) return { index: 0, count: 1 };
  const m = /^(\d+)\/(\d+)$/.exec(value);
  const index = m ? Number(m[1]) : NaN;
  const count = m ? Number(m[2]) : NaN;
  if (!(count >= 1 && index < count)) throw new UsageError(`batch: --shard must be i/n with 0 ≤ i < n, got '${value}'`);
  return { index, count };
}

/** The job of each input: output folder and stem (the input's extension kept in the stem when
 * two inputs of one folder share a name). */
function jobsOf(inputs, op, outDir, options, format) {
  const key = (x) => join(dirname(x.rel), basename(x.rel, extname(x.rel)));
  const seen = new Map();
  for (const x of inputs) seen.set(key(x), (seen.get(key(x)) ?? 0) + 1);
  return inputs.map((x) => {
    const ext = extname(x.rel);
    const stem = seen.get(key(x)) > 1 ? basename(x.rel) : basename(x.rel, ext);
    const own = ext.slice(1).toLowerCase() === 'gltf' ? 'glb' : ext.slice(1).toLowerCase();
    return {
      op,
      input: x.input,
      outDir: join(outDir, dirname(x.rel) === '.' ? '' : dirname(x.rel)),
      stem,
      options,
      format: format ?? (EXPORT_FORMATS.includes(own) ? own : 'obj'),
    };
  });
}

export async function run(args) {
  const { options: o, positional } = parseArgs(args, SPEC, 'batch');
  const [op, source, ...rest] = positional;
  if (!OPERATIONS.includes(op)) throw new UsageError(`batch: the first argument must be one of ${OPERATIONS.join('|')}, got '${op ?? ''}'`);
  if (source === undefined || rest.length > 0) throw new UsageError('batch takes one IN_DIR_OR_MANIFEST (see meshscope --help)');
  if (o.o === undefined) throw new UsageError('batch: -o OUT_DIR is required');
  const given = (keys) => keys.filter((k) => o[k] !== undefined);
  if (op !== 'simplify' && given([...SIMPLIFY_KEYS, 'format']).length > 0) throw new UsageError(`batch: --${given([...SIMPLIFY_KEYS, 'format'])[0]} applies to batch simplify only`);
  if (op !== 'bounds' && given(BOUNDS_KEYS).length > 0) throw new UsageError(`batch: --${given(BOUNDS_KEYS)[0]} applies to batch bounds only`);
  const shard = shardOption(o.shard);
  const threads = o.jobs ?? availableParallelism();
  if (threads < 1) throw new UsageError(`batch: --jobs must be at least 1, got '${threads}'`);
  if (o.timeout !== undefined && !(o.timeout > 0)) throw new UsageError(`batch: --timeout must be above 0 seconds, got '${o.timeout}'`);
  const d = await coreDefaults();
  let options = null;
  if (op === 'simplify') options = optionsFrom(Object.fromEntries(given(SIMPLIFY_KEYS).map((k) => [k, o[k]])), d);
  if (op === 'bounds') {
    if (o.step !== undefined && !(o.step > 0)) throw new UsageError(`batch: --step needs a positive number, got '${o.step}'`);
    const levels = levelsOption(o.levels, d.cli.boundsLevels, d.limits, 'batch');
    options = { ...d.bounds, levels, split: o.split ?? d.bounds.split, fit: o.fit ?? d.bounds.fit, step: o.step ?? null };
  }

  const all = jobsOf(inputsOf(source), op, o.o, options, o.format);
  const mine = all.filter((_, i) => i % shard.count === shard.index);
  const t0 = performance.now();
  const tally = { ok: 0, failed: 0, skipped: 0 };
  let ended = 0;
  const line = (job, fields) => {
    const status = fields.status;
    tally[status]++;
    ended++;
    process.stdout.write(JSON.stringify({ input: job.input, output: fields.output ?? null, status, figures: fields.figures ?? null, warnings: fields.warnings ?? [], error: fields.error ?? null, ms: fields.ms ?? 0 }) + '\n');
    process.stderr.write(`batch: ${ended}/${mine.length} ${status} ${job.input}${fields.error ? ` — ${fields.error}` : ''}\n`);
  };
  const todo = [];
  for (const job of mine) {
    if (!o.force && existsSync(mainOutput(job))) line(job, { status: 'skipped', output: mainOutput(job) });
    else if (!existsSync(job.input)) line(job, { status: 'failed', error: `cannot read '${job.input}': no such file` });
    else todo.push(job);
  }
  await runPool(todo, {
    threads,
    timeoutMs: (o.timeout ?? 0) * 1000,
    onResult: (job, r) => line(job, r.ok ? { status: 'ok', output: r.output, figures: r.figures, warnings: r.warnings, ms: r.ms } : { status: 'failed', error: r.error, ms: r.ms }),
  });
  const s = (performance.now() - t0) / 1000;
  process.stderr.write(
    `batch: ${mine.length} files${shard.count > 1 ? ` (shard ${shard.index}/${shard.count} of ${all.length})` : ''}: ${tally.ok} ok, ${tally.failed} failed, ${tally.skipped} skipped in ${s.toFixed(2)} s on ${Math.min(threads, Math.max(1, todo.length))} threads (${(tally.ok / Math.max(s, 1e-9)).toFixed(2)} files/s)\n`,
  );
}

