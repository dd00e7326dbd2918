#!/usr/bin/env node
// `npm test`: everything CI checks, with a time per step. Two cores and two chains: the WASM
// builds → glue → vite → the browser tests (the critical path: Chromium on SwiftShader keeps
// more than one core busy), and the native cargo steps, which need no WASM. The cargo chain
// starts first at the lowest priority (`--idle`: nice 19, its session's autogroup too) and keeps
// it to the end, so it takes only what the critical path leaves idle (the core the plain WASM
// build frees, the gaps between the page's bursts):
//   1. wasm-bindgen-cli's install and both WASM compiles at once (each mostly one core), the
//      cargo chain beside them;
//   2. the glue and vite build; tsc beside the browser tests, also at the lowest priority;
//   3. Playwright's first project, then at once the timing- and memory-sensitive one (a
//      lowest-priority compile beside it yields the CPU at each wake-up of the page's threads);
//   4. whatever is left of the cargo chain.
// `node scripts/test.mjs --step LABEL -- CMD ARGS…` runs one command as a timed step (how a
// background command gets its own step line); `--native` runs the cargo chain.
import { connect } from 'node:net';
import { cpuSpent, lowestPriority, main, root, run, start, step } from './lib.mjs';

const node = process.execPath;
const bin = (name) => `${root}/node_modules/.bin/${name}`;

/** Resolves once nothing accepts connections on the port (at most 15 s; the run then finds out). */
async function portFree(port) {
  const taken = () =>
    new Promise((resolve) => {
      const socket = connect({ port, host: 'localhost' });
      socket.once('connect', () => (socket.destroy(), resolve(true)));
      socket.once('error', () => resolve(false));
    });
  for (let i = 0; i < 150 && (await taken()); i++) await new Promise((r) => setTimeout(r, 100));
}

const message = (e) => (e instanceof Error ? e.message : String(e));

/** Settles every promise; throws one error naming every failure. */
async function all(promises) {
  const failed = (await Promise.allSettled(promises)).filter((r) => r.status === 'rejected');
  if (failed.length) throw new Error(failed.map((r) => message(r.reason)).join('; '));
}

/** The native cargo steps, one after another; each runs even when one before it failed. */
function nativeChain() {
  const failed = [];
  const manifest = ['--manifest-path', 'crate/Cargo.toml', '--quiet'];
  const cargo = (label, args) => {
    try {
      step(label, () => run('cargo', args));
    } catch (e) {
      failed.push(message(e));
    }
  };
  // The crate's rustfmt.toml is the layout: a change that skips `cargo fmt` fails here.
  cargo('cargo fmt --check', ['fmt', '--manifest-path', 'crate/Cargo.toml', '--check']);
  cargo('cargo test', ['test', ...manifest]);
  // The threads feature natively (rayon): one thread and four give the same results.
  cargo('cargo test (threads)', ['test', ...manifest, '--features', 'threads', '--test', 'threads']);
  cargo('cargo clippy', ['clippy', ...manifest, '--all-targets', '--', '-D', 'warnings']);
  cargo('cargo clippy (threads)', ['clippy', ...manifest, '--all-targets', '--features', 'threads', '--', '-D', 'warnings']);
  if (failed.length) throw new Error(failed.join('; '));
}

async function checks() {
  const t0 = performance.now();
  // A fresh clone has nothing to reuse: incremental state is pure cost (CI=true is .ci/run).
  if (process.env.CI && !process.env.CARGO_INCREMENTAL) process.env.CARGO_INCREMENTAL = '0';
  run(node, ['scripts/setup.mjs', '--browser', '--no-wasm-bindgen']);

  // Every step below runs even when one before it failed (the browser tests need the WASM);
  // the failures are listed at the end.
  const failed = [];
  const attempt = async (fn) => {
    try {
      await fn();
    } catch (e) {
      failed.push(message(e));
    }
  };
  /** This script in the background at the lowest priority. */
  const idle = (args, show) => start(node, ['scripts/test.mjs', '--idle', ...args], show);
  const idleStep = (label, cmd, args) => idle(['--step', label, '--', cmd, ...args]);
  // The native target dir's lock (target/debug) is not the WASM builds' (target/<triple>/release,
  // target/release, target/threads), so nothing here waits on them.
  const native = attempt(() => idle(['--native'], /^\[meshscope\]|^test result:/));

  // Only the glue needs wasm-bindgen-cli (a build of minutes on a fresh machine): both WASM
  // compiles run beside its install, and the glue after it.
  let built = false;
  await attempt(async () => {
    const bindgen = start(node, ['scripts/setup.mjs', '--wasm-bindgen']);
    const threaded = start(node, ['scripts/build-wasm.mjs', '--threads-only', '--no-bindgen']);
    const plain = new Promise((resolve) => resolve(run(node, ['scripts/build-wasm.mjs', '--plain-only', '--no-bindgen'])));
    await all([bindgen, threaded, plain]);
    run(node, ['scripts/build-wasm.mjs']);
    step('vite build', () => run(bin('vite'), ['build', '--logLevel', 'warn']));
    built = true;
  });
  if (built) {
    // tsc checks and emits nothing: off the critical path, beside the browser tests.
    const types = attempt(() => idleStep('tsc --noEmit', bin('tsc'), ['--noEmit', '-p', '.'])).then(() =>
      attempt(() => idleStep('tsc (benches, CLI, scripts)', bin('tsc'), ['--noEmit', '-p', 'tsconfig.scripts.json'])),
    );
    // playwright.config.ts: most specs, then the timing- and memory-sensitive ones (`--no-deps`:
    // they run even when the first project failed).
    await attempt(() => step('playwright (most specs)', () => run(bin('playwright'), ['test', '--project', 'parallel'])));
    // Playwright SIGKILLs its server's group and waits for the shell only: the first project's
    // vite may hold the port a moment longer, and the second project's start would fail on it.
    await portFree(Number(process.env.MESHSCOPE_PW_PORT ?? 4173));
    await attempt(() => step('playwright (timing, memory, cancel)', () => run(bin('playwright'), ['test', '--project', 'serial', '--no-deps'])));
    await types;
  } else {
    failed.push('the browser tests and tsc did not run (no WASM build)');
  }
  await native;
  const spent = `${((performance.now() - t0) / 1000).toFixed(0)} s, ${cpuSpent()?.toFixed(0) ?? '?'} CPU s`;
  if (failed.length) throw new Error(`${failed.length} failed (${spent}): ${failed.join('; ')}`);
  console.log(`[meshscope] all checks passed in ${spent}`);
}

// `--idle` first: at the lowest priority (a background step beside the critical path).
const argv = process.argv.slice(2);
if (argv[0] === '--idle') {
  argv.shift();
  lowestPriority();
}
if (argv[0] === '--step') {
  const [label, dashes, cmd, ...args] = argv.slice(1);
  main(() => {
    if (dashes !== '--' || !cmd) throw new Error('usage: test.mjs [--idle] --step LABEL -- CMD ARGS…');
    step(label, () => run(cmd, args));
  });
} else if (argv[0] === '--native') {
  main(nativeChain);
} else {
  main(checks);
}
