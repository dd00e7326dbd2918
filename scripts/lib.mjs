// Shared by the setup, build and test scripts: the repo root, a PATH that sees cargo's bin
// directory (rustup installs there, and a fresh shell may not have it), and command runners.
import { spawnSync } from 'node:child_process';
import { homedir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');

const cargoBin = join(process.env.CARGO_HOME ?? join(homedir(), '.cargo'), 'bin');
if (!(process.env.PATH ?? '').split(':').includes(cargoBin)) {
  process.env.PATH = `${cargoBin}:${process.env.PATH ?? ''}`;
}

/** Runs a command with inherited output; throws with the command line on failure. */
export function run(cmd, args, options = {}) {
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd: root, ...options });
  if (r.error) throw new Error(`${cmd}: ${r.error.message}`);
  if (r.status !== 0) throw new Error(`${[cmd, ...args].join(' ')} exited with ${r.status ?? r.signal}`);
}

/** Runs a command quietly and returns its stdout, or null when it is missing or fails. */
export function probe(cmd, args) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', cwd: root });
  return r.status === 0 ? r.stdout.trim() : null;
}

/** Times `fn` and prints one line; the label comes first so logs line up. */
export function step(label, fn) {
  const t0 = performance.now();
  const note = fn();
  const s = ((performance.now() - t0) / 1000).toFixed(1);
  console.log(`[meshscope] ${label}: ${note ?? 'done'} (${s} s)`);
}

/** Exits with one readable line instead of a stack trace. */
export function main(fn) {
  try {
    fn();
  } catch (e) {
    console.error(`[meshscope] ${e instanceof Error ? e.message : e}`);
    process.exit(1);
  }
}
