import { defineConfig } from '@playwright/test';

// Debian's Chromium with SwiftShader: a real WebGL context without a GPU. The background
// networking flags keep Chromium from dialling out of this closed network at every start.
// MESHSCOPE_PW_PORT lets two runs on one machine (two developers' sessions) keep their servers apart.
const port = Number(process.env.MESHSCOPE_PW_PORT ?? 4173);

export default defineConfig({
  testDir: 'tests',
  testMatch: '*.spec.ts',
  timeout: 60_000,
  expect: { timeout: 20_000 },
  fullyParallel: false,
  workers: 1,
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
  webServer: {
    command: `npx vite preview --port ${port} --strictPort${process.env.MESHSCOPE_PW_PORT ? ' --bypass-lock' : ''}`,
    url: `http://localhost:${port}/`,
    reuseExistingServer: !process.env.CI,
    timeout: 30_000,
  },
});
