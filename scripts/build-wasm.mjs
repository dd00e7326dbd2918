#!/usr/bin/env node
// Builds the core twice:
// - plain (web/src/wasm): stable Rust, one thread; the CLI and any page without cross-origin
//   isolation use it. One `--target web` glue, which Node loads with initSync.
//   `--experimental-reset-state-function` lets the worker start a fresh instance after a panic
//   instead of dying with it.
// - threaded (web/src/wasm-threads): the `threads` feature on nightly with atomics and a
//   std rebuilt for them (`-Z build-std`), in its own target dir so neither build invalidates
//   the other. The worker picks it when the page is cross-origin isolated. Shared memory
//   cannot be reset, so a panic there restarts the whole worker (client.ts); no reset flag.
//   Without nightly (setup.mjs could not install it) a stub that re-exports the plain glue
//   takes its place, and the worker sees `threadsBuilt === false`.
// `--plain-only` skips the threaded build (MESHSCOPE_THREADS=0 does too), `--threads-only` the
// plain one, and `--no-bindgen` the glue: scripts/test.mjs compiles both at once (two toolchains,
// two target dirs, so no shared lock; each is mostly one core: `lto`, one codegen unit) while
// wasm-bindgen-cli is still being installed, then runs this again for the glue (cargo: no-ops).
import { existsSync, mkdirSync, readdirSync, renameSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { main, probe, root, run, step } from './lib.mjs';

const TARGET = 'wasm32-unknown-unknown';
const plainWasm = join(root, 'crate', 'target', TARGET, 'release', 'meshscope.wasm');
const plainOut = join(root, 'web', 'src', 'wasm');
const threadsTargetDir = join(root, 'crate', 'target', 'threads');
const threadsWasm = join(threadsTargetDir, TARGET, 'release', 'meshscope.wasm');
const threadsOut = join(root, 'web', 'src', 'wasm-threads');
/** WASM memory ends at 4 GiB; a shared memory must declare its maximum (rustc's default is 1 GiB). */
const MAX_MEMORY = 4 * 1024 * 1024 * 1024;
const THREADS_RUSTFLAGS = '-C target-feature=+atomics,+bulk-memory,+mutable-globals,+simd128';
// Since nightly-2025-10-03 (rust-lang/rust#147225) atomics no longer imply a shared memory:
// the link asks for it, and exports the TLS symbols wasm-bindgen's thread transform needs.
// Given to the final crate only (`cargo rustc -- …`), so std and the dependencies stay built.
const THREADS_LINK = ['--shared-memory', '--import-memory', `--max-memory=${MAX_MEMORY}`, ...['__wasm_init_tls', '__tls_size', '__tls_align', '__tls_base'].map((s) => `--export=${s}`)].flatMap((a) => ['-C', `link-arg=${a}`]);

const fresh = (out, wasm) => existsSync(out) && existsSync(wasm) && statSync(out).mtimeMs >= statSync(wasm).mtimeMs;

function bindgen(wasm, outDir, extra, optFeatures = []) {
  const glue = join(outDir, 'meshscope_bg.wasm');
  if (fresh(glue, wasm) && existsSync(join(outDir, 'meshscope.js'))) return 'up to date';
  rmSync(outDir, { recursive: true, force: true });
  run('wasm-bindgen', ['--target', 'web', ...extra, '--out-dir', outDir, '--out-name', 'meshscope', wasm]);
  const opt = wasmOpt(glue, optFeatures);
  return `${outDir.slice(root.length + 1)} (${(statSync(glue).size / 1024).toFixed(0)} KiB${opt})`;
}

/** binaryen's wasm-opt (npm `binaryen`) over a glue's module, in place: what emscripten runs
 * over meshoptimizer's. Floating point is left as it is (no fast-math), so every output stays
 * bit for bit. Measured in Node (same process, alternating, README session 15): fast simplify
 * fandisk and bunny about 3% less CPU, the warm collision query 5-7% less.
 * `-ocimfs 50`: binaryen by default inlines every function that has one caller, however large,
 * and V8 compiles and tiers up per function, so the whole -O3 made the browser's first 1M load
 * slower (plain pick → card 907 / 1,423 ms against 705 / 880, TurboFan's CPU 400-600 ms against
 * 130-160): only small single-caller functions are inlined, and the first load is as without
 * wasm-opt; the per-line parse calls and the 32k-triangle pieces stay calls of their own.
 * Half a minute of one core per build. The module loses its function names (a profile shows
 * wasm-function[N]): MESHSCOPE_WASM_OPT=0 skips it. Written beside and renamed, so a failed run
 * leaves no half-written module that `fresh` would take as built. Rust's wasm32 output uses
 * these features; the threaded build adds `threads`. */
const WASM_OPT_FEATURES = ['simd', 'bulk-memory', 'nontrapping-float-to-int', 'sign-ext', 'mutable-globals', 'multivalue', 'reference-types'];
const WASM_OPT_ARGS = ['-O3', '--one-caller-inline-max-function-size', '50'];

function wasmOpt(module, extraFeatures) {
  if (process.env.MESHSCOPE_WASM_OPT === '0') return '; wasm-opt skipped (MESHSCOPE_WASM_OPT=0)';
  const bin = join(root, 'node_modules', '.bin', 'wasm-opt');
  if (!existsSync(bin)) return '; wasm-opt skipped: not installed (node scripts/setup.mjs)';
  const out = `${module}.opt`;
  const features = [...WASM_OPT_FEATURES, ...extraFeatures].map((f) => `--enable-${f}`);
  run(bin, [...WASM_OPT_ARGS, ...features, module, '-o', out]);
  renameSync(out, module);
  return `, wasm-opt ${WASM_OPT_ARGS.join(' ')}`;
}

/** wasm-bindgen-rayon's worker helper imports the glue as `../../..` (the out dir): a
 * package.json there names the module, as a bundler expects. The `threadsBuilt` marker tells
 * the worker this glue is the real threaded one. */
function markThreaded() {
  writeFileSync(join(threadsOut, 'package.json'), `${JSON.stringify({ name: 'meshscope-threads', type: 'module', main: 'meshscope.js', module: 'meshscope.js', sideEffects: true }, null, 2)}\n`);
  writeFileSync(join(threadsOut, 'built.js'), 'export const threadsBuilt = true;\n');
  writeFileSync(join(threadsOut, 'built.d.ts'), 'export declare const threadsBuilt: boolean;\n');
}

/** The plain glue under the threaded name, so the worker and the bundle stay the same. */
function writeStub(why) {
  rmSync(threadsOut, { recursive: true, force: true });
  mkdirSync(threadsOut, { recursive: true });
  const note = `// Stub (${why}): the plain build under the threaded name; written by scripts/build-wasm.mjs.\n`;
  writeFileSync(join(threadsOut, 'meshscope.js'), `${note}export * from '../wasm/meshscope.js';\nexport { default } from '../wasm/meshscope.js';\nexport function initThreadPool() { return Promise.reject(new Error('no threaded build')); }\nexport function threadPoolStarted() {}\n`);
  writeFileSync(join(threadsOut, 'meshscope.d.ts'), `${note}export * from '../wasm/meshscope.js';\nexport { default } from '../wasm/meshscope.js';\nexport function initThreadPool(num_threads: number): Promise<any>;\nexport function threadPoolStarted(): void;\n`);
  writeFileSync(join(threadsOut, 'built.js'), 'export const threadsBuilt = false;\n');
  writeFileSync(join(threadsOut, 'built.d.ts'), 'export declare const threadsBuilt: boolean;\n');
}

function nightlyReady() {
  if (process.env.MESHSCOPE_THREADS === '0' || flag('--plain-only')) return 'turned off (MESHSCOPE_THREADS=0 / --plain-only)';
  if (!probe('rustc', ['+nightly', '--version'])) return 'no nightly toolchain (node scripts/setup.mjs installs it)';
  const sysroot = probe('rustc', ['+nightly', '--print', 'sysroot']);
  if (!sysroot || !existsSync(join(sysroot, 'lib', 'rustlib', 'src', 'rust', 'library'))) return 'nightly lacks rust-src (node scripts/setup.mjs adds it)';
  return null;
}

const flag = (name) => process.argv.includes(name);
const withGlue = !flag('--no-bindgen');

main(() => {
  if (!flag('--threads-only')) {
    step('cargo build (wasm32, release)', () => {
      run('cargo', ['build', '--manifest-path', 'crate/Cargo.toml', '--lib', '--release', '--target', TARGET]);
    });
    if (withGlue) step('wasm-bindgen', () => bindgen(plainWasm, plainOut, ['--experimental-reset-state-function']));
  }

  const missing = nightlyReady();
  if (missing) {
    if (withGlue) {
      step('threaded build', () => {
        writeStub(missing);
        return `skipped: ${missing}; the app runs single-threaded`;
      });
    }
    return;
  }
  step('cargo build (wasm32, threads, nightly)', () => {
    const args = ['+nightly', 'rustc', '--manifest-path', 'crate/Cargo.toml', '--lib', '--release', '--target', TARGET, '--features', 'threads', '--target-dir', threadsTargetDir, '-Z', 'build-std=std,panic_abort', '--', ...THREADS_LINK];
    // RUSTFLAGS replaces .cargo/config.toml's target rustflags (simd128 is in ours).
    run('cargo', args, { env: { ...process.env, RUSTFLAGS: THREADS_RUSTFLAGS } });
  });
  if (!withGlue) return;
  step('wasm-bindgen (threads)', () => {
    const stub = existsSync(join(threadsOut, 'built.js')) && !existsSync(join(threadsOut, 'snippets'));
    if (stub) rmSync(threadsOut, { recursive: true, force: true });
    const note = bindgen(threadsWasm, threadsOut, [], ['threads']);
    if (!readdirSync(threadsOut).includes('snippets')) throw new Error('the threaded glue has no wasm-bindgen-rayon snippet');
    markThreaded();
    return note;
  });
});
