// Attribute changes as commands: one or several models get new values (name, placement,
// visibility, colour, up axis); undo gives them their old values back through the same route.
// Move, rename, hide/show, colour are built here; the placement operations that ask the core
// first (align, size, up axis) in placement.ts.

import type { Command } from './history';
import type { SceneEditor } from './editor';
import type { ModelPatch } from '../state/scene';
import { samePlacement, type Placement } from '../state/placement';

export interface Change {
  id: number;
  before: ModelPatch;
  after: ModelPatch;
}

export class UpdateCommand implements Command {
  constructor(
    private readonly editor: SceneEditor,
    readonly label: string,
    private readonly changes: Change[],
    /** Selected after do and after undo (the model the step is about), if any. */
    private readonly select: number | null = null,
  ) {}

  async do(): Promise<void> {
    for (const c of this.changes) await this.editor.update(c.id, c.after);
    if (this.select !== null) this.editor.scene.select(this.select);
  }

  async undo(): Promise<void> {
    for (const c of [...this.changes].reverse()) await this.editor.update(c.id, c.before);
    if (this.select !== null) this.editor.scene.select(this.select);
  }

  /** Whether doing it would change nothing (a field left with the value it had). */
  get empty(): boolean {
    return this.changes.every((c) => same(c.before, c.after));
  }
}

/** The old values of exactly the attributes `after` sets. */
export function beforeOf(editor: SceneEditor, id: number, after: ModelPatch): ModelPatch | null {
  const m = editor.scene.get(id);
  if (!m) return null;
  const before: ModelPatch = {};
  if (after.name !== undefined) before.name = m.name;
  if (after.placement !== undefined) before.placement = m.placement;
  if (after.visible !== undefined) before.visible = m.visible;
  if (after.color !== undefined) before.color = m.color;
  if (after.up !== undefined) before.up = m.up;
  return before;
}

/** One model's change from its current values; null when the model is gone or nothing changes. */
export function change(editor: SceneEditor, label: string, id: number, after: ModelPatch): UpdateCommand | null {
  const before = beforeOf(editor, id, after);
  if (!before) return null;
  const c = new UpdateCommand(editor, `${label} ${editor.scene.get(id)?.name ?? ''}`.trim(), [{ id, before, after }]);
  return c.empty ? null : c;
}

/** A move whose start the caller knows (a gizmo drag already moved the model live). */
export function move(editor: SceneEditor, id: number, before: Placement, after: Placement): UpdateCommand | null {
  const name = editor.scene.get(id)?.name ?? '';
  const c = new UpdateCommand(editor, `move ${name}`, [{ id, before: { placement: before }, after: { placement: after } }]);
  return c.empty ? null : c;
}

export const rename = (editor: SceneEditor, id: number, name: string) => {
  const clean = name.trim();
  return clean ? change(editor, 'rename', id, { name: clean }) : null;
};
/** Hide a shown model, show a hidden one (as it is when the command's turn comes: H pressed
 * twice quickly hides, then shows). */
export const toggleVisible = (editor: SceneEditor, id: number) => {
  const visible = !editor.scene.get(id)?.visible;
  return change(editor, visible ? 'show' : 'hide', id, { visible });
};
export const setColor = (editor: SceneEditor, id: number, color: number) => change(editor, 'colour', id, { color });

function same(a: ModelPatch, b: ModelPatch): boolean {
  return (
    a.name === b.name &&
    a.visible === b.visible &&
    a.color === b.color &&
    a.up === b.up &&
    (a.placement === b.placement || (!!a.placement && !!b.placement && samePlacement(a.placement, b.placement)))
  );
}
