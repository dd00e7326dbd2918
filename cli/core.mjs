// What every CLI command shares: the WASM core (the same `--target web` build as the browser
// worker, instantiated with initSync), its defaults and limits (`core.defaults()`: no default is
// written in the CLI), reading files, loading a model of any format with the companion files
// beside it (.mtl, .bin, the images they name), writing exports by extension, placing
// the second model of a pair, repeated runs, and option parsing. Errors are one line on stderr
// and exit code 1.

import { readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { basename, dirname, extname, join } from 'node:path';
import { loadGlue, wasmDir } from './glue.mjs';

/** A mistake of the user's (bad option, missing file, bad model): one line, exit 1. */
export class UsageError extends Error {}

export function readInput(path) {
  try {
    return readFileSync(path);
  } catch (e) {
    const why = { ENOENT: 'no such file', EISDIR: 'is a directory', EACCES: 'permission denied' }[e.code] ?? e.message;
    throw new UsageError(`cannot read '${path}': ${why}`);
  }
}

let glue = null;

export async function loadCore() {
  if (glue) return glue;
  try {
    glue = await loadGlue(wasmDir);
  } catch {
    throw new UsageError('the WASM core is not built: run `npm run build` first');
  }
  return glue;
}

/** The core's one table of defaults and limits. */
export async function coreDefaults() {
  return (await loadCore()).defaults();
}

/** `--levels L` within the core's limit, else `fallback`. */
export function levelsOption(value, fallback, limits, command) {
  const levels = value ?? fallback;
  if (levels > limits.maxLevels) throw new UsageError(`${command}: --levels must be 0 to ${limits.maxLevels}, got '${levels}'`);
  return levels;
}

/** The placement of B from --translate-b, --rotate-b (degrees, R = Rz·Ry·Rx) and --scale-b:
 * scaled about its origin, rotated, then moved; the core takes radians. */
export function placementOfB(options, command) {
  const scale = options['scale-b'] ?? 1;
  if (!(scale > 0)) throw new UsageError(`${command}: --scale-b must be above 0, got '${scale}'`);
  const rotation = (options['rotate-b'] ?? [0, 0, 0]).map((d) => (d * Math.PI) / 180);
  return { position: options['translate-b'] ?? [0, 0, 0], rotation, scale };
}

/** The options every pair command takes for B's pose. */
export const POSE_SPEC = { 'translate-b': 'vec3', 'rotate-b': 'vec3', 'scale-b': 'number' };

/** `--repeat N` (default 1): how many runs in one process. */
export function repeatOption(value, command) {
  const n = value ?? 1;
  if (n < 1) throw new UsageError(`${command}: --repeat must be at least 1, got '${n}'`);
  return n;
}

/** Runs `once()` `n` times; its `ms` as the minimum (warm) and `firstMs` (cold), with the first
 * run's result and the last one's. */
export function repeated(n, once, msOf) {
  const first = once();
  let last = first;
  let best = msOf(first);
  for (let i = 1; i < n; i++) {
    last = once(last);
    best = Math.min(best, msOf(last));
  }
  return { first, last, ms: best, firstMs: msOf(first) };
}

/** The companion files a model's loader may ask for by name. */
const IMAGE_EXTENSIONS = new Set(['.png', '.jpg', '.jpeg', '.webp']);

/** A name as the core matches it (`file_key`): the last path component, lower case. */
const fileKey = (name) => name.split(/[/\\]/).pop().toLowerCase();

/** The keys of the libraries an OBJ's `mtllib` lines name: each line's whole rest (a name with
 * spaces) and each of its words, as the core tries them. A native byte search finds the lines,
 * so a 40 MB file is not decoded for this. */
function mtllibKeys(bytes) {
  const keys = new Set();
  for (let at = bytes.indexOf('mtllib'); at >= 0; at = bytes.indexOf('mtllib', at + 6)) {
    let end = at + 6;
    while (end < bytes.length && bytes[end] !== 10 && bytes[end] !== 13) end++;
    const rest = bytes.toString('utf8', at + 6, end).trim();
    if (rest === '') continue;
    keys.add(fileKey(rest));
    for (const word of rest.split(/\s+/)) keys.add(fileKey(word));
  }
  return keys;
}

/** The glTF JSON of a `.gltf` or a `.glb` (its first chunk), as text to search for names. */
function gltfText(file, bytes) {
  const ext = extname(file).toLowerCase();
  if (ext === '.gltf') return bytes.toString('latin1');
  if (ext === '.glb' && bytes.length >= 20) return bytes.toString('latin1', 20, Math.min(bytes.length, 20 + bytes.readUInt32LE(12)));
  return null;
}

/** The files beside FILE the core may ask for by name, and only those: the `.mtl` libraries an
 * OBJ's `mtllib` lines name, the `.bin` buffers a glTF names, and the images those libraries
 * or the glTF name. A big folder of models costs a directory listing, not a read of every
 * library and image in it. */
export function siblingLibraries(file, bytes) {
  const dir = dirname(file);
  let names;
  try {
    names = readdirSync(dir);
  } catch {
    return [];
  }
  const read = (n) => ({ name: n, bytes: readFileSync(join(dir, n)) });
  const others = names.filter((n) => join(dir, n) !== file);
  const ext = extname(file).toLowerCase();
  const texts = [];
  const gltf = bytes ? gltfText(file, bytes) : null;
  if (gltf !== null) texts.push(gltf);
  let libraries = [];
  if (ext === '.obj' && bytes) {
    const keys = mtllibKeys(bytes);
    libraries = others.filter((n) => extname(n).toLowerCase() === '.mtl' && keys.has(n.toLowerCase())).map(read);
    texts.push(...libraries.map((l) => l.bytes.toString('latin1')));
  } else if (gltf !== null) {
    libraries = others.filter((n) => extname(n).toLowerCase() === '.bin' && (gltf.includes(n) || gltf.includes(encodeURIComponent(n)))).map(read);
  }
  const images = others.filter((n) => IMAGE_EXTENSIONS.has(extname(n).toLowerCase()) && texts.some((t) => t.includes(n))).map(read);
  return [...libraries, ...images];
}

/** Runs a core call, turning a trap into "internal error" and any other failure into a
 * UsageError prefixed with `label`. */
export function guard(core, label, fn) {
  try {
    return fn();
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      throw new Error(`internal error in the core: ${core.takePanicMessage() ?? e.message}`);
    }
    throw new UsageError(label ? `${label}: ${e.message}` : e.message);
  }
}

/** Loads FILE (any format the core reads: OBJ, STL, PLY, glTF/GLB, 3MF) into `ws` in its own
 * coordinates with its companions, hands its warnings to `warn` (default: stderr), returns its id.
 * @param {(warning: string) => unknown} [warn] */
export function loadModel(core, ws, file, warn = (w) => process.stderr.write(`meshscope: warning: ${basename(file)}: ${w}\n`)) {
  const bytes = readInput(file);
  for (const lib of siblingLibraries(file, bytes)) ws.addMaterialLibrary(lib.name, lib.bytes);
  const info = guard(core, basename(file), () => ws.loadObj(basename(file), bytes));
  for (const w of info.warnings) warn(w);
  return info.id;
}

/** A fresh core with A in its own coordinates and B placed at `placement` (collide and
 * experiments both compare two files this way). */
export async function loadPlacedPair(fileA, fileB, placement) {
  const core = await loadCore();
  const ws = new core.Workspace();
  const a = loadModel(core, ws, fileA);
  const b = loadModel(core, ws, fileB);
  guard(core, basename(fileB), () => ws.update(b, { placement }));
  return { core, ws, a, b };
}

/** The formats `-o` may name, by extension. */
export const EXPORT_FORMATS = ['obj', 'stl', 'ply', 'glb'];

/** The export format OUT's extension asks for. */
export function formatOf(output, command) {
  const ext = extname(output).slice(1).toLowerCase();
  if (!EXPORT_FORMATS.includes(ext)) throw new UsageError(`${command}: cannot write '.${ext}': -o must end in ${EXPORT_FORMATS.map((f) => `.${f}`).join(', ')}`);
  return ext;
}

/** An export's files ([{ name, bytes }], the model file first) renamed after `stem`: the model
 * file `stem.ext` and an OBJ's MTL `stem.mtl`, with the OBJ's `mtllib` line kept in step; images
 * keep their names (the MTL names them so). */
export function renamedExport(files, stem) {
  const ext = extname(files[0].name);
  const out = files.map((f, i) => ({ name: i === 0 ? `${stem}${ext}` : f.name, bytes: f.bytes }));
  if (ext.toLowerCase() === '.obj' && out.length > 1 && out[1].name.toLowerCase().endsWith('.mtl')) {
    out[1].name = `${stem}.mtl`;
    out[0].bytes = Buffer.from(Buffer.from(files[0].bytes).toString('utf8').replace(/^mtllib .*$/m, `mtllib ${stem}.mtl`));
  }
  return out;
}

/** Writes an export as OUT and, beside it, the rest (an OBJ's MTL named after OUT, its images).
 * Returns the paths written. */
export function writeExport(output, files) {
  const dir = dirname(output);
  const paths = [];
  for (const f of renamedExport(files, basename(output, extname(output)))) {
    const path = paths.length === 0 ? output : join(dir, f.name);
    try {
      writeFileSync(path, f.bytes);
    } catch (e) {
      const why = { ENOENT: 'no such directory', EISDIR: 'is a directory', EACCES: 'permission denied' }[e.code] ?? e.message;
      throw new UsageError(`cannot write '${path}': ${why}`);
    }
    paths.push(path);
  }
  return paths;
}

/**
 * Parses `args` against `spec`: { name: 'flag' | 'string' | 'number' | 'int' | 'vec3' }.
 * Returns { options, positional }. Unknown options and missing values are UsageErrors.
 */
export function parseArgs(args, spec, command) {
  const options = {};
  const positional = [];
  for (let i = 0; i < args.length; i++) {
    const a = args[i];
    if (!a.startsWith('--')) {
      if (a.startsWith('-') && a.length > 1 && !/^-\d/.test(a)) {
        if (a === '-o' && spec.o) {
          options.o = args[++i];
          if (options.o === undefined) throw new UsageError(`${command}: -o needs a file name`);
          continue;
        }
        throw new UsageError(`unknown option '${a}' (see meshscope --help)`);
      }
      positional.push(a);
      continue;
    }
    const [key, inline] = a.slice(2).split(/=(.*)/s, 2);
    const kind = spec[key];
    if (!kind) throw new UsageError(`unknown option '${a}' (see meshscope --help)`);
    if (kind === 'flag') {
      options[key] = true;
      continue;
    }
    const raw = inline ?? args[++i];
    if (raw === undefined) throw new UsageError(`${command}: --${key} needs a value`);
    options[key] = convert(raw, kind, key, command);
  }
  return { options, positional };
}

function convert(raw, kind, key, command) {
  const bad = (what) => new UsageError(`${command}: --${key} ${what}, got '${raw}'`);
  switch (kind) {
    case 'string':
      return raw;
    case 'number': {
      const x = Number(raw);
      if (raw.trim() === '' || !Number.isFinite(x)) throw bad('needs a number');
      return x;
    }
    case 'int': {
      const x = Number(raw);
      if (!Number.isInteger(x) || x < 0) throw bad('needs a whole number');
      return x;
    }
    case 'vec3': {
      const parts = raw.split(',').map((p) => Number(p));
      if (parts.length !== 3 || parts.some((p, k) => !Number.isFinite(p) || raw.split(',')[k].trim() === '')) throw bad('needs x,y,z');
      return parts;
    }
    default:
      if (Array.isArray(kind)) {
        if (!kind.includes(raw)) throw bad(`must be one of ${kind.join('|')}`);
        return raw;
      }
      throw new Error(`bad option kind for --${key}`);
  }
}

export const fmt = (x) => (Number.isInteger(x) ? x.toLocaleString('en-US') : Number(x.toPrecision(6)).toString());
