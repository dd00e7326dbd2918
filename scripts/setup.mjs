#!/usr/bin/env node
// Installs what a fresh machine of our kind lacks, skipping every step already satisfied so a
// second run costs a few probes. `--browser` also provides Debian's Chromium for Playwright
// (`npx playwright install` cannot download browsers here).
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { main, probe, root, run, step } from './lib.mjs';

const WASM_TARGET = 'wasm32-unknown-unknown';
const CHROMIUM = '/usr/bin/chromium';

function npmDeps() {
  const lock = join(root, 'package-lock.json');
  const marker = join(root, 'node_modules', '.meshscope-lock-hash');
  const hash = createHash('sha256').update(readFileSync(lock)).digest('hex');
  if (existsSync(marker) && readFileSync(marker, 'utf8') === hash) return 'up to date';
  run('npm', ['ci', '--no-audit', '--no-fund']);
  writeFileSync(marker, hash);
  return 'installed (npm ci)';
}

function rustTarget() {
  if (!probe('cargo', ['--version'])) throw new Error('cargo not found: install Rust with rustup first');
  const installed = probe('rustup', ['target', 'list', '--installed']) ?? '';
  if (installed.split('\n').includes(WASM_TARGET)) return `${WASM_TARGET} present`;
  run('rustup', ['target', 'add', WASM_TARGET]);
  return `${WASM_TARGET} added`;
}

/** The threaded build (scripts/build-wasm.mjs): nightly with rust-src (for `-Z build-std`) and
 * the wasm32 target. Never fatal: without them the build degrades to the plain core, and says so. */
function nightly() {
  if (process.env.MESHSCOPE_THREADS === '0') return 'skipped (MESHSCOPE_THREADS=0)';
  const added = [];
  try {
    if (!probe('rustc', ['+nightly', '--version'])) {
      console.log('[meshscope] installing the nightly toolchain for the threaded build (once)');
      run('rustup', ['toolchain', 'install', 'nightly', '--profile', 'minimal', '--component', 'rust-src']);
      added.push('nightly');
    }
    const components = probe('rustup', ['+nightly', 'component', 'list', '--installed']) ?? '';
    if (!components.split('\n').some((c) => c.startsWith('rust-src'))) {
      run('rustup', ['+nightly', 'component', 'add', 'rust-src']);
      added.push('rust-src');
    }
    const targets = probe('rustup', ['+nightly', 'target', 'list', '--installed']) ?? '';
    if (!targets.split('\n').includes(WASM_TARGET)) {
      run('rustup', ['+nightly', 'target', 'add', WASM_TARGET]);
      added.push(WASM_TARGET);
    }
  } catch (e) {
    return `not available (${e instanceof Error ? e.message : e}): the app will run single-threaded`;
  }
  const version = probe('rustc', ['+nightly', '--version']) ?? 'nightly';
  return added.length ? `${version}: added ${added.join(', ')}` : `${version} present`;
}

/** The CLI must match the crate's pinned wasm-bindgen exactly, or the glue will not load. */
function wasmBindgen() {
  const toml = readFileSync(join(root, 'crate', 'Cargo.toml'), 'utf8');
  const version = /^wasm-bindgen\s*=\s*"=([0-9.]+)"/m.exec(toml)?.[1];
  if (!version) throw new Error('crate/Cargo.toml must pin wasm-bindgen as "=X.Y.Z"');
  const have = probe('wasm-bindgen', ['--version']);
  if (have === `wasm-bindgen ${version}`) return `${have} present`;
  console.log(`[meshscope] installing wasm-bindgen-cli ${version} (found: ${have ?? 'none'}); this takes a few minutes once`);
  // --locked fails on this registry (a yanked webpki-roots), so resolve fresh. A debug build:
  // measured 386 CPU s to build against 761 for release, and each of our two bindgen runs takes
  // 3.6 s instead of 0.4 (a fresh machine builds it once and runs it twice).
  run('cargo', ['install', 'wasm-bindgen-cli', '--version', version, '--force', '--debug']);
  return `wasm-bindgen ${version} installed`;
}

function chromium() {
  if (existsSync(CHROMIUM)) return `${CHROMIUM} present`;
  const asRoot = process.getuid?.() === 0 ? [] : ['sudo', '-n'];
  const apt = (...args) => (asRoot.length ? run(asRoot[0], [...asRoot.slice(1), 'apt-get', ...args]) : run('apt-get', args));
  apt('update');
  apt('install', '-y', 'chromium');
  if (!existsSync(CHROMIUM)) throw new Error(`apt-get installed chromium but ${CHROMIUM} is missing`);
  return 'chromium installed';
}

// `--wasm-bindgen` alone, or everything else with `--no-wasm-bindgen`: scripts/test.mjs builds
// the CLI (minutes on a fresh machine) while cargo tests, which do not need it.
const flag = (name) => process.argv.includes(name);
main(() => {
  if (flag('--wasm-bindgen')) return step('wasm-bindgen', wasmBindgen);
  step('npm dependencies', npmDeps);
  step('rust target', rustTarget);
  if (!flag('--no-wasm-bindgen')) step('wasm-bindgen', wasmBindgen);
  step('nightly (threads)', nightly);
  if (flag('--browser')) step('browser', chromium);
});
