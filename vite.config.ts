import { defineConfig } from 'vite';

// The app lives in web/; public/ holds the default scene's models; the production bundle goes
// to dist/, which `vite preview` (and the Playwright suite) serves.
const ISOLATION = { 'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' };

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  // three.js alone is ~550 kB minified; the warning would fire on every build.
  build: { outDir: '../dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 800 },
  worker: { format: 'es' },
  // Cross-origin isolation gives the worker a SharedArrayBuffer: the page sets a cancel flag in
  // it that the core's progress callback reads while the worker is busy (a postMessage would
  // wait until the work is done). Everything the app loads is same-origin, so nothing breaks.
  server: { port: 5173, headers: ISOLATION },
  preview: { port: 4173, strictPort: true, headers: ISOLATION },
});
