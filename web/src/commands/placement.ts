// Placement operations that ask the core before they know where the model goes: align to the
// principal axes, set a size, the same size for all, the up axis. Each builds one UpdateCommand
// (one undo step, even for every model at once); every result stands on the ground.

import type { SceneEditor } from './editor';
import { UpdateCommand, change, type Change } from './update';
import { quarterTurnX, seatedOn, sizeOf, type Placement, type SizeMode } from '../state/placement';

/** `p` moved up or down so model `id` stands on the ground under it. */
async function seated(editor: SceneEditor, id: number, p: Placement): Promise<Placement> {
  return seatedOn(p, await editor.placedBox(id, p));
}

/** On its principal axes (largest spread along x), standing on the ground. */
export async function align(editor: SceneEditor, id: number): Promise<UpdateCommand | null> {
  const p = await seated(editor, id, await editor.alignedPlacement(id));
  return change(editor, 'align', id, { placement: p });
}

/** Scaled uniformly so its placed box's diagonal (or longest side) is `value`. */
export async function setSize(editor: SceneEditor, id: number, value: number, mode: SizeMode): Promise<UpdateCommand | null> {
  const m = editor.scene.get(id);
  if (!m || !(value > 0)) return null;
  const current = sizeOf(await editor.placedBox(id), mode);
  if (!(current > 0)) return null;
  const p = await seated(editor, id, { ...m.placement, scale: m.placement.scale * (value / current) });
  return change(editor, 'resize', id, { placement: p });
}

/** Every model gets model `id`'s size (the 2012 scene put the armadillo and the car together
 * this way). */
export async function sameSizeForAll(editor: SceneEditor, id: number, mode: SizeMode): Promise<UpdateCommand | null> {
  const target = sizeOf(await editor.placedBox(id), mode);
  if (!(target > 0)) return null;
  const changes: Change[] = [];
  for (const m of editor.scene.models) {
    if (m.id === id) continue;
    const current = sizeOf(await editor.placedBox(m.id), mode);
    if (!(current > 0)) continue;
    const p = await seated(editor, m.id, { ...m.placement, scale: m.placement.scale * (target / current) });
    changes.push({ id: m.id, before: { placement: m.placement }, after: { placement: p } });
  }
  const c = new UpdateCommand(editor, 'same size for all', changes);
  return c.empty ? null : c;
}

/** Y-up (as most files are) or Z-up (scanners, CAD): a quarter turn about x on top of the
 * current placement (an alignment stays), re-seated. */
export async function setUp(editor: SceneEditor, id: number, up: 'y' | 'z'): Promise<UpdateCommand | null> {
  const m = editor.scene.get(id);
  if (!m || m.up === up) return null;
  const p = await seated(editor, id, quarterTurnX(m.placement, up === 'z' ? -1 : 1));
  return change(editor, `${up.toUpperCase()}-up`, id, { placement: p, up });
}
