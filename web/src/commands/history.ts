// Undo / redo over command objects. Every scene operation is one `Command` that does its work
// through the worker and can undo it; the history runs them one after another (a key pressed
// twice quickly undoes twice, and a command never starts before the one before it has
// finished). The stack is bounded; a command that falls off (or is cut off by a new branch) is
// told to `forget`, so what only undo still needed (a deleted model kept in the core) can go.

export interface Command {
  label: string;
  do(): Promise<void>;
  undo(): Promise<void>;
  /** The command can no longer be undone or redone: free what it kept for that. */
  forget?(): void;
}

const LIMIT = 100;

/** What the history just did (its listeners are told after every step, failed or not). */
export type Step = 'run' | 'undo' | 'redo';

export class History {
  private done: Command[] = [];
  private undone: Command[] = [];
  private queue: Promise<void> = Promise.resolve();
  private readonly listeners: ((step: Step) => void)[] = [];

  /** Builds a command once everything queued before it has run (so it reads the scene as the
   * earlier steps left it), does it and records it; resolves to it, or to null when there was
   * nothing to do. A command that fails is not recorded. */
  run<C extends Command>(build: () => C | null | Promise<C | null>): Promise<C | null> {
    let made: C | null = null;
    return this.enqueue('run', async () => {
      made = await build();
      if (!made) return;
      await made.do();
      for (const u of this.undone) u.forget?.();
      this.undone = [];
      this.done.push(made);
      while (this.done.length > LIMIT) this.done.shift()?.forget?.();
    }).then(() => made);
  }

  get canUndo(): boolean {
    return this.done.length > 0;
  }

  get canRedo(): boolean {
    return this.undone.length > 0;
  }

  get nextUndo(): string | null {
    return this.done.at(-1)?.label ?? null;
  }

  get nextRedo(): string | null {
    return this.undone.at(-1)?.label ?? null;
  }

  undo(): Promise<void> {
    return this.enqueue('undo', () => this.move(this.done, this.undone, (c) => c.undo()));
  }

  redo(): Promise<void> {
    return this.enqueue('redo', () => this.move(this.undone, this.done, (c) => c.do()));
  }

  /** Takes the top command of `from`, acts, and puts it on `to` (back on `from` if it failed). */
  private async move(from: Command[], to: Command[], act: (c: Command) => Promise<void>): Promise<void> {
    const c = from.pop();
    if (!c) return;
    try {
      await act(c);
      to.push(c);
    } catch (err) {
      from.push(c);
      throw err;
    }
  }

  private enqueue(kind: Step, step: () => Promise<void>): Promise<void> {
    const run = this.queue.then(step).finally(() => {
      for (const f of this.listeners) f(kind);
    });
    this.queue = run.catch(() => {});
    return run;
  }

  /** Resolves once no step is queued or running. */
  async idle(): Promise<void> {
    for (let q = this.queue; ; q = this.queue) {
      await q;
      if (q === this.queue) return;
    }
  }

  subscribe(f: (step: Step) => void): void {
    this.listeners.push(f);
  }
}

/** A trigger for a view derived from the scene (live collision, the bounds overlay): however
 * often it is pulled, `f` runs once, after the steps queued by then. A step passes through
 * halfway scenes (a redone level is back before its source hides): a query of one would compute
 * what nobody sees, and the worker runs calls in order, so the step's own calls would wait
 * behind it. */
export class AfterSteps {
  private waiting = false;

  constructor(
    private readonly history: History,
    private readonly f: () => void,
  ) {}

  /** Pulled, and `f` not run yet. */
  get pending(): boolean {
    return this.waiting;
  }

  readonly pull = (): void => {
    if (this.waiting) return;
    this.waiting = true;
    void this.history.idle().then(() => {
      this.waiting = false;
      this.f();
    });
  };
}
