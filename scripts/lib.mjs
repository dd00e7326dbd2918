// Shared by the setup, build and test scripts: the repo root, a PATH that sees cargo's bin
// directory (rustup installs there, and a fresh shell may not have it), and command runners.
import { spawn, spawnSync } from 'node:child_process';
import { closeSync, mkdtempSync, openSync, readFileSync, writeFileSync } from 'node:fs';
import { homedir, setPriority, tmpdir } from 'node:os';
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

/** CPU seconds of the commands this process has waited for (Linux: cutime + cstime of
 * /proc/self/stat, in USER_HZ = 100 ticks), or null elsewhere. Wall time on a shared machine
 * says how busy the others were; this says what the step cost. A background command's time
 * counts toward the step during which it ended. */
function childCpu() {
  try {
    const fields = readFileSync('/proc/self/stat', 'utf8').split(') ')[1].split(' ');
    return (Number(fields[13]) + Number(fields[14])) / 100;
  } catch {
    return null;
  }
}

/** CPU seconds of every command this process has waited for so far (null off Linux). */
export const cpuSpent = childCpu;

/** Times `fn` and prints one line; the label comes first so logs line up. */
export function step(label, fn) {
  const t0 = performance.now();
  const cpu0 = childCpu();
  const note = fn();
  const s = ((performance.now() - t0) / 1000).toFixed(1);
  const cpu = cpu0 === null ? '' : `, ${(childCpu() - cpu0).toFixed(0)} CPU s`;
  console.log(`[meshscope] ${label}: ${note ?? 'done'} (${s} s${cpu})`);
}

/** Puts this process, and all it starts, at the lowest CPU priority. Where the kernel groups
 * tasks by session (autogroup: /proc/sys/kernel/sched_autogroup_enabled, on here and on many
 * distributions' kernels), nice only ranks the tasks inside one group and the groups share the
 * CPU evenly, so a `nice -n 19` compile in a session of its own (`start()` makes one) took as
 * much as the browser tests beside it. The group's own nice is raised too, but only when this
 * process leads its session, so a terminal's group is never touched. */
export function lowestPriority() {
  setPriority(19);
  try {
    const session = Number(readFileSync('/proc/self/stat', 'utf8').split(') ')[1].split(' ')[3]);
    if (session !== process.pid) return;
  } catch {
    return;
  }
  // The kernel takes one autogroup change per 100 ms from all unprivileged callers (EAGAIN).
  for (let tries = 0; tries < 50; tries++) {
    try {
      writeFileSync('/proc/self/autogroup', '19');
      return;
    } catch (e) {
      if (e?.code !== 'EAGAIN') return;
      Atomics.wait(new Int32Array(new SharedArrayBuffer(4)), 0, 0, 20);
    }
  }
}

const background = new Set();

/** Starts a command beside the steps that follow (a build that is only needed later): its
 * output goes to a log, shown whole when it fails, else only its `[meshscope]` lines and those
 * matching `show` (the
 * event loop runs at the `await`, later than the exit: the command's own step line has the
 * time). The process is killed if the script fails first. */
export function start(cmd, args, show = /^\[meshscope\]/) {
  const log = join(mkdtempSync(join(tmpdir(), 'meshscope-')), 'log');
  const fd = openSync(log, 'w');
  // Its own process group, so a failure elsewhere stops the whole build (cargo, rustc), not
  // just the command started.
  const child = spawn(cmd, args, { stdio: ['ignore', fd, fd], cwd: root, detached: true });
  closeSync(fd);
  background.add(child);
  return new Promise((resolve, reject) => {
    child.on('error', (e) => reject(new Error(`${cmd}: ${e.message}`)));
    child.on('exit', (code, signal) => {
      background.delete(child);
      const text = readFileSync(log, 'utf8');
      if (code === 0) {
        for (const line of text.split('\n').filter((l) => l.startsWith('[meshscope]') || show.test(l))) console.log(`${line} (in the background)`);
        resolve();
      } else {
        process.stdout.write(text);
        reject(new Error(`${[cmd, ...args].join(' ')} exited with ${code ?? signal} (in the background)`));
      }
    });
  });
}

/** Exits with one readable line instead of a stack trace; `fn` may be async. */
export async function main(fn) {
  try {
    await fn();
  } catch (e) {
    for (const child of background) {
      try {
        process.kill(-child.pid);
      } catch {
        // ended already; its exit event was still queued
      }
    }
    console.error(`[meshscope] ${e instanceof Error ? e.message : e}`);
    process.exit(1);
  }
}
