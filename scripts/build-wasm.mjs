#!/usr/bin/env node
// Builds the core for the browser worker and the Node CLI alike: one `--target web` glue, which
// Node loads with initSync. `--experimental-reset-state-function` lets the worker start a fresh
// instance after a panic instead of dying with it.
import { existsSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { main, root, run, step } from './lib.mjs';

const wasm = join(root, 'crate', 'target', 'wasm32-unknown-unknown', 'release', 'meshscope.wasm');
const outDir = join(root, 'web', 'src', 'wasm');

main(() => {
  step('cargo build (wasm32, release)', () => {
    run('cargo', ['build', '--manifest-path', 'crate/Cargo.toml', '--lib', '--release', '--target', 'wasm32-unknown-unknown']);
  });
  step('wasm-bindgen', () => {
    const glue = join(outDir, 'meshscope_bg.wasm');
    if (existsSync(glue) && statSync(glue).mtimeMs >= statSync(wasm).mtimeMs) return 'up to date';
    run('wasm-bindgen', ['--target', 'web', '--experimental-reset-state-function', '--out-dir', outDir, '--out-name', 'meshscope', wasm]);
    return `web/src/wasm (${(statSync(glue).size / 1024).toFixed(0)} KiB)`;
  });
});
