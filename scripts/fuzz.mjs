#!/usr/bin/env node
// `npm run fuzz [-- --seconds S] [--target NAME] [--update-corpus]`: coverage-guided fuzzing of
// the core (crate/fuzz). Installs what is missing (the nightly toolchain with rust-src, and
// cargo-fuzz), then runs each target for S seconds (default 60), one after another: the
// machine is shared, so never two at once. New inputs go to a scratch corpus under
// crate/fuzz/target; --update-corpus merges them into the kept corpus and minimises it
// (`cargo fuzz cmin`). libFuzzer runs in fork mode with -ignore_crashes, so one known bug does
// not end the search: every crash leaves its input in crate/fuzz/artifacts/TARGET/, and the
// run fails after all targets have run. Turn each into a test in crate/tests/it/repro/ (and a `mod` line in tests/it/repro.rs).
//
// No sanitizer (`-s none`): the core has no `unsafe`, so AddressSanitizer would find nothing
// Rust's own checks do not, at half the executions; debug assertions and overflow checks stay
// on (crate/fuzz/Cargo.toml).
import { cpSync, existsSync, mkdirSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { main, probe, root, run, step } from './lib.mjs';

const TARGETS = ['obj_stats', 'obj_simplify', 'collide', 'sphere', 'bounds_levels'];
const crate = join(root, 'crate');
const fuzzDir = join(crate, 'fuzz');

function arg(name, fallback) {
  const i = process.argv.indexOf(name);
  return i >= 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}

function nightly() {
  const toolchains = probe('rustup', ['toolchain', 'list']) ?? '';
  if (!toolchains.split('\n').some((l) => l.startsWith('nightly'))) {
    run('rustup', ['toolchain', 'install', 'nightly', '--profile', 'minimal']);
  }
  const components = probe('rustup', ['component', 'list', '--toolchain', 'nightly', '--installed']) ?? '';
  if (!components.split('\n').some((c) => c.startsWith('rust-src'))) {
    run('rustup', ['component', 'add', 'rust-src', '--toolchain', 'nightly']);
    return 'nightly + rust-src installed';
  }
  return 'nightly + rust-src present';
}

function cargoFuzz() {
  const have = probe('cargo', ['fuzz', '--version']);
  if (have) return `${have} present`;
  run('cargo', ['install', 'cargo-fuzz']);
  return 'cargo-fuzz installed';
}

/** One target for `seconds`; returns { target, runs, crashes, timeouts, ooms }. */
function fuzz(target, seconds) {
  const work = join(fuzzDir, 'target', 'corpus-work', target);
  const kept = join(fuzzDir, 'corpus', target);
  mkdirSync(work, { recursive: true });
  mkdirSync(kept, { recursive: true });
  const args = ['+nightly', 'fuzz', 'run', '-s', 'none', target, work, kept, '--',
    `-max_total_time=${seconds}`, '-timeout=10', '-rss_limit_mb=2048', '-fork=1', '-ignore_crashes=1',
    '-ignore_timeouts=1', '-ignore_ooms=1'];
  const r = spawnSync('cargo', args, { cwd: crate, encoding: 'utf8', stdio: ['ignore', 'ignore', 'pipe'],
    maxBuffer: 1 << 28 });
  const log = r.stderr ?? '';
  // Fork mode's progress lines: "#N: cov: … oom/timeout/crash: a/b/c time: …".
  const last = [...log.matchAll(/^#(\d+):.*oom\/timeout\/crash: (\d+)\/(\d+)\/(\d+)/gm)].at(-1);
  if (r.status !== 0 && !last) {
    process.stderr.write(log.slice(-4000));
    throw new Error(`cargo fuzz run ${target} exited with ${r.status}`);
  }
  const [runs, ooms, timeouts, crashes] = last ? last.slice(1).map(Number) : [0, 0, 0, 0];
  return { target, runs, crashes, timeouts, ooms };
}

function updateCorpus(target) {
  const work = join(fuzzDir, 'target', 'corpus-work', target);
  const kept = join(fuzzDir, 'corpus', target);
  if (!existsSync(work) || readdirSync(work).length === 0) return 'nothing new';
  cpSync(work, kept, { recursive: true });
  run('cargo', ['+nightly', 'fuzz', 'cmin', '-s', 'none', target, kept], { cwd: crate });
  return `${readdirSync(kept).length} inputs after cmin`;
}

main(() => {
  const seconds = Number(arg('--seconds', '60'));
  if (!Number.isFinite(seconds) || seconds <= 0) throw new Error('--seconds wants a positive number');
  const only = arg('--target', null);
  if (only && !TARGETS.includes(only)) throw new Error(`--target: one of ${TARGETS.join(', ')}`);
  step('nightly toolchain', nightly);
  step('cargo-fuzz', cargoFuzz);
  step('build fuzz targets', () => run('cargo', ['+nightly', 'fuzz', 'build', '-s', 'none'], { cwd: crate }));
  const results = [];
  for (const target of only ? [only] : TARGETS) {
    step(`fuzz ${target} (${seconds} s)`, () => {
      const r = fuzz(target, seconds);
      results.push(r);
      const bad = r.crashes + r.timeouts + r.ooms;
      return `${r.runs} executions, ${bad ? `${r.crashes} crashes, ${r.timeouts} timeouts, ${r.ooms} OOMs` : 'no crash'}`;
    });
    if (process.argv.includes('--update-corpus')) step(`corpus ${target}`, () => updateCorpus(target));
  }
  console.log('\n| target | seconds | executions | crashes | timeouts | OOMs |\n|---|---|---|---|---|---|');
  for (const r of results) console.log(`| ${r.target} | ${seconds} | ${r.runs} | ${r.crashes} | ${r.timeouts} | ${r.ooms} |`);
  const bad = results.filter((r) => r.crashes + r.timeouts + r.ooms > 0);
  if (bad.length) {
    throw new Error(`${bad.map((r) => r.target).join(', ')} failed: inputs in crate/fuzz/artifacts/`);
  }
});
