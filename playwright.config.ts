import { defineConfig } from '@playwright/test';

// Debian's Chromium with SwiftShader: a real WebGL context without a GPU. The background
// networking flags keep Chromium from dialling out of this closed network at every start.
// MESHSCOPE_PW_PORT lets two runs on one machine (two developers' sessions) keep their servers apart.
const port = Number(process.env.MESHSCOPE_PW_PORT ?? 4173);

// Two projects: what measures time, memory or threads, or cancels a job mid-run (a second worker
// would stretch or shrink the window it aims for) runs last, on one worker: the files below
// whole, and elsewhere the tests tagged @serial (cancels, responsiveness, the collide levels
// experiment, which times its queries). The first project runs on one worker too: on an idle
// 2-core machine two workers took 14.2 min for its 192 tests against about 12.8 on one (the
// page, SwiftShader and the core share the same two cores), and one test's route handler
// raced the page's teardown there. MESHSCOPE_PW_WORKERS=2 tries two.
// The grep string is "project file describe… title tags", so one pattern splits both ways.
const alone = /(^| )(memory|limits|threads|user-bugs)\.spec\.ts |@serial/;

export default defineConfig({
  testDir: 'tests',
  testMatch: '*.spec.ts',
  timeout: 60_000,
  expect: { timeout: 20_000 },
  fullyParallel: false,
  workers: Number(process.env.MESHSCOPE_PW_WORKERS ?? 1),
  retries: 0,
  reporter: 'list',
  use: {
    baseURL: `http://localhost:${port}/`,
    viewport: { width: 1280, height: 800 },
    launchOptions: {
      executablePath: '/usr/bin/chromium',
      args: [
        '--no-sandbox',
        '--use-angle=swiftshader',
        '--enable-unsafe-swiftshader',
        '--disable-background-networking',
        '--disable-component-update',
        '--disable-sync',
        '--no-first-run',
      ],
    },
  },
  projects: [
    { name: 'parallel', grepInvert: alone },
    // scripts/test.mjs runs it on its own (`--project serial --no-deps`) so that a failure in
    // the parallel project still lets these run.
    { name: 'serial', grep: alone, workers: 1, dependencies: ['parallel'] },
  ],
  // `--bypass-lock`: vite's command lock refuses a second preview of this project while the
  // lock's PID lives. Playwright ends its server with SIGKILL to the group (the lock stays), and
  // on session 17's CI the first project's vite was still counted alive (a process not yet
  // reaped) when the second project's started: "Found another Vite preview process", the whole
  // serial project lost. `--strictPort` and Playwright's own "already used" check still refuse
  // a port that is really taken.
  webServer: {
    command: `npx vite preview --port ${port} --strictPort --bypass-lock`,
    url: `http://localhost:${port}/`,
    reuseExistingServer: !process.env.CI,
    timeout: 30_000,
  },
});
