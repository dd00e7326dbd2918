// Loads a wasm-bindgen `--target web` glue directory (meshscope.js + meshscope_bg.wasm) into
// this Node process with initSync: the checkout's own build, or a copy of another's, so that
// two builds can be timed in one process (build-ab, simplify-ab) or one checkout (BENCH_WASM).

import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

/** @param {string} dir @returns {Promise<typeof import('../web/src/wasm/meshscope.js')>} */
export async function loadGlue(dir) {
  const glue = await import(pathToFileURL(join(dir, 'meshscope.js')).href);
  glue.initSync({ module: readFileSync(join(dir, 'meshscope_bg.wasm')) });
  glue.setPanicLogging(false);
  return glue;
}
