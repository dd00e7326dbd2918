#!/usr/bin/env node
// `npm test`: everything CI checks, in the order that fails fastest, with a time per step.
import { main, root, run, start, step } from './lib.mjs';

const node = process.execPath;
const bin = (name) => `${root}/node_modules/.bin/${name}`;

main(async () => {
  const t0 = performance.now();
  // Only the WASM builds need wasm-bindgen-cli; on a fresh machine its install (a release build
  // of ~7 min) runs beside the native cargo steps instead of before them.
  const bindgen = start(node, ['scripts/setup.mjs', '--wasm-bindgen']);
  run(node, ['scripts/setup.mjs', '--browser', '--no-wasm-bindgen']);
  step('cargo test', () => run('cargo', ['test', '--manifest-path', 'crate/Cargo.toml', '--quiet']));
  // The threads feature natively (rayon): one thread and four give the same results, and its
  // code passes clippy too.
  step('cargo test (threads)', () => run('cargo', ['test', '--manifest-path', 'crate/Cargo.toml', '--quiet', '--features', 'threads', '--test', 'threads']));
  step('cargo clippy', () =>
    run('cargo', ['clippy', '--manifest-path', 'crate/Cargo.toml', '--all-targets', '--quiet', '--', '-D', 'warnings']),
  );
  step('cargo clippy (threads)', () =>
    run('cargo', ['clippy', '--manifest-path', 'crate/Cargo.toml', '--all-targets', '--features', 'threads', '--quiet', '--', '-D', 'warnings']),
  );
  await bindgen;
  run(node, ['scripts/build-wasm.mjs']);
  step('tsc --noEmit', () => run(bin('tsc'), ['--noEmit', '-p', '.']));
  step('tsc (benches, CLI, scripts)', () => run(bin('tsc'), ['--noEmit', '-p', 'tsconfig.scripts.json']));
  step('vite build', () => run(bin('vite'), ['build', '--logLevel', 'warn']));
  // playwright.config.ts: most specs, then the timing- and memory-sensitive ones (one worker
  // each; MESHSCOPE_PW_WORKERS=2 gives the first two). Run apart, so a failure in the first
  // half still lets the second run.
  const failed = [];
  for (const [label, project] of [['playwright (most specs)', ['--project', 'parallel']], ['playwright (timing, memory, cancel)', ['--project', 'serial', '--no-deps']]]) {
    try {
      step(label, () => run(bin('playwright'), ['test', ...project]));
    } catch (e) {
      failed.push(e instanceof Error ? e.message : String(e));
    }
  }
  if (failed.length) throw new Error(failed.join('; '));
  console.log(`[meshscope] all checks passed in ${((performance.now() - t0) / 1000).toFixed(0)} s`);
});
