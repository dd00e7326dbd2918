import { defineConfig } from '@playwright/test';

// Debian's Chromium with SwiftShader: a real WebGL context without a GPU. The background
// networking flags keep Chromium from dialling out of this closed network at every start.
// MESHSCOPE_PW_PORT lets two runs on one machine (two developers' sessions) keep their servers apart.
const port = Number(process.env.MESHSCOPE_PW_PORT ?? 4173);

// Two projects. Most specs wait on the page, SwiftShader and timers, so two workers share the
// machine's two cores (CI: 19 min with one worker). What measures time, memory or threads, or
// cancels a job mid-run (a second worker would stretch or shrink the window it aims for), runs
// after them on one worker: the files below whole, and elsewhere the tests tagged @serial
// (cancels, responsiveness, the collide levels experiment, which times its queries).
// The grep string is "project file describe… title tags", so one pattern splits both ways.
const alone = /(^| )(memory|limits|threads|user-bugs)\.spec\.ts |@serial/;

export default defineConfig({
  testDir: 'tests',
  testMatch: '*.spec.ts',
  timeout: 60_000,
  expect: { timeout: 20_000 },
  fullyParallel: false,
  // MESHSCOPE_PW_WORKERS=1 runs the first project on one worker too (a busier machine than CI's).
  workers: Number(process.env.MESHSCOPE_PW_WORKERS ?? 2),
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
  webServer: {
    command: `npx vite preview --port ${port} --strictPort${process.env.MESHSCOPE_PW_PORT ? ' --bypass-lock' : ''}`,
    url: `http://localhost:${port}/`,
    reuseExistingServer: !process.env.CI,
    timeout: 30_000,
  },
});
