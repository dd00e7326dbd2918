// Promise RPC over the worker: one call, one promise; progress goes to the caller's callback.
// The UI talks to the core only through this.
//
// - Cancel: a call given an AbortSignal gets a slot in a SharedArrayBuffer; aborting raises
//   the flag, the core's progress callback sees it and the call rejects with kind 'cancelled',
//   leaving the workspace as it was. Without cross-origin isolation there is no shared memory:
//   `canCancel` is false and the UI hides its cancel buttons.
// - Latest wins: `latest(channel, …)` keeps at most one call of a channel running and one
//   waiting; a newer request replaces the waiting one, which resolves `{ dropped: true }` unsent. A drag
//   thus never queues work behind itself.
// - Every call ends: a reply, an error, or a timeout when the worker goes silent (no result and
//   no progress) for `timeoutMs`.

import type { Call, ErrorKind, Init, Method, Methods, Reply } from './protocol';

export interface CallOptions {
  transfer?: Transferable[];
  onProgress?: (stage: string, fraction: number) => void;
  signal?: AbortSignal;
  /** Silence (no progress, no reply) after which the call fails. */
  timeoutMs?: number;
}

/** A failed call. `kind`: 'cancelled' by the user, 'crashed' when the core panicked and was
 * restarted (models in `lost` are gone), or 'error'. */
export class CoreError extends Error {
  constructor(
    message: string,
    readonly kind: ErrorKind = 'error',
    readonly lost: number[] = [],
  ) {
    super(message);
    this.name = 'CoreError';
  }

  get cancelled(): boolean {
    return this.kind === 'cancelled';
  }
}

interface Pending {
  resolve: (value: never) => void;
  reject: (err: CoreError) => void;
  onProgress: CallOptions['onProgress'];
  slot: number | null;
  timeoutMs: number;
  timer: ReturnType<typeof setTimeout> | null;
  detach: () => void;
}

const SLOTS = 64;
const DEFAULT_TIMEOUT_MS = 120_000;

export type Latest<T> = { dropped: true } | { dropped: false; result: T };

interface Waiting {
  method: Method;
  args: unknown;
  options: CallOptions;
  resolve: (v: unknown) => void;
  reject: (e: unknown) => void;
}

export class CoreClient {
  private readonly worker = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' });
  private readonly pending = new Map<number, Pending>();
  private seq = 0;
  /** Set once the worker itself has died: later calls fail at once instead of hanging. */
  private dead: string | null = null;
  private readonly flags: Int32Array | null;
  private readonly freeSlots: number[] = [];
  private readonly channels = new Map<string, { running: boolean; waiting: Waiting | null }>();

  constructor() {
    this.flags = typeof SharedArrayBuffer !== 'undefined' && globalThis.crossOriginIsolated ? new Int32Array(new SharedArrayBuffer(SLOTS * 4)) : null;
    if (this.flags) for (let i = SLOTS - 1; i >= 0; i--) this.freeSlots.push(i);
    const init: Init = { type: 'init', cancelFlags: this.flags };
    this.worker.postMessage(init);
    this.worker.onmessage = (event: MessageEvent<Reply>) => this.receive(event.data);
    // worker.ts catches every failure of a call and replies with it, so an error event here
    // means the worker script itself could not load or run: nothing will answer any more.
    this.worker.onerror = (event: ErrorEvent) => {
      event.preventDefault();
      this.failAll(`the core worker failed: ${event.message || 'it could not be started'}`);
    };
  }

  /** Whether calls can be cancelled while they run. */
  get canCancel(): boolean {
    return this.flags !== null;
  }

  call<M extends Method>(method: M, args: Methods[M]['args'], options: CallOptions = {}): Promise<Methods[M]['result']> {
    const seq = ++this.seq;
    if (this.dead) return Promise.reject(new CoreError(this.dead));
    if (options.signal?.aborted) return Promise.reject(new CoreError('cancelled', 'cancelled'));
    return new Promise((resolve, reject) => {
      const slot = options.signal && this.flags ? (this.freeSlots.pop() ?? null) : null;
      if (slot !== null && this.flags) Atomics.store(this.flags, slot, 0);
      const onAbort = () => {
        if (slot !== null && this.flags) Atomics.store(this.flags, slot, 1);
      };
      options.signal?.addEventListener('abort', onAbort);
      const p: Pending = {
        resolve: resolve as (v: never) => void,
        reject,
        onProgress: options.onProgress,
        slot,
        timeoutMs: options.timeoutMs ?? DEFAULT_TIMEOUT_MS,
        timer: null,
        detach: () => options.signal?.removeEventListener('abort', onAbort),
      };
      this.pending.set(seq, p);
      this.arm(seq, p);
      const message: Call<M> = { type: 'call', seq, method, args, cancelSlot: slot };
      this.worker.postMessage(message, { transfer: options.transfer ?? [] });
    });
  }

  /** Latest wins within `channel`: resolves to `{ dropped: true }` when a newer request
   * replaced this one before it started. */
  latest<M extends Method>(channel: string, method: M, args: Methods[M]['args'], options: CallOptions = {}): Promise<Latest<Methods[M]['result']>> {
    let ch = this.channels.get(channel);
    if (!ch) {
      ch = { running: false, waiting: null };
      this.channels.set(channel, ch);
    }
    const state = ch;
    return new Promise((resolve, reject) => {
      state.waiting?.resolve({ dropped: true });
      state.waiting = { method, args, options, resolve: resolve as (v: unknown) => void, reject };
      this.pump(state);
    });
  }

  private pump(state: { running: boolean; waiting: Waiting | null }): void {
    if (state.running || !state.waiting) return;
    const w = state.waiting;
    state.waiting = null;
    state.running = true;
    this.call(w.method, w.args as never, w.options)
      .then((result) => w.resolve({ dropped: false, result }), w.reject)
      .finally(() => {
        state.running = false;
        this.pump(state);
      });
  }

  private arm(seq: number, p: Pending): void {
    if (p.timer !== null) clearTimeout(p.timer);
    p.timer = setTimeout(() => {
      this.settle(seq);
      p.reject(new CoreError(`the core did not answer for ${Math.round(p.timeoutMs / 1000)} s`));
    }, p.timeoutMs);
  }

  /** Forgets a call: its timer, its abort listener and its cancel slot. */
  private settle(seq: number): Pending | undefined {
    const p = this.pending.get(seq);
    if (!p) return undefined;
    this.pending.delete(seq);
    if (p.timer !== null) clearTimeout(p.timer);
    p.detach();
    if (p.slot !== null) this.freeSlots.push(p.slot);
    return p;
  }

  private receive(reply: Reply): void {
    const p = this.pending.get(reply.seq);
    if (!p) return;
    switch (reply.type) {
      case 'progress':
        this.arm(reply.seq, p);
        p.onProgress?.(reply.stage, reply.fraction);
        return;
      case 'result':
        this.settle(reply.seq);
        p.resolve(reply.result as never);
        return;
      case 'error':
        this.settle(reply.seq);
        p.reject(new CoreError(reply.message, reply.kind, reply.lost));
        return;
    }
  }

  private failAll(message: string): void {
    this.dead = message;
    for (const seq of [...this.pending.keys()]) this.settle(seq)?.reject(new CoreError(message));
  }
}
