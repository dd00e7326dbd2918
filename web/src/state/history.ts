// Undo / redo: every scene operation is a command that knows how to do and undo itself. The
// stack is bounded; a command that falls off (or is overwritten by a new branch) is told to
// `forget`, so what only undo still needed (a deleted model kept in the core) can go.

export interface Command {
  label: string;
  undo(): Promise<void> | void;
  redo(): Promise<void> | void;
  /** Called when the command can no longer be undone or redone. */
  forget?(): void;
}

const LIMIT = 100;

export class History {
  private done: Command[] = [];
  private undone: Command[] = [];
  private queue: Promise<void> = Promise.resolve();
  private readonly listeners: (() => void)[] = [];

  /** Records a command that has already been carried out. */
  push(c: Command): void {
    for (const u of this.undone) u.forget?.();
    this.undone = [];
    this.done.push(c);
    while (this.done.length > LIMIT) this.done.shift()?.forget?.();
    this.emit();
  }

  /** Forgets everything (a restored scene starts with nothing to undo). */
  clear(): void {
    for (const c of [...this.done, ...this.undone]) c.forget?.();
    this.done = [];
    this.undone = [];
    this.emit();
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

  /** Undo and redo run one after another: a key pressed twice quickly undoes twice. */
  undo(): Promise<void> {
    return this.enqueue(async () => {
      const c = this.done.pop();
      if (!c) return;
      try {
        await c.undo();
        this.undone.push(c);
      } catch (err) {
        this.done.push(c);
        throw err;
      }
    });
  }

  redo(): Promise<void> {
    return this.enqueue(async () => {
      const c = this.undone.pop();
      if (!c) return;
      try {
        await c.redo();
        this.done.push(c);
      } catch (err) {
        this.undone.push(c);
        throw err;
      }
    });
  }

  private enqueue(step: () => Promise<void>): Promise<void> {
    const run = this.queue.then(step).finally(() => this.emit());
    this.queue = run.catch(() => {});
    return run;
  }

  subscribe(f: () => void): void {
    this.listeners.push(f);
  }

  private emit(): void {
    for (const f of this.listeners) f();
  }
}
