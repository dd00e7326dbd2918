// Types of glue.mjs for the TypeScript specs (tests/peers.spec.ts, limits.spec.ts); the CLI and
// the benches check the .mjs itself through its JSDoc.
type Glue = typeof import('../web/src/wasm/meshscope.js');
export declare const wasmDir: string;
export declare function initGlue(dir: string): Promise<{ glue: Glue; exports: import('../web/src/wasm/meshscope.js').InitOutput }>;
export declare function loadGlue(dir: string): Promise<Glue>;
