// Worker side of the simplify feature: its messages (types only, imported by protocol.ts) and its
// handlers (run in the worker, over the WASM Workspace).

import type { Env, Handler } from '../core';

export interface SimplifyMethods {}

export function simplifyHandlers(_env: Env): { [M in keyof SimplifyMethods]: Handler<SimplifyMethods, M> } {
  return {};
}
