// Commands that add or take away a model: delete (the core keeps a tombstone while undo can
// bring it back) and copy. Each knows whether it is applied, so `forget` frees exactly what
// nothing can bring back any more: a deleted model when its delete leaves the history, a copy
// when its undone copy does.

import type { Command } from './history';
import type { SceneEditor } from './editor';

export class DeleteCommand implements Command {
  readonly label: string;
  private applied = false;

  constructor(
    private readonly editor: SceneEditor,
    private readonly id: number,
  ) {
    this.label = `delete ${editor.scene.get(id)?.name ?? ''}`.trim();
  }

  async do(): Promise<void> {
    await this.editor.delete(this.id);
    this.applied = true;
  }

  async undo(): Promise<void> {
    await this.editor.restore(this.id);
    this.applied = false;
  }

  forget(): void {
    if (this.applied) this.editor.background(this.editor.purge(this.id));
  }
}

export class CopyCommand implements Command {
  readonly label: string;
  /** The copy's id, once made. */
  copy: number | null = null;
  private applied = false;

  constructor(
    private readonly editor: SceneEditor,
    private readonly source: number,
  ) {
    this.label = `copy ${editor.scene.get(source)?.name ?? ''}`.trim();
  }

  async do(): Promise<void> {
    if (this.copy === null) this.copy = await this.editor.copy(this.source);
    else await this.editor.restore(this.copy);
    this.applied = true;
  }

  async undo(): Promise<void> {
    if (this.copy !== null) await this.editor.delete(this.copy);
    this.applied = false;
  }

  forget(): void {
    if (!this.applied && this.copy !== null) this.editor.background(this.editor.purge(this.copy));
  }
}

/** A delete command, or null when the model is not (or no longer) in the scene. */
export const remove = (editor: SceneEditor, id: number) => (editor.scene.get(id) ? new DeleteCommand(editor, id) : null);
export const copy = (editor: SceneEditor, id: number) => (editor.scene.get(id) ? new CopyCommand(editor, id) : null);

/** Deleting several models as one step (the "Default scene" action clears the scene this way). */
export class DeleteAllCommand implements Command {
  readonly label = 'clear the scene';

  constructor(private readonly parts: DeleteCommand[]) {}

  async do(): Promise<void> {
    for (const p of this.parts) await p.do();
  }

  async undo(): Promise<void> {
    for (const p of [...this.parts].reverse()) await p.undo();
  }

  forget(): void {
    for (const p of this.parts) p.forget();
  }
}

export const removeAll = (editor: SceneEditor, ids: number[]) => {
  const parts = ids.filter((id) => editor.scene.get(id)).map((id) => new DeleteCommand(editor, id));
  return parts.length > 0 ? new DeleteAllCommand(parts) : null;
};
