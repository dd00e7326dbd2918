// Worker side of the collide feature: its messages (types only, imported by protocol.ts) and its
// handlers (run in the worker, over the WASM Workspace).

import type { Env, Handler } from '../core';

export interface CollideMethods {}

export function collideHandlers(_env: Env): { [M in keyof CollideMethods]: Handler<CollideMethods, M> } {
  return {};
}
