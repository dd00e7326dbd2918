// Worker side of the bounds feature: its messages (types only, imported by protocol.ts) and its
// handlers (run in the worker, over the WASM Workspace).

import type { Env, Handler } from '../core';

export interface BoundsMethods {}

export function boundsHandlers(_env: Env): { [M in keyof BoundsMethods]: Handler<BoundsMethods, M> } {
  return {};
}
