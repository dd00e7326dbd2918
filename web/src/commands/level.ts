// A simplified level as one command: the first do asks the core for the level (cancellable,
// with progress), later ones bring it back; either way the level shows and every other visible
// model of its lineage (the source among them) hides, so the view holds one level of a chain.
// Undo takes the level away, shows what it hid and selects the source again.

import type { Command } from './history';
import type { SceneEditor } from './editor';
import type { CallOptions } from '../worker/client';
import type { SimplifyOptions, SimplifyReport } from '../worker/protocol';
import { UpdateCommand, type Change } from './update';

export class LevelCommand implements Command {
  /** The level's id and report, once made. */
  level: number | null = null;
  report: SimplifyReport | null = null;
  private hidden: number[] = [];
  private applied = false;

  constructor(
    private readonly editor: SceneEditor,
    readonly label: string,
    private readonly source: number,
    private readonly options: SimplifyOptions,
    /** For the first do only: progress and cancel of the simplification. */
    private readonly call: CallOptions,
    /** The models of model `id`'s lineage (the chain of levels and copies it belongs to). */
    private readonly lineage: (id: number) => number[],
  ) {}

  async do(): Promise<void> {
    if (this.level === null) {
      this.report = await this.editor.simplify(this.source, this.options, this.call);
      this.level = this.report.id;
    } else await this.editor.restore(this.level);
    const level = this.level;
    this.hidden = this.lineage(this.source).filter((id) => id !== level && this.editor.scene.get(id)?.visible);
    for (const id of this.hidden) await this.editor.update(id, { visible: false });
    this.editor.scene.select(level);
    this.applied = true;
  }

  async undo(): Promise<void> {
    if (this.level === null) return;
    for (const id of this.hidden) await this.editor.update(id, { visible: true });
    await this.editor.delete(this.level);
    this.editor.scene.select(this.source);
    this.applied = false;
  }

  forget(): void {
    if (!this.applied && this.level !== null) this.editor.background(this.editor.purge(this.level));
  }
}

/** Shows `show` alone of its lineage and selects it (the simplify panel's row click, and Reset
 * to the original): one step, or null when nothing would change. */
export function showAlone(editor: SceneEditor, label: string, show: number, lineage: number[]): UpdateCommand | null {
  const changes: Change[] = [];
  for (const id of lineage) {
    const m = editor.scene.get(id);
    const visible = id === show;
    if (m && m.visible !== visible) changes.push({ id, before: { visible: m.visible }, after: { visible } });
  }
  return changes.length > 0 ? new UpdateCommand(editor, label, changes, show) : null;
}
