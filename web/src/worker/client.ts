// Promise RPC over the worker: one call, one promise; progress messages go to the caller's
// callback. The UI talks to the core only through this.

import type { Call, Method, Methods, Reply } from './protocol';

export interface CallOptions {
  transfer?: Transferable[];
  onProgress?: (stage: string, fraction: number) => void;
}

/** A failed call. `crashed`: the core panicked and was restarted (models in `lost` are gone). */
export class CoreError extends Error {
  constructor(
    message: string,
    readonly crashed = false,
    readonly lost: number[] = [],
  ) {
    super(message);
    this.name = 'CoreError';
  }
}

interface Pending {
  resolve: (value: never) => void;
  reject: (err: CoreError) => void;
  onProgress: CallOptions['onProgress'];
}

export class CoreClient {
  private readonly worker = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' });
  private readonly pending = new Map<number, Pending>();
  private seq = 0;
  /** Set once the worker itself has died: later calls fail at once instead of hanging. */
  private dead: string | null = null;

  constructor() {
    this.worker.onmessage = (event: MessageEvent<Reply>) => this.receive(event.data);
    // worker.ts catches every failure of a call and replies with it, so an error event here
    // means the worker script itself could not load or run: nothing will answer any more.
    this.worker.onerror = (event: ErrorEvent) => {
      event.preventDefault();
      this.failAll(`the core worker failed: ${event.message || 'it could not be started'}`);
    };
  }

  call<M extends Method>(method: M, args: Methods[M]['args'], options: CallOptions = {}): Promise<Methods[M]['result']> {
    const seq = ++this.seq;
    if (this.dead) return Promise.reject(new CoreError(this.dead));
    return new Promise((resolve, reject) => {
      this.pending.set(seq, { resolve: resolve as (v: never) => void, reject, onProgress: options.onProgress });
      const message: Call<M> = { type: 'call', seq, method, args };
      this.worker.postMessage(message, { transfer: options.transfer ?? [] });
    });
  }

  private receive(reply: Reply): void {
    const p = this.pending.get(reply.seq);
    if (!p) return;
    switch (reply.type) {
      case 'progress':
        p.onProgress?.(reply.stage, reply.fraction);
        return;
      case 'result':
        this.pending.delete(reply.seq);
        p.resolve(reply.result as never);
        return;
      case 'error':
        this.pending.delete(reply.seq);
        p.reject(new CoreError(reply.message, reply.crashed, reply.lost));
        return;
    }
  }

  private failAll(message: string): void {
    this.dead = message;
    for (const p of this.pending.values()) p.reject(new CoreError(message));
    this.pending.clear();
  }
}
