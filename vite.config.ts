import { defineConfig } from 'vite';

// The app lives in web/; public/ holds the default scene's models; the production bundle goes
// to dist/, which `vite preview` (and the Playwright suite) serves.
export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  // three.js alone is ~550 kB minified; the warning would fire on every build.
  build: { outDir: '../dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 800 },
  worker: { format: 'es' },
  server: { port: 5173 },
  preview: { port: 4173, strictPort: true },
});
