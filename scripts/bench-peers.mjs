#!/usr/bin/env node
// The benches' native peers, kept out of the tests: a Python venv in .cache/bench-venv with
// MeshLib pinned, so bench/collide.bench.mjs can time MeshLib in the same run as our core
// instead of quoting figures from another day. Made only when missing; never fatal: without
// python3, venv or the wheel the bench prints the quoted figures and says so. A failed install is
// remembered for a day (.cache/bench-venv.failed), so an offline machine does not wait on pip's
// timeouts at every `npm run bench`; BENCH_PEERS_RETRY=1 tries again at once.
import { existsSync, mkdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { probe, root, run, step } from './lib.mjs';

export const MESHLIB_VERSION = '3.1.4.297';
const venv = join(root, '.cache', 'bench-venv');
const python = join(venv, 'bin', 'python');
const failedMark = join(root, '.cache', 'bench-venv.failed');
const RETRY_AFTER_MS = 24 * 3600 * 1000;

/** Why the last install failed, while that is recent enough to trust; null otherwise. */
function recentFailure() {
  if (process.env.BENCH_PEERS_RETRY === '1' || !existsSync(failedMark)) return null;
  if (Date.now() - statSync(failedMark).mtimeMs > RETRY_AFTER_MS) return null;
  return readFileSync(failedMark, 'utf8').trim();
}

/** The installed wheel's version, read from its metadata (importing MeshLib takes a second). */
const installed = () => (existsSync(python) ? probe(python, ['-c', 'from importlib.metadata import version; print(version("meshlib"))']) : null);

/** The venv's python when it holds the pinned MeshLib, else null with why. */
export function meshlibPython() {
  const version = installed();
  if (version === MESHLIB_VERSION) return { python, why: null };
  return { python: null, why: version ? `MeshLib ${version} in ${venv}, not ${MESHLIB_VERSION}` : `no MeshLib venv (${venv}); node scripts/bench-peers.mjs makes it` };
}

/** Makes the venv and installs the pinned wheel unless it is there; a sentence either way. */
export function ensurePeers() {
  if (meshlibPython().python) return `MeshLib ${MESHLIB_VERSION} present`;
  const system = probe('python3', ['-c', 'import sys, venv; print(sys.executable)']);
  if (!system) return 'python3 with venv not found: the collide bench quotes MeshLib';
  const failed = recentFailure();
  if (failed) return `${failed} (not retried until a day after it; BENCH_PEERS_RETRY=1 retries now)`;
  const why = attemptInstall(system);
  if (why) {
    mkdirSync(dirname(failedMark), { recursive: true });
    writeFileSync(failedMark, `${why}\n`);
    return why;
  }
  rmSync(failedMark, { force: true });
  return `MeshLib ${MESHLIB_VERSION} installed in ${venv}`;
}

/** Null when the pinned wheel is in the venv afterwards, else a sentence saying why not. */
function attemptInstall(system) {
  try {
    if (!existsSync(python)) run(system, ['-m', 'venv', venv]);
    run(python, ['-m', 'pip', 'install', '--disable-pip-version-check', '--quiet', `meshlib==${MESHLIB_VERSION}`]);
  } catch (e) {
    return `MeshLib not installed (${e instanceof Error ? e.message : e}): the collide bench quotes it`;
  }
  const after = meshlibPython();
  return after.python ? null : `${after.why}: the collide bench quotes it`;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) step('bench peers', ensurePeers);
