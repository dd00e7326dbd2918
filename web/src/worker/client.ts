// Promise RPC over the worker: one call, one promise; progress goes to the caller's callback.
// The UI talks to the core only through this.
//
// - Errors: a failed call rejects with a `CoreError` whose `code` says what happened (the core's
//   codes, `crashed`, `timeout`, `worker-dead`); callers switch on the code, never on the text.
// - Cancel: a call given an AbortSignal holds a slot in a SharedArrayBuffer; aborting raises the
//   flag, the core's progress callback sees it and the call rejects with code `cancelled`, leaving
//   the workspace as it was. A slot stays held until the worker has answered the call (even
//   after it timed out here), so a flag can never reach another call; when every slot is held a
//   new page of 64 is shared with the worker. Without cross-origin isolation there is no shared
//   memory: `canCancel` is false and the UI hides its cancel buttons.
// - Latest wins: `latest(channel, …)` keeps at most one call of a channel running and one
//   waiting; a newer request replaces the waiting one, which resolves `{ dropped: true }` unsent.
//   A drag thus never queues work behind itself.
// - Every call ends: a reply, an error, or a timeout when the worker goes silent (no result and
//   no progress) for `timeoutMs` (then its cancel flag is raised too, so the worker drops it as
//   soon as it reports again).
// - The worker may die (its script fails after it ran, or `restart` is called: a test, or a
//   caller that gave up on it). The client keeps the core's scene recipe from the replies; on
//   a death it starts a fresh worker, asks `recovery` for the bytes the recipe names and has the
//   core `replay` it under the same ids before any other call runs. The calls that were in
//   flight reject with code `crashed`; `onRestart` listeners hear what could not be rebuilt.
//   A threaded core that panicked cannot reset its shared memory: its error reply carries the
//   file bytes (`respawn`), and the trapping call rejects once a fresh worker replayed them.
//   A panic on one of its pool workers never reaches the worker (it waits in a join for work
//   that will not come): the panic hook posts it on a `BroadcastChannel` of this client's, and
//   the client restarts at once, as if the worker had been ended.
// - One report per restart: `onRestart` listeners hear every one (the worker reset its core
//   after a panic, a fresh worker replayed the scene), exactly once; the calls it failed reject
//   with code `crashed`, which their callers do not report again.

import type { Call, Defaults, ErrorCode, Init, Method, Methods, NamedBytes, ProgressStage, Reply, SceneRecipe } from './protocol';

export interface CallOptions {
  transfer?: Transferable[];
  onProgress?: (stage: ProgressStage, fraction: number) => void;
  signal?: AbortSignal;
  /** Silence (no progress, no reply) after which the call fails. */
  timeoutMs?: number;
}

/** A failed call: `code` says what happened; `line` is the input line of a bad file; `lost`
 * lists the models a crash could not rebuild. */
export class CoreError extends Error {
  constructor(
    message: string,
    readonly code: ErrorCode = 'internal',
    readonly line?: number,
    readonly lost: number[] = [],
  ) {
    super(message);
    this.name = 'CoreError';
  }

  get cancelled(): boolean {
    return this.code === 'cancelled';
  }
}

/** What the client needs of a Worker (tests give it a fake one). */
export interface WorkerPort {
  postMessage(message: unknown, options?: { transfer?: Transferable[] }): void;
  onmessage: ((event: MessageEvent<Reply>) => void) | null;
  onerror: ((event: ErrorEvent) => void) | null;
  terminate?(): void;
}

/** What a replay reads besides the recipe: the loaded entries' bytes by id, and the material
 * libraries in the recipe's order. */
export interface ReplayBytes {
  files: { id: number; bytes: ArrayBuffer }[];
  libraries: NamedBytes[];
}

export interface ClientOptions {
  /** Default: the module worker next to this file. */
  worker?: WorkerPort;
  /** Starts a worker again after one died (default: the module worker, unless `worker` was
   * given; without one a death is final). */
  spawn?: () => WorkerPort;
  /** Whether calls can be cancelled through shared memory (default: the page's isolation). */
  sharedMemory?: boolean;
  /** Silence after which a call fails, unless the call says otherwise (`Defaults.callTimeoutMs`). */
  timeoutMs?: number;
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

const PAGE = 64;
/** Until the core's defaults are read (the first call is `defaults` itself). */
const BOOT_TIMEOUT_MS = 120_000;

export type Latest<T> = { dropped: true } | { dropped: false; result: T };

interface Waiting {
  method: Method;
  args: unknown;
  options: CallOptions;
  resolve: (v: unknown) => void;
  reject: (e: unknown) => void;
}

/** A fresh core worker (the module next to this file). */
export const moduleWorker = () => new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' }) as unknown as WorkerPort;

export class CoreClient {
  private worker: WorkerPort;
  private readonly spawn: (() => WorkerPort) | null;
  /** The core's scene recipe as the last reply left it. */
  recipe: SceneRecipe | null = null;
  private readonly recipeListeners: ((r: SceneRecipe) => void)[] = [];
  private readonly restartListeners: ((lost: number[], message: string) => void)[] = [];
  /** Where a replay after a death reads the bytes of the files (the page's saved scene). */
  recovery: ((recipe: SceneRecipe) => Promise<ReplayBytes>) | null = null;
  /** Set while a fresh worker replays the scene: calls wait for it. */
  private restarting: Promise<unknown> | null = null;
  /** Whether the worker has answered anything (an error before that is a failed start). */
  private answered = false;
  private readonly pending = new Map<number, Pending>();
  /** Calls that timed out here but that the worker has not answered: their slots stay held. */
  private readonly unanswered = new Map<number, number | null>();
  private seq = 0;
  /** Set once the worker itself has died: later calls fail at once instead of hanging. */
  private dead: string | null = null;
  private readonly shared: boolean;
  private readonly pages: Int32Array[] = [];
  private readonly freeSlots: number[] = [];
  private readonly channels = new Map<string, { running: boolean; waiting: Waiting | null }>();
  /** Where the current worker's pool posts a panic (threaded cores only). */
  private panics: BroadcastChannel | null = null;
  timeoutMs: number;
  private startedNow: () => void = () => {};
  /** Resolves once the first worker's script runs (see Reply `started`). */
  readonly started = new Promise<void>((resolve) => (this.startedNow = resolve));

  constructor(options: ClientOptions = {}) {
    this.spawn = options.spawn ?? (options.worker ? null : moduleWorker);
    this.worker = options.worker ?? moduleWorker();
    this.shared = options.sharedMemory ?? (typeof SharedArrayBuffer !== 'undefined' && globalThis.crossOriginIsolated === true);
    this.timeoutMs = options.timeoutMs ?? BOOT_TIMEOUT_MS;
    this.attach();
  }

  /** Shares the cancel flags with the current worker and listens to it. */
  private attach(): void {
    if (this.shared && this.spawn && typeof BroadcastChannel !== 'undefined') {
      // Unique to this worker: a channel's name is shared by every tab of the origin.
      const panics = new BroadcastChannel(`meshscope-panic-${Date.now()}-${Math.random().toString(36).slice(2)}`);
      panics.onmessage = (event: MessageEvent<unknown>) => {
        if (this.panics === panics) void this.restart(`internal error in the core (${String(event.data)})`);
      };
      this.panics = panics;
    }
    if (this.shared) this.addPage();
    else this.worker.postMessage({ type: 'init', page: 0, cancelFlags: null } satisfies Init);
    this.worker.onmessage = (event: MessageEvent<Reply>) => this.receive(event.data);
    // worker.ts catches every failure of a call and replies with it, so an error event here
    // means the worker script itself failed: before any answer it could not start (nothing
    // will answer any more); after one, it died and a fresh one takes over.
    this.worker.onerror = (event: ErrorEvent) => {
      event.preventDefault();
      const why = `the core worker failed: ${event.message || 'it could not be started'}`;
      if (this.answered && this.spawn) void this.restart(why);
      else this.failAll(why);
    };
  }

  /** Every recipe the core reports (after each call that changed the scene). */
  onRecipe(listener: (r: SceneRecipe) => void): void {
    this.recipeListeners.push(listener);
  }

  /** After a fresh worker replayed the scene: the ids it could not rebuild. */
  onRestart(listener: (lost: number[], message: string) => void): void {
    this.restartListeners.push(listener);
  }

  /** Ends the worker (if it is still there) and starts a fresh one that replays the last
   * recipe before any other call runs; the calls in flight reject with code `crashed`, and the
   * listeners hear the restart once the replay is done. Resolves to the ids that could not be
   * rebuilt. */
  restart(reason = 'the core worker was stopped', bytes?: ReplayBytes): Promise<number[]> {
    if (!this.spawn) {
      this.failAll(reason);
      return Promise.resolve([]);
    }
    this.worker.onmessage = null;
    this.worker.onerror = null;
    this.worker.terminate?.();
    this.panics?.close();
    this.panics = null;
    const message = `${reason}; the core was restarted`;
    for (const seq of [...this.pending.keys()]) this.settle(seq)?.reject(new CoreError(message, 'crashed'));
    // The old worker took its slots with it: a fresh worker gets fresh pages.
    this.unanswered.clear();
    this.pages.length = 0;
    this.freeSlots.length = 0;
    this.worker = this.spawn();
    this.attach();
    const recipe = this.recipe;
    const replay = (async (): Promise<number[]> => {
      if (!recipe || recipe.entries.length === 0) return [];
      const shown = recipe.entries.filter((e) => e.state !== 'retained').map((e) => e.id);
      try {
        const from = bytes ?? (this.recovery ? await this.recovery(recipe) : null);
        if (!from) return shown;
        return (await this.send('replay', { recipe, ...from })).lost;
      } catch {
        return shown;
      }
    })();
    this.restarting = replay;
    return replay.then((lost) => {
      if (this.restarting === replay) this.restarting = null;
      this.restarted(lost, message);
      return lost;
    });
  }

  /** The one place a restart is reported. */
  private restarted(lost: number[], message: string): void {
    for (const f of this.restartListeners) f(lost, message);
  }

  private defaultsRead: Promise<Defaults> | null = null;

  /** The core's defaults and limits, read once; they also set the calls' timeout. */
  defaults(): Promise<Defaults> {
    this.defaultsRead ??= this.call('defaults', {}).then((d) => {
      this.timeoutMs = d.callTimeoutMs;
      return d;
    });
    return this.defaultsRead;
  }

  /** Whether calls can be cancelled while they run. */
  get canCancel(): boolean {
    return this.shared;
  }

  /** Shares 64 more cancel slots with the worker. */
  private addPage(): void {
    const page = this.pages.length;
    const flags = new Int32Array(new SharedArrayBuffer(PAGE * 4));
    this.pages.push(flags);
    for (let i = PAGE - 1; i >= 0; i--) this.freeSlots.push(page * PAGE + i);
    const panicChannel = page === 0 ? this.panics?.name : undefined;
    this.worker.postMessage({ type: 'init', page, cancelFlags: flags, ...(panicChannel ? { panicChannel } : {}) } satisfies Init);
  }

  private flag(slot: number, value: 0 | 1): void {
    const page = this.pages[Math.floor(slot / PAGE)];
    if (page) Atomics.store(page, slot % PAGE, value);
  }

  private takeSlot(): number {
    if (this.freeSlots.length === 0) this.addPage();
    return this.freeSlots.pop()!;
  }

  call<M extends Method>(method: M, args: Methods[M]['args'], options: CallOptions = {}): Promise<Methods[M]['result']> {
    const gate = this.restarting;
    if (gate) return gate.then(() => this.call(method, args, options));
    return this.send(method, args, options);
  }

  private send<M extends Method>(method: M, args: Methods[M]['args'], options: CallOptions = {}): Promise<Methods[M]['result']> {
    const seq = ++this.seq;
    if (this.dead) return Promise.reject(new CoreError(this.dead, 'worker-dead'));
    if (options.signal?.aborted) return Promise.reject(new CoreError('cancelled', 'cancelled'));
    return new Promise((resolve, reject) => {
      const slot = options.signal && this.shared ? this.takeSlot() : null;
      if (slot !== null) this.flag(slot, 0);
      const onAbort = () => {
        if (slot !== null) this.flag(slot, 1);
      };
      options.signal?.addEventListener('abort', onAbort);
      const p: Pending = {
        resolve: resolve as (v: never) => void,
        reject,
        onProgress: options.onProgress,
        slot,
        timeoutMs: options.timeoutMs ?? this.timeoutMs,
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
      this.settle(seq, true);
      p.reject(new CoreError(`the core did not answer for ${Math.round(p.timeoutMs / 1000)} s`, 'timeout'));
    }, p.timeoutMs);
  }

  /** Forgets a call here: its timer and its abort listener. Its slot is freed only once the
   * worker has answered (`answered`); a call given up before that raises its flag and keeps the
   * slot until the answer comes. */
  private settle(seq: number, givenUp = false): Pending | undefined {
    const p = this.pending.get(seq);
    if (!p) return undefined;
    this.pending.delete(seq);
    if (p.timer !== null) clearTimeout(p.timer);
    p.detach();
    if (givenUp) {
      if (p.slot !== null) this.flag(p.slot, 1);
      this.unanswered.set(seq, p.slot);
    } else if (p.slot !== null) this.freeSlots.push(p.slot);
    return p;
  }

  private receive(reply: Reply): void {
    if (reply.type === 'started') {
      this.startedNow();
      return;
    }
    if (reply.type !== 'progress') {
      this.answered = true;
      if (reply.recipe) {
        this.recipe = reply.recipe;
        for (const f of this.recipeListeners) f(reply.recipe);
      }
    }
    if (reply.type !== 'progress' && this.unanswered.has(reply.seq)) {
      const slot = this.unanswered.get(reply.seq) ?? null;
      this.unanswered.delete(reply.seq);
      if (slot !== null) this.freeSlots.push(slot);
      return;
    }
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
        if (reply.respawn) {
          // The call fails once the fresh worker has the scene back, with what it lost.
          void this.restart(reply.message, reply.respawn).then((lost) => p.reject(new CoreError(`${reply.message}; the core was restarted`, 'crashed', undefined, lost)));
          return;
        }
        // The worker reset its core after a panic and replayed the scene itself.
        if (reply.code === 'crashed') this.restarted(reply.lost ?? [], reply.message);
        p.reject(new CoreError(reply.message, reply.code, reply.line, reply.lost ?? []));
        return;
    }
  }

  private failAll(message: string): void {
    this.dead = message;
    for (const seq of [...this.pending.keys()]) this.settle(seq)?.reject(new CoreError(message, 'worker-dead'));
  }
}
