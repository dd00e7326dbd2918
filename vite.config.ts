import { defineConfig, type Plugin } from 'vite';

// The app lives in web/; public/ holds the default scene's models; the production bundle goes
// to dist/, which `vite preview` (and the Playwright suite) serves.
const ISOLATION = { 'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' };

// The Content-Security-Policy of the built app, also in public/_headers (tests/security.spec.ts
// checks the two agree): scripts only from this origin and no eval but WebAssembly's
// compilation, requests only to this origin, the worker from this origin. `frame-ancestors`
// works only as a header, so the meta tag leaves it out. The dev server gets none (it inlines
// its CSS and HMR client).
export const CSP = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self' blob:",
  "connect-src 'self'",
  "img-src 'self' blob: data:",
  "style-src 'self'",
  "font-src 'self'",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
].join('; ');

const cspMeta = (): Plugin => ({
  name: 'meshscope-csp',
  apply: 'build',
  transformIndexHtml: () => [{ tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CSP }, injectTo: 'head-prepend' }],
});

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  plugins: [cspMeta()],
  // three.js alone is ~550 kB minified: it and uPlot go in chunks of their own, which change
  // less often than the app's code and keep each chunk under the limit.
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 800,
    // The core's first worker starts from a chunk of its own (web/src/worker/early.ts), which
    // the entry imports first: it runs before three.js's chunk is evaluated.
    rollupOptions: { output: { manualChunks: (id) => /node_modules\/(three|uplot)\//.exec(id)?.[1] ?? (/web\/src\/worker\/(early|client)\.ts$/.test(id) ? 'early' : undefined) } },
  },
  worker: { format: 'es' },
  // Cross-origin isolation gives the worker a SharedArrayBuffer: the page sets a cancel flag in
  // it that the core's progress callback reads while the worker is busy (a postMessage would
  // wait until the work is done). Everything the app loads is same-origin, so nothing breaks.
  server: { port: 5173, headers: ISOLATION },
  // The preview serves what a static host serves with public/_headers: isolation and the CSP
  // as a header too (a worker gets its policy from its own response, not from the page's meta).
  preview: { port: 4173, strictPort: true, headers: { ...ISOLATION, 'Content-Security-Policy': `${CSP}; frame-ancestors 'none'` } },
});
