#!/usr/bin/env node
// The Meshscope CLI: the same WASM core as the browser worker (one `--target web` build,
// instantiated here with initSync). Errors are one line on stderr and exit code 1.

import { readFileSync, readdirSync } from 'node:fs';
import { basename, dirname, extname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const wasmDir = join(dirname(fileURLToPath(import.meta.url)), '..', 'web', 'src', 'wasm');

const HELP = `meshscope — mesh measurements from the Meshscope geometry core

Usage:
  meshscope stats FILE [--json]   counts, bounding box, area, volume and topology of an OBJ
  meshscope --help                show this text

Options:
  --json   print exactly one JSON object on stdout (warnings still go to stderr)

Material libraries (.mtl) beside FILE are offered to the loader; nothing else is read.
Triangles are counted after fan triangulation, in file order; identical points are merged.
`;

class UsageError extends Error {}

function fail(message) {
  process.stderr.write(`meshscope: ${message}\n`);
  process.exit(1);
}

function readInput(path) {
  try {
    return readFileSync(path);
  } catch (e) {
    const why = { ENOENT: 'no such file', EISDIR: 'is a directory', EACCES: 'permission denied' }[e.code] ?? e.message;
    throw new UsageError(`cannot read '${path}': ${why}`);
  }
}

async function loadCore() {
  let glue;
  try {
    glue = await import(pathToFileURL(join(wasmDir, 'meshscope.js')).href);
    glue.initSync({ module: readFileSync(join(wasmDir, 'meshscope_bg.wasm')) });
  } catch {
    throw new UsageError('the WASM core is not built: run `npm run build` first');
  }
  glue.setPanicLogging(false);
  return glue;
}

function siblingLibraries(file) {
  const dir = dirname(file);
  try {
    return readdirSync(dir)
      .filter((n) => extname(n).toLowerCase() === '.mtl')
      .map((n) => ({ name: n, bytes: readFileSync(join(dir, n)) }));
  } catch {
    return [];
  }
}

const fmt = (x) => (Number.isInteger(x) ? x.toLocaleString('en-US') : Number(x.toPrecision(6)).toString());

function printHuman(s, volumeReason) {
  const { min, max } = s.bbox;
  const rows = [
    ['vertices', fmt(s.vertices)],
    ['triangles', fmt(s.triangles)],
    ['parts', fmt(s.parts)],
    ['bbox min', min.map(fmt).join('  ')],
    ['bbox max', max.map(fmt).join('  ')],
    ['size', min.map((m, k) => fmt(max[k] - m)).join(' × ')],
    ['area', fmt(s.area)],
    ['volume', s.volume === null ? `none (${volumeReason})` : fmt(s.volume)],
    ['closed', s.closed ? 'yes' : 'no'],
    ['boundary edges', fmt(s.boundaryEdges)],
    ['non-manifold edges', fmt(s.nonManifoldEdges)],
    ['degenerate triangles', fmt(s.degenerateTriangles)],
  ];
  const lines = [s.file, ...rows.map(([k, v]) => `  ${k.padEnd(21)}${v}`)];
  process.stdout.write(lines.join('\n') + '\n');
}

async function stats(args) {
  const json = args.includes('--json');
  const rest = args.filter((a) => a !== '--json');
  const unknown = rest.find((a) => a.startsWith('-'));
  if (unknown) throw new UsageError(`unknown option '${unknown}' (see meshscope --help)`);
  if (rest.length !== 1) throw new UsageError('stats takes one FILE (see meshscope --help)');
  const file = rest[0];
  const bytes = readInput(file);
  const core = await loadCore();
  const ws = new core.Workspace();
  for (const lib of siblingLibraries(file)) ws.addMaterialLibrary(lib.name, lib.bytes);
  let s;
  try {
    s = ws.stats(ws.loadObj(basename(file), bytes));
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      throw new Error(`internal error in the core: ${core.takePanicMessage() ?? e.message}`);
    }
    throw new UsageError(`${basename(file)}: ${e.message}`);
  }
  for (const w of s.warnings) process.stderr.write(`meshscope: warning: ${basename(file)}: ${w}\n`);
  const out = {
    file,
    vertices: s.vertices,
    triangles: s.triangles,
    parts: s.parts,
    bbox: { min: s.bbox.min, max: s.bbox.max },
    area: s.area,
    volume: s.volume,
    closed: s.closed,
    boundaryEdges: s.boundaryEdges,
    nonManifoldEdges: s.nonManifoldEdges,
    degenerateTriangles: s.degenerateTriangles,
  };
  if (json) process.stdout.write(JSON.stringify(out) + '\n');
  else printHuman(out, s.volumeReason);
}

async function run(argv) {
  const [command, ...args] = argv;
  if (command === undefined) throw new UsageError('no command given (see meshscope --help)');
  if (command === '--help' || command === '-h' || command === 'help') {
    process.stdout.write(HELP);
    return;
  }
  if (command === 'stats') return stats(args);
  throw new UsageError(`unknown command '${command}' (see meshscope --help)`);
}

run(process.argv.slice(2)).catch((e) => fail(e instanceof Error ? e.message : String(e)));
