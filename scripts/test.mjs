#!/usr/bin/env node
// `npm test`: everything CI checks, in the order that fails fastest, with a time per step.
import { main, root, run, step } from './lib.mjs';

const node = process.execPath;
const bin = (name) => `${root}/node_modules/.bin/${name}`;

main(() => {
  const t0 = performance.now();
  run(node, ['scripts/setup.mjs', '--browser']);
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
  run(node, ['scripts/build-wasm.mjs']);
  step('tsc --noEmit', () => run(bin('tsc'), ['--noEmit', '-p', '.']));
  step('tsc (benches, CLI, scripts)', () => run(bin('tsc'), ['--noEmit', '-p', 'tsconfig.scripts.json']));
  step('vite build', () => run(bin('vite'), ['build', '--logLevel', 'warn']));
  step('playwright', () => run(bin('playwright'), ['test']));
  console.log(`[meshscope] all checks passed in ${((performance.now() - t0) / 1000).toFixed(0)} s`);
});
