// Loads a wasm-bindgen `--target web` glue directory (meshscope.js + meshscope_bg.wasm) into
// this process with initSync, panic logging off: the checkout's build for the CLI and the Node
// specs, or a copy of another build's, so the benches can time two builds in one process
// (bench/build-ab.mjs, query-ab.mjs, simplify-ab.bench.mjs). Its own module, with glue.d.mts
// beside it, so the TypeScript specs share it without a declaration shadowing core.mjs.

import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

/** The checkout's glue directory. */
export const wasmDir = join(dirname(fileURLToPath(import.meta.url)), '..', 'web', 'src', 'wasm');

/** The glue and the instance's exports (its `memory`, for the specs that measure it).
 * @param {string} dir @returns {Promise<{ glue: typeof import('../web/src/wasm/meshscope.js'), exports: import('../web/src/wasm/meshscope.js').InitOutput }>} */
export async function initGlue(dir) {
  const glue = await import(pathToFileURL(join(dir, 'meshscope.js')).href);
  const exports = glue.initSync({ module: readFileSync(join(dir, 'meshscope_bg.wasm')) });
  glue.setPanicLogging(false);
  return { glue, exports };
}

/** @param {string} dir @returns {Promise<typeof import('../web/src/wasm/meshscope.js')>} */
export async function loadGlue(dir) {
  return (await initGlue(dir)).glue;
}
