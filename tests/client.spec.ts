// The worker client on its own (Node, a fake worker): cancel slots, timeouts, error codes. What
// the page relies on when it cancels or gives up on a call, checked without a browser.

import { expect, test } from '@playwright/test';
import { CoreClient, CoreError, type WorkerPort } from '../web/src/worker/client';
import type { Call, Defaults, Init, Reply } from '../web/src/worker/protocol';

class FakeWorker implements WorkerPort {
  onmessage: ((event: MessageEvent<Reply>) => void) | null = null;
  onerror: ((event: ErrorEvent) => void) | null = null;
  readonly pages: (Int32Array | null)[] = [];
  readonly calls: Call[] = [];

  postMessage(message: unknown): void {
    const m = message as Call | Init;
    if (m.type === 'init') this.pages[m.page] = m.cancelFlags;
    else this.calls.push(m);
  }

  answer(reply: Reply): void {
    this.onmessage?.({ data: reply } as MessageEvent<Reply>);
  }

  raised(slot: number): boolean {
    return Atomics.load(this.pages[slot >> 6]!, slot & 63) !== 0;
  }
}

const client = (options: { timeoutMs?: number } = {}) => {
  const worker = new FakeWorker();
  return { worker, core: new CoreClient({ worker, sharedMemory: true, ...options }) };
};

test('every cancellable call holds its own slot, past 64 at once, and only its own flag rises', async () => {
  const { worker, core } = client();
  const aborts = Array.from({ length: 70 }, () => new AbortController());
  const calls = aborts.map((a) => core.call('debugBusy', { ms: 10 }, { signal: a.signal }).catch((e: CoreError) => e));
  const slots = worker.calls.map((c) => c.cancelSlot);
  expect(slots.every((s) => s !== null), 'no call is silently uncancellable').toBe(true);
  expect(new Set(slots).size).toBe(70);
  expect(worker.pages.filter(Boolean)).toHaveLength(2);
  aborts[69]!.abort();
  expect(slots.filter((s) => worker.raised(s!))).toEqual([slots[69]]);
  for (const c of worker.calls) worker.answer({ type: 'result', seq: c.seq, result: null });
  await Promise.all(calls);
});

test('a call that timed out keeps its slot, flagged, until the worker answers it', async () => {
  const { worker, core } = client();
  const first = core.call('debugBusy', { ms: 10 }, { signal: new AbortController().signal, timeoutMs: 20 });
  const err = await first.catch((e: CoreError) => e);
  expect(err).toBeInstanceOf(CoreError);
  expect((err as CoreError).code).toBe('timeout');
  const slot = worker.calls[0]!.cancelSlot!;
  expect(worker.raised(slot), 'the worker is told to drop it').toBe(true);
  // Still running in the worker: a new call must not get its slot.
  const second = core.call('debugBusy', { ms: 10 }, { signal: new AbortController().signal });
  expect(worker.calls[1]!.cancelSlot).not.toBe(slot);
  // Once the worker answers the timed-out call, the slot is free again (and lowered for its next holder).
  worker.answer({ type: 'error', seq: worker.calls[0]!.seq, code: 'cancelled', message: 'cancelled' });
  const third = core.call('debugBusy', { ms: 10 }, { signal: new AbortController().signal });
  expect(worker.calls[2]!.cancelSlot).toBe(slot);
  expect(worker.raised(slot)).toBe(false);
  for (const c of worker.calls.slice(1)) worker.answer({ type: 'result', seq: c.seq, result: null });
  await Promise.all([second, third]);
});

test('a failed call rejects with the code and line the worker sent', async () => {
  const { worker, core } = client();
  const p = core.call('debugBusy', { ms: 1 });
  worker.answer({ type: 'error', seq: worker.calls[0]!.seq, code: 'bad-input', message: 'line 3: bad', line: 3 });
  const e = (await p.catch((x: CoreError) => x)) as CoreError;
  expect([e.code, e.line, e.cancelled, e.message]).toEqual(['bad-input', 3, false, 'line 3: bad']);
  const crash = core.call('debugBusy', { ms: 1 });
  worker.answer({ type: 'error', seq: worker.calls[1]!.seq, code: 'crashed', message: 'restarted', lost: [4] });
  const c = (await crash.catch((x: CoreError) => x)) as CoreError;
  expect([c.code, c.lost]).toEqual(['crashed', [4]]);
});

/** Replaces the timers the client arms with ones the test fires by hand, so what is checked is
 * which wait is armed and for how long, never how long the machine took. */
function handTimers() {
  const live = new Map<number, { fire: () => void; ms: number }>();
  let next = 1;
  const saved = { set: globalThis.setTimeout, clear: globalThis.clearTimeout };
  globalThis.setTimeout = ((fire: () => void, ms: number) => {
    live.set(next, { fire, ms });
    return next++;
  }) as unknown as typeof setTimeout;
  globalThis.clearTimeout = ((id: number) => void live.delete(id)) as unknown as typeof clearTimeout;
  return { live, restore: () => Object.assign(globalThis, { setTimeout: saved.set, clearTimeout: saved.clear }) };
}

test('a call fails after the core\'s callTimeoutMs of silence, not of running: each progress starts the wait again', async () => {
  const timers = handTimers();
  try {
    const { worker, core } = client();
    // The core's defaults set the wait of every later call.
    const read = core.defaults();
    worker.answer({ type: 'result', seq: worker.calls[0]!.seq, result: { callTimeoutMs: 5_000 } as Defaults });
    expect((await read).callTimeoutMs).toBe(5_000);
    const busy = core.call('debugBusy', { ms: 60_000 }).catch((e: CoreError) => e);
    const seq = worker.calls[1]!.seq;
    expect([...timers.live.values()].map((t) => t.ms)).toEqual([5_000]);
    const [first] = [...timers.live.keys()];
    for (let i = 0; i < 3; i++) worker.answer({ type: 'progress', seq, stage: 'busy', fraction: i / 3 } as Reply);
    // The wait armed before the progress is gone; one wait of the full length is armed after it.
    expect(timers.live.has(first!)).toBe(false);
    expect([...timers.live.values()].map((t) => t.ms)).toEqual([5_000]);
    [...timers.live.values()][0]!.fire();
    const e = (await busy) as CoreError;
    expect([e.code, e.message]).toEqual(['timeout', 'the core did not answer for 5 s']);
  } finally {
    timers.restore();
  }
});
