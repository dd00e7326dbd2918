#!/usr/bin/env node
// `npm test`: everything CI checks, with a time per step. On two cores the long poles are the
// browser tests (one worker) and the native cargo steps, which need nothing from each other but
// the machine, so they run side by side:
//   1. wasm-bindgen-cli's install and both WASM compiles at once (each mostly one core);
//   2. the glue, tsc, vite build;
//   3. Playwright's first project beside the native cargo steps (those under `nice`: the page's
//      timeouts need the CPU more than a compile does);
//   4. the timing- and memory-sensitive project alone.
// `node scripts/test.mjs --step LABEL -- CMD ARGS…` runs one command as a timed step (how a
// background command gets its own step line).
import { cpuSpent, main, probe, root, run, start, step } from './lib.mjs';

const node = process.execPath;
const bin = (name) => `${root}/node_modules/.bin/${name}`;

if (process.argv[2] === '--step') {
  const [label, dashes, cmd, ...args] = process.argv.slice(3);
  main(() => {
    if (dashes !== '--' || !cmd) throw new Error('usage: test.mjs --step LABEL -- CMD ARGS…');
    step(label, () => run(cmd, args));
  });
} else {
  main(checks);
}

/** A timed step in the background: its output is shown whole only if it fails. */
const startStep = (label, cmd, args, show) => start(node, ['scripts/test.mjs', '--step', label, '--', cmd, ...args], show);

/** Settles every promise; throws one error naming every failure. */
async function all(promises) {
  const failed = (await Promise.allSettled(promises)).filter((r) => r.status === 'rejected');
  if (failed.length) throw new Error(failed.map((r) => (r.reason instanceof Error ? r.reason.message : String(r.reason))).join('; '));
}

async function checks() {
  const t0 = performance.now();
  // A fresh clone has nothing to reuse: incremental state is pure cost (CI=true is .ci/run).
  if (process.env.CI && !process.env.CARGO_INCREMENTAL) process.env.CARGO_INCREMENTAL = '0';
  run(node, ['scripts/setup.mjs', '--browser', '--no-wasm-bindgen']);

  // Only the glue needs wasm-bindgen-cli (a build of minutes on a fresh machine): both WASM
  // compiles run beside its install, and the glue after it.
  const bindgen = start(node, ['scripts/setup.mjs', '--wasm-bindgen']);
  const threaded = start(node, ['scripts/build-wasm.mjs', '--threads-only', '--no-bindgen']);
  const plain = new Promise((resolve) => resolve(run(node, ['scripts/build-wasm.mjs', '--plain-only', '--no-bindgen'])));
  await all([bindgen, threaded, plain]);
  run(node, ['scripts/build-wasm.mjs']);
  step('tsc --noEmit', () => run(bin('tsc'), ['--noEmit', '-p', '.']));
  step('tsc (benches, CLI, scripts)', () => run(bin('tsc'), ['--noEmit', '-p', 'tsconfig.scripts.json']));
  step('vite build', () => run(bin('vite'), ['build', '--logLevel', 'warn']));

  // playwright.config.ts: most specs, then the timing- and memory-sensitive ones. Every step
  // below runs even when one before it failed; the failures are listed at the end.
  const failed = [];
  const attempt = async (fn) => {
    try {
      await fn();
    } catch (e) {
      failed.push(e instanceof Error ? e.message : String(e));
    }
  };
  const browser = startStep('playwright (most specs)', bin('playwright'), ['test', '--project', 'parallel'], /^ +\d+ (passed|failed|flaky|skipped|did not run)/);
  const nice = probe('nice', ['true']) !== null;
  const cargo = (label, args) => attempt(() => step(label, () => (nice ? run('nice', ['-n', '10', 'cargo', ...args]) : run('cargo', args))));
  const manifest = ['--manifest-path', 'crate/Cargo.toml', '--quiet'];
  await cargo('cargo test', ['test', ...manifest]);
  // The threads feature natively (rayon): one thread and four give the same results.
  await cargo('cargo test (threads)', ['test', ...manifest, '--features', 'threads', '--test', 'threads']);
  await cargo('cargo clippy', ['clippy', ...manifest, '--all-targets', '--', '-D', 'warnings']);
  await cargo('cargo clippy (threads)', ['clippy', ...manifest, '--all-targets', '--features', 'threads', '--', '-D', 'warnings']);
  await attempt(() => browser);
  await attempt(() => step('playwright (timing, memory, cancel)', () => run(bin('playwright'), ['test', '--project', 'serial', '--no-deps'])));
  const spent = `${((performance.now() - t0) / 1000).toFixed(0)} s, ${cpuSpent()?.toFixed(0) ?? '?'} CPU s`;
  if (failed.length) throw new Error(`${failed.length} failed (${spent}): ${failed.join('; ')}`);
  console.log(`[meshscope] all checks passed in ${spent}`);
}
